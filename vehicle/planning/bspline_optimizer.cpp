#include "vehicle/planning/bspline_optimizer.h"

#include <ceres/ceres.h>

#include <cmath>

#include "common/params/param_table.h"

namespace tunnelfly::planning {
namespace {

using C = OptimizerConfig;

// The weights of eq. (1) have their own table under "<prefix>.weight".
const std::vector<ParamField<CostWeights>>& weight_table() {
  static const std::vector<ParamField<CostWeights>> fields = {
      {&CostWeights::smooth, nullptr, "smooth", 0.0, 1e4, "1",
       "lambda_s of eq. (1), jerk elastic band; 1 in the authors' follow-up system."},
      {&CostWeights::waypoint, nullptr, "waypoint", 0.0, 1e4, "1",
       "lambda_w, pull to the centre-line waypoints; 4 in the follow-up system."},
      {&CostWeights::speed, nullptr, "speed", 0.0, 1e4, "1",
       "lambda_v, control-point speed at v_des; 2 in the follow-up system."},
      {&CostWeights::start, nullptr, "start", 0.0, 1e6, "1",
       "lambda_i, initial state; larger than the others (paper) so the start is smooth: 100."},
      {&CostWeights::end, nullptr, "end", 0.0, 1e4, "1",
       "lambda_e, end state; small (0.5) since the end is replanned 10 times a second."},
  };
  return fields;
}

const std::vector<ParamField<C>>& table() {
  static const std::vector<ParamField<C>> fields = {
      {&C::max_solver_time_s, nullptr, "max_solver_time", 0.001, 5.0, "s",
       "Wall-clock cap of one solve (Ceres max_solver_time_in_seconds), a safety net only: the "
       "iteration cap bounds the solve (~1-3 ms CPU). A binding wall-clock cap makes plans "
       "depend on machine load (measured: a 50 ms cap broke same-seed-same-flight on a loaded "
       "2-core machine), so the default is far above any real solve; the follow-up system "
       "capped at 3-15 ms on its vehicle, where the replan deadline is real."},
      {nullptr, &C::max_iterations, "max_iterations", 1, 500, "1",
       "Levenberg-Marquardt iteration cap; the problem is nearly quadratic and converges in a "
       "few."},
      {&C::function_tolerance, nullptr, "function_tolerance", 1e-14, 1e-2, "1",
       "Relative cost decrease below which the solve counts as converged (Ceres)."},
  };
  return fields;
}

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

}  // namespace

void declare_params(ParamSet& params, OptimizerConfig& config, const std::string& prefix) {
  declare_fields(params, config.weights, prefix + ".weight", weight_table());
  declare_fields(params, config, prefix, table());
}

void validate(const OptimizerConfig& config, const std::string& prefix) {
  validate_fields(config.weights, prefix + ".weight", weight_table());
  validate_fields(config, prefix, table());
}

BSplineOptimizer::BSplineOptimizer(const OptimizerConfig& config) : config_(config) {
  validate(config_);
  std::string error;
  if (!solver_options(config_).IsValid(&error)) {
    throw std::invalid_argument("BSplineOptimizer: Ceres options invalid: " + error);
  }
}

namespace {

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

double BSplineOptimizer::evaluate(const BSplineProblem& problem, const std::vector<Vec3>& ctrl,
                                  std::vector<double>* gradient) const {
  std::vector<Vec3> storage = ctrl;
  ceres::Problem ceres_problem;
  build_problem(problem, config_.weights, &storage, &ceres_problem);
  ceres::Problem::EvaluateOptions options;
  for (Vec3& q : storage) options.parameter_blocks.push_back(q.data());  // fixes the order
  double cost = 0.0;
  ceres_problem.Evaluate(options, &cost, nullptr, gradient, nullptr);
  // Ceres minimises 1/2 sum r^2 with r = sqrt(lambda) * term residual: f = 2 * cost.
  if (gradient) {
    for (double& g : *gradient) g *= 2.0;
  }
  return 2.0 * cost;
}

OptimizerResult BSplineOptimizer::optimize(const BSplineProblem& problem,
                                           const std::vector<Vec3>& initial) const {
  const CostWeights& w = config_.weights;
  OptimizerResult result;
  OptimizerReport& report = result.report;
  report.before = evaluate_terms(initial, problem);  // throws on size mismatch
  report.total_before = report.before.weighted_total(w);

  std::vector<Vec3> ctrl = initial;
  ceres::Problem ceres_problem;
  build_problem(problem, w, &ctrl, &ceres_problem);
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(config_), &ceres_problem, &summary);

  report.after = evaluate_terms(ctrl, problem);
  report.total_after = report.after.weighted_total(w);
  report.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  report.solve_time_s = summary.total_time_in_seconds;
  report.message = summary.message;
  report.hit_time_cap = summary.termination_type == ceres::NO_CONVERGENCE &&
                        summary.total_time_in_seconds >= config_.max_solver_time_s;
  report.usable = summary.IsSolutionUsable() && std::isfinite(report.total_after) &&
                  report.total_after <= report.total_before * (1.0 + 1e-12) + 1e-15;
  if (report.usable) {
    result.spline.emplace(problem.degree, problem.knot_span_s, std::move(ctrl));
  }
  return result;
}

}  // namespace tunnelfly::planning
