// The operator inbox: confirm only when awaited, the speed range, duplicate ids, abort outside and
// inside the tunnel, hold/resume before the tunnel and hold refused inside it.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/unit/mission/mission_rig.h"

namespace tunnelfly::mission {
namespace {

using testing::contains;
using testing::MissionRig;
using testing::settle;

TEST(MissionCommands, ConfirmOutsideAwaitOperatorIsRejectedWithTheState) {
  MissionRig rig;
  rig.tick();
  ASSERT_EQ(rig.mission.state(), MissionState::kTakeoffHover);
  const CommandAck early = rig.send(CommandKind::kConfirmEntrance);
  EXPECT_EQ(early.result, CommandResult::kRejected);
  EXPECT_TRUE(contains(early.reason, "TAKEOFF_HOVER")) << early.reason;
  EXPECT_TRUE(contains(early.reason, "AWAIT_OPERATOR")) << early.reason;
  EXPECT_EQ(rig.mission.state(), MissionState::kTakeoffHover);

  ASSERT_TRUE(rig.run_until_state(MissionState::kAwaitOperator, 10.0));
  EXPECT_EQ(rig.send(CommandKind::kConfirmEntrance).result, CommandResult::kAccepted);
  const CommandAck again = rig.send(CommandKind::kConfirmEntrance);  // a new id, wrong state now
  EXPECT_EQ(again.result, CommandResult::kRejected);
  EXPECT_TRUE(contains(again.reason, "APPROACH")) << again.reason;
  EXPECT_EQ(rig.mission.stats().commands_rejected, 2);
}

TEST(MissionCommands, SpeedOutsideTheTestedRangeIsRejectedWithTheLimits) {
  MissionRig rig;
  rig.tick();
  for (double bad : {3.0, 0.05, -1.0, std::nan("")}) {
    const CommandAck ack = rig.send(CommandKind::kSetSpeed, bad);
    EXPECT_EQ(ack.result, CommandResult::kRejected) << bad;
    EXPECT_TRUE(contains(ack.reason, "[0.1, 2.5] m/s")) << ack.reason;
  }
  EXPECT_DOUBLE_EQ(rig.mission.speed_setpoint(), 1.0);
  for (double edge : {0.1, 2.5, 1.2}) {
    EXPECT_EQ(rig.send(CommandKind::kSetSpeed, edge).result, CommandResult::kAccepted) << edge;
    EXPECT_DOUBLE_EQ(rig.mission.speed_setpoint(), edge);
  }
}

TEST(MissionCommands, SpeedChangeDuringTheApproachReplansItToArriveAtTheNewSpeed) {
  MissionRig rig;
  rig.mission.set_auto_confirm(true);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > -2.0; }, 40.0));
  ASSERT_EQ(rig.mission.state(), MissionState::kApproach);
  const CommandAck ack = rig.send(CommandKind::kSetSpeed, 0.6);
  EXPECT_EQ(ack.result, CommandResult::kAccepted);
  EXPECT_TRUE(contains(ack.reason, "re-planned")) << ack.reason;
  ASSERT_TRUE(rig.run_until_state(MissionState::kInTunnel, 40.0));
  EXPECT_NEAR(rig.vehicle.v_world.x(), 0.6, 0.02);
}

TEST(MissionCommands, SpeedAfterTheFlightIsRejected) {
  MissionRig rig;
  rig.tick();
  rig.send(CommandKind::kAbort);
  const CommandAck ack = rig.send(CommandKind::kSetSpeed, 1.0);
  EXPECT_EQ(ack.result, CommandResult::kRejected);
  EXPECT_TRUE(contains(ack.reason, "ABORT")) << ack.reason;
}

