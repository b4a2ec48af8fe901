#include "vehicle/transport/command_gate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/params/param_set.h"

namespace tunnelfly::transport {
namespace {

OperatorCommand cmd(uint64_t id, CommandKind kind, double value = 0.0) {
  return {id, kind, value, "test"};
}

constexpr MissionState kAllStates[] = {
    MissionState::kInit,          MissionState::kTakeoffHover, MissionState::kLocaliseEntrance,
    MissionState::kAwaitOperator, MissionState::kApproach,     MissionState::kInTunnel,
    MissionState::kExit,          MissionState::kHover,        MissionState::kAbort};

TEST(CommandGate, HoldAndAbortAreAcceptedInEveryState) {
  CommandGate gate({});
  uint64_t id = 1;
  for (MissionState s : kAllStates) {
    for (CommandKind k : {CommandKind::kHold, CommandKind::kAbort}) {
      const GateDecision d = gate.evaluate(cmd(id, k), s);
      EXPECT_TRUE(d.execute) << to_string(s);
      EXPECT_EQ(d.ack.result, CommandResult::kAccepted);
      EXPECT_EQ(d.ack.command_id, id);
      ++id;
    }
  }
}

TEST(CommandGate, ConfirmOnlyWhileAwaitingTheOperator) {
  CommandGate gate({});
  uint64_t id = 1;
  for (MissionState s : kAllStates) {
    const GateDecision d = gate.evaluate(cmd(id++, CommandKind::kConfirmEntrance), s);
    EXPECT_EQ(d.execute, s == MissionState::kAwaitOperator) << to_string(s);
    if (!d.execute) {
      EXPECT_EQ(d.ack.result, CommandResult::kRejected);
      EXPECT_NE(d.ack.reason.find("AWAIT_OPERATOR"), std::string::npos) << d.ack.reason;
      EXPECT_NE(d.ack.reason.find(std::string(to_string(s))), std::string::npos) << d.ack.reason;
    }
  }
}

TEST(CommandGate, SpeedMustLieInTheConfiguredRange) {
  CommandGate gate({0.5, 2.0, 64});
  const MissionState s = MissionState::kInTunnel;
  EXPECT_TRUE(gate.evaluate(cmd(1, CommandKind::kSetSpeed, 0.5), s).execute);
  EXPECT_TRUE(gate.evaluate(cmd(2, CommandKind::kSetSpeed, 2.0), s).execute);
  EXPECT_TRUE(gate.evaluate(cmd(3, CommandKind::kSetSpeed, 1.2), s).execute);
  const GateDecision fast = gate.evaluate(cmd(4, CommandKind::kSetSpeed, 2.01), s);
  EXPECT_FALSE(fast.execute);
  EXPECT_NE(fast.ack.reason.find("outside [0.5, 2] m/s"), std::string::npos) << fast.ack.reason;
  EXPECT_FALSE(gate.evaluate(cmd(5, CommandKind::kSetSpeed, 0.49), s).execute);
  EXPECT_FALSE(gate.evaluate(cmd(6, CommandKind::kSetSpeed, -1.0), s).execute);
  EXPECT_FALSE(
      gate.evaluate(cmd(7, CommandKind::kSetSpeed, std::numeric_limits<double>::quiet_NaN()), s)
          .execute);
  EXPECT_FALSE(
      gate.evaluate(cmd(8, CommandKind::kSetSpeed, std::numeric_limits<double>::infinity()), s)
          .execute);
  EXPECT_FALSE(gate.evaluate(cmd(9, CommandKind::kSetSpeed, 1.0), MissionState::kAbort).execute);
}

TEST(CommandGate, ResumeOnlyAfterAHold) {
  CommandGate gate({});
  const MissionState s = MissionState::kInTunnel;
  const GateDecision early = gate.evaluate(cmd(1, CommandKind::kResume), s);
  EXPECT_FALSE(early.execute);
  EXPECT_EQ(early.ack.reason, "resume only after a hold");
  EXPECT_TRUE(gate.evaluate(cmd(2, CommandKind::kHold), s).execute);
  EXPECT_TRUE(gate.held());
  EXPECT_TRUE(gate.evaluate(cmd(3, CommandKind::kResume), s).execute);
  EXPECT_FALSE(gate.held());
  EXPECT_FALSE(gate.evaluate(cmd(4, CommandKind::kResume), s).execute);  // the hold was used up
  EXPECT_TRUE(gate.evaluate(cmd(5, CommandKind::kHold), s).execute);
  EXPECT_FALSE(gate.evaluate(cmd(6, CommandKind::kResume), MissionState::kAbort).execute);
  gate.clear_hold();
  EXPECT_FALSE(gate.evaluate(cmd(7, CommandKind::kResume), s).execute);
}

TEST(CommandGate, ADuplicateIdIsAnsweredOnceOnly) {
  CommandGate gate({});
  const GateDecision first = gate.evaluate(cmd(42, CommandKind::kHold), MissionState::kHover);
  EXPECT_FALSE(first.duplicate);
  EXPECT_TRUE(first.execute);
  const GateDecision again = gate.evaluate(cmd(42, CommandKind::kAbort), MissionState::kHover);
  EXPECT_TRUE(again.duplicate);
  EXPECT_FALSE(again.execute);
  // A rejected command's id is spent too: re-sending it does not get a second chance.
  EXPECT_FALSE(gate.evaluate(cmd(43, CommandKind::kConfirmEntrance), MissionState::kHover).execute);
  EXPECT_TRUE(gate.evaluate(cmd(43, CommandKind::kConfirmEntrance), MissionState::kAwaitOperator)
                  .duplicate);
}

TEST(CommandGate, ForgetsTheOldestIdsBeyondItsMemory) {
  CommandGate gate({0.5, 2.0, 2});
  gate.evaluate(cmd(1, CommandKind::kHold), MissionState::kHover);
  gate.evaluate(cmd(2, CommandKind::kHold), MissionState::kHover);
  gate.evaluate(cmd(3, CommandKind::kHold), MissionState::kHover);
  EXPECT_TRUE(gate.evaluate(cmd(3, CommandKind::kHold), MissionState::kHover).duplicate);
  EXPECT_FALSE(gate.evaluate(cmd(1, CommandKind::kHold), MissionState::kHover).duplicate);
}

TEST(CommandGate, BadConfigurationIsRefusedWithTheValues) {
  try {
    CommandGate gate({2.0, 1.0, 10});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("[2, 1]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CommandGate({0.0, 1.0, 10}), std::invalid_argument);
  EXPECT_THROW(CommandGate({0.5, 1.0, 0}), std::invalid_argument);
}

TEST(CommandGate, ParametersAreDeclaredWithRanges) {
  ParamSet params;
  CommandGateConfig config;
  declare_params(params, config);
  EXPECT_DOUBLE_EQ(params.get("transport.gate.speed_max_mps"), 2.0);
  EXPECT_THROW(params.set("transport.gate.speed_max_mps", 5.0), std::invalid_argument);
  params.set("transport.gate.speed_max_mps", 1.5);
  EXPECT_DOUBLE_EQ(config.speed_max_mps, 1.5);
}

}  // namespace
}  // namespace tunnelfly::transport
