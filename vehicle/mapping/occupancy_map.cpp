#include "vehicle/mapping/occupancy_map.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "common/map_codec/voxels.h"
#include "vehicle/mapping/clamped_key_cache.h"
#include "vehicle/mapping/flat_key_set.h"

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

std::uint64_t pack(const octomap::OcTreeKey& key) {
  return std::uint64_t{key[0]} | std::uint64_t{key[1]} << 16 | std::uint64_t{key[2]} << 32;
}

octomap::OcTreeKey unpack(std::uint64_t packed) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(packed & 0xffff),
                            static_cast<octomap::key_type>((packed >> 16) & 0xffff),
                            static_cast<octomap::key_type>((packed >> 32) & 0xffff));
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
  // Reused every scan (no per-voxel allocation): this scan's traversed and hit voxels.
  FlatKeySet free_cells{1 << 16};
  FlatKeySet occupied_cells{1 << 12};
  octomap::KeyRay ray;
  ClampedKeyCache clamped_free;  // voxels at the lower clamping bound: a miss changes nothing

  void collect_cells(const OccupancyMapConfig& config, const Vec3& p_sensor,
                     const std::vector<Vec3>& hits, const std::vector<Vec3>& free_ray_ends,
                     InsertStats* stats);
  void update_tree(InsertStats* stats);
  std::vector<VoxelChange> take_changes();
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
  std::vector<Vec3> rays = points_world;
  rays.insert(rays.end(), clear_endpoints_world.begin(), clear_endpoints_world.end());
  return insert_scan(p_world_sensor, points_world, rays);
}

namespace {

octomap::point3d to_point(const Vec3& p) {
  return octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()),
                          static_cast<float>(p.z()));
}

}  // namespace

// This scan's voxels, as OccupancyOcTreeBase::computeUpdate finds them without a BBX, with the
// free-space rays given separately from the hits: each hit within range, and the voxels each ray
// steps through up to its clipped end (only those within the thin free radius of the ray's line,
// when there is one). Rays from an origin inside the bound box to points inside it stay inside.
void OccupancyMap::Impl::collect_cells(const OccupancyMapConfig& config, const Vec3& p_sensor,
                                       const std::vector<Vec3>& hits,
                                       const std::vector<Vec3>& free_ray_ends, InsertStats* stats) {
  const double bound = config.bound_half_extent_m, max_range = config.max_insert_range_m;
  const double thin_radius = config.free_ray_radius_m;
  const auto in_bound = [bound](const Vec3& p) { return p.cwiseAbs().maxCoeff() <= bound; };
  free_cells.clear();
  occupied_cells.clear();
  for (const Vec3& p : hits) {
    octomap::OcTreeKey key;
    if (in_bound(p) && (p - p_sensor).norm() <= max_range &&
        tree.coordToKeyChecked(to_point(p), key)) {
      occupied_cells.insert(pack(key));
    }
  }
  const octomap::point3d origin = to_point(p_sensor);
  for (const Vec3& end : free_ray_ends) {
    if (!in_bound(end)) continue;
    const Vec3 d = end - p_sensor;
    const double range = d.norm();
    const Vec3 clipped = range > max_range ? Vec3(p_sensor + d * (max_range / range)) : end;
    if (!tree.computeRayKeys(origin, to_point(clipped), ray)) continue;
    ++stats->rays;
    stats->ray_voxels += ray.size();
    const Vec3 u = (clipped - p_sensor).normalized();
    for (const octomap::OcTreeKey& key : ray) {
      if (thin_radius > 0.0) {
        const octomap::point3d c = tree.keyToCoord(key);
        const Vec3 rel = Vec3(c.x(), c.y(), c.z()) - p_sensor;
        if (!((rel - rel.dot(u) * u).squaredNorm() <= thin_radius * thin_radius)) continue;
      }
      free_cells.insert(pack(key));
    }
  }
}

