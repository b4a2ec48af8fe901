#include "vehicle/mapping/occupancy_map.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "common/map_codec/voxels.h"

namespace tunnelfly::mapping {
namespace {

constexpr int kKeyOffset = 32768;  // octomap::OcTree tree_max_val for 16-level trees

struct IndexHash {
  std::size_t operator()(const VoxelIndex& i) const {
    return static_cast<std::size_t>(i.x()) * 73856093u ^
           static_cast<std::size_t>(i.y()) * 19349663u ^
           static_cast<std::size_t>(i.z()) * 83492791u;
  }
};

VoxelIndex to_index(const octomap::OcTreeKey& key) {
  return {key[0] - kKeyOffset, key[1] - kKeyOffset, key[2] - kKeyOffset};
}

}  // namespace

struct OccupancyMap::Impl {
  explicit Impl(const OccupancyMapConfig& c) : tree(c.resolution_m) {
    tree.setProbHit(c.prob_hit);
    tree.setProbMiss(c.prob_miss);
    tree.setClampingThresMin(c.clamp_min);
    tree.setClampingThresMax(c.clamp_max);
    tree.setOccupancyThres(c.occupancy_threshold);
    // Not OctoMap's own BBX limit: with it, insertPointCloud drops max-range rays entirely
    // instead of clearing space up to the range. insert() clips to the bound instead.
    tree.enableChangeDetection(true);
  }
  octomap::OcTree tree;
  std::unordered_set<VoxelIndex, IndexHash> pending_transport;
};

OccupancyMap::OccupancyMap(const OccupancyMapConfig& config) : config_(config) {
  validate(config);
  impl_ = std::make_unique<Impl>(config);
}

OccupancyMap::~OccupancyMap() = default;
OccupancyMap::OccupancyMap(OccupancyMap&&) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&&) noexcept = default;

std::vector<VoxelChange> OccupancyMap::insert(const Vec3& p_world_sensor,
                                              const std::vector<Vec3>& points_world,
                                              const std::vector<Vec3>& clear_endpoints_world) {
  octomap::OcTree& tree = impl_->tree;
  std::vector<VoxelChange> changes;
  // The bound is a box, so rays from an origin inside it to points inside it stay inside.
  const double bound = config_.bound_half_extent_m;
  const auto in_bound = [bound](const Vec3& p) { return p.cwiseAbs().maxCoeff() <= bound; };
  if (!in_bound(p_world_sensor)) return changes;
  const auto to_point = [](const Vec3& p) {
    return octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                            static_cast<float>(p.z()));
  };
  const octomap::point3d origin = to_point(p_world_sensor);
  const double max_range = config_.max_insert_range_m;

  // Same update as OccupancyOcTreeBase::computeUpdate without a BBX, plus free-only rays.
  octomap::KeySet free_cells, occupied_cells;
  octomap::KeyRay ray;
  const auto clear_towards = [&](const Vec3& end) {
    const Vec3 d = end - p_world_sensor;
    const double range = d.norm();
    const Vec3 clipped = range > max_range ? Vec3(p_world_sensor + d * (max_range / range)) : end;
    if (tree.computeRayKeys(origin, to_point(clipped), ray))
      free_cells.insert(ray.begin(), ray.end());
  };
  for (const Vec3& p : points_world) {
    if (!in_bound(p)) continue;
    clear_towards(p);
    octomap::OcTreeKey key;
    if ((p - p_world_sensor).norm() <= max_range && tree.coordToKeyChecked(to_point(p), key)) {
      occupied_cells.insert(key);
    }
  }
  for (const Vec3& e : clear_endpoints_world) {
    if (in_bound(e)) clear_towards(e);
  }
  for (const octomap::OcTreeKey& key : free_cells) {
    if (occupied_cells.find(key) == occupied_cells.end()) tree.updateNode(key, false);
  }
  for (const octomap::OcTreeKey& key : occupied_cells) tree.updateNode(key, true);

  changes.reserve(tree.numChangesDetected());
  for (auto it = tree.changedKeysBegin(); it != tree.changedKeysEnd(); ++it) {
    const octomap::OcTreeNode* node = tree.search(it->first);
    if (node == nullptr) continue;
    const VoxelIndex index = to_index(it->first);
    changes.push_back(
        {index, tree.isNodeOccupied(node) ? VoxelState::kOccupied : VoxelState::kFree});
    impl_->pending_transport.insert(index);
  }
  tree.resetChangeDetection();
  // The changed-key set is unordered: sort so the EDF sees the same order on every run.
  std::sort(changes.begin(), changes.end(), [](const VoxelChange& a, const VoxelChange& b) {
    return std::lexicographical_compare(a.index.data(), a.index.data() + 3, b.index.data(),
                                        b.index.data() + 3);
  });
  return changes;
}

VoxelState OccupancyMap::state(const VoxelIndex& index) const {
  const octomap::OcTree& tree = impl_->tree;
  for (int a = 0; a < 3; ++a) {
    if (index[a] < -kKeyOffset || index[a] >= kKeyOffset) return VoxelState::kUnknown;
  }
  const octomap::OcTreeKey key(static_cast<octomap::key_type>(index.x() + kKeyOffset),
                               static_cast<octomap::key_type>(index.y() + kKeyOffset),
                               static_cast<octomap::key_type>(index.z() + kKeyOffset));
  const octomap::OcTreeNode* node = tree.search(key);
  if (node == nullptr) return VoxelState::kUnknown;
  return tree.isNodeOccupied(node) ? VoxelState::kOccupied : VoxelState::kFree;
}

VoxelIndex OccupancyMap::index_of(const Vec3& p_world) const {
  const double r = config_.resolution_m;
  return {static_cast<int>(std::floor(p_world.x() / r)),
          static_cast<int>(std::floor(p_world.y() / r)),
          static_cast<int>(std::floor(p_world.z() / r))};
}

Vec3 OccupancyMap::center_of(const VoxelIndex& index) const {
  return (index.cast<double>() + Vec3::Constant(0.5)) * config_.resolution_m;
}

std::vector<Vec3> OccupancyMap::occupied_centers() const {
  return map_codec::occupied_voxels(impl_->tree).centers;
}

std::size_t OccupancyMap::num_leaves() const { return impl_->tree.getNumLeafNodes(); }

std::vector<VoxelIndex> OccupancyMap::take_changes_since_last_take() {
  std::vector<VoxelIndex> out(impl_->pending_transport.begin(), impl_->pending_transport.end());
  impl_->pending_transport.clear();
  std::sort(out.begin(), out.end(), [](const VoxelIndex& a, const VoxelIndex& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  return out;
}

const octomap::OcTree& OccupancyMap::octree() const { return impl_->tree; }

}  // namespace tunnelfly::mapping
