// Every failure path of the mission on analytic fields: no or unconfident entrance, a map frontier
// at the entrance or ahead (the governor slows, the vehicle stops in known space, recovers or
// ends STUCK), replan failures mid-tunnel (lagging map, degenerate geometry), clearance below the
// bound, an unhealthy pose estimate. Safety failures end in ABORT, at rest, with the reason
// stated; a horizon that never grows ends in STUCK, hovering, with the reason.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/unit/mission/mission_rig.h"

namespace tunnelfly::mission {
namespace {

using testing::contains;
using testing::MissionRig;
using testing::settle;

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

TEST(MissionFailure, FrontierAtTheEntranceStopsInKnownSpaceAndEndsStuckIfItNeverClears) {
  // GIVEN a map that has seen nothing past 5 cm inside the entrance
  MissionRig rig;
  rig.mission.set_auto_confirm(true);
  rig.tube.set_frontier(0.05);
  // WHEN the vehicle arrives at the entrance
  ASSERT_TRUE(rig.run_until_state(MissionState::kRecover, 40.0)) << rig.events_text();
  const double t_recover = rig.t;
  // THEN every replan found no horizon, the approach run-in was kept and braked to a stop before
  // it ran out, facing into the tunnel
  MissionStats stats = rig.mission.stats();
  EXPECT_EQ(stats.replans_ok, 0);
  EXPECT_GE(stats.replan_failures, 1);
  ASSERT_NE(rig.mission.last_attempt(), nullptr);
  EXPECT_EQ(rig.mission.last_attempt()->center_line.stop, planning::CenterLineStop::kMapFrontier);
  EXPECT_EQ(rig.mission.last_plan(), nullptr);
  EXPECT_TRUE(rig.has_event_containing("horizon_too_short")) << rig.events_text();
  EXPECT_NE(rig.last_state_text().find("stopping in known free space"), std::string::npos);
  settle(rig);
  EXPECT_LT(rig.vehicle.v_world.norm(), 1e-6);
  EXPECT_GT(rig.vehicle.p_world_body.x(), 0.0);
  EXPECT_LT(rig.vehicle.p_world_body.tail<2>().norm(), 0.01);  // stopped on the axis
  // AND it keeps replanning until the bounded recovery time, then declares STUCK with the reason
  ASSERT_TRUE(rig.run_until_state(MissionState::kStuck, t_recover + 60.0));
  EXPECT_NEAR(rig.t - t_recover, rig.mission.config().recovery_timeout_s, 0.02);
  stats = rig.mission.stats();
  EXPECT_GT(stats.replans, 100);
  EXPECT_NE(stats.stuck_reason.find("map_frontier"), std::string::npos) << stats.stuck_reason;
  EXPECT_TRUE(stats.abort_reason.empty()) << stats.abort_reason;
  for (MissionState s : rig.state_sequence()) {
    EXPECT_NE(s, MissionState::kExit);
    EXPECT_NE(s, MissionState::kAbort);
  }
}

TEST(MissionFailure, AFrontierAheadSlowsTheVehicleSoItCanAlwaysStopInKnownSpace) {
  // GIVEN a flight 1.5 m into a 6 m tunnel whose map then stops growing 1 m ahead of it
  MissionRig rig(testing::default_mission_config(), 6.0);
  rig.mission.set_auto_confirm(true);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > 1.5; }, 40.0));
  ASSERT_EQ(rig.mission.state(), MissionState::kInTunnel);
  const double frontier = rig.vehicle.p_world_body.x() + 1.0;
  rig.tube.set_frontier(frontier);
  // WHEN it flies on
  const planning::SpeedGovernorConfig& g = rig.planner.config().governor;
  double worst_excess = -1.0;  // braking distance beyond the frontier, worst over the flight
  ASSERT_TRUE(rig.run_until(
      [&] {
        const double v = rig.vehicle.v_world.norm();
        const double brake = v * v / (2.0 * g.braking_mps2);
        worst_excess = std::max(worst_excess, rig.vehicle.p_world_body.x() + brake - frontier);
        return rig.mission.state() == MissionState::kRecover;
      },
      rig.t + 20.0))
      << rig.events_text();
  settle(rig);
  EXPECT_LT(worst_excess, 0.0);
  // THEN it slowed as the horizon shrank (the governor) and came to rest before the frontier,
  // its braking distance within the known space all along
  EXPECT_GE(rig.mission.stats().governor_slowdowns, 1) << rig.events_text();
  EXPECT_LT(rig.vehicle.v_world.norm(), 1e-6);
  EXPECT_LT(rig.vehicle.p_world_body.x(), frontier - 0.5 * g.stop_margin_m);
  // AND once the map grows again it flies on, back at v_des, to the exit
  rig.tube.clear_frontier();
  ASSERT_TRUE(rig.run_until_state(MissionState::kInTunnel, rig.t + 2.0)) << rig.events_text();
  double v_max = 0.0;
  ASSERT_TRUE(rig.run_until(
      [&] {
        v_max = std::max(v_max, rig.vehicle.v_world.norm());
        return rig.mission.state() == MissionState::kHover;
      },
      rig.t + 40.0))
      << rig.events_text();
  EXPECT_NEAR(v_max, rig.mission.speed_setpoint(), 0.05);
  EXPECT_EQ(rig.mission.stats().recoveries, 1);
  EXPECT_TRUE(rig.mission.stats().abort_reason.empty());
}