// Misses first, then hits (a voxel both hit and traversed is a hit), as OctoMap's insertPointCloud.
void OccupancyMap::Impl::update_tree(InsertStats* stats) {
  const float clamp_min_log_odds = tree.getClampingThresMinLog();
  for (std::uint64_t packed : free_cells.keys()) {
    if (occupied_cells.contains(packed)) continue;
    ++stats->free_voxels;
    if (clamped_free.contains(packed)) continue;  // OctoMap would return early from updateNode too
    const octomap::OcTreeNode* node = tree.updateNode(unpack(packed), false);
    if (node != nullptr && node->getLogOdds() <= clamp_min_log_odds) clamped_free.insert(packed);
  }
  for (std::uint64_t packed : occupied_cells.keys()) {
    clamped_free.erase(packed);
    tree.updateNode(unpack(packed), true);
  }
  stats->hit_voxels = occupied_cells.size();
}

std::vector<VoxelChange> OccupancyMap::Impl::take_changes() {
  std::vector<VoxelChange> changes;
  changes.reserve(tree.numChangesDetected());
  for (auto it = tree.changedKeysBegin(); it != tree.changedKeysEnd(); ++it) {
    const octomap::OcTreeNode* node = tree.search(it->first);
    if (node == nullptr) continue;
    const VoxelIndex index = to_index(it->first);
    changes.push_back(
        {index, tree.isNodeOccupied(node) ? VoxelState::kOccupied : VoxelState::kFree});
    pending_transport.insert(index);
  }
  tree.resetChangeDetection();
  // The changed-key set is unordered: sort so the EDF sees the same order on every run.
  std::sort(changes.begin(), changes.end(), [](const VoxelChange& a, const VoxelChange& b) {
    return std::lexicographical_compare(a.index.data(), a.index.data() + 3, b.index.data(),
                                        b.index.data() + 3);
  });
  return changes;
}

std::vector<VoxelChange> OccupancyMap::insert_scan(
    const Vec3& p_world_sensor, const std::vector<Vec3>& hits_world,
    const std::vector<Vec3>& free_ray_endpoints_world) {
  stats_ = {};
  if (!(p_world_sensor.cwiseAbs().maxCoeff() <= config_.bound_half_extent_m)) return {};
  impl_->collect_cells(config_, p_world_sensor, hits_world, free_ray_endpoints_world, &stats_);
  impl_->update_tree(&stats_);
  return impl_->take_changes();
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

void OccupancyMap::for_each_known(
    const VoxelIndex& box_min, const VoxelIndex& box_max,
    const std::function<void(const VoxelIndex&, VoxelState)>& visit) const {
  const octomap::OcTree& tree = impl_->tree;
  VoxelIndex lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(box_min[a], -kKeyOffset);
    hi[a] = std::min(box_max[a], kKeyOffset - 1);
    if (lo[a] > hi[a]) return;
  }
  const auto key_of = [](const VoxelIndex& i) {
    return octomap::OcTreeKey(static_cast<octomap::key_type>(i.x() + kKeyOffset),
                              static_cast<octomap::key_type>(i.y() + kKeyOffset),
                              static_cast<octomap::key_type>(i.z() + kKeyOffset));
  };
  const double r = config_.resolution_m;
  for (auto it = tree.begin_leafs_bbx(key_of(lo), key_of(hi)), end = tree.end_leafs_bbx();
       it != end; ++it) {
    const VoxelState state = tree.isNodeOccupied(*it) ? VoxelState::kOccupied : VoxelState::kFree;
    // A pruned leaf spans n^3 voxels from its min corner.
    const int n = static_cast<int>(std::lround(it.getSize() / r));
    const octomap::point3d c = it.getCoordinate();
    const VoxelIndex first(static_cast<int>(std::lround(c.x() / r - 0.5 * n)),
                           static_cast<int>(std::lround(c.y() / r - 0.5 * n)),
                           static_cast<int>(std::lround(c.z() / r - 0.5 * n)));
    VoxelIndex from, to;
    for (int a = 0; a < 3; ++a) {
      from[a] = std::max(first[a], lo[a]);
      to[a] = std::min(first[a] + n - 1, hi[a]);
    }
    VoxelIndex i;
    for (i.x() = from.x(); i.x() <= to.x(); ++i.x())
      for (i.y() = from.y(); i.y() <= to.y(); ++i.y())
        for (i.z() = from.z(); i.z() <= to.z(); ++i.z()) visit(i, state);
  }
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
