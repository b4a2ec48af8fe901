#pragma once
// Map files for offline tools. write_bt is in tunnelfly::map_codec (OctoMap only);
// write_pcd/read_pcd are in tunnelfly::map_export (PCL io, which drags VTK: link only where
// needed).
#include <string>

#include "common/map_codec/map_update.h"

namespace octomap {
class OcTree;
}

namespace tunnelfly::map_codec {

// OctoMap .bt (writeBinary prunes and thresholds, so it runs on a copy; the tree is untouched).
// Throws std::runtime_error naming the path when the file cannot be written.
void write_bt(const octomap::OcTree& tree, const std::string& path);

enum class PcdEncoding { kAscii, kBinary };
// Occupied voxel centres as a PCL PointXYZ cloud. Throws std::invalid_argument for an empty
// cloud and std::runtime_error naming the path when it cannot be written.
void write_pcd(const VoxelCloud& voxels, const std::string& path, PcdEncoding encoding);
// Reads the points of a .pcd written by write_pcd (size_m is left 0: PCD has no voxel size).
VoxelCloud read_pcd(const std::string& path);

}  // namespace tunnelfly::map_codec
