// The executed trajectory: minimum jerk through points of the optimised B-spline, with the
// initial state met exactly even where the B-spline only approached it.
#include "vehicle/planning/final_trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tunnelfly::planning {
namespace {

// A gently curving optimised-looking spline: 1.8 s at ~1 m/s along x, sideways 0.1 m sine.
UniformBSpline curving_spline() {
  std::vector<Vec3> waypoints;
  for (int i = 0; i <= 36; ++i) {
    const double x = 0.05 * i;
    waypoints.emplace_back(x, 0.1 * std::sin(1.5 * x), 0.02 * x);
  }
  return UniformBSpline::fit(3, 0.05, waypoints);
}

TEST(FinalTrajectory, MeetsTheInitialStateExactlyAndFollowsTheSpline) {
  const UniformBSpline spline = curving_spline();
  // The executing trajectory's state differs from the B-spline start by 1 cm and 0.1 m/s.
  const FlatState b0 = spline.sample(0.0);
  const KinematicState start{b0.p + Vec3(0, 0.01, 0), b0.v + Vec3(-0.1, 0.05, 0), Vec3(0, 0.2, 0)};
  const PiecewiseQuintic traj = build_final_trajectory(spline, start, {});
  const FlatState s0 = traj.sample(0.0);
  EXPECT_LT((s0.p - start.p).norm(), 1e-9);
  EXPECT_LT((s0.v - start.v).norm(), 1e-9);
  EXPECT_LT((s0.a - start.a).norm(), 1e-9);
  EXPECT_NEAR(traj.duration(), spline.duration(), 1e-12);
  double worst = 0.0;
  for (double t = 0.0; t <= traj.duration(); t += 0.01) {
    worst = std::max(worst, (traj.sample(t).p - spline.evaluate(t, 0)).norm());
  }
  EXPECT_LT(worst, 0.03);
  const FlatState end = traj.sample(traj.duration());
  EXPECT_LT((end.p - spline.evaluate(spline.duration(), 0)).norm(), 1e-9);
  EXPECT_LT((end.v - spline.evaluate(spline.duration(), 1)).norm(), 1e-6);
}

TEST(FinalTrajectory, WaypointsAtTheConstantInterval) {
  const UniformBSpline spline = curving_spline();  // 1.8 s
  const FlatState b0 = spline.sample(0.0);
  FinalTrajectoryConfig config;
  config.sample_interval_s = 0.25;
  const MinJerkProblem problem = final_trajectory_problem(spline, {b0.p, b0.v, b0.a}, config);
  // Interior samples at 0.25 .. 1.5 s (1.75 s would leave a 0.05 s end segment), then the end.
  ASSERT_EQ(problem.durations.size(), 7u);
  for (size_t i = 0; i + 1 < problem.durations.size(); ++i) {
    EXPECT_DOUBLE_EQ(problem.durations[i], 0.25);
    EXPECT_LT((problem.waypoints[i + 1] - spline.evaluate(0.25 * (i + 1), 0)).norm(), 1e-12);
  }
  EXPECT_NEAR(problem.durations.back(), 0.3, 1e-12);
}

TEST(FinalTrajectory, BadIntervalNamesTheKey) {
  FinalTrajectoryConfig config;
  config.sample_interval_s = 0.0;
  const UniformBSpline spline = curving_spline();
  try {
    build_final_trajectory(spline, {}, config);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("planning.final_trajectory.sample_interval"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace tunnelfly::planning
