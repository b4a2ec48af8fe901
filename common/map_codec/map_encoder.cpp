#include "common/map_codec/map_encoder.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "common/map_codec/octree_bytes.h"

namespace tunnelfly::map_codec {
namespace {

constexpr int kKeyOffset = 32768;

bool to_key(const Eigen::Vector3i& index, octomap::OcTreeKey* key) {
  for (int a = 0; a < 3; ++a) {
    const int k = index[a] + kKeyOffset;
    if (k < 0 || k > 65535) return false;
    (*key)[a] = static_cast<octomap::key_type>(k);
  }
  return true;
}

}  // namespace

MapEncoder::MapEncoder(int zstd_level) : zstd_level_(zstd_level) {
  if (zstd_level < 1 || zstd_level > 19) {
    throw std::invalid_argument("MapEncoder zstd_level = " + std::to_string(zstd_level) +
                                " outside [1, 19]");
  }
}

MapUpdate MapEncoder::encode_full(const octomap::OcTree& tree) {
  MapUpdate update;
  update.sequence = next_sequence_++;
  update.full = true;
  update.resolution_m = tree.getResolution();
  double x, y, z;
  tree.getMetricMin(x, y, z);
  update.box_min = Vec3(x, y, z);
  tree.getMetricMax(x, y, z);
  update.box_max = Vec3(x, y, z);
  update.zstd_bytes = compress_tree(tree, zstd_level_);
  return update;
}

MapUpdate MapEncoder::encode_region(const octomap::OcTree& tree,
                                    const std::vector<Eigen::Vector3i>& changed_voxels) {
  MapUpdate update;
  update.sequence = next_sequence_++;
  update.full = false;
  update.resolution_m = tree.getResolution();
  octomap::OcTree region(tree.getResolution());
  Eigen::Vector3i lo = Eigen::Vector3i::Constant(65535), hi = Eigen::Vector3i::Constant(-65535);
  for (const Eigen::Vector3i& index : changed_voxels) {
    octomap::OcTreeKey key;
    if (!to_key(index, &key)) continue;
    const octomap::OcTreeNode* node = tree.search(key);
    if (node == nullptr) continue;
    const float log_odds = tree.isNodeOccupied(node) ? region.getClampingThresMaxLog()
                                                     : region.getClampingThresMinLog();
    region.setNodeValue(key, log_odds, /*lazy_eval=*/true);
    lo = lo.cwiseMin(index);
    hi = hi.cwiseMax(index);
  }
  if ((lo.array() <= hi.array()).all()) {
    update.box_min = lo.cast<double>() * update.resolution_m;
    update.box_max = (hi + Eigen::Vector3i::Ones()).cast<double>() * update.resolution_m;
  }
  update.zstd_bytes = compress_tree(region, zstd_level_);
  return update;
}

}  // namespace tunnelfly::map_codec
