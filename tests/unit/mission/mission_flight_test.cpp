// The mission flown end to end on an analytic straight square tube, with a vehicle that follows the
// reference exactly: every transition of the happy path, the approach's end state, the 10 Hz
// replanning, and the exit run-out to a hover.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "tests/unit/mission/mission_rig.h"

namespace tunnelfly::mission {
namespace {

using testing::MissionRig;

TEST(MissionFlight, HappyPathVisitsEveryStateInOrderAndHoversPastTheExit) {
  // GIVEN a 4 m tunnel whose entrance is at the origin, the vehicle hovering 3 m in front of it
  MissionRig rig;
  rig.mission.set_auto_confirm(true);
  double worst_axis_offset_m = 0.0;  // inside the tunnel
  rig.on_tick = [&](MissionRig& r) {
    const Vec3& p = r.vehicle.p_world_body;
    if (p.x() > 0.0 && p.x() < r.tube.x1()) {
      worst_axis_offset_m = std::max(worst_axis_offset_m, std::hypot(p.y(), p.z()));
    }
  };
  // WHEN the mission runs until it hovers
  ASSERT_TRUE(rig.run_until_state(MissionState::kHover, 40.0)) << rig.last_state_text();
  // THEN it went through every state of the workflow, in order
  const std::vector<MissionState> expected = {
      MissionState::kTakeoffHover, MissionState::kLocaliseEntrance, MissionState::kAwaitOperator,
      MissionState::kApproach,     MissionState::kInTunnel,         MissionState::kExit,
      MissionState::kHover};
  EXPECT_EQ(rig.state_sequence(), expected);
  // AND it flew the tunnel on its centre line, and stopped past the exit
  EXPECT_LT(worst_axis_offset_m, 0.03);
  rig.run_for(1.0);
  EXPECT_GT(rig.vehicle.p_world_body.x(), rig.tube.x1());
  EXPECT_LT(rig.vehicle.v_world.norm(), 1e-6);
  EXPECT_EQ(rig.mission.state(), MissionState::kHover);
  const MissionStats stats = rig.mission.stats();
  EXPECT_GT(stats.replans_ok, 20);
  EXPECT_EQ(stats.replan_failures, 0);
  EXPECT_TRUE(stats.abort_reason.empty());
  EXPECT_FALSE(stats.exit_reason.empty());
  ASSERT_NE(rig.mission.last_plan(), nullptr);
  EXPECT_TRUE(rig.mission.last_plan()->ok());
  // The plan's own clock: its t = 0 is where the executed reference was at that time.
  const planning::PlanResult& plan = *rig.mission.last_plan();
  EXPECT_LT((plan.trajectory->sample(0.0).p - plan.center_line.waypoints_world.front()).norm(),
            1e-9);
  EXPECT_GT(rig.mission.last_plan_start_s(), stats.t_tunnel_entered_s);
  std::cout << "[figures] replans " << stats.replans << " ok " << stats.replans_ok << " in-tunnel "
            << stats.t_exit_s - stats.t_tunnel_entered_s << " s, replan time p50 "
            << stats.replan_time_p50_s * 1e3 << " ms p99 " << stats.replan_time_p99_s * 1e3
            << " ms max " << stats.replan_time_max_s * 1e3 << " ms; exit: " << stats.exit_reason
            << "\n";
}

TEST(MissionFlight, ReplansEveryTenthOfASecondInsideTheTunnel) {
  MissionRig rig;
  rig.mission.set_auto_confirm(true);
  std::vector<double> replan_times;
  int seen = 0;
  rig.on_tick = [&](MissionRig& r) {
    const int n = r.mission.stats().replans;
    if (n != seen) replan_times.push_back(r.t);
    EXPECT_LE(n - seen, 1) << "two replans in one tick at t = " << r.t;
    seen = n;
  };
  ASSERT_TRUE(rig.run_until_state(MissionState::kExit, 40.0)) << rig.last_state_text();
  const MissionStats stats = rig.mission.stats();
  ASSERT_GE(replan_times.size(), 20u);
  for (size_t i = 1; i < replan_times.size(); ++i) {
    EXPECT_NEAR(replan_times[i] - replan_times[i - 1], 0.1, 1e-9) << "replan " << i;
  }
  // One replan on entering, then one per period until the exit.
  const double in_tunnel_s = stats.t_exit_s - stats.t_tunnel_entered_s;
  EXPECT_NEAR(stats.replans, std::floor(in_tunnel_s / 0.1 + 1e-6) + 1, 1.0);
  EXPECT_NEAR(replan_times.front(), stats.t_tunnel_entered_s, 1e-9);
}

TEST(MissionFlight, ApproachArrivesAtTheEntranceWithTheDesiredVelocityAlongTheNormal) {
  MissionRig rig;
  rig.mission.set_auto_confirm(true);
  ASSERT_TRUE(rig.send(CommandKind::kSetSpeed, 1.4).result == CommandResult::kAccepted);
  // Sample the reference where it crosses the entrance plane x = 0.
  std::optional<ReferenceState> at_plane;
  Vec3 prev = rig.vehicle.p_world_body;
  rig.on_tick = [&](MissionRig& r) {
    const Vec3& p = r.vehicle.p_world_body;
    if (!at_plane && prev.x() < 0.0 && p.x() >= 0.0) at_plane = r.server.reference(r.t);
    prev = p;
  };
  ASSERT_TRUE(rig.run_until_state(MissionState::kInTunnel, 40.0)) << rig.last_state_text();
  rig.run_for(0.1);
  ASSERT_TRUE(at_plane.has_value());
  EXPECT_NEAR(at_plane->v_world.x(), 1.4, 0.02);
  EXPECT_NEAR(at_plane->v_world.y(), 0.0, 0.01);
  EXPECT_NEAR(at_plane->v_world.z(), 0.0, 0.01);
  EXPECT_LT(at_plane->p_world.tail<2>().norm(), 0.01);  // on the entrance axis
  EXPECT_DOUBLE_EQ(rig.mission.speed_setpoint(), 1.4);
}

TEST(MissionFlight, WithoutAutoConfirmItWaitsForTheOperator) {
  MissionRig rig;
  ASSERT_TRUE(rig.run_until_state(MissionState::kAwaitOperator, 10.0));
  ASSERT_TRUE(rig.mission.entrance().has_value());
  EXPECT_LT((rig.mission.entrance()->center_world - Vec3::Zero()).norm(), 1e-12);
  rig.run_for(30.0);  // no timeout while awaiting the operator
  EXPECT_EQ(rig.mission.state(), MissionState::kAwaitOperator);
  const Vec3 hover = rig.vehicle.p_world_body;
  EXPECT_LT((hover - Vec3(-3.0, 0.4, 0.2)).norm(), 1e-9);
  const CommandAck ack = rig.send(CommandKind::kConfirmEntrance);
  EXPECT_EQ(ack.result, CommandResult::kAccepted) << ack.reason;
  EXPECT_EQ(rig.mission.state(), MissionState::kApproach);
  ASSERT_TRUE(rig.run_until_state(MissionState::kHover, 80.0)) << rig.last_state_text();
}

TEST(MissionFlight, SpeedChangeInsideTheTunnelIsAppliedAtTheNextReplan) {
  MissionRig rig(testing::default_mission_config(), 6.0);
  rig.mission.set_auto_confirm(true);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > 1.0; }, 40.0));
  ASSERT_EQ(rig.mission.state(), MissionState::kInTunnel);
  const CommandAck ack = rig.send(CommandKind::kSetSpeed, 1.5);
  EXPECT_EQ(ack.result, CommandResult::kAccepted);
  EXPECT_NE(ack.reason.find("next replan"), std::string::npos) << ack.reason;
  rig.run_for(2.0);
  ASSERT_EQ(rig.mission.state(), MissionState::kInTunnel);
  EXPECT_NEAR(rig.vehicle.v_world.norm(), 1.5, 0.1);
}