TEST(MissionCommands, DuplicateIdIsAckedWithTheFirstResultAndNotExecutedAgain) {
  MissionRig rig;
  rig.tick();
  const OperatorCommand first{7, CommandKind::kSetSpeed, 1.2, "ground-1"};
  const CommandAck a = rig.mission.handle(first, rig.t);
  EXPECT_EQ(a.result, CommandResult::kAccepted);
  // The same id again (a retry), even with another value: not executed, same result.
  const CommandAck b = rig.mission.handle({7, CommandKind::kSetSpeed, 2.0, "ground-1"}, rig.t);
  EXPECT_EQ(b.command_id, 7u);
  EXPECT_EQ(b.result, CommandResult::kAccepted);
  EXPECT_EQ(b.reason.rfind("duplicate", 0), 0u) << b.reason;
  EXPECT_DOUBLE_EQ(rig.mission.speed_setpoint(), 1.2);
  // A rejected command's duplicate is rejected again.
  const CommandAck c = rig.mission.handle({8, CommandKind::kSetSpeed, 9.0, "ground-1"}, rig.t);
  const CommandAck d = rig.mission.handle({8, CommandKind::kSetSpeed, 1.0, "ground-1"}, rig.t);
  EXPECT_EQ(c.result, CommandResult::kRejected);
  EXPECT_EQ(d.result, CommandResult::kRejected);
  EXPECT_TRUE(contains(d.reason, "duplicate")) << d.reason;
  // Ids are unique per issuer: another issuer's 7 is a new command.
  EXPECT_EQ(rig.mission.handle({7, CommandKind::kSetSpeed, 2.0, "ground-2"}, rig.t)
                .reason.find("duplicate"),
            std::string::npos);
  EXPECT_DOUBLE_EQ(rig.mission.speed_setpoint(), 2.0);
  EXPECT_EQ(rig.mission.stats().commands_duplicate, 2);
}

TEST(MissionCommands, AbortBeforeTheTunnelHoldsInPlace) {
  MissionRig rig;
  ASSERT_TRUE(rig.run_until_state(MissionState::kAwaitOperator, 10.0));
  const CommandAck ack = rig.send(CommandKind::kAbort);
  EXPECT_EQ(ack.result, CommandResult::kAccepted);
  EXPECT_EQ(rig.mission.state(), MissionState::kAbort);
  rig.run_for(3.0);
  EXPECT_LT((rig.vehicle.p_world_body - Vec3(-3.0, 0.4, 0.2)).norm(), 1e-9);
  // ABORT is final.
  EXPECT_EQ(rig.send(CommandKind::kConfirmEntrance).result, CommandResult::kRejected);
  EXPECT_EQ(rig.send(CommandKind::kResume).result, CommandResult::kRejected);
  EXPECT_EQ(rig.mission.state(), MissionState::kAbort);
}

TEST(MissionCommands, AbortBeforeTheFirstUpdateDoesNotMoveTheVehicle) {
  MissionRig rig;
  EXPECT_EQ(rig.send(CommandKind::kAbort).result, CommandResult::kAccepted);
  rig.run_for(2.0);
  EXPECT_EQ(rig.mission.state(), MissionState::kAbort);
  EXPECT_LT((rig.vehicle.p_world_body - Vec3(-3.0, 0.4, 0.2)).norm(), 1e-9);
}

TEST(MissionCommands, AbortDuringTheApproachBrakesToAHoverOutsideTheTunnel) {
  MissionRig rig;
  rig.mission.set_auto_confirm(true);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > -1.5; }, 40.0));
  const double speed = rig.vehicle.v_world.norm();
  ASSERT_GT(speed, 0.5);
  const Vec3 p_abort = rig.vehicle.p_world_body;
  EXPECT_EQ(rig.send(CommandKind::kAbort).result, CommandResult::kAccepted);
  settle(rig);
  EXPECT_EQ(rig.mission.state(), MissionState::kAbort);
  EXPECT_LT(rig.vehicle.v_world.norm(), 1e-6);
  EXPECT_LT(rig.vehicle.p_world_body.x(), 0.0);  // never entered
  // About the braking distance at 1.5 m/s^2 (constant-deceleration model).
  const double braked_m = (rig.vehicle.p_world_body - p_abort).norm();
  EXPECT_NEAR(braked_m, speed * speed / (2 * 1.5), 0.05);
}

