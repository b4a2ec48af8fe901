// Command rules that no other test pinned (found by tests/mutation/check_rules.py: with the rule
// removed every test stayed green). Each test here fails without its rule.
#include <gtest/gtest.h>

#include <string>

#include "tests/unit/mission/mission_rig.h"

namespace tunnelfly::mission {
namespace {

using testing::contains;
using testing::MissionRig;
using testing::settle;

// GIVEN the vehicle awaiting the operator and held WHEN the entrance is confirmed THEN the confirm
// is refused and nothing moves (a held vehicle must not start the approach behind the operator's
// back); after resume the same confirm starts it.
TEST(MissionCommandRules, ConfirmWhileHeldIsRejectedUntilResumed) {
  MissionRig rig;
  ASSERT_TRUE(rig.run_until_state(MissionState::kAwaitOperator, 10.0));
  ASSERT_EQ(rig.send(CommandKind::kHold).result, CommandResult::kAccepted);
  const Vec3 p_held = rig.vehicle.p_world_body;

  const CommandAck ack = rig.send(CommandKind::kConfirmEntrance);
  EXPECT_EQ(ack.result, CommandResult::kRejected);
  EXPECT_TRUE(contains(ack.reason, "held")) << ack.reason;
  rig.run_for(2.0);
  EXPECT_EQ(rig.mission.state(), MissionState::kAwaitOperator);
  EXPECT_LT((rig.vehicle.p_world_body - p_held).norm(), 1e-9);

  ASSERT_EQ(rig.send(CommandKind::kResume).result, CommandResult::kAccepted);
  EXPECT_EQ(rig.send(CommandKind::kConfirmEntrance).result, CommandResult::kAccepted);
  EXPECT_EQ(rig.mission.state(), MissionState::kApproach);
}

// GIVEN an approach held to a hover WHEN the speed is changed THEN it is taken for later but the
// vehicle stays held (a re-planned approach would fly off while the operator holds it); resume
// flies at the new speed.
TEST(MissionCommandRules, SpeedChangeWhileHeldInTheApproachKeepsTheHold) {
  MissionRig rig;
  rig.mission.set_auto_confirm(true);
  ASSERT_TRUE(rig.run_until([&] { return rig.vehicle.p_world_body.x() > -2.0; }, 40.0));
  ASSERT_EQ(rig.send(CommandKind::kHold).result, CommandResult::kAccepted);
  settle(rig);
  const Vec3 p_held = rig.vehicle.p_world_body;

  EXPECT_EQ(rig.send(CommandKind::kSetSpeed, 0.6).result, CommandResult::kAccepted);
  rig.run_for(3.0);
  EXPECT_TRUE(rig.mission.held());
  EXPECT_LT((rig.vehicle.p_world_body - p_held).norm(), 1e-9);

  ASSERT_EQ(rig.send(CommandKind::kResume).result, CommandResult::kAccepted);
  ASSERT_TRUE(rig.run_until_state(MissionState::kInTunnel, 40.0)) << rig.events_text();
  EXPECT_NEAR(rig.vehicle.v_world.x(), 0.6, 0.02);
}

// GIVEN an aborted mission WHEN the operator sends hold, then resume THEN the hold changes nothing
// and the resume is still refused: ABORT stays final (a hold must not arm a resume out of it).
TEST(MissionCommandRules, HoldAfterAnAbortChangesNothingAndResumeStaysRefused) {
  MissionRig rig;
  ASSERT_TRUE(rig.run_until_state(MissionState::kAwaitOperator, 10.0));
  ASSERT_EQ(rig.send(CommandKind::kAbort).result, CommandResult::kAccepted);
  const CommandAck hold = rig.send(CommandKind::kHold);
  EXPECT_EQ(hold.result, CommandResult::kAccepted);
  EXPECT_TRUE(contains(hold.reason, "already hovering")) << hold.reason;
  EXPECT_FALSE(rig.mission.held());
  EXPECT_EQ(rig.send(CommandKind::kResume).result, CommandResult::kRejected);
  EXPECT_EQ(rig.mission.state(), MissionState::kAbort);
}

}  // namespace
}  // namespace tunnelfly::mission
