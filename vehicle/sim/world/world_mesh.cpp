// Triangle mesh of the world for the sensor renderer. Winding: every triangle is counter-clockwise
// seen from the free space it faces, so (b - a) x (c - a) is the outward normal of the solid.
#include <algorithm>
#include <cmath>
#include <limits>

#include "vehicle/sim/world/world_geometry.h"

namespace tunnelfly::sim::detail {
namespace {

using Outline = std::vector<std::array<double, 2>>;

class MeshBuilder {
 public:
  // Adds a triangle wound so that its normal points along `free_side` (towards free space).
  void add(const Vec3& a, const Vec3& b, const Vec3& c, int surface, const Vec3& free_side) {
    const Vec3 n = (b - a).cross(c - a);
    if (n.squaredNorm() < 1e-24) return;  // degenerate
    if (n.dot(free_side) >= 0.0) {
      triangles_.push_back({a, b, c, surface});
    } else {
      triangles_.push_back({a, c, b, surface});
    }
  }
  void add_quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int surface,
                const Vec3& free_side) {
    add(a, b, c, surface, free_side);
    add(a, c, d, surface, free_side);
  }
  std::vector<Triangle> take() { return std::move(triangles_); }

 private:
  std::vector<Triangle> triangles_;
};

std::vector<double> ring_positions(double s_from, double s_to) {
  const int steps = std::max(1, static_cast<int>(std::ceil((s_to - s_from) / kMeshStepS)));
  std::vector<double> s(steps + 1);
  for (int k = 0; k <= steps; ++k) s[k] = s_from + (s_to - s_from) * k / steps;
  return s;
}

std::vector<Vec3> ring(const TunnelAxis& axis, double s, const Outline& outline) {
  Vec3 t, l, u;
  axis.frame(s, &t, &l, &u);
  const Vec3 center = axis.point(s);
  std::vector<Vec3> points;
  points.reserve(outline.size());
  for (const auto& o : outline) points.push_back(center + o[0] * l + o[1] * u);
  return points;
}

// A wall swept along the axis; `inward` makes it face the axis (inner wall) or away (outer wall).
void add_swept_wall(MeshBuilder* mesh, const TunnelAxis& axis, const Outline& outline,
                    double s_from, double s_to, bool inward, int surface) {
  const std::vector<double> s = ring_positions(s_from, s_to);
  std::vector<Vec3> previous = ring(axis, s[0], outline);
  const size_t n = outline.size();
  for (size_t k = 1; k < s.size(); ++k) {
    const std::vector<Vec3> current = ring(axis, s[k], outline);
    const Vec3 center = axis.point(0.5 * (s[k - 1] + s[k]));
    for (size_t j = 0; j < n; ++j) {
      const size_t jn = (j + 1) % n;
      const Vec3 mid = 0.25 * (previous[j] + previous[jn] + current[j] + current[jn]);
      const Vec3 free_side = inward ? Vec3(center - mid) : Vec3(mid - center);
      mesh->add_quad(previous[j], previous[jn], current[jn], current[j], surface, free_side);
    }
    previous = current;
  }
}

// The annulus closing the tube at its exit end.
void add_exit_rim(MeshBuilder* mesh, const WorldGeometry& g, const Outline& inner,
                  const Outline& outer) {
  const double s = g.axis.length();
  const std::vector<Vec3> a = ring(g.axis, s, inner), b = ring(g.axis, s, outer);
  const Vec3 t = g.axis.tangent(s);
  for (size_t j = 0; j < a.size(); ++j) {
    const size_t jn = (j + 1) % a.size();
    mesh->add_quad(a[j], a[jn], b[jn], b[j], 2, t);
  }
}

double wrap_angle(double angle) {
  const double two_pi = 2.0 * M_PI;
  angle = std::fmod(angle, two_pi);
  return angle < 0.0 ? angle + two_pi : angle;
}

// Where the ray from the opening centre at `angle` leaves the plate rectangle (lateral, vertical).
std::array<double, 2> ray_to_rectangle(const EntranceFace& f, double angle) {
  const double dy = std::cos(angle), dz = std::sin(angle);
  double t = std::numeric_limits<double>::infinity();
  if (std::abs(dy) > 1e-12) t = std::min(t, (dy > 0 ? f.half_width : -f.half_width) / dy);
  if (std::abs(dz) > 1e-12) t = std::min(t, (dz > 0 ? f.v_top : f.v_bottom) / dz);
  return {t * dy, t * dz};
}

// The plate plane at `along` minus the opening `hole` (vertices in increasing angle): each hole
// edge owns the sector between the rays through its end points, clipped by the rectangle. Each
// sector is a convex polygon (hole edge, two rays, the rectangle side and any corner between them):
// fan it.
void add_plate_with_hole(MeshBuilder* mesh, const EntranceFace& f, double along,
                         const Outline& hole, const Vec3& free_side) {
  const std::array<std::array<double, 2>, 4> corners = {{{f.half_width, f.v_bottom},
                                                         {f.half_width, f.v_top},
                                                         {-f.half_width, f.v_top},
                                                         {-f.half_width, f.v_bottom}}};
  const auto to_world = [&](const std::array<double, 2>& q) { return f.world(along, q[0], q[1]); };
  const size_t n = hole.size();
  for (size_t k = 0; k < n; ++k) {
    const auto& h0 = hole[k];
    const auto& h1 = hole[(k + 1) % n];
    const double a0 = std::atan2(h0[1], h0[0]), a1 = std::atan2(h1[1], h1[0]);
    const double span = wrap_angle(a1 - a0);
    std::vector<std::pair<double, std::array<double, 2>>> between;
    for (const auto& c : corners) {
      const double offset = wrap_angle(std::atan2(c[1], c[0]) - a0);
      if (offset > 0.0 && offset < span) between.push_back({offset, c});
    }
    std::sort(between.begin(), between.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    std::vector<std::array<double, 2>> polygon = {h0, ray_to_rectangle(f, a0)};
    for (const auto& b : between) polygon.push_back(b.second);
    polygon.push_back(ray_to_rectangle(f, a1));
    polygon.push_back(h1);
    for (size_t i = 1; i + 1 < polygon.size(); ++i) {
      mesh->add(to_world(polygon[0]), to_world(polygon[i]), to_world(polygon[i + 1]), 3, free_side);
    }
  }
}

void add_plate_edges(MeshBuilder* mesh, const EntranceFace& f) {
  const double x0 = 0.0, x1 = f.thickness, w = f.half_width;
  auto quad = [&](double y0, double z0, double y1, double z1, const Vec3& out) {
    mesh->add_quad(f.world(x0, y0, z0), f.world(x0, y1, z1), f.world(x1, y1, z1),
                   f.world(x1, y0, z0), 3, out);
  };
  quad(w, f.v_top, -w, f.v_top, f.u);       // top edge
  quad(w, f.v_bottom, w, f.v_top, f.l);     // left edge
  quad(-w, f.v_bottom, -w, f.v_top, -f.l);  // right edge
  const bool on_ground = std::abs(f.world(0.0, 0.0, f.v_bottom).z()) < 1e-9;
  if (!on_ground) quad(w, f.v_bottom, -w, f.v_bottom, -f.u);  // bottom edge when it floats
}

void add_ground(MeshBuilder* mesh, const TunnelAxis& axis) {
  Vec3 lo = axis.samples().front(), hi = lo;
  for (const Vec3& p : axis.samples()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double cx = 0.5 * (lo.x() + hi.x()), cy = 0.5 * (lo.y() + hi.y()), r = kGroundHalfSize;
  mesh->add_quad(Vec3(cx - r, cy - r, 0), Vec3(cx + r, cy - r, 0), Vec3(cx + r, cy + r, 0),
                 Vec3(cx - r, cy + r, 0), 0, Vec3::UnitZ());
}

}  // namespace

std::vector<Triangle> build_mesh(const WorldGeometry& g) {
  MeshBuilder mesh;
  add_ground(&mesh, g.axis);
  if (g.has_tube()) {
    const Outline inner = section_outline(g.cross_section, g.inner_half);
    const Outline outer = section_outline(g.cross_section, g.outer_half);
    const double length = g.axis.length();
    // The inner wall starts at s = 0: its first kFaceThickness lines the opening of the plate.
    add_swept_wall(&mesh, g.axis, inner, 0.0, length, /*inward=*/true, 1);
    // The outer wall starts behind the plate; the part inside the plate would never be seen.
    add_swept_wall(&mesh, g.axis, outer, std::min(g.face.thickness, length), length, false, 2);
    add_exit_rim(&mesh, g, inner, outer);
    add_plate_with_hole(&mesh, g.face, 0.0, inner, -g.face.t);
    add_plate_with_hole(&mesh, g.face, g.face.thickness, outer, g.face.t);
    add_plate_edges(&mesh, g.face);
  }
  return mesh.take();
}

}  // namespace tunnelfly::sim::detail
