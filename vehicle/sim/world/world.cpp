#include "vehicle/sim/world/world.h"

#include "vehicle/sim/world/world_geometry.h"

namespace tunnelfly::sim {

struct World::Impl {
  explicit Impl(const WorldSpec& spec) : geometry(spec) {}
  detail::WorldGeometry geometry;
};

World::World(WorldSpec spec) : spec_(std::move(spec)) {
  const std::string source = "world '" + spec_.name + "'";
  detail::validate_spec_values(spec_, source);
  auto impl = std::make_shared<Impl>(spec_);
  detail::validate_geometry(spec_, impl->geometry, source);
  impl_ = std::move(impl);
}

double World::length() const { return impl_->geometry.axis.length(); }

Vec3 World::axis_point(double s) const { return impl_->geometry.axis.point(s); }

void World::axis_frame(double s, Vec3* tangent, Vec3* left, Vec3* up) const {
  impl_->geometry.axis.frame(s, tangent, left, up);
}

SectionQuery World::section(const Vec3& p_world) const {
  return detail::section_at(impl_->geometry, p_world);
}

Clearances World::clearances(const Vec3& p_world) const {
  return detail::clearances_at(impl_->geometry, p_world);
}

double World::signed_distance(const Vec3& p_world) const {
  return detail::signed_distance_at(impl_->geometry, p_world, nullptr);
}

Vec3 World::surface_normal(const Vec3& p_world) const {
  return detail::normal_at(impl_->geometry, p_world);
}

Vec3 World::entrance_normal() const { return impl_->geometry.axis.tangent(0.0); }

std::vector<Vec3> World::marker_centers() const {
  std::vector<Vec3> centers;
  for (const auto& c : marker_corners()) centers.push_back(0.25 * (c[0] + c[1] + c[2] + c[3]));
  return centers;
}

std::vector<std::array<Vec3, 4>> World::marker_corners() const {
  if (!spec_.markers) return {};
  return detail::marker_corners_of(impl_->geometry, *spec_.markers);
}

std::vector<Triangle> World::mesh() const { return detail::build_mesh(impl_->geometry); }

double World::wall_albedo(const Vec3& p_world) const {
  const detail::WorldGeometry& g = impl_->geometry;
  if (!g.plain_walls.empty()) {
    const double s = detail::section_at(g, p_world).s;
    for (const auto& [s0, s1] : g.plain_walls) {
      if (s >= s0 && s <= s1) return kPlainWallAlbedo;
    }
  }
  return detail::albedo_at(g.texture_seed, p_world);
}

}  // namespace tunnelfly::sim
