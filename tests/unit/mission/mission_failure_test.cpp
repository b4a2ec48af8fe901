// Every failure path of the mission on analytic fields: no or unconfident entrance, a map frontier
// at the entrance, replan failures mid-tunnel (lagging map, degenerate geometry), clearance below
// the bound, an unhealthy pose estimate. Each ends in ABORT, at rest, with the reason stated.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/unit/mission/mission_rig.h"

namespace tunnelfly::mission {
namespace {

using testing::MissionRig;

// Runs until the vehicle has come to rest (reference speed ~0) and stays so for a while.
void settle(MissionRig& rig, double max_s = 10.0) {
  const double t_end = rig.t + max_s;
  int still = 0;
  while (rig.t < t_end && still < 50) {
    rig.tick();
    still = rig.vehicle.v_world.norm() < 1e-6 ? still + 1 : 0;
  }
}

TEST(MissionFailure, NoEntranceEstimateTimesOutIntoAnAbortHold) {
  MissionRig rig;
  rig.mission.set_auto_confirm(true);
  rig.entrance_visible = false;
  ASSERT_TRUE(rig.run_until_state(MissionState::kLocaliseEntrance, 5.0));
  const double t_localise = rig.t;
  ASSERT_TRUE(rig.run_until_state(MissionState::kAbort, 60.0));
  EXPECT_NEAR(rig.t - t_localise, rig.mission.config().localisation_timeout_s, 0.011);
  const std::string reason = rig.mission.stats().abort_reason;
  EXPECT_NE(reason.find("no confident entrance estimate after 20 s"), std::string::npos) << reason;
  // AND it holds where it hovered
  rig.run_for(2.0);
  EXPECT_LT((rig.vehicle.p_world_body - Vec3(-3.0, 0.4, 0.2)).norm(), 1e-9);
  EXPECT_FALSE(rig.mission.wants_entrance_localisation());
}

TEST(MissionFailure, LowConfidenceEntranceIsNotOfferedAndTimesOutWithTheReason) {
  MissionRig rig;
  rig.mission.set_auto_confirm(true);
  rig.entrance.confidence = 0.4;
  rig.entrance.status = "marker 2 spread 0.08 m";
  ASSERT_TRUE(rig.run_until_state(MissionState::kAbort, 60.0));
  for (MissionState s : rig.state_sequence()) EXPECT_NE(s, MissionState::kAwaitOperator);
  const std::string reason = rig.mission.stats().abort_reason;
  EXPECT_NE(reason.find("confidence 0.4 below 0.7"), std::string::npos) << reason;
  EXPECT_NE(reason.find("marker 2 spread"), std::string::npos) << reason;
}

TEST(MissionFailure, ConfidenceRisingBeforeTheTimeoutProceeds) {
  MissionRig rig;
  rig.entrance.confidence = 0.4;
  rig.on_tick = [](MissionRig& r) {
    if (r.t > 8.0) r.entrance.confidence = 0.8;
  };
  ASSERT_TRUE(rig.run_until_state(MissionState::kAwaitOperator, 30.0));
  EXPECT_NEAR(rig.t, 8.0, 0.02);
}

TEST(MissionFailure, FrontierAtTheEntranceStopsSafelyInsideTheTunnel) {
  // GIVEN a map that has seen nothing past 5 cm inside the entrance
  MissionRig rig;
  rig.mission.set_auto_confirm(true);
  rig.tube.set_frontier(0.05);
  // WHEN the vehicle arrives at the entrance
  ASSERT_TRUE(rig.run_until_state(MissionState::kAbort, 40.0)) << rig.events_text();
  // THEN every replan failed at the frontier, the last valid trajectory (the approach run-in) was
  // kept, and the mission stopped before it ran out
  const MissionStats stats = rig.mission.stats();
  EXPECT_EQ(stats.replans_ok, 0);
  EXPECT_GE(stats.replan_failures, 1);
  ASSERT_NE(rig.mission.last_attempt(), nullptr);
  EXPECT_EQ(rig.mission.last_attempt()->center_line.stop, planning::CenterLineStop::kMapFrontier);
  EXPECT_EQ(rig.mission.last_plan(), nullptr);
  EXPECT_TRUE(rig.has_event_containing("too_short")) << rig.events_text();
  EXPECT_NE(rig.last_state_text().find("safe stop inside the tunnel"), std::string::npos);
  settle(rig);
  EXPECT_LT(rig.vehicle.v_world.norm(), 1e-6);
  EXPECT_GT(rig.vehicle.p_world_body.x(), 0.0);
  EXPECT_LT(rig.vehicle.p_world_body.tail<2>().norm(), 0.01);  // stopped on the axis
  for (MissionState s : rig.state_sequence()) EXPECT_NE(s, MissionState::kExit);
}

TEST(MissionFailure, ConsecutiveReplanFailuresTriggerTheSafeStopAlongTheCentreLine) {
  // GIVEN a flight 1.5 m into a 6 m tunnel whose map then stops updating right ahead of it
  MissionRig rig(testing::default_mission_config(), 6.0);
  rig.mission.set_auto_confirm(true);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > 1.5; }, 40.0));
  ASSERT_EQ(rig.mission.state(), MissionState::kInTunnel);
  const int ok_before = rig.mission.stats().replans_ok;
  rig.tube.set_frontier(rig.vehicle.p_world_body.x() + 0.2);
  const double t_lag = rig.t;
  // WHEN the replans keep failing
  ASSERT_TRUE(rig.run_until_state(MissionState::kAbort, 40.0));
  // THEN the fifth consecutive failure (0.4-0.5 s later) stopped it, not the trajectory running out
  const MissionStats stats = rig.mission.stats();
  EXPECT_EQ(stats.max_consecutive_failures, 5);
  EXPECT_EQ(stats.replans_ok, ok_before);
  EXPECT_GE(rig.t - t_lag, 0.4 - 1e-9);
  EXPECT_LE(rig.t - t_lag, 0.5 + 1e-9);
  EXPECT_NE(stats.abort_reason.find("5 consecutive replan failures"), std::string::npos)
      << stats.abort_reason;
  // AND it decelerated along the centre line to rest inside the tunnel
  settle(rig);
  EXPECT_LT(rig.vehicle.v_world.norm(), 1e-6);
  EXPECT_LT(rig.vehicle.p_world_body.x(), 6.0);
  EXPECT_LT(rig.vehicle.p_world_body.tail<2>().norm(), 0.01);
}

