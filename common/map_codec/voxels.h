#pragma once
// Occupied voxels of an OcTree (OctoMap forward-declared), shared by the vehicle's map and the
// ground's decoder so both expand pruned blocks the same way.
#include "common/map_codec/map_update.h"

namespace octomap {
class OcTree;
}

namespace tunnelfly::map_codec {

// Occupied leaves expanded to full-resolution voxel centres [m, world]; size_m = resolution.
VoxelCloud occupied_voxels(const octomap::OcTree& tree);

}  // namespace tunnelfly::map_codec
