// Multi-process tests of the ground station over real DDS on localhost (CYCLONEDDS_URI =
// deploy/cyclonedds/loopback.xml): tunnelfly-ground against fake_vehicle_fixture (a scripted
// vehicle using the real VehicleLink and CommandGate), observed through a WebSocket client that
// mirrors the map as the dashboard does.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <random>
#include <thread>

#include "tests/integration/process_harness.h"
#include "tests/integration/ws_test_client.h"

namespace tunnelfly::testing {
namespace {

using nlohmann::json;

const std::string kToken = "0123456789abcdef0123456789abcdef";

// A domain and vehicle id of our own, so parallel tests on this machine never see each other.
struct Isolation {
  int domain = 0;
  std::string vehicle_id;
  Isolation() {
    std::mt19937_64 rng(static_cast<uint64_t>(getpid()) * 7919u + std::random_device{}());
    domain = 1 + static_cast<int>(rng() % 200);
    vehicle_id = "test" + std::to_string(getpid());
  }
};

std::map<std::string, std::string> dds_env() {
  const char* src = std::getenv("TUNNELFLY_SOURCE_DIR");
  return {{"CYCLONEDDS_URI",
           std::string("file://") + (src ? src : ".") + "/deploy/cyclonedds/loopback.xml"}};
}

bool has_type(const std::vector<json>& ms, const std::string& type) {
  for (const json& m : ms) {
    if (m.is_object() && m.value("type", "") == type) return true;
  }
  return false;
}

// The latest message of a type satisfying pred, or null.
json find_last(
    const std::vector<json>& ms, const std::string& type,
    const std::function<bool(const json&)>& pred = [](const json&) { return true; }) {
  for (auto it = ms.rbegin(); it != ms.rend(); ++it) {
    if (it->is_object() && it->value("type", "") == type && pred(*it)) return *it;
  }
  return nullptr;
}

class GroundStationTest : public ::testing::Test {
 protected:
  void start_vehicle(std::vector<std::string> extra) {
    std::vector<std::string> argv = {built_program("tests/integration/fake_vehicle_fixture"),
                                     "--vehicle-id", iso_.vehicle_id, "--domain",
                                     std::to_string(iso_.domain)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    vehicle_ = std::make_unique<ChildProcess>(argv, dds_env());
    ASSERT_TRUE(vehicle_->wait_for_line("ready", 10.0)) << vehicle_->output();
  }

  void start_ground() {
    port_ = free_local_port();
    const std::string token_file =
        built_program("tests/integration/test_token_" + std::to_string(getpid()));
    std::ofstream(token_file) << kToken << "\n";
    ground_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{built_program("ground/tunnelfly-ground"), "--http",
                                 "127.0.0.1:" + std::to_string(port_), "--vehicle-id",
                                 iso_.vehicle_id, "--domain", std::to_string(iso_.domain),
                                 "--token-file", token_file},
        dds_env());
    ASSERT_TRUE(ground_->wait_for_line("dashboard http://", 10.0)) << ground_->output();
  }

  std::string origin() const { return "http://127.0.0.1:" + std::to_string(port_); }

  std::unique_ptr<WsTestClient> connect() {
    auto c = std::make_unique<WsTestClient>(port_, kToken, origin());
    EXPECT_TRUE(c->connected()) << c->connect_error();
    return c;
  }

  // Sends a command and returns the ground's answer to it: an "error" or the vehicle's "ack".
  json command(WsTestClient& c, const std::string& kind, double value, double timeout_s = 5.0) {
    const uint64_t id = ++next_id_;
    c.send_text(
        json{{"token", kToken}, {"kind", kind}, {"value", value}, {"command_id", id}}.dump());
    json answer;
    c.wait_until(
        [&](const std::vector<json>& ms) {
          answer = find_last(ms, "ack", [&](const json& m) {
            return m.value("client_command_id", uint64_t{0}) == id &&
                   m.value("result", "") != "in_progress";
          });
          if (answer.is_null()) {
            answer = find_last(ms, "error", [&](const json& m) {
              return m.value("client_command_id", uint64_t{0}) == id;
            });
          }
          return !answer.is_null();
        },
        timeout_s);
    return answer;
  }

  // Waits for the next "error" message after `before` messages.
  json next_error(WsTestClient& c, std::size_t before) {
    json e;
    c.wait_until(
        [&](const std::vector<json>& ms) {
          for (std::size_t i = before; i < ms.size(); ++i) {
            if (ms[i].is_object() && ms[i].value("type", "") == "error") {
              e = ms[i];
              return true;
            }
          }
          return false;
        },
        5.0);
    return e;
  }

