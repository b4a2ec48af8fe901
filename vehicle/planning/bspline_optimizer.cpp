#include "vehicle/planning/bspline_optimizer.h"

#include <algorithm>
#include <chrono>

#include <cmath>

#include "common/params/param_table.h"
#include "vehicle/planning/banded_normal_equations.h"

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
       "Wall-clock cap of one solve, a safety net only: the iteration cap bounds the solve "
       "(~0.1-0.5 ms CPU). A binding wall-clock cap makes plans "
       "depend on machine load (measured: a 50 ms cap broke same-seed-same-flight on a loaded "
       "2-core machine), so the default is far above any real solve; the follow-up system "
       "capped at 3-15 ms on its vehicle, where the replan deadline is real."},
      {nullptr, &C::max_iterations, "max_iterations", 1, 500, "1",
       "Levenberg-Marquardt iteration cap; the problem is nearly quadratic and converges in a "
       "few."},
      {&C::function_tolerance, nullptr, "function_tolerance", 1e-14, 1e-2, "1",
       "Relative cost decrease below which the solve counts as converged."},
  };
  return fields;
}

// Ceres' Levenberg-Marquardt defaults: the first damping is 1e-4 of the diagonal, a step counts if
// it achieves 1e-3 of the decrease the model predicted.
constexpr double kInitialRadius = 1e4, kMaxRadius = 1e16, kMinRadius = 1e-32;
constexpr double kMinDiagonal = 1e-6, kMaxDiagonal = 1e32, kMinRelativeDecrease = 1e-3;
constexpr double kGradientTolerance = 1e-10, kParameterTolerance = 1e-8;

// Residuals reach degree + 1 consecutive control points (the jerk band 4) of 3 variables each.
int half_bandwidth(int degree) { return 3 * std::max(degree, 3) + 2; }

// Eq. (1) at the control points as one sum of squared residuals r (each term's residuals scaled
// by sqrt(lambda)); with H and g also J^T J and J^T r. Variable 3 i + a is axis a of Q_i.
class Residuals {
 public:
  Residuals(const BSplineProblem& problem, const CostWeights& w, int n)
      : problem_(problem), w_(w), terms_(build_linear_terms(problem, n)) {}

  double evaluate(const std::vector<Vec3>& ctrl, BandedNormalEquations* H,
                  std::vector<double>* g) const {
    if (H) H->set_zero();
    if (g) g->assign(3 * ctrl.size(), 0.0);
    double cost = 0.0;
    cost += add_linear(terms_.smooth, w_.smooth, ctrl, H, g);
    cost += add_linear(terms_.waypoint, w_.waypoint, ctrl, H, g);
    cost += add_linear(terms_.start, w_.start, ctrl, H, g);
    cost += add_linear(terms_.end, w_.end, ctrl, H, g);
    return cost + add_speed(ctrl, H, g);
  }

 private:
  // A linear residual has one row per axis over the same coefficients: J^T J gets w c_k c_l on
  // each axis, J^T r gets w c_k r_a.
  static double add_linear(const std::vector<LinearResidual>& residuals, double w,
                           const std::vector<Vec3>& ctrl, BandedNormalEquations* H,
                           std::vector<double>* g) {
    if (w <= 0.0) return 0.0;
    double cost = 0.0;
    for (const LinearResidual& r : residuals) {
      const Vec3 value = r.evaluate(ctrl);
      cost += w * value.squaredNorm();
      const int m = static_cast<int>(r.coeff.size());
      for (int k = 0; k < m; ++k) {
        const int vk = 3 * (r.first + k);
        for (int a = 0; a < 3; ++a) {
          if (g) (*g)[vk + a] += w * r.coeff[k] * value[a];
          for (int l = 0; H && l <= k; ++l) {
            H->add(vk + a, 3 * (r.first + l) + a, w * r.coeff[k] * r.coeff[l]);
          }
        }
      }
    }
    return cost;
  }

  double add_speed(const std::vector<Vec3>& ctrl, BandedNormalEquations* H,
                   std::vector<double>* g) const {
    if (w_.speed <= 0.0) return 0.0;
    double cost = 0.0;
    for (int i = 0; i + 1 < static_cast<int>(ctrl.size()); ++i) {
      Vec3 d[2];
      const double r = speed_residual(ctrl[i], ctrl[i + 1], problem_.knot_span_s,
                                      problem_.speed_target(i), &d[0], &d[1]);
      cost += w_.speed * r * r;
      for (int row = 0; row < 6; ++row) {  // the 6 variables of Q_i, Q_{i+1}
        const double j_row = d[row / 3][row % 3];
        if (g) (*g)[3 * i + row] += w_.speed * r * j_row;
        for (int col = 0; H && col <= row; ++col) {
          H->add(3 * i + row, 3 * i + col, w_.speed * j_row * d[col / 3][col % 3]);
        }
      }
    }
    return cost;
  }

  const BSplineProblem& problem_;
  CostWeights w_;
  LinearTerms terms_;
};

std::vector<Vec3> stepped(const std::vector<Vec3>& ctrl, const std::vector<double>& dx) {
  std::vector<Vec3> out = ctrl;
  for (size_t i = 0; i < out.size(); ++i) out[i] += Vec3(dx[3 * i], dx[3 * i + 1], dx[3 * i + 2]);
  return out;
}

