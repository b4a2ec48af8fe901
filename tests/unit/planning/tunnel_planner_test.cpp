// The whole intra-tunnel planner on analytic tunnels: plans that start exactly where the executing
// trajectory will be, stay on the centre line, and fail with the right status.
#include "vehicle/planning/tunnel_planner.h"

#include <gtest/gtest.h>

#include <numbers>

#include "tests/support/analytic_tube.h"

namespace tunnelfly::planning {
namespace {

using testing::AnalyticTube;
constexpr double kPi = std::numbers::pi;

FlatState moving_at(const Vec3& p, const Vec3& v) {
  FlatState s;
  s.p = p;
  s.v = v;
  return s;
}

double max_axis_error(const Trajectory& traj, const AnalyticTube& tube) {
  double worst = 0.0;
  for (double t = 0.0; t <= traj.duration(); t += 0.01) {
    worst = std::max(worst, tube.lateral_offset(traj.sample(t).p));
  }
  return worst;
}

TEST(TunnelPlanner, StraightTunnelPlanStartsAtTheStateAndHoldsTheAxisAndSpeed) {
  const AnalyticTube tube = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
  TunnelPlanner planner({});
  const FlatState start = moving_at(Vec3(0.0, 0.0, 0.0), Vec3(1.0, 0.0, 0.0));
  const PlanResult r = planner.plan(start, 1.0, 0.6, tube);
  ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.detail;
  ASSERT_TRUE(r.trajectory && r.optimized);
  EXPECT_EQ(r.center_line.stop, CenterLineStop::kRangeReached);
  const FlatState s0 = r.trajectory->sample(0.0);
  EXPECT_LT((s0.p - start.p).norm(), 1e-9);
  EXPECT_LT((s0.v - start.v).norm(), 1e-9);
  EXPECT_LT(max_axis_error(*r.trajectory, tube), 0.02);
  EXPECT_NEAR(r.trajectory->sample(0.5 * r.trajectory->duration()).v.norm(), 1.0, 0.05);
  EXPECT_GT(r.timings.center_line_s, 0.0);
  EXPECT_GT(r.timings.optimization_s, 0.0);
  EXPECT_GE(r.timings.total_s,
            r.timings.center_line_s + r.timings.optimization_s + r.timings.min_jerk_s);
  EXPECT_LT(r.optimizer.total_after, r.optimizer.total_before + 1e-12);
}

TEST(TunnelPlanner, BentTunnelPlanFollowsTheCentreLine) {
  for (auto section : {AnalyticTube::Section::kCircle, AnalyticTube::Section::kSquare}) {
    const AnalyticTube tube =
        AnalyticTube::lateral_bend(section, 0.3, -0.5, 0.3, 1.5, kPi / 2, 2.0);
    TunnelPlanner planner({});
    const PlanResult r = planner.plan(moving_at(Vec3::Zero(), Vec3(1, 0, 0)), 1.0, 0.6, tube);
    ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.detail;
    EXPECT_LT(max_axis_error(*r.trajectory, tube), 0.05);
  }
}

constexpr double kReplanPeriodS = 0.1;  // the mission's 10 Hz

TEST(TunnelPlanner, TenHertzReplanningStaysContinuousAndOnTheAxis) {
  // GIVEN a bent tunnel and a first plan from its start
  const AnalyticTube tube =
      AnalyticTube::lateral_bend(AnalyticTube::Section::kCircle, 0.3, -0.5, 0.5, 1.5, kPi / 2, 3.0);
  TunnelPlanner planner({});
  PlanResult current = planner.plan(moving_at(Vec3::Zero(), Vec3(1, 0, 0)), 1.0, 0.6, tube);
  ASSERT_TRUE(current.ok()) << current.detail;
  // A plan made at T starts at T + commit; the next replan comes at T + period, when the executing
  // plan's own clock reads period - commit.
  const double t_now = kReplanPeriodS - planner.config().commit_time_s;
  // WHEN it replans every 0.1 s from the executing trajectory at now + commit time
  for (int cycle = 0; cycle < 30; ++cycle) {
    const FlatState start = planner.start_for_replan(*current.trajectory, t_now);
    PlanResult next = planner.plan(start, 1.0, 0.6, tube);
    ASSERT_TRUE(next.ok()) << "cycle " << cycle << ": " << next.detail;
    // THEN each new plan begins exactly on the old one and keeps to the axis
    const FlatState n0 = next.trajectory->sample(0.0);
    EXPECT_LT((n0.p - start.p).norm(), 1e-9);
    EXPECT_LT((n0.v - start.v).norm(), 1e-9);
    EXPECT_LT((n0.a - start.a).norm(), 1e-9);
    EXPECT_LT(max_axis_error(*next.trajectory, tube), 0.05) << "cycle " << cycle;
    current = std::move(next);
  }
  // AND 30 cycles of 0.1 s at 1 m/s carried the start 3 m along: past the 2.9 m bend.
  const Vec3 reached = current.trajectory->sample(0.0).p;
  EXPECT_NEAR(reached.x(), 2.0, 0.05);
  EXPECT_GT(reached.y(), 1.5);
}

TEST(TunnelPlanner, SameSeedSamePlans) {
  const AnalyticTube tube =
      AnalyticTube::lateral_bend(AnalyticTube::Section::kSquare, 0.3, -0.5, 0.3, 1.5, kPi / 2, 2.0);
  TunnelPlanner a({}), b({});
  const FlatState start = moving_at(Vec3(0.1, 0.03, -0.02), Vec3(1.0, 0.05, 0.0));
  for (int i = 0; i < 3; ++i) {  // the sampler's state advances identically plan after plan
    const PlanResult ra = a.plan(start, 1.0, 0.6, tube), rb = b.plan(start, 1.0, 0.6, tube);
    ASSERT_TRUE(ra.ok() && rb.ok());
    EXPECT_EQ(ra.optimized->control_points(), rb.optimized->control_points());
    for (double t = 0.0; t < ra.trajectory->duration(); t += 0.1) {
      EXPECT_EQ(ra.trajectory->sample(t).p, rb.trajectory->sample(t).p);
    }
  }
}

TEST(TunnelPlanner, NearTheExitThePlanRunsOutAtFullSpeedAndPastItTheExitIsAhead) {
  const AnalyticTube tube = AnalyticTube::straight_square(-0.5, 1.2, 0.3);
  TunnelPlanner planner({});
  // Just before the exit: a short line, but free space beyond it, so the governor does not slow
  const PlanResult near = planner.plan(moving_at(Vec3(1.0, 0, 0), Vec3(1, 0, 0)), 1.0, 0.6, tube);
  ASSERT_TRUE(near.ok()) << near.detail;
  EXPECT_EQ(near.center_line.stop, CenterLineStop::kExitReached);
  EXPECT_LT(near.center_line.length_m, 0.6);
  EXPECT_DOUBLE_EQ(near.v_plan_mps, 1.0);
  EXPECT_TRUE(std::isinf(near.horizon_m));
  // At the exit plane: no line to plan on, and that is no failure
  const PlanResult at = planner.plan(moving_at(Vec3(1.45, 0, 0), Vec3(1, 0, 0)), 1.0, 0.6, tube);
  EXPECT_EQ(at.status, PlanStatus::kExitAhead) << at.detail;
  EXPECT_EQ(at.center_line.stop, CenterLineStop::kExitReached);
  EXPECT_FALSE(at.trajectory.has_value());
}

TEST(TunnelPlanner, DegenerateGeometryGivesNoHorizonWithTheReason) {
  const testing::SlotField slot(0.3);
  TunnelPlanner planner({});
  const PlanResult r = planner.plan(moving_at(Vec3::Zero(), Vec3(1, 0, 0)), 1.0, 0.6, slot);
  EXPECT_EQ(r.status, PlanStatus::kHorizonTooShort);
  EXPECT_NE(r.detail.find("fallback steps in a row"), std::string::npos) << r.detail;
}

TEST(TunnelPlanner, BadSpeedOrDimensionThrows) {
  const AnalyticTube tube = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
  TunnelPlanner planner({});
  EXPECT_THROW(planner.plan(moving_at(Vec3::Zero(), Vec3(1, 0, 0)), 0.0, 0.6, tube),
               std::invalid_argument);
  EXPECT_THROW(planner.plan(moving_at(Vec3::Zero(), Vec3(1, 0, 0)), 1.0, -0.6, tube),
               std::invalid_argument);
}

TEST(PlannerParams, EveryParameterDeclaredOnceWithItsDefault) {
  ParamSet params;
  PlannerConfig config;  // its member initialisers are the defaults
  declare_params(params, config);
  EXPECT_DOUBLE_EQ(params.get("planning.center_line.step_length"), 0.05);
  EXPECT_DOUBLE_EQ(params.get("planning.center_line.plan_range"), 1.9);
  EXPECT_DOUBLE_EQ(params.get("planning.optimizer.weight.waypoint"), 4.0);
  EXPECT_DOUBLE_EQ(params.get("planning.optimizer.weight.start"), 100.0);
  EXPECT_DOUBLE_EQ(params.get("planning.commit_time"), 0.1);
  EXPECT_DOUBLE_EQ(params.get("planning.governor.braking"), 2.0);
  for (const ParamSpec& spec : params.specs()) {
    EXPECT_FALSE(spec.unit.empty()) << spec.key;
    EXPECT_GT(spec.description.size(), 20u) << spec.key;
  }
  params.set("planning.center_line.min_samples", 8);
  EXPECT_EQ(config.center_line.min_samples, 8);
  EXPECT_THROW(params.set("planning.optimizer.max_solver_time", 50.0), std::invalid_argument);
  validate(config);
  TunnelPlanner planner(config);  // a loaded config builds a planner
}

}  // namespace
}  // namespace tunnelfly::planning