  void wait_state(WsTestClient& c, const std::string& state, double timeout_s) {
    ASSERT_TRUE(c.wait_until(
        [&](const std::vector<json>& ms) {
          const json s = find_last(ms, "state");
          return !s.is_null() && s.value("mission_state", "") == state;
        },
        timeout_s))
        << "mission state never became " << state;
  }

  Isolation iso_;
  int port_ = 0;
  uint64_t next_id_ = 0;
  std::unique_ptr<ChildProcess> vehicle_;
  std::unique_ptr<ChildProcess> ground_;
};

TEST_F(GroundStationTest, TelemetryAndTheWholeMapReachTheBrowser) {
  // 6 m of tunnel revealed in 12 updates of 0.5 m (full snapshots at 0.5, 2, 4, 6 m).
  start_vehicle({"--await-after", "1.0", "--map-period", "0.1"});
  start_ground();
  auto c = connect();
  ASSERT_TRUE(c->wait_map([](std::size_t, uint64_t seq) { return seq == 12; }, 15.0))
      << "map sequence " << c->map_sequence();
  const auto voxels = c->map_voxels();
  ASSERT_GT(voxels.size(), 5000u);
  for (const auto& v : voxels) {
    const double r = std::hypot(v[1] * 1e-3, v[2] * 1e-3 - 1.0);
    ASSERT_NEAR(r, 0.3, 0.05) << "voxel off the tube wall";
    ASSERT_GE(v[0], -40);  // within one 0.04 m voxel of the tunnel's ends
    ASSERT_LE(v[0], 6040);
  }
  ASSERT_TRUE(c->wait_until(
      [](const std::vector<json>& ms) {
        const json e = find_last(ms, "entrance");
        const json l = find_last(ms, "link");
        return has_type(ms, "state") && has_type(ms, "markers") && !e.is_null() &&
               e.value("confidence", 0.0) > 0.9 && !l.is_null() && l.value("vehicle_seen", false) &&
               l.value("rtt_ms", -1.0) >= 0.0 && l.value("map_seq", 0) == 12 &&
               has_type(ms, "trajectory");
      },
      10.0));
  const json link = find_last(c->messages(), "link");
  EXPECT_FALSE(link.value("lost", true));
  EXPECT_DOUBLE_EQ(link.value("speed_max_mps", 0.0), 2.0);
  EXPECT_EQ(link.value("map_voxels", std::size_t{0}), voxels.size());
  const json centre = find_last(c->messages(), "trajectory",
                                [](const json& m) { return m.value("kind", "") == "centre_line"; });
  ASSERT_FALSE(centre.is_null());
  EXPECT_EQ(centre["points"].size() % 3, 0u);
}

TEST_F(GroundStationTest, HandshakeNeedsTokenAndOwnOrigin) {
  start_vehicle({});
  start_ground();
  WsTestClient wrong_token(port_, "ffffffffffffffffffffffffffffffff", origin());
  EXPECT_FALSE(wrong_token.connected());
  WsTestClient wrong_origin(port_, kToken, "http://evil.example:8080");
  EXPECT_FALSE(wrong_origin.connected());
  WsTestClient right(port_, kToken, origin());
  EXPECT_TRUE(right.connected()) << right.connect_error();
}

TEST_F(GroundStationTest, BadCommandsAreRefusedWithReasons) {
  start_vehicle({"--await-after", "4.0"});
  start_ground();
  auto c = connect();
  wait_state(*c, "LOCALISE_ENTRANCE", 5.0);

  std::size_t n = c->messages().size();
  c->send_text("{not json");
  EXPECT_EQ(next_error(*c, n).value("code", ""), "malformed_json");

  n = c->messages().size();
  c->send_text(json{{"token", "wrong"}, {"kind", "hold"}, {"command_id", 900}}.dump());
  EXPECT_EQ(next_error(*c, n).value("code", ""), "bad_token");

  n = c->messages().size();
  c->send_text(json{{"token", kToken}, {"kind", "self_destruct"}, {"command_id", 901}}.dump());
  EXPECT_EQ(next_error(*c, n).value("code", ""), "unknown_kind");

  n = c->messages().size();
  c->send_text(std::string(200000, 'x'));
  EXPECT_EQ(next_error(*c, n).value("code", ""), "too_large");

  n = c->messages().size();
  c->send_text(
      json{{"token", kToken}, {"kind", "set_speed"}, {"value", "fast"}, {"command_id", 902}}
          .dump());
  EXPECT_EQ(next_error(*c, n).value("code", ""), "bad_value");

  // Refused by the vehicle's CommandGate, relayed as acks.
  json a = command(*c, "confirm_entrance", 0);
  EXPECT_EQ(a.value("result", ""), "rejected") << a.dump();
  EXPECT_NE(a.value("reason", "").find("AWAIT_OPERATOR"), std::string::npos) << a.dump();
  a = command(*c, "set_speed", 5.0);
  EXPECT_EQ(a.value("result", ""), "rejected") << a.dump();
  EXPECT_NE(a.value("reason", "").find("outside"), std::string::npos) << a.dump();
  a = command(*c, "resume", 0);
  EXPECT_EQ(a.value("result", ""), "rejected") << a.dump();

  // The connection still works after all that.
  a = command(*c, "set_speed", 1.2);
  EXPECT_EQ(a.value("result", ""), "accepted") << a.dump();
  EXPECT_TRUE(ground_->running());
}

TEST_F(GroundStationTest, OperatorFliesTheMission) {
  start_vehicle({"--await-after", "1.0"});
  start_ground();
  auto c = connect();
  wait_state(*c, "AWAIT_OPERATOR", 10.0);
  json a = command(*c, "set_speed", 1.5);
  EXPECT_EQ(a.value("result", ""), "accepted") << a.dump();
  a = command(*c, "confirm_entrance", 0);
  EXPECT_EQ(a.value("result", ""), "accepted") << a.dump();
  wait_state(*c, "IN_TUNNEL", 5.0);
  a = command(*c, "hold", 0);
  EXPECT_EQ(a.value("result", ""), "accepted") << a.dump();
  a = command(*c, "resume", 0);
  EXPECT_EQ(a.value("result", ""), "accepted") << a.dump();
  a = command(*c, "abort", 0);
  EXPECT_EQ(a.value("result", ""), "accepted") << a.dump();
  wait_state(*c, "ABORT", 5.0);
  a = command(*c, "set_speed", 1.0);
  EXPECT_EQ(a.value("result", ""), "rejected") << a.dump();

  // The same browser command id twice: the second is refused by the ground, not re-sent.
  const json cmd = {{"token", kToken}, {"kind", "hold"}, {"command_id", 4242}};
  c->send_text(cmd.dump());
  c->send_text(cmd.dump());
  ASSERT_TRUE(c->wait_until(
      [](const std::vector<json>& ms) {
        return !find_last(ms, "error", [](const json& m) {
                  return m.value("code", "") == "duplicate_command_id";
                }).is_null();
      },
      5.0));
  const json events = find_last(c->messages(), "event",
                                [](const json& m) { return m.value("to", "") == "APPROACH"; });
  EXPECT_FALSE(events.is_null());
}

TEST_F(GroundStationTest, CommandFloodIsRateLimited) {
  start_vehicle({});
  start_ground();
  auto c = connect();
  for (int i = 0; i < 30; ++i) {
    c->send_text(json{{"token", kToken}, {"kind", "hold"}, {"command_id", 5000 + i}}.dump());
  }
  ASSERT_TRUE(c->wait_until(
      [](const std::vector<json>& ms) {
        return !find_last(ms, "error", [](const json& m) {
                  return m.value("code", "") == "rate_limited";
                }).is_null();
      },
      5.0));
}

TEST_F(GroundStationTest, RestartedGroundGetsTheWholeMapBack) {
  // 40 m in 80 updates with one full snapshot: more than the map topic's 64-sample history, so
  // only the vehicle's replay (last full + every region since) can rebuild the map.
  start_vehicle({"--tunnel-length", "40", "--map-period", "0.05", "--full-every", "1000"});
  start_ground();
  {
    auto c = connect();
    ASSERT_TRUE(c->wait_map([](std::size_t, uint64_t seq) { return seq == 80; }, 30.0))
        << "map sequence " << c->map_sequence();
  }
  WsTestClient before(port_, kToken, origin());
  ASSERT_TRUE(
      before.wait_map([](std::size_t n, uint64_t seq) { return seq == 80 && n > 0; }, 10.0));
  const auto expected = before.map_voxels();
  ASSERT_GT(expected.size(), 30000u);

  ground_->kill();  // SIGKILL: no goodbye
  start_ground();
  auto after = connect();
  ASSERT_TRUE(after->wait_map(
      [&](std::size_t n, uint64_t seq) { return seq == 80 && n == expected.size(); }, 20.0))
      << "after restart: " << after->map_voxels().size() << " voxels, seq "
      << after->map_sequence();
  EXPECT_EQ(after->map_voxels(), expected);
}

}  // namespace
}  // namespace tunnelfly::testing
