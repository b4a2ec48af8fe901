#pragma once
// What the grey camera sees on a surface: albedo (tunnel walls from World::wall_albedo, a seeded
// ground texture, the entrance face with its ArUco markers) and the ambient light reaching it
// (full sky outside, fading to none within ambient_penetration_m of an open tunnel end).
#include <memory>
#include <vector>

#include "common/math/types.h"
#include "vehicle/sim/sensors/camera_config.h"
#include "vehicle/sim/sensors/marker_texture.h"
#include "vehicle/sim/sensors/procedural_texture.h"
#include "vehicle/sim/sensors/triangle_atlas.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {

class SceneAppearance {
 public:
  // world must outlive this object. mesh is World::mesh() (triangle indices match RayScene).
  SceneAppearance(const World& world, const std::vector<Triangle>& mesh,
                  const GreyCameraConfig& config);

  // Albedo in [0, 1] at a point p_world on triangle `triangle`, barycentrics (u, v).
  double albedo(int triangle, float u, float v, const Vec3& p_world) const;
  // Ambient illuminance [lx] at barycentrics (u, v) of a triangle.
  double ambient_lux(int triangle, float u, float v) const;

 private:
  double ground_albedo(const Vec3& p_world) const;
  double face_albedo(const Vec3& p_world) const;
  void compute_ambient(const std::vector<Triangle>& mesh);

  const World& world_;
  std::vector<int> surface_;           // surface tag per triangle
  std::vector<float> ambient_vertex_;  // 3 per triangle [lx]
  GreyCameraConfig config_;
  ProceduralTexture texture_;
  std::unique_ptr<MarkerTexture> markers_;
  // Cached wall albedo (null when wall_texel_m == 0).
  std::unique_ptr<TriangleAtlas> inner_atlas_, outer_atlas_;
};

}  // namespace tunnelfly::sim
