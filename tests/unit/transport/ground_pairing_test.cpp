// GroundPairing: the vehicle obeys the first ground session it hears, reports and ignores a
// second one while the first is alive, and re-pairs with a new session only after the paired one
// has been silent for the link-loss timeout (a restarted ground).
#include "vehicle/transport/ground_pairing.h"

#include <gtest/gtest.h>

namespace tunnelfly::transport {
namespace {

constexpr double kTimeoutS = 5.0;
constexpr uint64_t kGround = 0x1111, kIntruder = 0x2222, kRestarted = 0x3333;

OperatorCommand command(uint64_t id, const std::string& issuer = "ground:1111/client 1") {
  return {id, CommandKind::kHold, 0.0, issuer};
}

TEST(GroundPairing, CommandsBeforeAnyHeartbeatAreRefused) {
  GroundPairing p(kTimeoutS);
  std::string reason;
  EXPECT_FALSE(p.on_command(kGround, &reason).accept);
  EXPECT_NE(reason.find("no ground paired yet"), std::string::npos) << reason;
}

TEST(GroundPairing, FirstHeartbeatPairsAndItsCommandsAreObeyed) {
  GroundPairing p(kTimeoutS);
  const PairingVerdict v = p.on_heartbeat(kGround, 1.0);
  EXPECT_TRUE(v.accept);
  EXPECT_NE(v.event.find("paired with ground session 0000000000001111"), std::string::npos);
  EXPECT_TRUE(p.on_command(kGround, nullptr).accept);
  EXPECT_TRUE(p.on_heartbeat(kGround, 2.0).event.empty());  // nothing new to say
}

TEST(GroundPairing, ASecondGroundIsReportedOnceAndNeverObeyed) {
  GroundPairing p(kTimeoutS);
  p.on_heartbeat(kGround, 1.0);
  const PairingVerdict hb = p.on_heartbeat(kIntruder, 1.5);
  EXPECT_FALSE(hb.accept);
  EXPECT_TRUE(hb.warning);
  EXPECT_NE(hb.event.find("second ground station"), std::string::npos) << hb.event;
  EXPECT_TRUE(p.on_heartbeat(kIntruder, 2.0).event.empty());  // reported once
  std::string reason;
  const PairingVerdict c = p.on_command(kIntruder, &reason);
  EXPECT_FALSE(c.accept);
  EXPECT_NE(reason.find("paired with session 0000000000001111"), std::string::npos) << reason;
  EXPECT_FALSE(p.on_command(kIntruder, &reason).accept);
  EXPECT_EQ(*p.paired(), kGround);
}

TEST(GroundPairing, ASecondGroundCannotTakeOverWhileThePairedOneIsAlive) {
  GroundPairing p(kTimeoutS);
  for (double t = 0.0; t < 30.0; t += 1.0) {
    EXPECT_TRUE(p.on_heartbeat(kGround, t).accept);
    EXPECT_FALSE(p.on_heartbeat(kIntruder, t + 0.5).accept) << t;
  }
  EXPECT_EQ(*p.paired(), kGround);
}

TEST(GroundPairing, ARestartedGroundIsPairedAfterTheOldOneFellSilent) {
  GroundPairing p(kTimeoutS);
  p.on_heartbeat(kGround, 1.0);
  EXPECT_FALSE(p.on_heartbeat(kRestarted, 1.0 + kTimeoutS - 0.5).accept);  // too soon
  const PairingVerdict v = p.on_heartbeat(kRestarted, 1.0 + kTimeoutS + 0.5);
  EXPECT_TRUE(v.accept);
  EXPECT_NE(v.event.find("ground session changed"), std::string::npos) << v.event;
  EXPECT_TRUE(p.on_command(kRestarted, nullptr).accept);
  EXPECT_FALSE(p.on_command(kGround, nullptr).accept);  // the old session is gone for good
}

TEST(GroundPairing, AFloodOfSessionIdsIsBounded) {
  GroundPairing p(kTimeoutS);
  p.on_heartbeat(kGround, 0.0);
  int events = 0;
  for (uint64_t s = 100; s < 100100; ++s) {
    if (!p.on_heartbeat(s, 1.0).event.empty()) ++events;
    if (!p.on_command(s, nullptr).event.empty()) ++events;
  }
  EXPECT_LE(events, 128);
  EXPECT_EQ(*p.paired(), kGround);
}

// The command gate: the session is checked before the kind, so an intruder learns nothing about
// the kinds, and the paired ground's unknown kind is refused with the octet named.
TEST(AdmitCommand, TheSessionIsCheckedBeforeTheKind) {
  GroundPairing p(kTimeoutS);
  p.on_heartbeat(kGround, 0.0);
  const CommandAdmission intruder = admit_command(p, kIntruder, command(7), 200, false);
  ASSERT_TRUE(intruder.refusal);
  EXPECT_FALSE(intruder.unknown_kind);
  EXPECT_EQ(intruder.refusal->command_id, 7u);
  EXPECT_NE(intruder.refusal->reason.find("paired with session"), std::string::npos);

  const CommandAdmission unknown = admit_command(p, kGround, command(8), 200, false);
  ASSERT_TRUE(unknown.refusal);
  EXPECT_TRUE(unknown.unknown_kind);
  EXPECT_EQ(unknown.refusal->result, CommandResult::kRejected);
  EXPECT_EQ(unknown.refusal->reason, "unknown command kind 200");

  EXPECT_FALSE(admit_command(p, kGround, command(9), 1, true).refusal);
}

// The vehicle's own issuers are not the network's: a forged "link-loss" #1 would shadow the
// vehicle's own link-loss hold as a duplicate.
TEST(AdmitCommand, TheVehiclesOwnIssuersAreRefusedFromTheNetwork) {
  GroundPairing p(kTimeoutS);
  p.on_heartbeat(kGround, 0.0);
  for (const std::string issuer : {"link-loss", "auto-confirm"}) {
    const CommandAdmission a = admit_command(p, kGround, command(1, issuer), 2, true);
    ASSERT_TRUE(a.refusal) << issuer;
    EXPECT_NE(a.refusal->reason.find("the vehicle's own"), std::string::npos) << a.refusal->reason;
  }
  EXPECT_FALSE(admit_command(p, kGround, command(1, "ground:00ab/client 3"), 2, true).refusal);
}

}  // namespace
}  // namespace tunnelfly::transport
