#include "vehicle/mapping/mapper.h"

#include <chrono>

#include "vehicle/mapping/depth_to_cloud.h"

namespace tunnelfly::mapping {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

const MapperConfig& validated(const MapperConfig& c) {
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
  const Clock::time_point start = Clock::now();

  Clock::time_point stage = Clock::now();
  const WorldCloud cloud = depth_to_world_cloud(frame, p_world_body, q_world_body, config_.cloud);
  t.lift_ms = ms_since(stage);
  t.points_lifted = cloud.points_world.size();

  stage = Clock::now();
  const std::vector<Vec3> points = filter_.filter(cloud.points_world);
  const std::vector<Vec3> clear_endpoints = filter_.voxelise(cloud.clear_endpoints_world);
  t.filter_ms = ms_since(stage);
  t.points_filtered = points.size();
  t.clear_rays = clear_endpoints.size();

  stage = Clock::now();
  const std::vector<VoxelChange> changes =
      map_.insert(cloud.p_world_sensor, points, clear_endpoints);
  t.octomap_ms = ms_since(stage);
  t.voxels_changed = changes.size();

  stage = Clock::now();
  t.edf = edf_.update(map_, changes, p_world_body, q_world_body);
  t.edf_ms = ms_since(stage);

  t.total_ms = ms_since(start);
  return t;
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
