#include "vehicle/sim/sensors/scene_appearance.h"

#include <algorithm>
#include <cmath>

#include "vehicle/sim/sensors/pixel_noise.h"

namespace tunnelfly::sim {
namespace {

constexpr int kGround = 0, kInnerWall = 1, kOuterWall = 2, kEntranceFace = 3;

std::unique_ptr<MarkerTexture> make_markers(const World& world, const GreyCameraConfig& c) {
  if (!world.spec().markers || world.spec().markers->ids.empty()) return nullptr;
  const MarkerAppearance look{c.marker_black_albedo, c.marker_white_albedo, c.marker_quiet_zone};
  return std::make_unique<MarkerTexture>(world.spec().markers->dictionary,
                                         world.spec().markers->ids, world.marker_corners(), look);
}

}  // namespace

SceneAppearance::SceneAppearance(const World& world, const std::vector<Triangle>& mesh,
                                 const GreyCameraConfig& config)
    : world_(world),
      config_(config),
      texture_(mix64(0x7e47u ^ world.spec().texture_seed)),
      markers_(make_markers(world, config)) {
  surface_.reserve(mesh.size());
  for (const Triangle& t : mesh) surface_.push_back(t.surface);
  compute_ambient(mesh);
  if (config.wall_texel_m > 0.0) {
    // The outer walls are only seen from outside, from a distance: 3x coarser texels suffice.
    const auto albedo = [this](const Vec3& p) { return world_.wall_albedo(p); };
    inner_atlas_ = std::make_unique<TriangleAtlas>(
        mesh, config.wall_texel_m, [](const Triangle& t) { return t.surface == kInnerWall; },
        albedo);
    outer_atlas_ = std::make_unique<TriangleAtlas>(
        mesh, 3.0 * config.wall_texel_m, [](const Triangle& t) { return t.surface == kOuterWall; },
        albedo);
  }
}

// Ambient per vertex, interpolated across triangles: outside, an overcast sky gives a surface
// tilted by theta from up (1 + cos theta) / 2 of the upward illuminance; inside the tunnel the
// light from an open end falls linearly to zero over ambient_penetration_m.
void SceneAppearance::compute_ambient(const std::vector<Triangle>& mesh) {
  ambient_vertex_.resize(3 * mesh.size());
  const double length = world_.length();
  const double reach = config_.ambient_penetration_m;
  for (size_t i = 0; i < mesh.size(); ++i) {
    const Triangle& t = mesh[i];
    const Vec3 n = (t.b - t.a).cross(t.c - t.a).normalized();
    const Vec3* vertices[3] = {&t.a, &t.b, &t.c};
    for (int k = 0; k < 3; ++k) {
      double lux = config_.ambient_lux * 0.5 * (1.0 + std::abs(n.z()));
      if (t.surface == kInnerWall) {
        const double s = world_.section(*vertices[k]).s;
        const double depth_in = std::min(s, length - s);
        const double fraction = reach > 0 ? std::clamp(1.0 - depth_in / reach, 0.0, 1.0) : 0.0;
        lux = config_.ambient_lux * 0.5 * fraction;
      } else if (t.surface == kGround) {
        lux = config_.ambient_lux;
      }
      ambient_vertex_[3 * i + k] = float(lux);
    }
  }
}

double SceneAppearance::ambient_lux(int triangle, float u, float v) const {
  const float* a = &ambient_vertex_[3 * size_t(triangle)];
  return double((1.0f - u - v) * a[0] + u * a[1] + v * a[2]);
}

double SceneAppearance::ground_albedo(const Vec3& p) const {
  return std::clamp(config_.ground_albedo * (0.6 + 0.8 * texture_.sample(p.x(), p.y())), 0.0, 1.0);
}

double SceneAppearance::face_albedo(const Vec3& p) const {
  if (markers_) {
    if (const auto a = markers_->albedo(p)) return *a;
  }
  // Mild grain in the face plane; the face is vertical, so texture over (horizontal extent, z).
  const double h = p.x() + p.y();
  return std::clamp(config_.face_albedo * (0.85 + 0.3 * texture_.sample(h + 3.7, p.z() + 5.1)), 0.0,
                    1.0);
}

double SceneAppearance::albedo(int triangle, float u, float v, const Vec3& p_world) const {
  for (const auto* atlas : {inner_atlas_.get(), outer_atlas_.get()}) {
    if (atlas && atlas->has(triangle)) return std::clamp(atlas->sample(triangle, u, v), 0.0, 1.0);
  }
  switch (surface_[size_t(triangle)]) {
    case kGround:
      return ground_albedo(p_world);
    case kEntranceFace:
      return face_albedo(p_world);
    case kInnerWall:
    case kOuterWall:
    default:
      return std::clamp(world_.wall_albedo(p_world), 0.0, 1.0);
  }
}

}  // namespace tunnelfly::sim
