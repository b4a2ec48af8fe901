#pragma once
// Occupied voxels of an OcTree (OctoMap forward-declared), shared by the vehicle's map and the
// ground's decoder so both expand pruned blocks the same way.
#include <cstdint>

#include "common/map_codec/map_update.h"

namespace octomap {
class OcTree;
}

namespace tunnelfly::map_codec {

// Occupied leaves expanded to full-resolution voxel centres [m, world]; size_m = resolution.
VoxelCloud occupied_voxels(const octomap::OcTree& tree);
// How many full-resolution voxels the leaves cover (occupied ones only, or all), without
// expanding them: a pruned leaf near the root stands for up to 2^45 voxels.
std::uint64_t expanded_voxel_count(const octomap::OcTree& tree, bool occupied_only);

}  // namespace tunnelfly::map_codec
