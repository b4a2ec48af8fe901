#pragma once
// Probabilistic occupancy map: a pimpl over octomap::OcTree (OctoMap stays in the .cpp). Voxels
// are addressed by a global integer index whose centre is (index + 0.5) * resolution, the same
// grid as the OctoMap keys (index = key - 2^15).
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "common/math/types.h"
#include "vehicle/mapping/mapping_config.h"

namespace octomap {
class OcTree;
}

namespace tunnelfly::mapping {

using VoxelIndex = Eigen::Vector3i;

enum class VoxelState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

struct VoxelChange {
  VoxelIndex index;
  VoxelState state;  // state after the insertion
};

class OccupancyMap {
 public:
  // Throws std::invalid_argument for a config that fails validate().
  explicit OccupancyMap(const OccupancyMapConfig& config);
  ~OccupancyMap();
  OccupancyMap(OccupancyMap&&) noexcept;
  OccupancyMap& operator=(OccupancyMap&&) noexcept;

  // Ray-casts every point from p_world_sensor: voxels along the ray become more free, the end
  // voxel more occupied; rays longer than max_insert_range_m only clear up to that range.
  // clear_endpoints_world (no-return pixels) only clear space along their rays. As in OctoMap's
  // insertPointCloud, a voxel hit by any ray of this scan is not also cleared by it.
  // Returns the voxels that were first observed or flipped between free and occupied.
  std::vector<VoxelChange> insert(const Vec3& p_world_sensor, const std::vector<Vec3>& points_world,
                                  const std::vector<Vec3>& clear_endpoints_world = {});

  // The same update with the free-space rays decoupled from the hits: every hit within
  // max_insert_range_m becomes more occupied, and only the rays towards free_ray_endpoints_world
  // carve free space (clipped to the range; a voxel hit in this scan is never cleared by it). The
  // mapper passes a coarser voxelisation of hits and no-return endpoints here, which bounds the
  // ray count when the surfaces are far.
  std::vector<VoxelChange> insert_scan(const Vec3& p_world_sensor,
                                       const std::vector<Vec3>& hits_world,
                                       const std::vector<Vec3>& free_ray_endpoints_world);

  // Ray-casting work of the last insertion (for the benchmark and the run summary).
  struct InsertStats {
    std::size_t rays = 0;
    std::size_t ray_voxels = 0;   // voxels stepped through, with repeats
    std::size_t free_voxels = 0;  // distinct voxels updated as free
    std::size_t hit_voxels = 0;   // distinct voxels updated as occupied
  };
  const InsertStats& last_insert_stats() const { return stats_; }

  VoxelState state(const VoxelIndex& index) const;
  VoxelState state_at(const Vec3& p_world) const { return state(index_of(p_world)); }
  bool is_occupied(const Vec3& p_world) const { return state_at(p_world) == VoxelState::kOccupied; }
  bool is_known(const Vec3& p_world) const { return state_at(p_world) != VoxelState::kUnknown; }

  // Calls visit(index, state) once for every known voxel with box_min <= index <= box_max
  // (inclusive, per axis), expanding pruned blocks; unknown voxels are never visited, so the cost
  // follows the observed volume, not the box volume. Order: OctoMap's (deterministic).
  void for_each_known(const VoxelIndex& box_min, const VoxelIndex& box_max,
                      const std::function<void(const VoxelIndex&, VoxelState)>& visit) const;

  VoxelIndex index_of(const Vec3& p_world) const;
  Vec3 center_of(const VoxelIndex& index) const;
  double resolution() const { return config_.resolution_m; }
  const OccupancyMapConfig& config() const { return config_; }

  // Centres of all occupied voxels at full resolution (pruned blocks are expanded).
  std::vector<Vec3> occupied_centers() const;
  std::size_t num_leaves() const;

  // Voxels first observed or flipped since the previous call (for region map updates).
  std::vector<VoxelIndex> take_changes_since_last_take();
  // The live tree, for the map codec. Never modify it through a const_cast.
  const octomap::OcTree& octree() const;

 private:
  struct Impl;
  OccupancyMapConfig config_;
  InsertStats stats_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tunnelfly::mapping
