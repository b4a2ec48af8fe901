#pragma once
// Test-side depth rendering by exact ray-plane intersection, for scenes made of planar rectangles
// (a single plane, a square tube). Header-only; used by the mapping tests and benchmarks.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "common/math/types.h"
#include "common/types/sensor.h"

namespace tunnelfly::mapping::testing {

// L515-like 320x240 depth camera (70 x 55 deg field of view).
inline CameraIntrinsics depth_intrinsics_320x240() {
  CameraIntrinsics k;
  k.width = 320;
  k.height = 240;
  k.fx = 228.5;
  k.fy = 230.5;
  k.cx = 159.5;
  k.cy = 119.5;
  return k;
}

// Camera looking along body x: camera x right = -y_body, y down = -z_body, z forward = x_body.
inline CameraExtrinsics forward_camera(const Vec3& p_body_cam = Vec3(0.1, 0.0, 0.02)) {
  CameraExtrinsics e;
  e.p_body_cam = p_body_cam;
  e.R_body_cam << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return e;
}

// Points x with n.x = offset and lo <= x <= hi component-wise (a bounded plane patch).
struct PlanePatch {
  Vec3 normal;
  double offset;
  Vec3 lo = Vec3::Constant(-1e9);
  Vec3 hi = Vec3::Constant(1e9);
};

// A square tube along +x: walls at y = +-half_width, z = +-half_width for x in [x_begin, x_end].
inline std::vector<PlanePatch> square_tube(double half_width, double x_begin, double x_end) {
  std::vector<PlanePatch> walls;
  const double w = half_width;
  const Vec3 lo(x_begin, -w, -w), hi(x_end, w, w);
  for (int axis = 1; axis < 3; ++axis) {
    for (double side : {-1.0, 1.0}) {
      Vec3 n = Vec3::Zero();
      n[axis] = 1.0;
      walls.push_back({n, side * w, lo, hi});
    }
  }
  return walls;
}

// Ray parameter of the nearest hit of o + t d (t > 0), or +inf.
inline double cast(const std::vector<PlanePatch>& scene, const Vec3& o, const Vec3& d) {
  double best = std::numeric_limits<double>::infinity();
  for (const PlanePatch& p : scene) {
    const double denom = p.normal.dot(d);
    if (std::abs(denom) < 1e-12) continue;
    const double t = (p.offset - p.normal.dot(o)) / denom;
    if (!(t > 1e-9 && t < best)) continue;
    const Vec3 x = o + t * d;
    const double eps = 1e-9;
    if (((x.array() >= p.lo.array() - eps) && (x.array() <= p.hi.array() + eps)).all()) best = t;
  }
  return best;
}

// z-depth image of the scene: pixel centres at integer (u, v); no hit -> 0 (invalid).
inline DepthFrame render_depth(const std::vector<PlanePatch>& scene, const CameraIntrinsics& k,
                               const CameraExtrinsics& e, const Vec3& p_world_body,
                               const Quat& q_world_body) {
  DepthFrame frame;
  frame.intrinsics = k;
  frame.extrinsics = e;
  frame.depth_m.assign(static_cast<std::size_t>(k.width) * k.height, 0.0f);
  const Mat3 R_world_cam = q_world_body.toRotationMatrix() * e.R_body_cam;
  const Vec3 p_world_cam = q_world_body * e.p_body_cam + p_world_body;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Vec3 ray_cam((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      // With the ray's z component 1, the ray parameter is the z-depth.
      const double t = cast(scene, p_world_cam, R_world_cam * ray_cam);
      if (std::isfinite(t))
        frame.depth_m[static_cast<std::size_t>(v) * k.width + u] = static_cast<float>(t);
    }
  }
  return frame;
}

inline Quat yaw_pitch(double yaw_rad, double pitch_rad = 0.0) {
  return Quat(Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()) *
              Eigen::AngleAxisd(pitch_rad, Vec3::UnitY()));
}

}  // namespace tunnelfly::mapping::testing
