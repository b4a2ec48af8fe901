// The optimiser of eqs. (1)-(6): its residual blocks must compute the paper's terms (checked
// against the B-spline's own evaluation and against numeric gradients), and solving must lower the
// terms it should on a noisy centre line.
#include "vehicle/planning/bspline_optimizer.h"

#include <gtest/gtest.h>

#include "tests/support/ceres_bspline_baseline.h"
#include "vehicle/planning/banded_normal_equations.h"

#include <Eigen/Dense>
#include <cstdio>
#include <random>

namespace tunnelfly::planning {
namespace {

constexpr double kDt = 0.05;  // S / v_des with S = 0.05 m, v_des = 1 m/s

// A straight centre line along x at 1 m/s with lateral noise (perception noise of the map).
BSplineProblem noisy_straight_problem(double noise_m, unsigned seed, int waypoints = 38) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_m);
  BSplineProblem problem;
  problem.degree = 3;
  problem.knot_span_s = kDt;
  problem.v_des_mps = 1.0;
  for (int i = 0; i < waypoints; ++i) {
    Vec3 w(0.05 * i, 0.0, 1.0);
    if (i > 0) w += Vec3(0.3 * noise(rng), noise(rng), noise(rng));
    problem.waypoints.push_back(w);
  }
  problem.start = {problem.waypoints.front(), Vec3(1, 0, 0), Vec3::Zero()};
  problem.end = {problem.waypoints.back(), Vec3(1, 0, 0), Vec3::Zero()};
  return problem;
}

std::vector<Vec3> initial_control_points(const BSplineProblem& problem) {
  return UniformBSpline::fit(problem.degree, problem.knot_span_s, problem.waypoints)
      .control_points();
}

TEST(BSplineCostTerms, LinearTermsAreTheSplinesOwnValues) {
  const BSplineProblem problem = noisy_straight_problem(0.01, 1);
  std::vector<Vec3> ctrl = initial_control_points(problem);
  for (Vec3& q : ctrl) q += Vec3(0.01, -0.02, 0.005);  // so nothing is trivially zero
  const UniformBSpline spline(3, kDt, ctrl);
  const LinearTerms terms = build_linear_terms(problem, static_cast<int>(ctrl.size()));
  ASSERT_EQ(terms.waypoint.size(), problem.waypoints.size());
  for (size_t i = 0; i < terms.waypoint.size(); ++i) {
    const Vec3 expected = spline.evaluate(i * kDt, 0) - problem.waypoints[i];
    EXPECT_LT((terms.waypoint[i].evaluate(ctrl) - expected).norm(), 1e-12) << i;
  }
  const Vec3 start_targets[3] = {problem.start.p, problem.start.v, problem.start.a};
  const Vec3 end_targets[3] = {problem.end.p, problem.end.v, problem.end.a};
  for (int d = 0; d < 3; ++d) {
    EXPECT_LT((terms.start[d].evaluate(ctrl) - (spline.evaluate(0.0, d) - start_targets[d])).norm(),
              1e-9);
    EXPECT_LT(
        (terms.end[d].evaluate(ctrl) - (spline.evaluate(spline.duration(), d) - end_targets[d]))
            .norm(),
        1e-9);
  }
  ASSERT_EQ(terms.smooth.size(), ctrl.size() - 3);
  const Vec3 jerk_band = -ctrl[2] + 3 * ctrl[3] - 3 * ctrl[4] + ctrl[5];
  EXPECT_LT((terms.smooth[2].evaluate(ctrl) - jerk_band).norm(), 1e-15);
}

