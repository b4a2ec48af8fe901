#include "tests/unit/mission/square_tube.h"

#include <algorithm>
#include <cmath>

namespace tunnelfly::mission::testing {

void SquareTube::evaluate(const Vec3& p, double* d, Vec3* g) const {
  // Cross-section clearance c to the nearest side wall and its gradient (away from that wall).
  const double ay = std::abs(p.y()), az = std::abs(p.z());
  const double c = h_ - std::max(ay, az);
  const Vec3 grad_c =
      ay >= az ? Vec3(0, p.y() >= 0.0 ? -1.0 : 1.0, 0) : Vec3(0, 0, p.z() >= 0.0 ? -1.0 : 1.0);
  // Beyond an open end the nearest wall point is on the rim of the end's cross-section.
  double beyond = 0.0;
  Vec3 outward = Vec3::Zero();
  if (p.x() < x0_) {
    beyond = x0_ - p.x();
    outward = -Vec3::UnitX();
  } else if (p.x() > x1_) {
    beyond = p.x() - x1_;
    outward = Vec3::UnitX();
  }
  if (beyond > 0.0) {
    *d = std::hypot(beyond, c);
    *g = (beyond * outward + c * grad_c) / *d;
  } else {
    *d = std::max(0.0, c);
    *g = grad_c;
  }
  if (*d >= max_distance_) {
    *d = max_distance_;
    *g = Vec3::Zero();
  }
}

double SquareTube::distance(const Vec3& p) const {
  double d;
  Vec3 g;
  evaluate(p, &d, &g);
  return d;
}

Vec3 SquareTube::gradient(const Vec3& p) const {
  double d;
  Vec3 g;
  evaluate(p, &d, &g);
  return g;
}

double SlotField::distance(const Vec3& p) const { return std::max(0.0, h_ - std::abs(p.y())); }

Vec3 SlotField::gradient(const Vec3& p) const { return Vec3(0, p.y() >= 0.0 ? -1.0 : 1.0, 0); }

}  // namespace tunnelfly::mission::testing
