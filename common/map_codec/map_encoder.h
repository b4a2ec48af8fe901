#pragma once
// Vehicle side of the map transport. OctoMap is only forward-declared here.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "common/map_codec/map_update.h"

namespace octomap {
class OcTree;
}

namespace tunnelfly::map_codec {

class MapEncoder {
 public:
  // zstd_level in [1, 19]; 3 is zstd's default (bench_mapping gives sizes and times).
  explicit MapEncoder(int zstd_level = 3);

  // The whole tree, not modified (writeBinaryConst).
  MapUpdate encode_full(const octomap::OcTree& tree);
  // The current state of the given voxels (global index = OctoMap key - 2^15; centre at
  // (index + 0.5) * resolution). Voxels unknown in the tree are skipped.
  MapUpdate encode_region(const octomap::OcTree& tree,
                          const std::vector<Eigen::Vector3i>& changed_voxels);

  std::uint64_t next_sequence() const { return next_sequence_; }

 private:
  int zstd_level_;
  std::uint64_t next_sequence_ = 1;
};

}  // namespace tunnelfly::map_codec
