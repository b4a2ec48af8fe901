// Multi-process tests of the whole operator path with the REAL vehicle: tunnelfly-vehicle (the
// full onboard stack on the simulated `straight` world, no --auto-confirm) and tunnelfly-ground
// over loopback DDS, with the WebSocket test client playing the browser. Each test flies one
// mission to HOVER (~15 s simulated, paced to the wall clock; slower on a loaded machine). The
// vehicle starts with 0.8 m/s as its default and the operator sets 1.0 m/s, so the setpoint
// visibly changes while the flight stays at the speed the vehicle is tuned and tested for.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "tests/integration/ground_test_support.h"

namespace tunnelfly::testing {
namespace {

using nlohmann::json;

// Wall-clock budgets: generous for a loaded 2-core machine (the vehicle then runs at ~0.4x real
// time), never reached on a healthy run.
constexpr double kToAwaitS = 120.0;  // settle 2 s + localise (simulated)
constexpr double kToTunnelS = 60.0;  // approach ~3 s (simulated)
constexpr double kToHoverS = 120.0;  // tunnel ~6 s + exit + stop (simulated)
constexpr double kSummaryS = 30.0;   // linger 1.5 s, then the summary line
constexpr double kDefaultSpeedMps = 0.8;   // --speed of the vehicle
constexpr double kOperatorSpeedMps = 1.0;  // what the operator sets

bool contains(const json& m, const std::string& field, const std::string& text) {
  return m.is_object() && m.value(field, "").find(text) != std::string::npos;
}

class VehicleGroundTest : public ::testing::Test {
 protected:
  void start(bool with_ground = true) {
    vehicle_ = start_real_vehicle(iso_, kDefaultSpeedMps);
    if (!with_ground) return;
    ground_ = std::make_unique<GroundProcess>(iso_);
    ASSERT_TRUE(ground_->started()) << ground_->process().output();
    op_ = std::make_unique<Operator>(ground_->port());
    ASSERT_TRUE(op_->connected()) << op_->ws().connect_error();
    // The vehicle obeys only the ground it paired with (ground_pairing.h) and echoes only its
    // heartbeats: a round-trip time on the link means this ground is paired.
    ASSERT_TRUE(op_->ws().wait_until(
        [](const std::vector<json>& ms) {
          const json l = find_last(ms, "link");
          return !l.is_null() && l.value("rtt_ms", -1.0) >= 0.0;
        },
        kToAwaitS));
  }

  // The flight ends in HOVER and the vehicle exits 0 with a successful summary.
  void expect_flight_ends_in_hover(Operator& op) {
    ASSERT_TRUE(op.wait_state("HOVER", kToHoverS)) << "last state " << op.last_state();
    const json summary = wait_vehicle_summary(*vehicle_, kSummaryS);
    ASSERT_TRUE(summary.is_object()) << vehicle_->output();
    EXPECT_EQ(summary.value("outcome", ""), "success") << summary.dump();
    EXPECT_EQ(summary.value("state", ""), "HOVER") << summary.dump();
    EXPECT_EQ(summary.value("wall_contacts", -1), 0) << summary.dump();
    ASSERT_TRUE(vehicle_->wait_exit(10.0));
    EXPECT_TRUE(WIFEXITED(vehicle_->exit_status()) && WEXITSTATUS(vehicle_->exit_status()) == 0);
  }

  // SIGKILLs the ground (no goodbye) and starts a new one with a new session and browser.
  void restart_ground() {
    op_.reset();
    ground_->process().kill();
    ground_ = std::make_unique<GroundProcess>(iso_);
    ASSERT_TRUE(ground_->started()) << ground_->process().output();
    op_ = std::make_unique<Operator>(ground_->port());
    ASSERT_TRUE(op_->connected()) << op_->ws().connect_error();
  }

  // An event whose text contains `text` reached the browser (events are transient-local, so a
  // ground started after the event still gets it).
  static bool wait_event(Operator& op, const std::string& text) {
    return op.ws().wait_until(
        [&](const std::vector<json>& ms) {
          return !find_last(ms, "event", [&](const json& m) { return contains(m, "text", text); })
                      .is_null();
        },
        kToTunnelS);
  }

  // Sends the command until the vehicle accepts it: a new ground is obeyed only once the vehicle
  // has re-paired with it (after the old session's link-loss timeout).
  static bool command_accepted(Operator& op, const std::string& kind, double value) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(90);
    while (std::chrono::steady_clock::now() < deadline) {
      if (op.command(kind, value).value("result", "") == "accepted") return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    return false;
  }

