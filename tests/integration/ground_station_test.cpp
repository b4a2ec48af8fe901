// Ground-only multi-process tests over real DDS on localhost: tunnelfly-ground against
// fake_vehicle_fixture (TEST FIXTURE: a scripted vehicle on the real VehicleLink), observed through
// the WebSocket client that mirrors the map as the dashboard does. They cover what a real flight
// cannot show quickly or exactly: a known map geometry mirrored voxel for voxel, the vehicle's
// map replay beyond the DDS history depth (80 updates > 64), the handshake checks and the command
// rate limit. The operator path with the real vehicle is in vehicle_ground_test.cpp.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "tests/integration/ground_test_support.h"
#include "tests/integration/raw_socket.h"
#include "tests/integration/ws_frame.h"

namespace tunnelfly::testing {
namespace {

using nlohmann::json;

double wall_s() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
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
    ground_ = std::make_unique<GroundProcess>(iso_);
    ASSERT_TRUE(ground_->started()) << ground_->process().output();
    port_ = ground_->port();
  }

  std::string origin() const { return ground_->origin(); }

  std::unique_ptr<WsTestClient> connect() {
    auto c = std::make_unique<WsTestClient>(port_, kTestToken, origin());
    EXPECT_TRUE(c->connected()) << c->connect_error();
    return c;
  }

  Isolation iso_;
  int port_ = 0;
  std::unique_ptr<ChildProcess> vehicle_;
  std::unique_ptr<GroundProcess> ground_;
};

TEST_F(GroundStationTest, TelemetryAndTheWholeMapReachTheBrowser) {
  // 6 m of tunnel revealed in 12 updates of 0.5 m (full snapshots at 0.5, 2, 4, 6 m).
  start_vehicle({"--await-after", "1.0", "--map-period", "0.1"});
  start_ground();
  auto c = connect();
  ASSERT_TRUE(c->wait_map([](std::size_t, uint64_t seq) { return seq == 12; }, 15.0))
      << "map sequence " << c->map_sequence();
  const auto voxels = c->map_voxels();
  std::string frame_error;
  EXPECT_EQ(c->bad_map_frames(&frame_error), 0u) << frame_error;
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
  EXPECT_DOUBLE_EQ(link.value("speed_max_mps", 0.0), 2.5);  // VehicleLinkConfig default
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
  WsTestClient wrong_origin(port_, kTestToken, "http://evil.example:8080");
  EXPECT_FALSE(wrong_origin.connected());
  WsTestClient right(port_, kTestToken, origin());
  EXPECT_TRUE(right.connected()) << right.connect_error();
}

TEST_F(GroundStationTest, CommandFloodIsRateLimited) {
  start_vehicle({});
  start_ground();
  auto c = connect();
  for (int i = 0; i < 30; ++i) {
    c->send_text(json{{"token", kTestToken}, {"kind", "hold"}, {"command_id", 5000 + i}}.dump());
  }
  ASSERT_TRUE(c->wait_until(
      [](const std::vector<json>& ms) {
        return !find_last(ms, "error", [](const json& m) {
                  return m.value("code", "") == "rate_limited";
                }).is_null();
      },
      5.0));
}

TEST_F(GroundStationTest, BrowserThatStopsReadingDoesNotStopTheGround) {
  // 400 m of tunnel in 100 updates, complete before the measurement (no decoding load then). Its
  // full map is ~20 kB as TFM3 frames (it was 4.5 MB as TFM2), far less than a non-reading
  // peer's socket buffers take (~3 MB on loopback), so the stuck peer makes its own backlog: 4 MB
  // of pings, whose pongs the ground owes it and cannot deliver, so its writes to it stick.
  start_vehicle({"--tunnel-length", "400", "--reveal-step", "4", "--map-period", "0.02",
                 "--full-every", "1000"});
  start_ground();
  ASSERT_TRUE(vehicle_->wait_for_line("ground link up", 10.0)) << vehicle_->output();
  Operator op(port_);
  ASSERT_TRUE(op.connected());
  ASSERT_TRUE(op.ws().wait_map([](std::size_t, uint64_t seq) { return seq >= 100; }, 30.0))
      << "map sequence " << op.ws().map_sequence();
  RawSocket slow(port_, 4096);
  ASSERT_TRUE(slow.websocket_handshake(port_, kTestToken));
  std::string pings;
  for (int i = 0; i < 32000; ++i) pings += ws_frame(0x89, std::string(125, 'p'));
  ASSERT_TRUE(slow.send_all(pings));
  const double t0 = wall_s();

  // 7 s: longer than the vehicle's 5 s link-loss timeout, so a stalled ground would show.
  double worst_ack_s = 0.0;
  for (int i = 0; i < 14; ++i) {
    const double sent = wall_s();
    const json answer = op.command("set_speed", 1.0, 3.0);
    worst_ack_s = std::max(worst_ack_s, answer.is_null() ? 1e9 : wall_s() - sent);
    EXPECT_EQ(answer.is_null() ? "(none)" : answer.value("result", ""), "accepted")
        << answer.dump();
    const double rest_s = 0.5 - (wall_s() - sent);
    if (rest_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(rest_s));
  }
  const double t1 = wall_s();
  std::size_t states = 0;
  for (const json& m : op.ws().messages()) {
    const double t = m.is_object() ? m.value("_rx_wall_s", 0.0) : 0.0;
    states += m.is_object() && m.value("type", "") == "state" && t >= t0 && t < t1;
  }
  const double rate_hz = states / (t1 - t0);
  std::printf(
      "[measure] real ground, stuck browser: operator %.1f Hz state, worst ack %.0f ms "
      "over %.1f s; operator map %zu frame bytes\n",
      rate_hz, 1e3 * worst_ack_s, t1 - t0, op.ws().map_bytes());
  EXPECT_GE(rate_hz, 15.0 / timing_scale());
  EXPECT_LT(worst_ack_s, 1.0 * timing_scale());
  EXPECT_EQ(vehicle_->output().find("ground link lost"), std::string::npos) << vehicle_->output();
  EXPECT_TRUE(slow.wait_closed(10.0)) << "the stuck browser was not dropped";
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
  WsTestClient before(port_, kTestToken, origin());
  ASSERT_TRUE(
      before.wait_map([](std::size_t n, uint64_t seq) { return seq == 80 && n > 0; }, 10.0));
  const auto expected = before.map_voxels();
  ASSERT_GT(expected.size(), 30000u);

  ground_->process().kill();  // SIGKILL: no goodbye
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
