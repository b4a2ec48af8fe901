#pragma once
// Geometry shared by the two halves of Algorithm 1 (center_line.cpp: one step's sampling, descent
// and fit; center_line_walk.cpp: the walk along the tunnel). Internal to the planning module.
#include <array>
#include <string>
#include <vector>

#include "common/math/types.h"
#include "vehicle/mapping/distance_field.h"

namespace tunnelfly::planning::center_line_detail {

// "what = value limit", the form of every stop reason and rejection.
std::string describe(const std::string& what, double value, const std::string& limit);
// Orthonormal e1, e2 completing the unit vector dir to a right-handed frame (dir, e1, e2).
void complete_frame(const Vec3& dir, Vec3* e1, Vec3* e2);
// A fitted normal or axis has no sign: the one pointing along the travel direction.
inline Vec3 oriented_like(const Vec3& v, const Vec3& dir) {
  return v.dot(dir) < 0.0 ? Vec3(-v) : v;
}
double angle_between(const Vec3& a, const Vec3& b);  // unit vectors [rad]
// The 8 points of the circle of `radius` around p in the plane normal to dir.
std::array<Vec3, 8> ring_points(const Vec3& p_world, const Vec3& dir, double radius);
// Points of that ring in unknown space. The EDF measures distance to observed walls only, so a
// large EDF next to unobserved space (the inner side of a bend not yet seen) is a map frontier,
// not a tunnel end.
int unknown_on_ring(const Vec3& p_world, const Vec3& dir, double radius,
                    const mapping::DistanceField& field);
double min_distance_on_ring(const Vec3& p_world, const Vec3& dir, double radius,
                            const mapping::DistanceField& field);
double polyline_length(const std::vector<Vec3>& points);

}  // namespace tunnelfly::planning::center_line_detail
