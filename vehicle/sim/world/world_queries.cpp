// Section, clearance and distance queries against the true tunnel geometry.
#include <algorithm>
#include <cmath>
#include <limits>

#include "vehicle/sim/world/world_geometry.h"

namespace tunnelfly::sim::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEndTolerance = 1e-9;  // [m] s within this of an end counts as that end
constexpr double kNormalStep = 1e-5;    // [m] central-difference step for surface normals

// Exact 2-D signed distance to an axis-aligned box centred at the origin.
double box_sdf(double x, double y, double half_x, double half_y) {
  const double qx = std::abs(x) - half_x, qy = std::abs(y) - half_y;
  return std::hypot(std::max(qx, 0.0), std::max(qy, 0.0)) + std::min(std::max(qx, qy), 0.0);
}

// Exact distance to a 2-D shape extruded over an interval, given the 2-D distance and the signed
// distance to the interval along the extrusion.
double extrude(double d_section, double d_interval) {
  return std::min(std::max(d_section, d_interval), 0.0) +
         std::hypot(std::max(d_section, 0.0), std::max(d_interval, 0.0));
}

double face_distance(const WorldGeometry& g, const Vec3& p_world) {
  const EntranceFace& f = g.face;
  const Vec3 q = f.local(p_world);
  const double center_v = 0.5 * (f.v_top + f.v_bottom), half_v = 0.5 * (f.v_top - f.v_bottom);
  // Plate outline minus the opening: exact because the opening lies inside the outline.
  const double d_plate = std::max(box_sdf(q.y(), q.z() - center_v, f.half_width, half_v),
                                  -section_sdf(g.cross_section, g.inner_half, q.y(), q.z()));
  const double d_thickness = std::abs(q.x() - 0.5 * f.thickness) - 0.5 * f.thickness;
  return extrude(d_plate, d_thickness);
}

double tube_distance(const WorldGeometry& g, const Vec3& p_world) {
  const SectionQuery q = section_at(g, p_world);
  // Annulus between the outer and the inner section: exact because the sections are nested.
  const double d_ring =
      std::max(section_sdf(g.cross_section, g.outer_half, q.lateral, q.vertical),
               -section_sdf(g.cross_section, g.inner_half, q.lateral, q.vertical));
  const double d_length =
      q.along != 0.0 ? std::abs(q.along) : -std::min(q.s, g.axis.length() - q.s);
  return extrude(d_ring, d_length);
}

}  // namespace

double section_sdf(CrossSection shape, double half, double lateral, double vertical) {
  switch (shape) {
    case CrossSection::kSquare:
      return box_sdf(lateral, vertical, half, half);
    case CrossSection::kCircle:
      return std::hypot(lateral, vertical) - half;
    case CrossSection::kNone:
      break;
  }
  return kInf;
}

SectionQuery section_at(const WorldGeometry& g, const Vec3& p_world) {
  const AxisClosest closest = g.axis.closest(p_world);
  SectionQuery q;
  q.s = closest.s;
  q.p_axis = closest.p_axis;
  q.tangent = closest.tangent;
  level_frame(q.tangent, &q.left, &q.up);
  const Vec3 d = p_world - q.p_axis;
  q.lateral = d.dot(q.left);
  q.vertical = d.dot(q.up);
  const double along = d.dot(q.tangent);
  const bool at_start = q.s <= kEndTolerance, at_end = q.s >= g.axis.length() - kEndTolerance;
  if ((at_start && along < 0.0) || (at_end && along > 0.0)) q.along = along;
  q.inside = g.has_tube() && q.along == 0.0 &&
             section_sdf(g.cross_section, g.inner_half, q.lateral, q.vertical) < 0.0;
  return q;
}

Clearances clearances_at(const WorldGeometry& g, const Vec3& p_world) {
  Clearances c;
  const SectionQuery q = g.has_tube() ? section_at(g, p_world) : SectionQuery{};
  if (!q.inside) {
    // Outside a tube only the ground plane counts (a vehicle above the tube roof sees z = 0).
    c.ground = std::max(p_world.z(), 0.0);
    c.ceiling = c.wall_left = c.wall_right = c.nearest_wall = kInf;
    return c;
  }
  const double a = g.inner_half;
  c.in_tunnel = true;
  c.section_size = 2.0 * a;
  if (g.cross_section == CrossSection::kSquare) {
    c.ground = a + q.vertical;
    c.ceiling = a - q.vertical;
    c.wall_left = a - q.lateral;
    c.wall_right = a + q.lateral;
    c.nearest_wall = std::min(c.wall_left, c.wall_right);
    c.nearest_wall_dir = c.wall_left <= c.wall_right ? q.left : Vec3(-q.left);
    return c;
  }
  // Circle: floor and ceiling along the section's up axis, side walls along left, nearest radial.
  const double half_chord_v = std::sqrt(std::max(a * a - q.lateral * q.lateral, 0.0));
  const double half_chord_l = std::sqrt(std::max(a * a - q.vertical * q.vertical, 0.0));
  c.ground = half_chord_v + q.vertical;
  c.ceiling = half_chord_v - q.vertical;
  c.wall_left = half_chord_l - q.lateral;
  c.wall_right = half_chord_l + q.lateral;
  const double r = std::hypot(q.lateral, q.vertical);
  c.nearest_wall = a - r;
  c.nearest_wall_dir = r > 1e-12 ? Vec3((q.lateral * q.left + q.vertical * q.up) / r) : Vec3(-q.up);
  return c;
}

double solid_distance(const WorldGeometry& g, Solid solid, const Vec3& p_world) {
  switch (solid) {
    case Solid::kGround:
      return p_world.z();
    case Solid::kFace:
      return g.has_tube() ? face_distance(g, p_world) : kInf;
    case Solid::kTube:
      return g.has_tube() ? tube_distance(g, p_world) : kInf;
  }
  return kInf;
}

double signed_distance_at(const WorldGeometry& g, const Vec3& p_world, Solid* nearest) {
  double best = p_world.z();
  Solid which = Solid::kGround;
  if (g.has_tube()) {
    for (Solid solid : {Solid::kFace, Solid::kTube}) {
      const double d = solid_distance(g, solid, p_world);
      if (d < best) {
        best = d;
        which = solid;
      }
    }
  }
  if (nearest) *nearest = which;
  return best;
}

Vec3 normal_at(const WorldGeometry& g, const Vec3& p_world) {
  Solid nearest = Solid::kGround;
  signed_distance_at(g, p_world, &nearest);
  if (nearest == Solid::kGround) return Vec3::UnitZ();
  // Gradient of the nearest solid's own distance: smooth there, unlike the min over all solids.
  Vec3 gradient;
  for (int i = 0; i < 3; ++i) {
    const Vec3 step = kNormalStep * Vec3::Unit(i);
    gradient[i] =
        solid_distance(g, nearest, p_world + step) - solid_distance(g, nearest, p_world - step);
  }
  const double norm = gradient.norm();
  return norm > 0.0 ? Vec3(gradient / norm) : Vec3::UnitZ();
}

}  // namespace tunnelfly::sim::detail
