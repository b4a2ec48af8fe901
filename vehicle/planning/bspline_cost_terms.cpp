#include "vehicle/planning/bspline_cost_terms.h"

#include <sstream>
#include <stdexcept>

#include "common/math/bspline.h"

namespace tunnelfly::planning {
namespace {

void check_sizes(const BSplineProblem& problem, int n) {
  const int m = static_cast<int>(problem.waypoints.size());
  if (problem.degree < 3) {
    throw std::invalid_argument("BSplineProblem: degree = " + std::to_string(problem.degree) +
                                " must be >= 3");
  }
  if (n < problem.degree + 1 || n != m + problem.degree - 1) {
    std::ostringstream os;
    os << "BSplineProblem: control points = " << n << " must equal waypoints (" << m
       << ") + degree - 1 and be >= degree + 1 = " << problem.degree + 1;
    throw std::invalid_argument(os.str());
  }
  if (!(problem.knot_span_s > 0.0)) {
    throw std::invalid_argument(
        "BSplineProblem: knot_span_s = " + std::to_string(problem.knot_span_s) + " must be > 0");
  }
}

// Residuals of the derivatives 0..2 of the spline at (segment, u) against a state.
void add_state_residuals(const BSplineProblem& problem, int segment, double u,
                         const KinematicState& state, std::vector<LinearResidual>* out) {
  const Vec3 targets[3] = {state.p, state.v, state.a};
  for (int d = 0; d < 3; ++d) {
    out->push_back({segment,
                    UniformBSpline::basis_weights(problem.degree, u, d, problem.knot_span_s),
                    targets[d]});
  }
}

double squared_sum(const std::vector<LinearResidual>& residuals, const std::vector<Vec3>& ctrl) {
  double sum = 0.0;
  for (const auto& r : residuals) sum += r.evaluate(ctrl).squaredNorm();
  return sum;
}

}  // namespace

Vec3 LinearResidual::evaluate(const std::vector<Vec3>& ctrl) const {
  Vec3 value = -target;
  for (size_t k = 0; k < coeff.size(); ++k) value += coeff[k] * ctrl[first + k];
  return value;
}

LinearTerms build_linear_terms(const BSplineProblem& problem, int n) {
  check_sizes(problem, n);
  const int p = problem.degree;
  const int last_segment = n - p - 1;
  LinearTerms terms;
  for (int i = 0; i + 3 < n; ++i) {
    terms.smooth.push_back({i, {-1.0, 3.0, -3.0, 1.0}, Vec3::Zero()});
  }
  const std::vector<double> at_start =
      UniformBSpline::basis_weights(p, 0.0, 0, problem.knot_span_s);
  const std::vector<double> at_end = UniformBSpline::basis_weights(p, 1.0, 0, problem.knot_span_s);
  const int m = static_cast<int>(problem.waypoints.size());
  for (int i = 0; i < m; ++i) {
    // W_i sits at the start of segment i; the last one at the end of the last segment.
    const bool is_last = i > last_segment;
    terms.waypoint.push_back(
        {is_last ? last_segment : i, is_last ? at_end : at_start, problem.waypoints[i]});
  }
  add_state_residuals(problem, 0, 0.0, problem.start, &terms.start);
  add_state_residuals(problem, last_segment, 1.0, problem.end, &terms.end);
  return terms;
}

double speed_residual(const Vec3& q0, const Vec3& q1, double dt, double v_des, Vec3* dr_dq0,
                      Vec3* dr_dq1) {
  const Vec3 delta = q1 - q0;
  const double length = delta.norm();
  const Vec3 gradient = length > 1e-12 ? Vec3(delta / (length * dt)) : Vec3::Zero();
  if (dr_dq0) *dr_dq0 = -gradient;
  if (dr_dq1) *dr_dq1 = gradient;
  return length / dt - v_des;
}

TermCosts evaluate_terms(const std::vector<Vec3>& ctrl, const BSplineProblem& problem) {
  const int n = static_cast<int>(ctrl.size());
  const LinearTerms terms = build_linear_terms(problem, n);
  TermCosts costs;
  costs.smooth = squared_sum(terms.smooth, ctrl);
  costs.waypoint = squared_sum(terms.waypoint, ctrl);
  costs.start = squared_sum(terms.start, ctrl);
  costs.end = squared_sum(terms.end, ctrl);
  for (int i = 0; i + 1 < n; ++i) {
    const double r = speed_residual(ctrl[i], ctrl[i + 1], problem.knot_span_s,
                                    problem.speed_target(i), nullptr, nullptr);
    costs.speed += r * r;
  }
  return costs;
}

}  // namespace tunnelfly::planning