TEST(MissionFailure, AMapThatLagsBrieflyCostsFailuresButTheFlightContinues) {
  MissionRig rig(testing::default_mission_config(), 6.0);
  rig.mission.set_auto_confirm(true);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > 1.5; }, 40.0));
  rig.tube.set_frontier(rig.vehicle.p_world_body.x() + 0.2);
  rig.run_for(0.25);  // 2-3 failed replans: fewer than the 5 allowed
  rig.tube.clear_frontier();
  ASSERT_TRUE(rig.run_until_state(MissionState::kHover, 40.0)) << rig.events_text();
  const MissionStats stats = rig.mission.stats();
  EXPECT_GE(stats.replan_failures, 2);
  EXPECT_LE(stats.replan_failures, 3);
  EXPECT_TRUE(stats.abort_reason.empty());
}

TEST(MissionFailure, DegenerateGeometryIsACentreLineFailureCountedTowardsTheStop) {
  MissionRig rig(testing::default_mission_config(), 6.0);
  rig.mission.set_auto_confirm(true);
  const testing::SlotField slot(0.3);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > 1.0; }, 40.0));
  rig.field.point_at(&slot);
  ASSERT_TRUE(rig.run_until_state(MissionState::kAbort, 40.0));
  ASSERT_NE(rig.mission.last_attempt(), nullptr);
  EXPECT_EQ(rig.mission.last_attempt()->status, planning::PlanStatus::kCenterLineFailed);
  EXPECT_NE(rig.mission.stats().abort_reason.find("center_line_failed"), std::string::npos)
      << rig.mission.stats().abort_reason;
}

// The tube until x_slot, then only its side walls (a slot: known, clear, but Algorithm 1 finds no
// direction there), so centre lines from just before x_slot stop a few steps into it.
class TubeThenSlot : public mapping::DistanceField {
 public:
  TubeThenSlot(const testing::SquareTube& tube, double x_slot)
      : tube_(tube), slot_(tube.half_width()), x_slot_(x_slot) {}
  double distance(const Vec3& p) const override {
    return p.x() < x_slot_ ? tube_.distance(p) : slot_.distance(p);
  }
  Vec3 gradient(const Vec3& p) const override {
    return p.x() < x_slot_ ? tube_.gradient(p) : slot_.gradient(p);
  }
  bool is_known(const Vec3&) const override { return true; }
  double max_distance() const override { return tube_.max_distance(); }

 private:
  const testing::SquareTube& tube_;
  testing::SlotField slot_;
  double x_slot_;
};

// GIVEN a flight on full plans WHEN for a moment the map ahead turns into a stretch where the
// centre line stops short (the executing trajectory through it stays clear), as just past a bend
// before its inner wall is seen, THEN the short plans are not taken and the flight goes on to the
// hover; taking every plan leaves the vehicle on a short trajectory that ends before the map
// recovers: a safe stop.
TEST(MissionFailure, AShortPlanDoesNotReplaceALongerClearTrajectory) {
  const auto fly = [](double keep_horizon_margin_s, MissionStats* stats) {
    MissionConfig config = testing::default_mission_config();
    config.keep_horizon_margin_s = keep_horizon_margin_s;
    MissionRig rig(config, 6.0);
    rig.mission.set_auto_confirm(true);
    EXPECT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > 1.0; }, 40.0));
    const TubeThenSlot field(rig.tube, rig.vehicle.p_world_body.x() + 0.5);
    rig.field.point_at(&field);
    rig.run_for(0.6);
    rig.field.point_at(&rig.tube);
    rig.run_until(
        [&] {
          return rig.mission.state() == MissionState::kHover ||
                 rig.mission.state() == MissionState::kAbort;
        },
        40.0);
    *stats = rig.mission.stats();
    return rig.mission.state();
  };
  MissionStats keep, take;
  EXPECT_EQ(fly(testing::default_mission_config().keep_horizon_margin_s, &keep),
            MissionState::kHover)
      << keep.abort_reason;
  EXPECT_GT(keep.shorter_plans_skipped, 0);
  EXPECT_EQ(fly(10.0, &take), MissionState::kAbort);  // no plan is 10 s shorter: all are taken
  EXPECT_EQ(take.shorter_plans_skipped, 0);
}

