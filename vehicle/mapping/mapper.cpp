#include "vehicle/mapping/mapper.h"

#include <time.h>

#include <cmath>

#include <chrono>
#include <stdexcept>
#include <string>

#include "vehicle/mapping/depth_to_cloud.h"

namespace tunnelfly::mapping {
namespace {

using Clock = std::chrono::steady_clock;

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

// Wall and thread-CPU stopwatch for one stage.
class Stopwatch {
 public:
  Stopwatch() : wall_(Clock::now()), cpu_ms_(thread_cpu_ms()) {}
  StageTime elapsed() const {
    return {std::chrono::duration<double, std::milli>(Clock::now() - wall_).count(),
            thread_cpu_ms() - cpu_ms_};
  }

 private:
  Clock::time_point wall_;
  double cpu_ms_;
};

const MapperConfig& validated(const MapperConfig& c) {
  if (!(c.rate_hz > 0.0)) {
    throw std::invalid_argument("mapping.rate_hz = " + std::to_string(c.rate_hz) + " must be > 0");
  }
  const KeyframeGateConfig& g = c.keyframe;
  if (!(g.min_travel_m >= 0.0 && g.min_rotation_rad >= 0.0 && g.max_interval_s >= 0.0)) {
    throw std::invalid_argument(
        "mapping.keyframe.* must be >= 0 (min_travel_m = " + std::to_string(g.min_travel_m) +
        ", min_rotation_rad = " + std::to_string(g.min_rotation_rad) +
        ", max_interval_s = " + std::to_string(g.max_interval_s) + ")");
  }
  validate(c.cloud);
  validate(c.map);
  return c;
}

}  // namespace

Mapper::Mapper(const MapperConfig& config)
    : config_(validated(config)),
      filter_(config.filter),
      map_(config.map),
      edf_(config.edf, config.map.resolution_m) {}

MapperTimings Mapper::insert(const DepthFrame& frame, const Vec3& p_world_body,
                             const Quat& q_world_body) {
  MapperTimings t;
  const Stopwatch all;

  Stopwatch stage;
  const WorldCloud cloud = depth_to_world_cloud(frame, p_world_body, q_world_body, config_.cloud);
  t.lift_time = stage.elapsed();
  t.points_lifted = cloud.points_world.size();

  stage = Stopwatch();
  const std::vector<Vec3> points = filter_.filter(cloud.points_world);
  std::vector<Vec3> ray_ends = filter_.voxelise(cloud.clear_endpoints_world);
  t.clear_rays = ray_ends.size();
  ray_ends.insert(ray_ends.end(), points.begin(), points.end());
  // A coarse grid moves by half a leaf per axis from frame to frame (8 anchors in turn), so a
  // hovering vehicle still sends rays through every voxel within a few frames.
  const int k = static_cast<int>(frames_inserted_ % 8);
  const Vec3 anchor(0.5 * (k & 1), 0.5 * ((k >> 1) & 1), 0.5 * ((k >> 2) & 1));
  if (config_.filter.free_ray_leaf_m > 0.0) {
    ray_ends = filter_.voxelise(ray_ends, config_.filter.free_ray_leaf_m, anchor);
  } else if (config_.filter.far_ray_leaf_m > 0.0) {
    ray_ends = thin_far_rays(cloud.p_world_sensor, std::move(ray_ends), anchor);
  }
  ++frames_inserted_;
  t.filter_time = stage.elapsed();
  t.points_filtered = points.size();

  stage = Stopwatch();
  const std::vector<VoxelChange> changes = map_.insert_scan(cloud.p_world_sensor, points, ray_ends);
  t.octomap_time = stage.elapsed();
  t.voxels_changed = changes.size();
  t.rays = map_.last_insert_stats().rays;
  t.ray_voxels = map_.last_insert_stats().ray_voxels;
  t.free_voxels = map_.last_insert_stats().free_voxels;

  stage = Stopwatch();
  t.edf = edf_.update(map_, changes, p_world_body, q_world_body);
  t.edf_time = stage.elapsed();

  t.total_time = all.elapsed();
  t.lift_ms = t.lift_time.wall_ms;
  t.filter_ms = t.filter_time.wall_ms;
  t.octomap_ms = t.octomap_time.wall_ms;
  t.edf_ms = t.edf_time.wall_ms;
  t.total_ms = t.total_time.wall_ms;
  return t;
}

std::vector<Vec3> Mapper::thin_far_rays(const Vec3& p_world_sensor, std::vector<Vec3> ray_ends,
                                        const Vec3& anchor) const {
  // Every ray passes the space near the sensor, so far endpoints are dense in angle: per coarse
  // cell one ray carves the far field as well, while the near ones (the tunnel walls beside the
  // vehicle, whose misses keep the walls thin) all stay.
  const double far_sq = config_.filter.far_ray_range_m * config_.filter.far_ray_range_m;
  std::vector<Vec3> far;
  std::size_t kept = 0;
  for (const Vec3& p : ray_ends) {
    if ((p - p_world_sensor).squaredNorm() > far_sq) {
      far.push_back(p);
    } else {
      ray_ends[kept++] = p;
    }
  }
  ray_ends.resize(kept);
  const std::vector<Vec3> coarse = filter_.voxelise(far, config_.filter.far_ray_leaf_m, anchor);
  ray_ends.insert(ray_ends.end(), coarse.begin(), coarse.end());
  return ray_ends;
}

bool Mapper::frame_due(double t_s, const Vec3& p_world_body, const Quat& q_world_body) {
  if (t_s + 1e-9 < next_due_s_) return false;
  const double period_s = 1.0 / config_.rate_hz;
  // Next slot on the fixed grid after t_s: no drift, and a late frame does not shift the grid.
  next_due_s_ = (std::floor((t_s + 1e-9) / period_s) + 1.0) * period_s;
  const KeyframeGateConfig& g = config_.keyframe;
  const bool key = !any_keyframe_ || (p_world_body - last_keyframe_p_).norm() >= g.min_travel_m ||
                   last_keyframe_q_.angularDistance(q_world_body) >= g.min_rotation_rad ||
                   t_s - last_keyframe_t_s_ + 1e-9 >= g.max_interval_s;
  if (!key) return false;
  any_keyframe_ = true;
  last_keyframe_t_s_ = t_s;
  last_keyframe_p_ = p_world_body;
  last_keyframe_q_ = q_world_body;
  return true;
}

map_codec::MapUpdate Mapper::next_map_update(bool force_full) {
  if (force_full || !sent_full_) {
    sent_full_ = true;
    map_.take_changes_since_last_take();  // a snapshot covers them
    return encoder_.encode_full(map_.octree());
  }
  return encoder_.encode_region(map_.octree(), map_.take_changes_since_last_take());
}

}  // namespace tunnelfly::mapping
