#pragma once
// Uniform (clamped-free) B-splines of degree p >= 3 with knot span dt: the centre-line and
// optimiser representation of the planner (Zhou et al. 2019 style). With N control points Q_0..Q_{N-1}
// the curve is defined on t in [0, (N - p) * dt]; segment k uses Q_k..Q_{k+p}.
#include <vector>

#include "common/math/trajectory.h"

namespace tunnelfly {

class UniformBSpline : public Trajectory {
 public:
  UniformBSpline(int degree, double knot_span_s, std::vector<Vec3> control_points);

  int degree() const { return degree_; }
  double knot_span() const { return dt_; }
  const std::vector<Vec3>& control_points() const { return ctrl_; }
  int num_segments() const { return static_cast<int>(ctrl_.size()) - degree_; }

  double duration() const override { return num_segments() * dt_; }
  FlatState sample(double t) const override;
  // d-th derivative (0..degree) at t; t is clamped into [0, duration()].
  Vec3 evaluate(double t, int derivative) const;

  // Basis weights of the d-th derivative at local parameter u in [0,1] of a segment: the curve value
  // is sum_i w[i] * Q_{k+i}. Exposed so optimisers can build costs on control points.
  static std::vector<double> basis_weights(int degree, double u, int derivative, double knot_span_s);

  // Least-squares control points so that the spline passes near waypoints sampled at t_i = i * dt
  // (waypoint i at the start of segment i), with optional start/end velocity and acceleration rows
  // weighted by boundary_weight (derivative rows are scaled by dt^d so all rows are in metres); a
  // tiny second-difference smoothness term keeps it well posed. Result: waypoints.size() + degree - 1
  // control points. Needs >= 2 finite waypoints; throws std::invalid_argument otherwise.
  struct FitBoundary {
    Vec3 v_start = Vec3::Zero(), a_start = Vec3::Zero();
    Vec3 v_end = Vec3::Zero(), a_end = Vec3::Zero();
    bool use_start = false, use_end = false;
    double boundary_weight = 1.0;
  };
  static UniformBSpline fit(int degree, double knot_span_s, const std::vector<Vec3>& waypoints,
                            const FitBoundary& boundary);
  // Without boundary rows. (An overload, not a default argument: g++ cannot use the nested struct's
  // member initialisers in a default argument inside the class.)
  static UniformBSpline fit(int degree, double knot_span_s, const std::vector<Vec3>& waypoints) {
    return fit(degree, knot_span_s, waypoints, FitBoundary{});
  }

 private:
  int degree_;
  double dt_;
  std::vector<Vec3> ctrl_;
};

}  // namespace tunnelfly
