#pragma once
// Shared helpers for the camera tests: worlds, poses and per-pixel ray geometry.
#include <cmath>

#include "vehicle/sim/sensors/rgbd_camera.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim::test {

inline const World& straight_world() {
  static const World world(resolve_world("straight"));
  return world;
}

// Body at p facing along +x (the straight tunnel's axis), at rest.
inline RigidBodyState body_at(const Vec3& p_world, double yaw_rad = 0.0) {
  RigidBodyState s;
  s.p_world_body = p_world;
  s.q_world_body = Quat(Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()));
  return s;
}

// World direction (unnormalised, camera z = 1) of pixel (col, row).
inline Vec3 pixel_ray_world(const CameraIntrinsics& k, const Quat& q_world_cam, int col, int row) {
  return q_world_cam * Vec3((col - k.cx) / k.fx, (row - k.cy) / k.fy, 1.0);
}

// Range along a unit ray to the nearest solid by sphere tracing World::signed_distance; a negative
// value when nothing is hit within max_range.
inline double sphere_trace(const World& world, const Vec3& origin, const Vec3& unit_dir,
                           double max_range) {
  double t = 0.0;
  for (int i = 0; i < 2000 && t < max_range; ++i) {
    const double d = world.signed_distance(origin + t * unit_dir);
    if (d < 2e-5) return t;
    t += d;
  }
  return -1.0;
}

}  // namespace tunnelfly::sim::test
