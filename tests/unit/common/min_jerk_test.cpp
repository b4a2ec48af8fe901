#include "common/math/min_jerk.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

namespace tunnelfly {
namespace {

::testing::AssertionResult ThrowsWith(const std::function<void()>& f, const std::string& expected) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).find(expected) != std::string::npos) {
      return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure()
           << "message '" << e.what() << "' lacks '" << expected << "'";
  }
  return ::testing::AssertionFailure() << "no std::invalid_argument thrown";
}

// A 3-D problem with moving start and end states, so every boundary term matters.
MinJerkProblem moving_problem() {
  MinJerkProblem pr;
  pr.waypoints = {Vec3(0, 0, 1), Vec3(1.0, 0.4, 1.2), Vec3(2.1, 0.1, 0.9), Vec3(2.8, -0.6, 1.1),
                  Vec3(4.0, -0.5, 1.0)};
  pr.durations = {1.0, 0.8, 1.2, 0.9};
  pr.start = {pr.waypoints.front(), Vec3(0.5, 0.1, 0.0), Vec3(0.2, -0.1, 0.3)};
  pr.end = {pr.waypoints.back(), Vec3(0.3, 0.0, -0.1), Vec3(-0.2, 0.1, 0.0)};
  return pr;
}

std::vector<double> knot_times(const std::vector<double>& durations) {
  std::vector<double> t{0.0};
  for (double d : durations) t.push_back(t.back() + d);
  return t;
}

