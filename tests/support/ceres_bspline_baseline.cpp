// The B-spline optimiser the planner used until issue 13: the same residuals as eq. (1) as Ceres
// residual blocks, solved by Ceres' Levenberg-Marquardt with sparse normal Cholesky. Kept only as
// a baseline: replan_bench times it beside BSplineOptimizer, and a unit test checks that both
// reach the same minimum.
#include "tests/support/ceres_bspline_baseline.h"

#include <ceres/ceres.h>

#include <cmath>

namespace tunnelfly::testing {

using namespace planning;

namespace {

// sqrt(w) * (sum_k c_k Q_{first+k} - target): one parameter block of 3 per control point.
class LinearCost : public ceres::CostFunction {
 public:
  LinearCost(const LinearResidual& residual, double weight)
      : residual_(residual), scale_(std::sqrt(weight)) {
    set_num_residuals(3);
    for (size_t k = 0; k < residual_.coeff.size(); ++k)
      mutable_parameter_block_sizes()->push_back(3);
  }
  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    Eigen::Map<Vec3> r(residuals);
    r = -residual_.target;
    for (size_t k = 0; k < residual_.coeff.size(); ++k) {
      r += residual_.coeff[k] * Eigen::Map<const Vec3>(params[k]);
    }
    r *= scale_;
    if (!jacobians) return true;
    for (size_t k = 0; k < residual_.coeff.size(); ++k) {
      if (!jacobians[k]) continue;
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> jacobian(jacobians[k]);
      jacobian = (scale_ * residual_.coeff[k]) * Mat3::Identity();
    }
    return true;
  }

 private:
  LinearResidual residual_;
  double scale_;
};

// sqrt(w) * (||Q_{i+1} - Q_i|| / dt - v_des), analytic Jacobian from speed_residual().
class SpeedCost : public ceres::SizedCostFunction<1, 3, 3> {
 public:
  SpeedCost(double dt, double v_des, double weight)
      : dt_(dt), v_des_(v_des), scale_(std::sqrt(weight)) {}
  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    Vec3 d0, d1;
    residuals[0] =
        scale_ * speed_residual(Eigen::Map<const Vec3>(params[0]),
                                Eigen::Map<const Vec3>(params[1]), dt_, v_des_, &d0, &d1);
    for (int block = 0; jacobians && block < 2; ++block) {
      if (!jacobians[block]) continue;
      Eigen::Map<Vec3> jacobian(jacobians[block]);  // 1 x 3, row-major = contiguous
      jacobian = scale_ * (block == 0 ? d0 : d1);
    }
    return true;
  }

 private:
  double dt_, v_des_, scale_;
};

void add_linear(ceres::Problem* problem, const std::vector<LinearResidual>& residuals,
                double weight, std::vector<Vec3>* ctrl) {
  if (weight <= 0.0) return;
  for (const auto& r : residuals) {
    std::vector<double*> blocks;
    for (size_t k = 0; k < r.coeff.size(); ++k) blocks.push_back((*ctrl)[r.first + k].data());
    problem->AddResidualBlock(new LinearCost(r, weight), nullptr, blocks);
  }
}

ceres::Solver::Options solver_options(const OptimizerConfig& config) {
  ceres::Solver::Options options;
  // The normal equations are banded (bandwidth = degree): sparse Cholesky stays O(N).
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = config.max_iterations;
  options.max_solver_time_in_seconds = config.max_solver_time_s;
  options.function_tolerance = config.function_tolerance;
  options.num_threads = 1;  // deterministic and leaves the other core to the rest of the stack
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  return options;
}

// Adds every residual block of eq. (1) on the control points stored in *ctrl.
void build_problem(const BSplineProblem& problem, const CostWeights& w, std::vector<Vec3>* ctrl,
                   ceres::Problem* ceres_problem) {
  const int n = static_cast<int>(ctrl->size());
  const LinearTerms terms = build_linear_terms(problem, n);  // throws on size mismatch
  for (Vec3& q : *ctrl) ceres_problem->AddParameterBlock(q.data(), 3);
  add_linear(ceres_problem, terms.smooth, w.smooth, ctrl);
  add_linear(ceres_problem, terms.waypoint, w.waypoint, ctrl);
  add_linear(ceres_problem, terms.start, w.start, ctrl);
  add_linear(ceres_problem, terms.end, w.end, ctrl);
  if (w.speed <= 0.0) return;
  for (int i = 0; i + 1 < n; ++i) {
    ceres_problem->AddResidualBlock(
        new SpeedCost(problem.knot_span_s, problem.speed_target(i), w.speed), nullptr,
        (*ctrl)[i].data(), (*ctrl)[i + 1].data());
  }
}

}  // namespace

OptimizerResult ceres_optimize(const OptimizerConfig& config, const BSplineProblem& problem,
                               const std::vector<Vec3>& initial) {
  const CostWeights& w = config.weights;
  OptimizerResult result;
  OptimizerReport& report = result.report;
  report.before = evaluate_terms(initial, problem);
  report.total_before = report.before.weighted_total(w);
  std::vector<Vec3> ctrl = initial;
  ceres::Problem ceres_problem;
  build_problem(problem, w, &ctrl, &ceres_problem);
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(config), &ceres_problem, &summary);
  report.after = evaluate_terms(ctrl, problem);
  report.total_after = report.after.weighted_total(w);
  report.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  report.solve_time_s = summary.total_time_in_seconds;
  report.message = summary.message;
  report.usable = summary.IsSolutionUsable() && std::isfinite(report.total_after) &&
                  report.total_after <= report.total_before * (1.0 + 1e-12) + 1e-15;
  if (report.usable) result.spline.emplace(problem.degree, problem.knot_span_s, std::move(ctrl));
  return result;
}

}  // namespace tunnelfly::testing
