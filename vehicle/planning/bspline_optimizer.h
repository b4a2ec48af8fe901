#pragma once
// Smooths the centre-line B-spline into a trajectory at the desired speed (paper Sec. III-B-2):
// nonlinear least squares over the control points, each term's residuals scaled by sqrt(weight)
// so the solver minimises exactly eq. (1). Levenberg-Marquardt on banded normal equations
// (banded_normal_equations.h): every residual reaches only degree + 1 consecutive control points,
// so a step costs O(N) and a whole solve ~0.1-0.5 ms for the planner's ~40 points, 5-10x less
// than the general sparse solver (Ceres) it replaced (replan_bench prints both).
#include <optional>
#include <string>
#include <vector>

#include "common/math/bspline.h"
#include "common/params/param_set.h"
#include "vehicle/planning/bspline_cost_terms.h"

namespace tunnelfly::planning {

struct OptimizerConfig {
  CostWeights weights;
  double max_solver_time_s = 1.0;  // wall-clock safety cap of one solve (see declare_params)
  int max_iterations = 30;
  double function_tolerance = 1e-8;  // relative cost change that ends the solve
};

void declare_params(ParamSet& params, OptimizerConfig& config,
                    const std::string& prefix = "planning.optimizer");
void validate(const OptimizerConfig& config, const std::string& prefix = "planning.optimizer");

struct OptimizerReport {
  TermCosts before, after;                       // unweighted f_s, f_w, f_v, f_i, f_e
  double total_before = 0.0, total_after = 0.0;  // weighted sums, eq. (1)
  int iterations = 0;
  double solve_time_s = 0.0;  // wall-clock time of the solve (report only)
  bool usable = false;        // the solve reached a finite point that did not raise f
  bool hit_time_cap = false;  // the time cap, not convergence, ended the solve
  std::string message;        // why the solve ended
};

struct OptimizerResult {
  std::optional<UniformBSpline> spline;  // set when report.usable
  OptimizerReport report;
};

class BSplineOptimizer {
 public:
  explicit BSplineOptimizer(const OptimizerConfig& config);  // validates (std::invalid_argument)

  // Starts from `initial` (same degree and knot span as the problem; N = M + degree - 1 control
  // points) and returns the optimised spline with the per-term report. Size mismatches throw
  // std::invalid_argument; a failed solve is reported, not thrown.
  OptimizerResult optimize(const BSplineProblem& problem, const std::vector<Vec3>& initial) const;

  // Eq. (1) at `ctrl` and its gradient (3 per control point, Q_0 first) computed through the very
  // residuals and Jacobians the solver uses: checks them against the plain cost terms.
  double evaluate(const BSplineProblem& problem, const std::vector<Vec3>& ctrl,
                  std::vector<double>* gradient) const;

  const OptimizerConfig& config() const { return config_; }

 private:
  OptimizerConfig config_;
};

}  // namespace tunnelfly::planning
