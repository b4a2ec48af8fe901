#pragma once
// The mission tests' tunnel: a straight square tube along +x from x0 to x1 with half width h, open
// at both ends, from the shared analytic fields (tests/support/analytic_tube.h). A frontier at x
// makes space beyond it unknown, as a map that has not seen that far yet.
#include "common/math/types.h"
#include "tests/support/analytic_tube.h"
#include "vehicle/mapping/distance_field.h"

namespace tunnelfly::mission::testing {

using tunnelfly::testing::SlotField;

class SquareTube : public tunnelfly::testing::AnalyticTube {
 public:
  SquareTube(double x0, double x1, double half_width, double max_distance = 1.5)
      : AnalyticTube({tunnelfly::testing::AxisPiece::segment(Vec3(x0, 0, 0), Vec3(x1, 0, 0))},
                     Section::kSquare, half_width, max_distance),
        x0_(x0),
        x1_(x1) {}
  void set_frontier(double x) { AnalyticTube::set_frontier(Vec3(x, 0, 0), Vec3::UnitX()); }
  double x0() const { return x0_; }
  double x1() const { return x1_; }

 private:
  double x0_, x1_;
};

// Forwards to whichever field the test points it at (a map that changes under the mission).
class SwitchableField : public mapping::DistanceField {
 public:
  explicit SwitchableField(const mapping::DistanceField* field) : field_(field) {}
  void point_at(const mapping::DistanceField* field) { field_ = field; }
  double distance(const Vec3& p) const override { return field_->distance(p); }
  Vec3 gradient(const Vec3& p) const override { return field_->gradient(p); }
  bool is_known(const Vec3& p) const override { return field_->is_known(p); }
  double max_distance() const override { return field_->max_distance(); }

 private:
  const mapping::DistanceField* field_;
};

}  // namespace tunnelfly::mission::testing
