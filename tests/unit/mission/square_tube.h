#pragma once
// Test-side analytic distance field: a straight square tube along +x from x0 to x1 with half width
// h, open at both ends (beyond an end the distance is to the rim). An optional frontier x_frontier
// makes space beyond it unknown, as a map that has not seen that far yet.
#include <limits>
#include <optional>

#include "common/math/types.h"
#include "vehicle/mapping/distance_field.h"

namespace tunnelfly::mission::testing {

class SquareTube : public mapping::DistanceField {
 public:
  SquareTube(double x0, double x1, double half_width, double max_distance = 1.5)
      : x0_(x0), x1_(x1), h_(half_width), max_distance_(max_distance) {}

  void set_frontier(double x) { frontier_x_ = x; }
  void clear_frontier() { frontier_x_.reset(); }

  double distance(const Vec3& p) const override;
  Vec3 gradient(const Vec3& p) const override;
  bool is_known(const Vec3& p) const override { return !frontier_x_ || p.x() <= *frontier_x_; }
  double max_distance() const override { return max_distance_; }

  double x0() const { return x0_; }
  double x1() const { return x1_; }
  double half_width() const { return h_; }

 private:
  void evaluate(const Vec3& p, double* d, Vec3* g) const;
  double x0_, x1_, h_, max_distance_;
  std::optional<double> frontier_x_;
};

// Two infinite walls y = +-h: no direction along the slot is preferred, so Algorithm 1's plane fit
// is degenerate (the planner reports a centre-line failure).
class SlotField : public mapping::DistanceField {
 public:
  explicit SlotField(double h) : h_(h) {}
  double distance(const Vec3& p) const override;
  Vec3 gradient(const Vec3& p) const override;
  bool is_known(const Vec3&) const override { return true; }
  double max_distance() const override { return 2.0; }

 private:
  double h_;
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