double sum_of(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

TEST(MinJerk, MeetsStartAndEndStatesExactly) {
  const MinJerkProblem pr = moving_problem();
  const PiecewiseQuintic traj = solve_min_jerk(pr);
  EXPECT_NEAR(traj.duration(), sum_of(pr.durations), 1e-12);
  const FlatState s0 = traj.sample(0.0), s1 = traj.sample(traj.duration());
  EXPECT_LT((s0.p - pr.start.p).norm(), 1e-12);
  EXPECT_LT((s0.v - pr.start.v).norm(), 1e-12);
  EXPECT_LT((s0.a - pr.start.a).norm(), 1e-12);
  EXPECT_LT((s1.p - pr.end.p).norm(), 1e-9);
  EXPECT_LT((s1.v - pr.end.v).norm(), 1e-9);
  EXPECT_LT((s1.a - pr.end.a).norm(), 1e-9);
}

TEST(MinJerk, PassesThroughEveryWaypoint) {
  const MinJerkProblem pr = moving_problem();
  const PiecewiseQuintic traj = solve_min_jerk(pr);
  const auto t = knot_times(pr.durations);
  for (size_t i = 0; i < pr.waypoints.size(); ++i) {
    EXPECT_LT((traj.sample(t[i]).p - pr.waypoints[i]).norm(), 1e-9) << "waypoint " << i;
  }
}

TEST(MinJerk, PositionThroughJerkContinuousAtInteriorWaypoints) {
  const MinJerkProblem pr = moving_problem();
  const PiecewiseQuintic traj = solve_min_jerk(pr);
  const auto t = knot_times(pr.durations);
  const double eps = 1e-8;
  for (size_t i = 1; i + 1 < t.size(); ++i) {
    const FlatState before = traj.sample(t[i] - eps), after = traj.sample(t[i] + eps);
    EXPECT_LT((before.p - after.p).norm(), 1e-7) << "waypoint " << i;
    EXPECT_LT((before.v - after.v).norm(), 1e-6) << "waypoint " << i;
    EXPECT_LT((before.a - after.a).norm(), 1e-5) << "waypoint " << i;
    // Jerk continuity is not imposed: it is a property of the optimum (the solution is C4).
    EXPECT_LT((before.j - after.j).norm(), 1e-4) << "waypoint " << i;
  }
}

TEST(MinJerk, SingleRestToRestSegmentIsTheClassicQuintic) {
  MinJerkProblem pr;
  const Vec3 goal(1.0, 2.0, -1.0);
  const double T = 2.0;
  pr.waypoints = {Vec3::Zero(), goal};
  pr.durations = {T};
  pr.start.p = Vec3::Zero();
  pr.end.p = goal;
  const PiecewiseQuintic traj = solve_min_jerk(pr);
  for (double t = 0.0; t <= T; t += 0.05) {
    const double u = t / T;
    const double shape = 10 * std::pow(u, 3) - 15 * std::pow(u, 4) + 6 * std::pow(u, 5);
    const double shape_rate = (30 * u * u - 60 * std::pow(u, 3) + 30 * std::pow(u, 4)) / T;
    const FlatState s = traj.sample(t);
    EXPECT_LT((s.p - shape * goal).norm(), 1e-12) << "t " << t;
    EXPECT_LT((s.v - shape_rate * goal).norm(), 1e-12) << "t " << t;
  }
  // Closed-form cost of the rest-to-rest quintic: 720 |goal|^2 / T^5.
  EXPECT_NEAR(traj.jerk_cost(), 720.0 * goal.squaredNorm() / std::pow(T, 5), 1e-9);
}

// Cost of the same waypoints when the interior states are forced to given values: each segment is
// then an independent single-segment problem.
double cost_with_interior_states(const MinJerkProblem& pr, const std::vector<KinematicState>& st) {
  double cost = 0.0;
  for (size_t seg = 0; seg < pr.durations.size(); ++seg) {
    MinJerkProblem one;
    one.waypoints = {pr.waypoints[seg], pr.waypoints[seg + 1]};
    one.durations = {pr.durations[seg]};
    one.start = st[seg];
    one.end = st[seg + 1];
    cost += solve_min_jerk(one).jerk_cost();
  }
  return cost;
}

TEST(MinJerk, CostIsBelowEveryPerturbedFeasibleAlternative) {
  const MinJerkProblem pr = moving_problem();
  const PiecewiseQuintic traj = solve_min_jerk(pr);
  const auto t = knot_times(pr.durations);
  std::vector<KinematicState> optimal_states;
  for (size_t i = 0; i < t.size(); ++i) {
    const FlatState s = traj.sample(t[i]);
    optimal_states.push_back({pr.waypoints[i], s.v, s.a});
  }
  optimal_states.front() = pr.start;
  optimal_states.back() = pr.end;
  // Rebuilding from the optimal interior states reproduces the optimum's cost.
  EXPECT_NEAR(cost_with_interior_states(pr, optimal_states), traj.jerk_cost(),
              1e-9 * traj.jerk_cost());

  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (int trial = 0; trial < 20; ++trial) {
    auto perturbed = optimal_states;
    for (size_t i = 1; i + 1 < perturbed.size(); ++i) {
      perturbed[i].v += Vec3(noise(rng), noise(rng), noise(rng));
      perturbed[i].a += Vec3(noise(rng), noise(rng), noise(rng));
    }
    EXPECT_GT(cost_with_interior_states(pr, perturbed), traj.jerk_cost()) << "trial " << trial;
  }
}

TEST(MinJerk, SampledDerivativesMatchFiniteDifferences) {
  const PiecewiseQuintic traj = solve_min_jerk(moving_problem());
  const double h = 1e-6;
  for (double t = 0.013; t < traj.duration() - 0.01; t += 0.0731) {
    const FlatState lo = traj.sample(t - h), mid = traj.sample(t), hi = traj.sample(t + h);
    EXPECT_LT(((hi.p - lo.p) / (2 * h) - mid.v).norm(), 1e-6) << "t " << t;
    EXPECT_LT(((hi.v - lo.v) / (2 * h) - mid.a).norm(), 1e-5) << "t " << t;
    EXPECT_LT(((hi.a - lo.a) / (2 * h) - mid.j).norm(), 1e-4) << "t " << t;
  }
}

TEST(MinJerk, JerkCostMatchesNumericalIntegral) {
  const MinJerkProblem pr = moving_problem();
  const PiecewiseQuintic traj = solve_min_jerk(pr);
  // Three-point Gauss-Legendre per segment is exact for the degree-4 integrand |j|^2.
  double integral = 0.0;
  const auto t = knot_times(pr.durations);
  const double node = std::sqrt(3.0 / 5.0);
  for (size_t seg = 0; seg < pr.durations.size(); ++seg) {
    const double mid = 0.5 * (t[seg] + t[seg + 1]), half = 0.5 * pr.durations[seg];
    integral += half * (5.0 / 9.0 * traj.sample(mid - node * half).j.squaredNorm() +
                        8.0 / 9.0 * traj.sample(mid).j.squaredNorm() +
                        5.0 / 9.0 * traj.sample(mid + node * half).j.squaredNorm());
  }
  EXPECT_NEAR(traj.jerk_cost(), integral, 1e-6 * integral);
}

TEST(MinJerk, SampleClampsOutsideTheTrajectory) {
  const MinJerkProblem pr = moving_problem();
  const PiecewiseQuintic traj = solve_min_jerk(pr);
  const FlatState before = traj.sample(-2.0);
  EXPECT_LT((before.p - pr.start.p).norm(), 1e-12);
  EXPECT_LT((before.v - pr.start.v).norm(), 1e-12);
  const FlatState after = traj.sample(traj.duration() + 3.0);
  EXPECT_LT((after.p - pr.end.p).norm(), 1e-9);
  EXPECT_EQ(after.v, Vec3::Zero());
  EXPECT_EQ(after.a, Vec3::Zero());
}

TEST(MinJerk, ManySegmentsStayAccurateWithShortAndLongDurations) {
  MinJerkProblem pr;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> step(-0.5, 0.5), dur(0.05, 2.0);
  pr.waypoints.push_back(Vec3::Zero());
  for (int i = 0; i < 100; ++i) {
    pr.waypoints.push_back(pr.waypoints.back() + Vec3(1.0, step(rng), step(rng)));
    pr.durations.push_back(dur(rng));
  }
  pr.start.p = pr.waypoints.front();
  pr.end.p = pr.waypoints.back();
  const PiecewiseQuintic traj = solve_min_jerk(pr);
  const auto t = knot_times(pr.durations);
  for (size_t i = 1; i + 1 < t.size(); ++i) {
    const FlatState before = traj.sample(t[i] - 1e-9), after = traj.sample(t[i] + 1e-9);
    ASSERT_LT((traj.sample(t[i]).p - pr.waypoints[i]).norm(), 1e-8) << "waypoint " << i;
    // Relative to the local acceleration scale: short segments carry large accelerations.
    EXPECT_LT((before.a - after.a).norm(), 1e-6 * (1.0 + before.a.norm())) << "waypoint " << i;
  }
}

TEST(AllocateDurations, CruisesInTheMiddleAndRampsAtRestEnds) {
  std::vector<Vec3> line;
  for (int i = 0; i <= 10; ++i) line.push_back(Vec3(i * 1.0, 0, 1));
  const double v = 2.0, a = 1.0;  // ramps take v^2 / (2a) = 2 m at each end
  const auto d = allocate_durations(line, v, 0.0, 0.0, a);
  ASSERT_EQ(d.size(), 10u);
  EXPECT_NEAR(d[0], std::sqrt(2.0 * 1.0 / a), 1e-12);  // s = a t^2 / 2 from rest
  EXPECT_NEAR(d[1], 2.0 - std::sqrt(2.0), 1e-12);      // reaches cruise exactly at 2 m
  for (int i = 2; i < 8; ++i) EXPECT_NEAR(d[i], 1.0 / v, 1e-12) << "segment " << i;
  EXPECT_NEAR(d[9], d[0], 1e-12);
  EXPECT_NEAR(sum_of(d), 10.0 / v + v / a, 1e-12);  // trapezoid: L / v + v / a
}

TEST(AllocateDurations, ShortPathUsesATriangularProfile) {
  const std::vector<Vec3> pts{Vec3::Zero(), Vec3(0.5, 0, 0), Vec3(1.0, 0, 0)};
  const auto d = allocate_durations(pts, 10.0, 0.0, 0.0, 1.0);
  EXPECT_NEAR(sum_of(d), 2.0 * std::sqrt(1.0 / 1.0), 1e-12);  // 2 sqrt(L / a)
  EXPECT_NEAR(d[0], d[1], 1e-12);
}

TEST(AllocateDurations, MovingStartCruisesImmediatelyAndCoincidentPointsGetTheMinimum) {
  const std::vector<Vec3> pts{Vec3::Zero(), Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(3, 0, 0)};
  const auto d = allocate_durations(pts, 2.0, 2.0, 2.0, 1.0);
  EXPECT_NEAR(d[0], 0.5, 1e-12);
  EXPECT_GT(d[1], 0.0);
  EXPECT_LT(d[1], 0.05);
  EXPECT_NEAR(d[2], 1.0, 1e-12);
}

TEST(AllocateDurations, FeedsAMinJerkTrajectoryNearCruiseSpeed) {
  std::vector<Vec3> line;
  for (int i = 0; i <= 12; ++i) line.push_back(Vec3(i * 0.5, 0.05 * std::sin(i), 1));
  MinJerkProblem pr;
  pr.waypoints = line;
  pr.durations = allocate_durations(line, 1.5, 0.0, 0.0, 2.0);
  pr.start.p = line.front();
  pr.end.p = line.back();
  const PiecewiseQuintic traj = solve_min_jerk(pr);
  const double mid_speed = traj.sample(0.5 * traj.duration()).v.norm();
  EXPECT_NEAR(mid_speed, 1.5, 0.15);
}

TEST(MinJerk, RejectsMalformedProblemsNamingTheField) {
  MinJerkProblem pr = moving_problem();
  pr.durations.pop_back();
  EXPECT_TRUE(ThrowsWith([&] { solve_min_jerk(pr); },
                         "durations.size() = 3 must equal waypoints.size() - 1 = 4"));
  pr = moving_problem();
  pr.durations[1] = -0.5;
  EXPECT_TRUE(ThrowsWith([&] { solve_min_jerk(pr); }, "durations[1] = -0.5 [s] must be finite"));
  pr = moving_problem();
  pr.start.p.x() += 1e-3;
  EXPECT_TRUE(ThrowsWith([&] { solve_min_jerk(pr); }, "start.p - waypoint distance = 0.001"));
  pr = moving_problem();
  pr.end.p.z() -= 0.1;
  EXPECT_TRUE(ThrowsWith([&] { solve_min_jerk(pr); }, "end.p"));
  pr = moving_problem();
  pr.waypoints[2].y() = std::nan("");
  EXPECT_TRUE(ThrowsWith([&] { solve_min_jerk(pr); }, "waypoints[2] is not finite"));
  pr = moving_problem();
  pr.end.v.x() = INFINITY;
  EXPECT_TRUE(ThrowsWith([&] { solve_min_jerk(pr); }, "end.v is not finite"));
  pr = moving_problem();
  pr.waypoints.resize(1);
  EXPECT_TRUE(ThrowsWith([&] { solve_min_jerk(pr); }, "waypoints.size() = 1 must be >= 2"));
}

TEST(AllocateDurations, RejectsNonPositiveSpeedAndAcceleration) {
  const std::vector<Vec3> pts{Vec3::Zero(), Vec3(1, 0, 0)};
  EXPECT_TRUE(ThrowsWith([&] { allocate_durations(pts, 0.0, 0, 0, 1); }, "v_cruise = 0"));
  EXPECT_TRUE(ThrowsWith([&] { allocate_durations(pts, 1.0, 0, 0, -2); }, "a_max = -2"));
  EXPECT_TRUE(ThrowsWith([&] { allocate_durations(pts, 1.0, -1, 0, 1); }, "start_speed = -1"));
  EXPECT_TRUE(
      ThrowsWith([&] { allocate_durations({pts[0]}, 1.0, 0, 0, 1); }, "waypoints.size() = 1"));
}

TEST(PiecewiseQuintic, RejectsMismatchedSizesAndNonPositiveDurations) {
  const Eigen::Matrix<double, 6, 3> c = Eigen::Matrix<double, 6, 3>::Zero();
  EXPECT_TRUE(ThrowsWith([&] { PiecewiseQuintic({1.0, 2.0}, {c}); }, "durations.size() = 2"));
  EXPECT_TRUE(ThrowsWith([&] { PiecewiseQuintic({0.0}, {c}); }, "durations[0] = 0"));
}

}  // namespace
}  // namespace tunnelfly
