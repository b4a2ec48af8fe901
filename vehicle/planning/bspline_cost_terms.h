#pragma once
// The terms of the paper's trajectory cost (Sec. III-B-2, eqs. (1)-(6)) on the control points of a
// uniform B-spline, in plain Eigen: the optimiser accumulates these residuals and Jacobians, and
// tests and reports evaluate the same code.
//   f = ls*fs + lw*fw + lv*fv + li*fi + le*fe
//   fs = sum ||-Q_i + 3Q_{i+1} - 3Q_{i+2} + Q_{i+3}||^2          (jerk elastic band)
//   fw = sum ||B(t_i) - W_i||^2, t_i = i * dt                     (waypoints)
//   fv = sum (||Q_{i+1} - Q_i|| / dt - v_des)^2                  (speed)
//   fi = sum_{d=0..2} ||B^(d)(0) - I_d||^2, fe likewise at the end (initial / end state)
#include <vector>

#include "common/math/min_jerk.h"
#include "common/math/types.h"

namespace tunnelfly::planning {

struct CostWeights {
  double smooth = 1.0;    // lambda_s
  double waypoint = 4.0;  // lambda_w
  double speed = 2.0;     // lambda_v
  double start = 100.0;   // lambda_i
  double end = 0.5;       // lambda_e
};

struct BSplineProblem {
  int degree = 3;
  double knot_span_s = 0.05;    // dt
  std::vector<Vec3> waypoints;  // W_i at t = i * dt; needs N = waypoints.size() + degree - 1
  double v_des_mps = 1.0;
  // Target speed per control-point interval (N - 1 of them) when the speed changes along the
  // plan (time_allocation.h); empty: v_des_mps everywhere.
  std::vector<double> v_des_per_interval;
  double speed_target(int interval) const {
    return v_des_per_interval.empty() ? v_des_mps : v_des_per_interval.at(interval);
  }
  KinematicState start;  // I_0..I_2 (p, v, a) at t = 0
  KinematicState end;    // E_0..E_2 at the end of the spline
};

// Unweighted term values f_s, f_w, f_v, f_i, f_e.
struct TermCosts {
  double smooth = 0.0, waypoint = 0.0, speed = 0.0, start = 0.0, end = 0.0;
  double weighted_total(const CostWeights& w) const {
    return w.smooth * smooth + w.waypoint * waypoint + w.speed * speed + w.start * start +
           w.end * end;
  }
};

// One linear residual r = sum_k coeff[k] * Q_{first + k} - target (3 rows). Every term but the
// speed term is a list of these.
struct LinearResidual {
  int first = 0;
  std::vector<double> coeff;
  Vec3 target = Vec3::Zero();
  Vec3 evaluate(const std::vector<Vec3>& ctrl) const;
};

struct LinearTerms {
  std::vector<LinearResidual> smooth, waypoint, start, end;
};
// The linear residuals of fs, fw, fi, fe; throws std::invalid_argument when the control point
// count does not match the waypoints (N != M + degree - 1) or is below degree + 1.
LinearTerms build_linear_terms(const BSplineProblem& problem, int num_control_points);

// Speed residual r = ||q1 - q0|| / dt - v_des with its gradients; the gradients are
// zero when q1 == q0 (the norm has no derivative there; the residual is then -v_des).
double speed_residual(const Vec3& q0, const Vec3& q1, double dt, double v_des, Vec3* dr_dq0,
                      Vec3* dr_dq1);

TermCosts evaluate_terms(const std::vector<Vec3>& ctrl, const BSplineProblem& problem);

}  // namespace tunnelfly::planning