TEST(MissionCommands, AbortInsideTheTunnelDeceleratesAlongTheCentreLine) {
  MissionRig rig(testing::default_mission_config(), 6.0);
  rig.mission.set_auto_confirm(true);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > 2.0; }, 40.0));
  ASSERT_EQ(rig.mission.state(), MissionState::kInTunnel);
  const int replans = rig.mission.stats().replans;
  const CommandAck ack = rig.send(CommandKind::kAbort);
  EXPECT_EQ(ack.result, CommandResult::kAccepted);
  EXPECT_TRUE(contains(ack.reason, "centre line")) << ack.reason;
  double worst_offset = 0.0;
  rig.on_tick = [&](MissionRig& r) {
    worst_offset = std::max(worst_offset, r.vehicle.p_world_body.tail<2>().norm());
  };
  settle(rig);
  EXPECT_EQ(rig.mission.state(), MissionState::kAbort);
  EXPECT_EQ(rig.mission.stats().replans, replans);  // no replanning after the abort
  EXPECT_LT(rig.vehicle.v_world.norm(), 1e-6);
  EXPECT_LT(rig.vehicle.p_world_body.x(), 3.0);  // stopped inside, ~0.33 m after 2 m
  EXPECT_LT(worst_offset, 0.01);
}

TEST(MissionCommands, HoldBeforeTheTunnelBrakesAndResumeContinues) {
  MissionRig rig;
  rig.mission.set_auto_confirm(true);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > -2.0; }, 40.0));
  EXPECT_EQ(rig.send(CommandKind::kHold).result, CommandResult::kAccepted);
  EXPECT_TRUE(rig.mission.held());
  settle(rig);
  const Vec3 p_held = rig.vehicle.p_world_body;
  rig.run_for(5.0);
  EXPECT_LT((rig.vehicle.p_world_body - p_held).norm(), 1e-9);
  EXPECT_EQ(rig.mission.state(), MissionState::kApproach);
  EXPECT_EQ(rig.send(CommandKind::kHold).reason, "already held");
  EXPECT_EQ(rig.send(CommandKind::kResume).result, CommandResult::kAccepted);
  EXPECT_FALSE(rig.mission.held());
  ASSERT_TRUE(rig.run_until_state(MissionState::kHover, 60.0)) << rig.events_text();
}

TEST(MissionCommands, HoldTooCloseToTheEntranceToStopOutsideIsRejected) {
  MissionRig rig;
  rig.mission.set_auto_confirm(true);
  // At 1 m/s braking at 1.5 m/s^2 takes 0.33 m.
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > -0.2; }, 40.0));
  const CommandAck ack = rig.send(CommandKind::kHold);
  EXPECT_EQ(ack.result, CommandResult::kRejected);
  EXPECT_TRUE(contains(ack.reason, "would stop inside")) << ack.reason;
  EXPECT_FALSE(rig.mission.held());
}

TEST(MissionCommands, HoldDuringLocalisationPausesItsTimeout) {
  MissionRig rig;
  rig.entrance_visible = false;
  ASSERT_TRUE(rig.run_until_state(MissionState::kLocaliseEntrance, 5.0));
  EXPECT_EQ(rig.send(CommandKind::kHold).result, CommandResult::kAccepted);
  rig.run_for(30.0);  // longer than the 20 s timeout
  EXPECT_EQ(rig.mission.state(), MissionState::kLocaliseEntrance);
  EXPECT_EQ(rig.send(CommandKind::kResume).result, CommandResult::kAccepted);
  rig.entrance_visible = true;
  ASSERT_TRUE(rig.run_until_state(MissionState::kAwaitOperator, 60.0));
}

TEST(MissionCommands, HoldInsideTheTunnelIsRejectedAsUnsafe) {
  MissionRig rig(testing::default_mission_config(), 6.0);
  rig.mission.set_auto_confirm(true);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > 1.0; }, 40.0));
  const CommandAck ack = rig.send(CommandKind::kHold);
  EXPECT_EQ(ack.result, CommandResult::kRejected);
  EXPECT_TRUE(contains(ack.reason, "unsafe")) << ack.reason;
  EXPECT_TRUE(contains(ack.reason, "abort")) << ack.reason;
  EXPECT_FALSE(rig.mission.held());
  ASSERT_TRUE(rig.run_until_state(MissionState::kHover, 40.0));  // the flight went on
}

TEST(MissionCommands, ResumeWithoutHoldIsRejected) {
  MissionRig rig;
  rig.tick();
  const CommandAck ack = rig.send(CommandKind::kResume);
  EXPECT_EQ(ack.result, CommandResult::kRejected);
  EXPECT_TRUE(contains(ack.reason, "not held")) << ack.reason;
}

}  // namespace
}  // namespace tunnelfly::mission