  Isolation iso_;
  std::unique_ptr<ChildProcess> vehicle_;
  std::unique_ptr<GroundProcess> ground_;
  std::unique_ptr<Operator> op_;
};

TEST_F(VehicleGroundTest, OperatorFliesToHoverAndEveryCommandIsAcked) {
  start();
  Operator& op = *op_;
  ASSERT_TRUE(op.wait_state("AWAIT_OPERATOR", kToAwaitS)) << "last state " << op.last_state();
  // By now the browser has the entrance estimate, markers, a map and the vehicle's speed range.
  ASSERT_TRUE(op.ws().wait_until(
      [](const std::vector<json>& ms) {
        const json l = find_last(ms, "link");
        return !find_last(ms, "entrance").is_null() && has_type(ms, "markers") && !l.is_null() &&
               l.value("vehicle_seen", false) && l.value("speed_max_mps", 0.0) > 0.0;
      },
      10.0));
  const json link = find_last(op.ws().messages(), "link");
  EXPECT_DOUBLE_EQ(link.value("speed_min_mps", 0.0), 0.1);  // mission.speed.min
  EXPECT_DOUBLE_EQ(link.value("speed_max_mps", 0.0), 2.5);  // mission.speed.max
  EXPECT_GT(find_last(op.ws().messages(), "entrance").value("confidence", 0.0), 0.5);
  EXPECT_GT(op.ws().map_voxels().size(), 0u);

  EXPECT_DOUBLE_EQ(find_last(op.ws().messages(), "state").value("speed_setpoint_mps", 0.0),
                   kDefaultSpeedMps);
  json a = op.command("set_speed", kOperatorSpeedMps);
  EXPECT_EQ(a.value("result", ""), "accepted") << a.dump();
  EXPECT_TRUE(contains(a, "reason", "speed set to 1 m/s")) << a.dump();
  a = op.command("confirm_entrance", 0);
  EXPECT_EQ(a.value("result", ""), "accepted") << a.dump();
  EXPECT_TRUE(contains(a, "reason", "approaching the entrance at 1 m/s")) << a.dump();
  ASSERT_TRUE(op.wait_state("IN_TUNNEL", kToTunnelS)) << "last state " << op.last_state();
  a = op.command("set_speed", kOperatorSpeedMps);  // applied at the next replan in the tunnel
  EXPECT_EQ(a.value("result", ""), "accepted") << a.dump();
  EXPECT_TRUE(contains(a, "reason", "next replan")) << a.dump();
  expect_flight_ends_in_hover(op);

  // Every command the browser sent got exactly one final ack, all accepted, none timed out.
  const std::vector<json> ms = op.ws().messages();
  int sent = 0, acked = 0;
  for (const json& m : ms) {
    if (!m.is_object()) continue;
    if (m.value("type", "") == "sent") ++sent;
    if (m.value("type", "") == "ack" && m.value("result", "") != "in_progress") {
      ++acked;
      EXPECT_EQ(m.value("result", ""), "accepted") << m.dump();
      EXPECT_LT(m.value("latency_ms", 1e9), 3000.0) << m.dump();
    }
  }
  EXPECT_EQ(sent, 3);
  EXPECT_EQ(acked, 3);
  // The mission's transitions reached the browser as events, in order.
  std::vector<std::string> to;
  for (const json& m : ms) {
    if (m.is_object() && m.value("type", "") == "event" && m.value("from", "") != m.value("to", ""))
      to.push_back(m.value("to", ""));
  }
  const std::vector<std::string> expected = {"APPROACH", "IN_TUNNEL", "EXIT", "HOVER"};
  auto it = to.begin();
  for (const std::string& s : expected) {
    it = std::find(it, to.end(), s);
    EXPECT_NE(it, to.end()) << "no transition to " << s;
  }
  // The state the browser saw reflected the operator's speed.
  EXPECT_TRUE(!find_last(ms, "state", [](const json& m) {
                 return std::abs(m.value("speed_setpoint_mps", 0.0) - kOperatorSpeedMps) < 1e-9;
               }).is_null());
  EXPECT_TRUE(ground_->process().running());
}

// Ground A watches the whole flight; ground B is killed with SIGKILL in the tunnel and started
// again. The browser of the new B must end up with exactly the map A's browser has.
TEST_F(VehicleGroundTest, GroundKilledMidFlightGivesTheBrowserTheWholeMapAgain) {
  start();
  GroundProcess& watcher = *ground_;  // A: never killed, keeps the link alive
  Operator& watching = *op_;
  auto restarted = std::make_unique<GroundProcess>(iso_);  // B
  ASSERT_TRUE(restarted->started());
  auto op = std::make_unique<Operator>(restarted->port());
  ASSERT_TRUE(op->connected());
  ASSERT_TRUE(op->wait_state("AWAIT_OPERATOR", kToAwaitS)) << "last state " << op->last_state();
  // The vehicle is paired with A (ground_pairing.h), so A commands and B watches.
  EXPECT_EQ(watching.command("set_speed", kOperatorSpeedMps).value("result", ""), "accepted");
  EXPECT_EQ(watching.command("confirm_entrance", 0).value("result", ""), "accepted");
  ASSERT_TRUE(op->wait_state("IN_TUNNEL", kToTunnelS)) << "last state " << op->last_state();
  const std::size_t voxels_before = op->ws().map_voxels().size();
  const uint64_t seq_before = op->ws().map_sequence();
  ASSERT_GT(voxels_before, 100u);

  op.reset();
  restarted->process().kill();  // SIGKILL: no goodbye
  restarted = std::make_unique<GroundProcess>(iso_);
  ASSERT_TRUE(restarted->started()) << restarted->process().output();
  op = std::make_unique<Operator>(restarted->port());
  ASSERT_TRUE(op->connected());

  // Same map sequence on both browsers -> same voxels (the map keeps growing, so compare at a
  // moment where both show the same update).
  bool same = false;
  std::size_t voxels_after = 0;
  uint64_t seq_after = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!same && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    seq_after = op->ws().map_sequence();
    if (seq_after < seq_before || seq_after != watching.ws().map_sequence()) continue;
    const auto mine = op->ws().map_voxels();
    const auto reference = watching.ws().map_voxels();
    if (seq_after != op->ws().map_sequence() || seq_after != watching.ws().map_sequence()) continue;
    same = mine == reference;
    voxels_after = mine.size();
  }
  ASSERT_TRUE(same) << "restarted ground's browser: " << op->ws().map_voxels().size()
                    << " voxels at seq " << op->ws().map_sequence()
                    << "; watcher's: " << watching.ws().map_voxels().size() << " at seq "
                    << watching.ws().map_sequence();
  EXPECT_GE(voxels_after, voxels_before / 2) << "the map cannot shrink much in flight";
  // The link of the new ground reports an intact chain and the same voxel count.
  ASSERT_TRUE(op->ws().wait_until(
      [](const std::vector<json>& ms) {
        const json l = find_last(ms, "link");
        return !l.is_null() && l.value("vehicle_seen", false) && !l.value("map_need_full", true);
      },
      10.0));
  // The restarted ground may watch but not command while A, the paired ground, is alive: its
  // command is answered with the pairing's refusal, never silently obeyed.
  const json a = op->command("set_speed", kOperatorSpeedMps);
  EXPECT_EQ(a.value("type", ""), "ack") << a.dump();
  EXPECT_EQ(a.value("result", ""), "rejected") << a.dump();
  EXPECT_NE(a.dump().find("paired with session"), std::string::npos) << a.dump();
  expect_flight_ends_in_hover(*op);
  EXPECT_TRUE(watcher.process().running());
  EXPECT_TRUE(find_last(watching.ws().messages(), "event",
                        [](const json& m) { return contains(m, "text", "link lost"); })
                  .is_null())
      << "ground A kept the link alive: no link-loss event expected";
}

// Link loss, end to end, with the only ground killed (SIGKILL) twice. Before the tunnel the vehicle
// holds and says so; a restarted ground sees the vehicle, and once the old session has been silent
// for the link-loss timeout (5 s) the vehicle re-pairs with the new one, whose operator confirms.
// In the tunnel the vehicle finishes the traversal and hovers on its own, and the ground started
// after the kill sees the link-loss event and the hover.
TEST_F(VehicleGroundTest, GroundLostBeforeAndInTheTunnelHoldsThenFinishesAndARestartResumes) {
  start();
  ASSERT_TRUE(op_->wait_state("AWAIT_OPERATOR", kToAwaitS)) << "last state " << op_->last_state();
  restart_ground();
  ASSERT_TRUE(wait_event(*op_, "ground link lost before the tunnel: holding"));
  EXPECT_EQ(op_->last_state(), "AWAIT_OPERATOR") << "the vehicle holds while the link is down";
  // The vehicle re-pairs with the new ground's session: its operator's command is obeyed.
  ASSERT_TRUE(command_accepted(*op_, "confirm_entrance", 0.0)) << op_->last_state();
  ASSERT_TRUE(op_->wait_state("IN_TUNNEL", kToTunnelS)) << "last state " << op_->last_state();

  // Killed in the tunnel: the vehicle notices after the timeout, says so, finishes and hovers;
  // the ground started at once sees all of it (transient-local events) and the hover.
  restart_ground();
  ASSERT_TRUE(wait_event(*op_, "ground link lost in the tunnel: finishing the traversal"));
  expect_flight_ends_in_hover(*op_);
}

TEST_F(VehicleGroundTest, BadCommandsAreRefusedWhileTheFlightGoesOn) {
  start();
  Operator& op = *op_;
  // Confirm before the vehicle awaits the operator: the mission refuses it.
  ASSERT_TRUE(
      op.ws().wait_until([](const std::vector<json>& ms) { return has_type(ms, "state"); }, 30.0));
  if (op.last_state() != "AWAIT_OPERATOR") {
    const json a = op.command("confirm_entrance", 0);
    EXPECT_EQ(a.value("result", ""), "rejected") << a.dump();
    EXPECT_TRUE(contains(a, "reason", "only accepted in AWAIT_OPERATOR")) << a.dump();
  }
  // Refused by the ground before anything reaches DDS.
  EXPECT_EQ(op.send_expecting_error("{not json").value("code", ""), "malformed_json");
  EXPECT_EQ(op.send_expecting_error(
                  json{{"token", "wrong"}, {"kind", "hold"}, {"command_id", 900}}.dump())
                .value("code", ""),
            "bad_token");
  EXPECT_EQ(
      op.send_expecting_error(
            json{{"token", kTestToken}, {"kind", "self_destruct"}, {"command_id", 901}}.dump())
          .value("code", ""),
      "unknown_kind");
  EXPECT_EQ(op.send_expecting_error(std::string(200000, 'x')).value("code", ""), "too_large");
  EXPECT_EQ(op
                .send_expecting_error(json{
                    {"token", kTestToken},
                    {"kind", "set_speed"},
                    {"value", "fast"},
                    {"command_id", 902}}.dump())
                .value("code", ""),
            "bad_value");
  // Refused by the mission, relayed as acks with its reasons.
  json a = op.command("set_speed", 3.0);
  EXPECT_EQ(a.value("result", ""), "rejected") << a.dump();
  EXPECT_TRUE(contains(a, "reason", "outside the allowed range [0.1, 2.5]")) << a.dump();
  a = op.command("set_speed", 0.05);
  EXPECT_EQ(a.value("result", ""), "rejected") << a.dump();
  // The same browser command id twice: the second is refused by the ground, not re-sent.
  const json cmd = {{"token", kTestToken},
                    {"kind", "set_speed"},
                    {"value", kOperatorSpeedMps},
                    {"command_id", 4242}};
  op.ws().send_text(cmd.dump());
  EXPECT_EQ(op.send_expecting_error(cmd.dump()).value("code", ""), "duplicate_command_id");

  ASSERT_TRUE(op.wait_state("AWAIT_OPERATOR", kToAwaitS)) << "last state " << op.last_state();
  a = op.command("confirm_entrance", 0);
  EXPECT_EQ(a.value("result", ""), "accepted") << a.dump();
  ASSERT_TRUE(op.wait_state("IN_TUNNEL", kToTunnelS)) << "last state " << op.last_state();
  a = op.command("hold", 0);
  EXPECT_EQ(a.value("result", ""), "rejected") << a.dump();
  EXPECT_TRUE(contains(a, "reason", "unsafe")) << a.dump();
  a = op.command("confirm_entrance", 0);
  EXPECT_EQ(a.value("result", ""), "rejected") << a.dump();
  EXPECT_TRUE(ground_->process().running());
  expect_flight_ends_in_hover(op);
  // The first set_speed (id 4242) was accepted: the operator's speed, not the default, was flown.
  EXPECT_FALSE(find_last(op.ws().messages(), "ack", [](const json& m) {
                 return m.value("client_command_id", 0) == 4242 &&
                        m.value("result", "") == "accepted";
               }).is_null());
}

}  // namespace
}  // namespace tunnelfly::testing
