// The speed governor: the speed it allows always stops within the known horizon, is the largest
// that does, and never exceeds v_des. The planner flies a short line slower and a clear one at
// v_des, and refuses a line too short to stop on.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/analytic_tube.h"
#include "vehicle/planning/speed_governor.h"
#include "vehicle/planning/tunnel_planner.h"

namespace tunnelfly::planning {
namespace {

using testing::AnalyticTube;

TEST(SpeedGovernor, TheGovernedSpeedStopsExactlyWithinTheHorizon) {
  const SpeedGovernorConfig g;
  for (double horizon : {0.15, 0.3, 0.5, 0.8, 1.2, 1.9}) {
    const double v = governed_speed(horizon, 10.0, g);
    EXPECT_GT(v, 0.0) << horizon;
    EXPECT_NEAR(stopping_length(v, g), horizon, 1e-9) << horizon;  // the largest that fits
    EXPECT_GT(stopping_length(v + 0.01, g), horizon) << horizon;
  }
  EXPECT_LT(governed_speed(0.5, 10.0, g), governed_speed(1.0, 10.0, g));  // shorter is slower
}

TEST(SpeedGovernor, NeverAboveVDesAndZeroInsideTheMargin) {
  const SpeedGovernorConfig g;
  EXPECT_DOUBLE_EQ(governed_speed(100.0, 1.0, g), 1.0);
  EXPECT_DOUBLE_EQ(governed_speed(std::numeric_limits<double>::infinity(), 1.5, g), 1.5);
  EXPECT_DOUBLE_EQ(governed_speed(0.5 * g.stop_margin_m, 1.0, g), 0.0);
  EXPECT_DOUBLE_EQ(governed_speed(-1.0, 1.0, g), 0.0);
}

TEST(SpeedGovernor, ParametersAreDeclaredWithRangesAndValidated) {
  ParamSet params;
  SpeedGovernorConfig g;
  declare_params(params, g);
  EXPECT_DOUBLE_EQ(params.get("planning.governor.latency"), 0.3);
  EXPECT_THROW(params.set("planning.governor.braking", 0.0), std::invalid_argument);
  g.braking_mps2 = -1.0;
  EXPECT_THROW(validate(g), std::invalid_argument);
}

FlatState moving(const Vec3& p, const Vec3& v) {
  FlatState s;
  s.p = p;
  s.v = v;
  return s;
}

TEST(TunnelPlannerGovernor, AShortKnownLineIsFlownSlowerAndAClearOneAtVDes) {
  // GIVEN a straight tube whose map ends 0.6 m ahead, and the same tube fully known
  AnalyticTube short_map = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
  short_map.set_frontier(Vec3(0.6, 0, 0), Vec3::UnitX());
  const AnalyticTube clear = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
  TunnelPlanner planner({});
  const FlatState start = moving(Vec3::Zero(), Vec3(0.5, 0, 0));
  // WHEN both are planned for v_des = 1.5 m/s
  const PlanResult slow = planner.plan(start, 1.5, 0.6, short_map);
  const PlanResult fast = planner.plan(start, 1.5, 0.6, clear);
  // THEN the short one flies at the governed speed of its horizon, the clear one at v_des
  ASSERT_TRUE(slow.ok()) << slow.detail;
  ASSERT_TRUE(fast.ok()) << fast.detail;
  EXPECT_LE(slow.horizon_m, 0.6);
  EXPECT_NEAR(slow.v_plan_mps, governed_speed(slow.horizon_m, 1.5, planner.config().governor),
              1e-12);
  EXPECT_LT(slow.v_plan_mps, 1.0);
  EXPECT_DOUBLE_EQ(fast.v_plan_mps, 1.5);
  // AND the slow plan can stop within what is known, the clear one reaches the braking distance
  EXPECT_LE(stopping_length(slow.v_plan_mps, planner.config().governor), slow.horizon_m + 1e-9);
  EXPECT_GE(fast.center_line.length_m,
            stopping_length(1.5, planner.config().governor) - 1e-9);
}

TEST(TunnelPlannerGovernor, ALineShorterThanTheBrakingDistanceIsRefused) {
  AnalyticTube tube = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
  tube.set_frontier(Vec3(0.3, 0, 0), Vec3::UnitX());
  TunnelPlanner planner({});
  const PlanResult r = planner.plan(moving(Vec3::Zero(), Vec3(1.5, 0, 0)), 1.5, 0.6, tube);
  EXPECT_EQ(r.status, PlanStatus::kHorizonTooShort);
  EXPECT_NE(r.detail.find("braking from 1.5 m/s needs"), std::string::npos) << r.detail;
}

TEST(TunnelPlannerGovernor, FromAHoverTheDirectionHintStartsTheLine) {
  const AnalyticTube tube = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
  TunnelPlanner planner({});
  const FlatState rest = moving(Vec3(1.0, 0.05, 0.0), Vec3::Zero());
  EXPECT_FALSE(planner.plan(rest, 1.0, 0.6, tube).ok());  // no velocity, no hint: no direction
  const PlanResult r = planner.plan(rest, 1.0, 0.6, tube, Vec3::UnitX());
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_GT(r.center_line.length_m, 1.5);
  EXPECT_LT((r.trajectory->sample(0.0).v).norm(), 1e-9);  // starts at rest, where it hovers
  EXPECT_GT(r.trajectory->sample(r.trajectory->duration()).p.x(), 2.0);
  // AND it accelerates to v_des without overshooting it (the waypoints follow a speed ramp)
  double v_max = 0.0;
  for (double t = 0.0; t <= r.trajectory->duration(); t += 0.01) {
    v_max = std::max(v_max, r.trajectory->sample(t).v.norm());
  }
  EXPECT_GT(v_max, 0.9);
  EXPECT_LT(v_max, 1.1);
}

}  // namespace
}  // namespace tunnelfly::planning