double norm(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

double norm(const std::vector<Vec3>& v) {
  double s = 0.0;
  for (const Vec3& x : v) s += x.squaredNorm();
  return std::sqrt(s);
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

// Levenberg-Marquardt on F = sum r^2: the step solves (J^T J + D / radius) dx = -J^T r, D the
// clamped diagonal of J^T J; the radius grows after good steps and shrinks after bad ones. Ends
// on a relative decrease below function_tolerance, a vanishing gradient or step, the iteration cap
// or the wall-clock safety cap; run() is false only when the cost is not finite.
class LevenbergMarquardt {
 public:
  LevenbergMarquardt(const Residuals& residuals, const OptimizerConfig& config, int degree,
                     std::vector<Vec3> x, OptimizerReport* report)
      : residuals_(residuals),
        config_(config),
        x_(std::move(x)),
        report_(report),
        H_(3 * static_cast<int>(x_.size()), half_bandwidth(degree)),
        damped_(H_.size(), half_bandwidth(degree)) {}

  bool run() {
    cost_ = residuals_.evaluate(x_, &H_, &g_);
    for (;;) {
      if (!std::isfinite(cost_)) return finish(false, "cost is not finite");
      if (report_->iterations >= config_.max_iterations) return finish(true, "iteration cap");
      if (elapsed_s() >= config_.max_solver_time_s) {
        report_->hit_time_cap = true;
        return finish(true, "wall-clock cap");
      }
      if (max_abs(g_) <= kGradientTolerance) return finish(true, "gradient vanished");
      ++report_->iterations;
      const bool solved = damped_step();
      if (solved && norm(dx_) <= kParameterTolerance * (norm(x_) + kParameterTolerance)) {
        return finish(true, "step below parameter tolerance");
      }
      if (solved && try_step()) {
        if (last_relative_decrease_ <= config_.function_tolerance) {
          return finish(true, "relative cost decrease below function_tolerance");
        }
        continue;
      }
      radius_ /= shrink_;
      shrink_ *= 2.0;
      // As Ceres' minimum trust region radius: converged as far as steps go; the point reached is
      // kept (optimize() still refuses it if it raised the cost).
      if (radius_ < kMinRadius) return finish(true, "damping exhausted: no step lowers the cost");
    }
  }

  std::vector<Vec3>& x() { return x_; }

 private:
  bool damped_step() {
    damped_ = H_;
    for (int i = 0; i < H_.size(); ++i) {
      damped_.add_diagonal(i, std::clamp(H_.diagonal(i), kMinDiagonal, kMaxDiagonal) / radius_);
    }
    minus_g_.resize(g_.size());
    for (size_t i = 0; i < g_.size(); ++i) minus_g_[i] = -g_[i];
    return damped_.solve(minus_g_, &dx_);
  }

  // Takes the step if the cost fell by enough of what the model of F/2 predicted.
  bool try_step() {
    const std::vector<Vec3> candidate = stepped(x_, dx_);
    const double candidate_cost = residuals_.evaluate(candidate, nullptr, nullptr);
    const double predicted = -(dot(g_, dx_) + 0.5 * H_.quadratic_form(dx_));
    const double rho = predicted > 0.0 ? 0.5 * (cost_ - candidate_cost) / predicted : -1.0;
    if (!std::isfinite(candidate_cost) || !(rho > kMinRelativeDecrease)) return false;
    last_relative_decrease_ = (cost_ - candidate_cost) / std::max(cost_, 1e-300);
    x_ = candidate;
    cost_ = residuals_.evaluate(x_, &H_, &g_);
    radius_ =
        std::min(kMaxRadius, radius_ / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)));
    shrink_ = 2.0;
    return true;
  }

  double elapsed_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

  bool finish(bool usable, const char* why) {
    report_->message = why;
    report_->solve_time_s = elapsed_s();
    return usable;
  }

  const Residuals& residuals_;
  const OptimizerConfig& config_;
  std::vector<Vec3> x_;
  OptimizerReport* report_;
  BandedNormalEquations H_, damped_;
  std::vector<double> g_, dx_, minus_g_;
  double cost_ = 0.0, radius_ = kInitialRadius, shrink_ = 2.0, last_relative_decrease_ = 0.0;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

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
}

double BSplineOptimizer::evaluate(const BSplineProblem& problem, const std::vector<Vec3>& ctrl,
                                  std::vector<double>* gradient) const {
  const Residuals residuals(problem, config_.weights, static_cast<int>(ctrl.size()));
  const double f = residuals.evaluate(ctrl, nullptr, gradient);
  if (gradient) {
    for (double& g : *gradient) g *= 2.0;  // d(sum r^2) = 2 J^T r
  }
  return f;
}

OptimizerResult BSplineOptimizer::optimize(const BSplineProblem& problem,
                                           const std::vector<Vec3>& initial) const {
  const CostWeights& w = config_.weights;
  OptimizerResult result;
  OptimizerReport& report = result.report;
  report.before = evaluate_terms(initial, problem);  // throws on size mismatch
  report.total_before = report.before.weighted_total(w);
  const Residuals residuals(problem, w, static_cast<int>(initial.size()));
  LevenbergMarquardt solver(residuals, config_, problem.degree, initial, &report);
  const bool finished = solver.run();
  report.after = evaluate_terms(solver.x(), problem);
  report.total_after = report.after.weighted_total(w);
  report.usable = finished && std::isfinite(report.total_after) &&
                  report.total_after <= report.total_before * (1.0 + 1e-12) + 1e-15;
  if (report.usable) {
    result.spline.emplace(problem.degree, problem.knot_span_s, std::move(solver.x()));
  }
  return result;
}

}  // namespace tunnelfly::planning