TEST(BSplineCostTerms, SpeedResidualJacobianMatchesCentralDifferences) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 1e-7;
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 q0(u(rng), u(rng), u(rng)), q1(u(rng), u(rng), u(rng));
    Vec3 d0, d1;
    speed_residual(q0, q1, kDt, 1.3, &d0, &d1);
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = h * Vec3::Unit(k);
      const double n0 = (speed_residual(q0 + e, q1, kDt, 1.3, nullptr, nullptr) -
                         speed_residual(q0 - e, q1, kDt, 1.3, nullptr, nullptr)) /
                        (2 * h);
      const double n1 = (speed_residual(q0, q1 + e, kDt, 1.3, nullptr, nullptr) -
                         speed_residual(q0, q1 - e, kDt, 1.3, nullptr, nullptr)) /
                        (2 * h);
      EXPECT_NEAR(d0[k], n0, 1e-5 * (1 + std::abs(n0)));
      EXPECT_NEAR(d1[k], n1, 1e-5 * (1 + std::abs(n1)));
    }
  }
  Vec3 d0, d1;
  EXPECT_DOUBLE_EQ(speed_residual(Vec3::Ones(), Vec3::Ones(), kDt, 1.0, &d0, &d1), -1.0);
  EXPECT_EQ(d0, Vec3::Zero());
}

TEST(BSplineOptimizer, ItsResidualsGiveEquationOneAndItsGradient) {
  const BSplineProblem problem = noisy_straight_problem(0.02, 5, 12);
  const BSplineOptimizer optimizer({});
  std::vector<Vec3> ctrl = initial_control_points(problem);
  ctrl[4] += Vec3(0.01, 0.03, -0.02);
  std::vector<double> gradient;
  const double f = optimizer.evaluate(problem, ctrl, &gradient);
  EXPECT_NEAR(f, evaluate_terms(ctrl, problem).weighted_total(optimizer.config().weights),
              1e-9 * (1 + f));
  ASSERT_EQ(gradient.size(), 3 * ctrl.size());
  const double h = 1e-6;
  for (size_t i = 0; i < ctrl.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      std::vector<Vec3> plus = ctrl, minus = ctrl;
      plus[i][k] += h;
      minus[i][k] -= h;
      const CostWeights& w = optimizer.config().weights;
      const double numeric = (evaluate_terms(plus, problem).weighted_total(w) -
                              evaluate_terms(minus, problem).weighted_total(w)) /
                             (2 * h);
      EXPECT_NEAR(gradient[3 * i + k], numeric, 1e-4 * (1 + std::abs(numeric))) << i << "," << k;
    }
  }
}

TEST(BSplineOptimizer, SmoothsANoisyCentreLineAtTheDesiredSpeed) {
  const BSplineProblem problem = noisy_straight_problem(0.01, 11);
  const BSplineOptimizer optimizer({});
  const OptimizerResult result = optimizer.optimize(problem, initial_control_points(problem));
  const OptimizerReport& r = result.report;
  ASSERT_TRUE(r.usable) << r.message;
  ASSERT_TRUE(result.spline.has_value());
  EXPECT_GT(r.iterations, 0);
  EXPECT_LT(r.total_after, r.total_before);
  EXPECT_LT(r.after.smooth, 0.1 * r.before.smooth);  // jerk band: most of the noise gone
  // The line still follows the waypoints (RMS deviation about the noise itself) and is closer to
  // the true, noise-free line than the waypoints are.
  const double m = static_cast<double>(problem.waypoints.size());
  double noise_sq = 0.0, error_sq = 0.0;
  for (size_t i = 0; i < problem.waypoints.size(); ++i) {
    const Vec3 truth(0.05 * i, 0.0, 1.0);
    noise_sq += (problem.waypoints[i] - truth).tail<2>().squaredNorm();
    error_sq += (result.spline->evaluate(i * kDt, 0) - truth).tail<2>().squaredNorm();
  }
  std::printf("waypoint rms %.4f, lateral noise rms %.4f, lateral error rms %.4f\n",
              std::sqrt(r.after.waypoint / m), std::sqrt(noise_sq / m), std::sqrt(error_sq / m));
  EXPECT_LT(std::sqrt(r.after.waypoint / m), 1.5 * std::sqrt(noise_sq / m));
  EXPECT_LT(error_sq, 0.5 * noise_sq);
  // Control-point speeds at v_des: RMS error of a few cm/s (it starts at ~0.3 m/s).
  EXPECT_LT(std::sqrt(r.after.speed / m), 0.05);
  EXPECT_LT(r.after.speed, 0.1 * r.before.speed);
  EXPECT_LT(r.after.start, 1e-3);  // soft initial state nearly met
  const FlatState s0 = result.spline->sample(0.0);
  EXPECT_LT((s0.p - problem.start.p).norm(), 0.01);
  EXPECT_LT((s0.v - problem.start.v).norm(), 0.05);
}