TEST(MissionFailure, WhileRecoveringItBacksOffAlongThePathFlownFacingTheWayOn) {
  // GIVEN a vehicle stopped 1.5 m into a tunnel whose map ends just ahead of it
  MissionRig rig(testing::default_mission_config(), 6.0);
  rig.mission.set_auto_confirm(true);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > 1.5; }, 40.0));
  rig.tube.set_frontier(rig.vehicle.p_world_body.x() + 0.5);
  ASSERT_TRUE(rig.run_until_state(MissionState::kRecover, rig.t + 10.0));
  settle(rig);
  const double x_stop = rig.vehicle.p_world_body.x();
  // WHEN the replans keep failing for a while
  double x_min = x_stop, worst_yaw = 0.0;
  rig.run_until(
      [&] {
        x_min = std::min(x_min, rig.vehicle.p_world_body.x());
        const Vec3 heading = rig.vehicle.q_world_body * Vec3::UnitX();
        worst_yaw = std::max(worst_yaw, std::abs(std::atan2(heading.y(), heading.x())));
        return false;
      },
      rig.t + 6.0);
  // THEN it backed off the retreat distance along the path it flew, still facing the way on
  EXPECT_TRUE(rig.has_event_containing("backing off")) << rig.events_text();
  // (to the first point of the 5 cm trail at least the retreat distance back)
  EXPECT_GE(x_stop - x_min, rig.mission.config().recovery_retreat_m - 1e-6);
  EXPECT_LE(x_stop - x_min, rig.mission.config().recovery_retreat_m + 0.05 + 1e-6);
  EXPECT_LE(worst_yaw, rig.mission.config().recovery_look_angle_rad + 1e-6);
  EXPECT_LT(rig.vehicle.p_world_body.tail<2>().norm(), 0.01);
  EXPECT_EQ(rig.mission.state(), MissionState::kRecover);
}

