#pragma once
// Ground side of the map transport: applies a stream of MapUpdates to its own OcTree. Corrupt or
// out-of-order input is reported in the result, never thrown and never crashes: every byte stream
// is decompressed with a size cap and checksum and its OctoMap structure is checked before OctoMap
// parses it.
#include <cstdint>
#include <memory>
#include <string>

#include "common/map_codec/map_update.h"

namespace octomap {
class OcTree;
}

namespace tunnelfly::map_codec {

enum class ApplyStatus {
  kApplied,
  kNeedFullSnapshot,  // no map yet, or a sequence number was skipped: wait for a full snapshot
  kStale,             // sequence at or below the last applied one: ignored
  kCorrupt,           // bytes or fields invalid: ignored (a corrupt region also breaks the chain)
};

struct ApplyResult {
  ApplyStatus status;
  std::string message;
  bool applied() const { return status == ApplyStatus::kApplied; }
};

class MapDecoder {
 public:
  MapDecoder();
  ~MapDecoder();
  MapDecoder(MapDecoder&&) noexcept;
  MapDecoder& operator=(MapDecoder&&) noexcept;

  ApplyResult apply(const MapUpdate& update);

  bool has_map() const;
  bool needs_full_snapshot() const { return need_full_; }
  std::uint64_t last_sequence() const { return last_sequence_; }
  // Occupied voxels at full resolution (empty before the first snapshot).
  VoxelCloud occupied_voxels() const;
  // nullptr before the first full snapshot.
  const octomap::OcTree* tree() const { return tree_.get(); }

 private:
  ApplyResult apply_full(const MapUpdate& update);
  ApplyResult apply_region(const MapUpdate& update);

  std::unique_ptr<octomap::OcTree> tree_;
  std::uint64_t last_sequence_ = 0;
  bool need_full_ = true;
};

}  // namespace tunnelfly::map_codec
