#pragma once
// The map on the wire: OctoMap binary streams (writeBinaryConst: occupied/free per leaf, 2 bits a
// node) compressed with zstd (content checksum on). A full snapshot carries the whole tree; a
// region update carries only the voxels that were first observed or flipped since the previous
// update, as a small OcTree, plus their bounding box. Sequence numbers are contiguous across both
// kinds, so a receiver detects a lost update and waits for the next full snapshot.
#include <cstdint>
#include <vector>

#include "common/math/types.h"

namespace tunnelfly::map_codec {

struct MapUpdate {
  std::uint64_t sequence = 0;   // 1, 2, 3, ... per encoder
  bool full = false;            // true: replaces the receiver's map
  double resolution_m = 0.0;    // leaf size of the encoded tree
  Vec3 box_min = Vec3::Zero();  // world-frame bounds of the region's voxels [m] (region only)
  Vec3 box_max = Vec3::Zero();
  std::vector<std::uint8_t> zstd_bytes;
};

// Occupied voxels for display: centres [m, world] of cubes of edge size_m.
struct VoxelCloud {
  double size_m = 0.0;
  std::vector<Vec3> centers;
};

}  // namespace tunnelfly::map_codec