TEST(MissionFailure, RecoveringOverAndOverWithoutProgressEndsStuck) {
  // GIVEN a map that stops growing 1 m ahead of the vehicle and, every few seconds of hovering,
  // flickers 0.8 m further for a moment (a noisy frontier: a plan succeeds, then its space is gone)
  MissionRig rig(testing::default_mission_config(), 6.0);
  rig.mission.set_auto_confirm(true);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > 1.5; }, 40.0));
  const double frontier = rig.vehicle.p_world_body.x() + 1.0;
  rig.tube.set_frontier(frontier);
  ASSERT_TRUE(rig.run_until_state(MissionState::kRecover, rig.t + 10.0));
  const double t_first_recover = rig.t;
  double recover_since = rig.t;
  rig.on_tick = [&](MissionRig& r) {
    if (r.mission.state() != MissionState::kRecover) {
      recover_since = r.t;
      r.tube.set_frontier(frontier);
    } else if (r.t - recover_since > 3.0 && r.t - recover_since < 3.3) {
      r.tube.set_frontier(frontier + 0.8);
    } else {
      r.tube.set_frontier(frontier);
    }
  };
  // WHEN it keeps stopping, flying a little on a flicker and stopping again
  const double timeout = rig.mission.config().recovery_timeout_s;
  const bool stuck = rig.run_until_state(MissionState::kStuck, t_first_recover + timeout + 10.0);
  // THEN it did fly on at least once, and the recovery timer counted from the first stop as long
  // as no real progress was made: STUCK with the reason, not a creep until the mission limit
  EXPECT_GE(rig.mission.stats().recoveries, 1) << rig.events_text();
  ASSERT_TRUE(stuck) << rig.events_text();
  EXPECT_LT(rig.vehicle.p_world_body.x(), frontier + rig.mission.config().recovery_min_progress_m);
  EXPECT_NE(rig.mission.stats().stuck_reason.find("progress"), std::string::npos)
      << rig.mission.stats().stuck_reason;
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

TEST(MissionFailure, DegenerateGeometryAheadStopsTheVehicleAndRecoveryEndsStuckWithTheReason) {
  MissionRig rig(testing::default_mission_config(), 6.0);
  rig.mission.set_auto_confirm(true);
  const testing::SlotField slot(0.3);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > 1.0; }, 40.0));
  rig.field.point_at(&slot);
  ASSERT_TRUE(rig.run_until_state(MissionState::kStuck, rig.t + 40.0)) << rig.events_text();
  ASSERT_NE(rig.mission.last_attempt(), nullptr);
  EXPECT_EQ(rig.mission.last_attempt()->status, planning::PlanStatus::kHorizonTooShort);
  const std::string reason = rig.mission.stats().stuck_reason;
  EXPECT_NE(reason.find("horizon_too_short"), std::string::npos) << reason;
  EXPECT_NE(reason.find("degenerate"), std::string::npos) << reason;
  EXPECT_LT(rig.vehicle.v_world.norm(), 1e-6);
  // AND the operator may retry the recovery, or abort to a hover
  EXPECT_EQ(rig.send(CommandKind::kResume).result, CommandResult::kAccepted);
  EXPECT_EQ(rig.mission.state(), MissionState::kRecover);
  EXPECT_EQ(rig.send(CommandKind::kAbort).result, CommandResult::kAccepted);
  EXPECT_EQ(rig.mission.state(), MissionState::kAbort);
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
// before its inner wall is seen, THEN the short plans are not taken and the flight goes on at
// v_des to the hover; taking every plan slows the vehicle (the governor) or stops it for nothing.
TEST(MissionFailure, AShortPlanDoesNotReplaceALongerClearTrajectory) {
  const auto fly = [](double keep_horizon_margin_m, MissionStats* stats) {
    MissionConfig config = testing::default_mission_config();
    config.keep_horizon_margin_m = keep_horizon_margin_m;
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
        60.0);
    *stats = rig.mission.stats();
    return rig.mission.state();
  };
  MissionStats keep, take;
  EXPECT_EQ(fly(testing::default_mission_config().keep_horizon_margin_m, &keep),
            MissionState::kHover)
      << keep.abort_reason;
  EXPECT_GT(keep.shorter_plans_skipped, 0);
  EXPECT_EQ(keep.governor_slowdowns, 0);
  EXPECT_EQ(keep.recovery_stops, 0);
  EXPECT_EQ(fly(10.0, &take), MissionState::kHover);  // no plan is 10 m shorter: all are taken
  EXPECT_EQ(take.shorter_plans_skipped, 0);
  EXPECT_GT(take.governor_slowdowns + take.recovery_stops, 0);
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