TEST(MissionFlight, SameInputsGiveTheSameFlight) {
  auto fly = [] {
    MissionRig rig;
    rig.mission.set_auto_confirm(true);
    std::vector<Vec3> track;
    rig.on_tick = [&](MissionRig& r) { track.push_back(r.vehicle.p_world_body); };
    rig.run_until_state(MissionState::kHover, 40.0);
    return std::make_pair(track, rig.mission.stats().replans_ok);
  };
  const auto a = fly();
  const auto b = fly();
  ASSERT_EQ(a.first.size(), b.first.size());
  EXPECT_EQ(a.second, b.second);
  for (size_t i = 0; i < a.first.size(); ++i) ASSERT_EQ(a.first[i], b.first[i]) << "tick " << i;
}

// Past the tube's end everything below its floor stays unobserved (the floor hides it, as at the
// top of a climb), so the ring where walls would be is never all seen and each centre line finds
// the exit as open space a tunnel dimension ahead of wherever it starts.
class FloorHidesWhatLiesBelow : public mapping::DistanceField {
 public:
  explicit FloorHidesWhatLiesBelow(const testing::SquareTube* tube) : tube_(tube) {}
  double distance(const Vec3& p) const override { return tube_->distance(p); }
  Vec3 gradient(const Vec3& p) const override { return tube_->gradient(p); }
  bool is_known(const Vec3& p) const override {
    return !(p.x() > tube_->x1() && p.z() < -tube_->half_width() - 0.01);
  }
  double max_distance() const override { return tube_->max_distance(); }

 private:
  const testing::SquareTube* tube_;
};

TEST(MissionFlight, AnExitThatMovesOnWithTheVehicleIsNotFollowedAway) {
  // GIVEN a 4 m tube whose far side below the floor is never seen
  MissionRig rig;
  const FloorHidesWhatLiesBelow field(&rig.tube);
  rig.field.point_at(&field);
  rig.mission.set_auto_confirm(true);
  // THEN the vehicle exits and hovers within a tunnel dimension (plus the 1 m run-out) of the
  // first exit found (D of open space past x = 4.2), instead of chasing later ones into the open
  // (without the bound it hovered at x = 20.6, where the field's distance saturates)
  ASSERT_TRUE(rig.run_until_state(MissionState::kHover, 60.0)) << rig.events_text();
  EXPECT_LT(rig.vehicle.p_world_body.x(), 4.2 + 2.0 * MissionRig::kD + 1.0 + 0.1)
      << rig.events_text();
}

TEST(MissionFlight, AWideReadingAtTheVehicleAloneIsNotTheExit) {
  // GIVEN an EDF reading at the vehicle wider than the tunnel's half width all along (as over a
  // hole in the map's wall), in a 6 m tunnel
  MissionRig rig(testing::default_mission_config(), 6.0);
  rig.mission.set_auto_confirm(true);
  rig.clearance_override = 0.5;
  ASSERT_TRUE(rig.run_until_state(MissionState::kExit, 40.0)) << rig.events_text();
  // THEN the exit is where the centre line confirmed the walls fell away, at the real end
  const std::string why = rig.mission.stats().exit_reason;
  EXPECT_NE(why.find("centre line"), std::string::npos) << why;
  EXPECT_GT(rig.vehicle.p_world_body.x(), 5.5);
  ASSERT_TRUE(rig.run_until_state(MissionState::kHover, 40.0));
}

}  // namespace
}  // namespace tunnelfly::mission