TEST(MissionFailure, BriefLowClearanceInsideTheTunnelIsAWarningNotAStop) {
  MissionRig rig(testing::default_mission_config(), 6.0);
  rig.mission.set_auto_confirm(true);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > 1.0; }, 40.0));
  rig.clearance_override = 0.15;
  const double recovery = rig.mission.config().clearance_recovery_s;
  EXPECT_FALSE(rig.run_until([&] { return rig.mission.state() != MissionState::kInTunnel; },
                             rig.t + 0.5 * recovery));
  EXPECT_NE(rig.events_text().find("continuing while replanning re-centres"), std::string::npos);
  rig.clearance_override.reset();
  ASSERT_TRUE(rig.run_until_state(MissionState::kHover, rig.t + 40.0)) << rig.events_text();
}

TEST(MissionFailure, ClearanceBelowTheBoundInsideTheTunnelStopsSafelyIfItLasts) {
  MissionRig rig(testing::default_mission_config(), 6.0);
  rig.mission.set_auto_confirm(true);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > 1.0; }, 40.0));
  rig.clearance_override = 0.15;
  const double t_low = rig.t;
  ASSERT_TRUE(rig.run_until_state(MissionState::kAbort, rig.t + 5.0));
  EXPECT_GE(rig.t - t_low, rig.mission.config().clearance_recovery_s - 0.02);
  const std::string reason = rig.mission.stats().abort_reason;
  EXPECT_NE(reason.find("clearance 0.15 m below the bound 0.2 m"), std::string::npos) << reason;
  rig.clearance_override.reset();
  settle(rig);
  EXPECT_LT(rig.vehicle.v_world.norm(), 1e-6);
  EXPECT_LT(rig.vehicle.p_world_body.x(), 6.0);
}

TEST(MissionFailure, UnknownClearanceIsNotAViolation) {
  MissionRig rig;
  rig.mission.set_auto_confirm(true);
  rig.clearance_override = std::numeric_limits<double>::quiet_NaN();
  // Without a clearance reading the exit comes from the centre line alone.
  ASSERT_TRUE(rig.run_until_state(MissionState::kHover, 40.0)) << rig.events_text();
}

TEST(MissionFailure, UnhealthyEstimateInsideTheTunnelStopsSafely) {
  MissionRig rig(testing::default_mission_config(), 6.0);
  rig.mission.set_auto_confirm(true);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > 1.0; }, 40.0));
  rig.healthy = false;
  rig.tick();
  EXPECT_EQ(rig.mission.state(), MissionState::kAbort);
  EXPECT_NE(rig.mission.stats().abort_reason.find("features lost"), std::string::npos);
  settle(rig);
  EXPECT_LT(rig.vehicle.v_world.norm(), 1e-6);
}

TEST(MissionFailure, UnhealthyEstimateBeforeTheTunnelHoldsUntilResumedWhenHealthy) {
  MissionRig rig;
  rig.mission.set_auto_confirm(true);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > -2.0; }, 40.0));
  ASSERT_EQ(rig.mission.state(), MissionState::kApproach);
  rig.healthy = false;
  rig.tick();
  EXPECT_TRUE(rig.mission.held());
  settle(rig);
  EXPECT_LT(rig.vehicle.v_world.norm(), 1e-6);  // braked to a hover before the entrance
  EXPECT_LT(rig.vehicle.p_world_body.x(), 0.0);
  const CommandAck early = rig.send(CommandKind::kResume);
  EXPECT_EQ(early.result, CommandResult::kRejected);
  EXPECT_NE(early.reason.find("unhealthy"), std::string::npos) << early.reason;
  rig.healthy = true;
  rig.run_for(1.0);
  EXPECT_EQ(rig.mission.state(), MissionState::kApproach);  // still held: the operator resumes
  EXPECT_LT(rig.vehicle.v_world.norm(), 1e-6);
  EXPECT_EQ(rig.send(CommandKind::kResume).result, CommandResult::kAccepted);
  ASSERT_TRUE(rig.run_until_state(MissionState::kHover, 60.0)) << rig.events_text();
}

}  // namespace
}  // namespace tunnelfly::mission
