#pragma once
// The mapping pipeline per depth frame: lift -> VoxelGrid + outlier filter -> OctoMap ray casting
// -> local EDF update. Owns the map, the EDF and the transport encoder.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/map_codec/map_encoder.h"
#include "common/math/types.h"
#include "common/types/sensor.h"
#include "vehicle/mapping/cloud_filter.h"
#include "vehicle/mapping/local_edf.h"
#include "vehicle/mapping/mapping_config.h"
#include "vehicle/mapping/occupancy_map.h"

namespace tunnelfly::mapping {

// Wall and thread-CPU time of one stage [ms] (measurement only, never fed back). On a shared
// machine wall time includes other processes' slices; CPU time is this thread's own work.
struct StageTime {
  double wall_ms = 0.0;
  double cpu_ms = 0.0;
};

// Cost per stage, for the run summary and the benchmark.
struct MapperTimings {
  double lift_ms = 0.0;  // wall times, kept for the run summary
  double filter_ms = 0.0;
  double octomap_ms = 0.0;
  double edf_ms = 0.0;
  double total_ms = 0.0;
  StageTime lift_time, filter_time, octomap_time, edf_time, total_time;
  std::size_t points_lifted = 0;
  std::size_t points_filtered = 0;
  std::size_t clear_rays = 0;   // no-return rays after the voxel grid
  std::size_t rays = 0;         // free-space rays cast (after the free-ray voxel grid)
  std::size_t ray_voxels = 0;   // voxels stepped through by them, with repeats
  std::size_t free_voxels = 0;  // distinct voxels updated as free
  std::size_t voxels_changed = 0;
  EdfUpdateStats edf;
};

class Mapper {
 public:
  // Validates the whole config (std::invalid_argument naming the key and limit).
  explicit Mapper(const MapperConfig& config);

  // Frame selection for the caller: true when a frame sampled at t_s [s] at the estimated body
  // pose should be inserted. Slots lie on a fixed grid of 1 / rate_hz from t = 0 (with the 30 Hz
  // camera and 15 Hz it picks every other frame); of those, the keyframe gate keeps the ones where
  // the body moved, turned or waited enough since the last inserted frame. Simulated time and the
  // pose estimate only, so it is deterministic.
  bool frame_due(double t_s, const Vec3& p_world_body, const Quat& q_world_body);

  // p_world_body, q_world_body: the estimated body pose at the frame's sample time.
  MapperTimings insert(const DepthFrame& frame, const Vec3& p_world_body, const Quat& q_world_body);

  const DistanceField& distance_field() const { return edf_; }
  const LocalEdf& local_edf() const { return edf_; }
  const OccupancyMap& occupancy() const { return map_; }
  std::vector<Vec3> occupied_centers() const { return map_.occupied_centers(); }

  // Next transport update: a full snapshot when asked (late joiner, periodic refresh) or before
  // any was sent, else the voxels changed since the previous update.
  map_codec::MapUpdate next_map_update(bool force_full);

 private:
  // Free-ray endpoints beyond mapping.filter.far_ray_range_m go through a far_ray_leaf_m grid.
  std::vector<Vec3> thin_far_rays(const Vec3& p_world_sensor, std::vector<Vec3> ray_ends,
                                  const Vec3& anchor) const;

  MapperConfig config_;
  CloudFilter filter_;
  OccupancyMap map_;
  LocalEdf edf_;
  map_codec::MapEncoder encoder_;
  bool sent_full_ = false;
  std::uint64_t frames_inserted_ = 0;  // selects the free-ray grid anchor
  double next_due_s_ = 0.0;
  bool any_keyframe_ = false;  // the gate's reference below is set
  double last_keyframe_t_s_ = 0.0;
  Vec3 last_keyframe_p_ = Vec3::Zero();
  Quat last_keyframe_q_ = Quat::Identity();
};

}  // namespace tunnelfly::mapping