TEST(BSplineOptimizer, SizeMismatchAndBadConfigThrow) {
  BSplineProblem problem = noisy_straight_problem(0.01, 2);
  const BSplineOptimizer optimizer({});
  std::vector<Vec3> ctrl = initial_control_points(problem);
  ctrl.pop_back();
  EXPECT_THROW(optimizer.optimize(problem, ctrl), std::invalid_argument);
  OptimizerConfig config;
  config.weights.start = -1.0;
  try {
    BSplineOptimizer bad(config);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("planning.optimizer.weight.start"), std::string::npos)
        << e.what();
  }
}

TEST(BSplineOptimizer, SameInputSameOutput) {
  const BSplineProblem problem = noisy_straight_problem(0.01, 4);
  const BSplineOptimizer optimizer({});
  const auto a = optimizer.optimize(problem, initial_control_points(problem));
  const auto b = optimizer.optimize(problem, initial_control_points(problem));
  ASSERT_TRUE(a.spline && b.spline);
  EXPECT_EQ(a.spline->control_points(), b.spline->control_points());
}

// The banded solve against a dense one on a random symmetric positive definite band.
TEST(BandedNormalEquations, SolvesLikeADenseCholesky) {
  const int n = 30, kd = 5;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BandedNormalEquations H(n, kd);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = j; i <= std::min(n - 1, j + kd); ++i) {
      const double v = i == j ? 2.0 * kd + 1.0 + u(rng) : u(rng);  // diagonally dominant
      H.add(i, j, v);
      dense(i, j) = dense(j, i) = v;
    }
  }
  std::vector<double> b(n), x;
  for (double& v : b) v = u(rng);
  ASSERT_TRUE(H.solve(b, &x));
  const Eigen::VectorXd expected = dense.llt().solve(Eigen::Map<Eigen::VectorXd>(b.data(), n));
  for (int i = 0; i < n; ++i) EXPECT_NEAR(x[i], expected[i], 1e-12) << i;
  EXPECT_NEAR(H.quadratic_form(x), Eigen::Map<Eigen::VectorXd>(x.data(), n).dot(dense * expected),
              1e-12);
  BandedNormalEquations indefinite(2, 1);
  indefinite.add(0, 0, 1.0);
  indefinite.add(1, 0, 2.0);
  indefinite.add(1, 1, 1.0);
  EXPECT_FALSE(indefinite.solve({1.0, 1.0}, &x));
}

// The planner's solver must find the minimum Ceres' Levenberg-Marquardt (the solver it replaced)
// finds, on noisy lines of several lengths and speeds, in a like number of iterations.
TEST(BSplineOptimizer, ReachesTheMinimumCeresReaches) {
  const OptimizerConfig config{};
  const BSplineOptimizer optimizer(config);
  for (unsigned seed = 1; seed <= 6; ++seed) {
    BSplineProblem problem = noisy_straight_problem(0.004 * seed, seed, 8 + 6 * seed);
    problem.v_des_mps = 0.3 * seed;
    const std::vector<Vec3> initial = initial_control_points(problem);
    const OptimizerResult ours = optimizer.optimize(problem, initial);
    const OptimizerResult ceres = testing::ceres_optimize(config, problem, initial);
    ASSERT_TRUE(ours.report.usable && ceres.report.usable) << ours.report.message;
    EXPECT_NEAR(ours.report.total_after, ceres.report.total_after,
                1e-6 * ceres.report.total_after + 1e-12)
        << seed;
    EXPECT_LE(ours.report.iterations, ceres.report.iterations + 2) << seed;
    const auto& a = ours.spline->control_points();
    const auto& b = ceres.spline->control_points();
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) EXPECT_LT((a[i] - b[i]).norm(), 1e-5) << seed << " " << i;
  }
}

}  // namespace
}  // namespace tunnelfly::planning
