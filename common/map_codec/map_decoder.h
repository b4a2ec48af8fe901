#pragma once
// Ground side of the map transport: applies a stream of MapUpdates to its own OcTree. Corrupt or
// out-of-order input is reported in the result, never thrown and never crashes: every byte stream
// is decompressed with a size cap and checksum and its OctoMap structure is checked before OctoMap
// parses it.
#include <cstdint>
#include <memory>
#include <optional>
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
  // Expansion limits (occupied_voxels() makes one point per voxel, a region writes each voxel):
  // far above a flight's map (~10^5 occupied voxels, regions of ~10^4), far below what a pruned
  // leaf near the root stands for (2^45). Found by tests/fuzz/fuzz_map_decoder.
  static constexpr std::uint64_t kMaxOccupiedVoxels = std::uint64_t{1} << 22;
  static constexpr std::uint64_t kMaxRegionVoxels = std::uint64_t{1} << 22;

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
  std::optional<ApplyResult> check_limits(const octomap::OcTree& region, const MapUpdate& update,
                                          std::uint64_t* occupied) const;

  std::unique_ptr<octomap::OcTree> tree_;
  std::uint64_t last_sequence_ = 0;
  bool need_full_ = true;
  // Occupied voxels of the tree at most: exact at a full snapshot, plus each region's since.
  std::uint64_t occupied_bound_ = 0;
};

}  // namespace tunnelfly::map_codec
