#pragma once
// Ray casting over a triangle mesh (Embree 3 behind a pimpl; the header speaks Eigen only).
// One static geometry, BVH built once at RTC_BUILD_QUALITY_HIGH; rays are traced as coherent
// streams (rtcIntersect1M), about 3x faster than one rtcIntersect1 per ray for camera rays.
#include <memory>
#include <vector>

#include "common/math/types.h"
#include "common/types/sensor.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {

struct RayHit {
  float t = 0.0f;            // hit parameter in units of the (unnormalised) ray direction
  int triangle = -1;         // index into the mesh, -1 = no hit
  float u = 0.0f, v = 0.0f;  // barycentrics: p = (1-u-v) a + u b + v c
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // unit geometric normal, facing the ray origin
  bool hit() const { return triangle >= 0; }
};

class RayScene {
 public:
  // Throws std::invalid_argument for an empty mesh. Building is single-threaded so it does not
  // compete with the simulation for the cores.
  explicit RayScene(std::vector<Triangle> triangles);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  const std::vector<Triangle>& triangles() const;

  // One ray; t_max in units of |direction_world|.
  RayHit cast(const Vec3& origin_world, const Vec3& direction_world, double t_max) const;

  // Pinhole rays through pixel centres (u, v integer) of rows [row_begin, row_end): the
  // camera-frame direction is ((u-cx)/fx, (v-cy)/fy, 1), so a hit's t is its z-depth. hits holds
  // (row_end-row_begin)*width entries, row-major. Safe to call from several threads at once.
  // With Fill::kDepthOnly only t and triangle are filled (a depth image needs no normal or
  // barycentrics, and normalising the normal was a tenth of the depth render).
  enum class Fill { kSurface, kDepthOnly };
  void cast_pinhole_rows(const Vec3& p_world_cam, const Mat3& R_world_cam,
                         const CameraIntrinsics& k, int row_begin, int row_end, double t_max,
                         RayHit* hits, Fill fill = Fill::kSurface) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tunnelfly::sim
