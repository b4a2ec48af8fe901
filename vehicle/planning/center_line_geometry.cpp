#include "vehicle/planning/center_line_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace tunnelfly::planning::center_line_detail {

std::string describe(const std::string& what, double value, const std::string& limit) {
  std::ostringstream os;
  os << what << " = " << value << " " << limit;
  return os.str();
}

void complete_frame(const Vec3& dir, Vec3* e1, Vec3* e2) {
  const Vec3 helper = std::abs(dir.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  *e1 = helper.cross(dir).normalized();
  *e2 = dir.cross(*e1);
}

double angle_between(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
}

std::array<Vec3, 8> ring_points(const Vec3& p_world, const Vec3& dir, double radius) {
  Vec3 e1, e2;
  complete_frame(dir, &e1, &e2);
  std::array<Vec3, 8> ring;
  for (size_t i = 0; i < ring.size(); ++i) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / ring.size();
    ring[i] = p_world + radius * (std::cos(a) * e1 + std::sin(a) * e2);
  }
  return ring;
}

int unknown_on_ring(const Vec3& p_world, const Vec3& dir, double radius,
                    const mapping::DistanceField& field) {
  int unknown = 0;
  for (const Vec3& q : ring_points(p_world, dir, radius)) unknown += field.is_known(q) ? 0 : 1;
  return unknown;
}

double min_distance_on_ring(const Vec3& p_world, const Vec3& dir, double radius,
                            const mapping::DistanceField& field) {
  double d = std::numeric_limits<double>::infinity();
  for (const Vec3& q : ring_points(p_world, dir, radius)) d = std::min(d, field.distance(q));
  return d;
}

double polyline_length(const std::vector<Vec3>& points) {
  double length = 0.0;
  for (size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

}  // namespace tunnelfly::planning::center_line_detail
