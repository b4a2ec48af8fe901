#include "ground/station_core.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <optional>

#include "common/map_codec/map_encoder.h"
#include "ground/map_frame.h"

namespace tunnelfly::ground {
namespace {

using nlohmann::json;
const std::string kToken = "0123456789abcdef0123456789abcdef";

std::vector<json> texts(const std::vector<Outgoing>& out, int client = -2) {
  std::vector<json> v;
  for (const Outgoing& o : out) {
    if (!o.binary && (client == -2 || o.client_id == client)) v.push_back(json::parse(o.data));
  }
  return v;
}

std::vector<MapFrame> frames(const std::vector<Outgoing>& out) {
  std::vector<MapFrame> v;
  for (const Outgoing& o : out) {
    if (!o.binary) continue;
    std::string error;
    std::optional<MapFrame> f = decode_map_frame(o.data, &error);
    if (f) {
      v.push_back(std::move(*f));
    } else {
      ADD_FAILURE() << "the ground sent a frame its own decoder refuses: " << error;
    }
  }
  return v;
}

json first_of(const std::vector<json>& v, const std::string& type) {
  for (const json& j : v) {
    if (j.value("type", "") == type) return j;
  }
  return nullptr;
}

class StationCoreTest : public ::testing::Test {
 protected:
  StationCoreTest() : core_(config(), kToken, 0xabcdefull, 1000) {}
  static StationConfig config() {
    StationConfig c;
    c.vehicle_id = "tf1";
    return c;
  }
  std::string cmd(const std::string& kind, uint64_t id, double value = 0) {
    return json{{"token", kToken}, {"kind", kind}, {"value", value}, {"command_id", id}}.dump();
  }
  messages::HeartbeatSample vehicle_hb(uint64_t session, uint64_t seq) {
    messages::HeartbeatSample hb;
    hb.vehicle_id = "tf1";
    hb.session_id = session;
    hb.seq = seq;
    hb.speed_min_mps = 0.5;
    hb.speed_max_mps = 2.0;
    return hb;
  }
  StationCore core_;
};

TEST_F(StationCoreTest, CommandGoesOutWithAGroundIdAndItsAckComesBack) {
  core_.on_client_open(3);
  core_.take_outgoing();
  const auto sample = core_.on_client_text(3, cmd("set_speed", 17, 1.3), 10.0);
  ASSERT_TRUE(sample);
  EXPECT_EQ(sample->vehicle_id, "tf1");
  EXPECT_EQ(sample->command.command_id, 1000u);
  EXPECT_EQ(sample->command.kind, CommandKind::kSetSpeed);
  EXPECT_DOUBLE_EQ(sample->command.value, 1.3);
  EXPECT_NE(sample->command.issuer.find("client 3"), std::string::npos);
  core_.take_outgoing();

  core_.on_ack({"tf1", 10.1, {1000, CommandResult::kAccepted, "speed set"}}, 10.2);
  const json ack = first_of(texts(core_.take_outgoing()), "ack");
  ASSERT_FALSE(ack.is_null());
  EXPECT_EQ(ack["client_command_id"], 17);
  EXPECT_EQ(ack["client_id"], 3);
  EXPECT_EQ(ack["result"], "accepted");
  EXPECT_EQ(ack["reason"], "speed set");
  EXPECT_NEAR(ack["latency_ms"].get<double>(), 200.0, 1e-6);

  // Acks for commands this station did not send are not relayed.
  core_.on_ack({"tf1", 10.1, {999, CommandResult::kAccepted, "x"}}, 10.2);
  EXPECT_TRUE(first_of(texts(core_.take_outgoing()), "ack").is_null());
}

// GIVEN a command that passed every check WHEN it has not been written to DDS yet THEN the browser
// has been told nothing; after the write it hears "sent", and after a failed write an error with
// the reason at once (not a timeout 3 s later), and no ack is awaited for it.
TEST_F(StationCoreTest, TheBrowserHearsSentOnlyAfterTheWriteAndAFailedWriteAtOnce) {
  core_.on_client_open(3);
  core_.take_outgoing();
  const auto sample = core_.on_client_text(3, cmd("hold", 21), 10.0);
  ASSERT_TRUE(sample);
  EXPECT_TRUE(texts(core_.take_outgoing()).empty());
  core_.on_command_published(*sample, "");
  const json sent = first_of(texts(core_.take_outgoing(), 3), "sent");
  ASSERT_FALSE(sent.is_null());
  EXPECT_EQ(sent["client_command_id"], 21);
  EXPECT_EQ(sent["command_id"], 1000);
  EXPECT_EQ(sent["kind"], "hold");

  const auto failed = core_.on_client_text(3, cmd("abort", 22), 10.5);
  ASSERT_TRUE(failed);
  core_.on_command_published(*failed, "DDS_RETCODE_TIMEOUT");
  const std::vector<json> out = texts(core_.take_outgoing(), 3);
  EXPECT_TRUE(first_of(out, "sent").is_null());
  const json error = first_of(out, "error");
  ASSERT_FALSE(error.is_null());
  EXPECT_EQ(error["code"], "send_failed");
  EXPECT_EQ(error["client_command_id"], 22);
  EXPECT_NE(error["message"].get<std::string>().find("DDS_RETCODE_TIMEOUT"), std::string::npos);
  core_.tick(20.0);  // the failed command is not pending: no timeout ack for it
  for (const json& j : texts(core_.take_outgoing(), 3)) {
    EXPECT_FALSE(j.value("type", "") == "ack" && j.value("client_command_id", 0) == 22) << j;
  }
  EXPECT_TRUE(core_.on_client_text(3, cmd("abort", 22), 21.0));  // nothing went out: retry
}

TEST_F(StationCoreTest, UnansweredCommandTimesOut) {
  core_.on_client_open(1);
  ASSERT_TRUE(core_.on_client_text(1, cmd("hold", 5), 0.0));
  core_.take_outgoing();
  core_.tick(2.9);
  EXPECT_TRUE(first_of(texts(core_.take_outgoing()), "ack").is_null());
  core_.tick(3.1);
  const json ack = first_of(texts(core_.take_outgoing()), "ack");
  ASSERT_FALSE(ack.is_null());
  EXPECT_EQ(ack["result"], "timeout");
}

TEST_F(StationCoreTest, RefusalsGoOnlyToTheSender) {
  core_.on_client_open(1);
  core_.on_client_open(2);
  core_.take_outgoing();
  EXPECT_FALSE(core_.on_client_text(1, "{oops", 0.0));
  const auto out = core_.take_outgoing();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].client_id, 1);
  EXPECT_EQ(json::parse(out[0].data)["code"], "malformed_json");
  ASSERT_TRUE(core_.on_client_text(2, cmd("hold", 9), 0.0));
  EXPECT_FALSE(core_.on_client_text(2, cmd("hold", 9), 0.1));
  EXPECT_EQ(first_of(texts(core_.take_outgoing(), 2), "error")["code"], "duplicate_command_id");
}

TEST_F(StationCoreTest, StateIsPushedAtABoundedRate) {
  messages::StateSample s;
  s.mission_state = MissionState::kInTunnel;
  s.v_world = Vec3(1.0, 0.0, 0.0);
  auto states_in = [](const std::vector<Outgoing>& out) {
    const auto t = texts(out);
    return std::count_if(t.begin(), t.end(), [](const json& j) { return j["type"] == "state"; });
  };
  // A burst of two goes out at once, then the 20 Hz budget holds the rest back.
  core_.on_state("tf1", s, 0.000);
  core_.on_state("tf1", s, 0.001);
  EXPECT_EQ(states_in(core_.take_outgoing()), 2);
  s.speed_setpoint_mps = 1.5;
  core_.on_state("tf1", s, 0.002);
  core_.tick(0.020);
  EXPECT_EQ(states_in(core_.take_outgoing()), 0);
  core_.tick(0.055);  // one token back after 50 ms: the newest state
  const auto out = texts(core_.take_outgoing());
  const json state = first_of(out, "state");
  ASSERT_FALSE(state.is_null());
  EXPECT_EQ(state["mission_state"], "IN_TUNNEL");
  EXPECT_DOUBLE_EQ(state["speed_mps"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(state["speed_setpoint_mps"].get<double>(), 1.5);
  // 100 Hz input for one second comes out near 20 Hz (plus the burst).
  int pushed = 0;
  for (int i = 1; i <= 100; ++i) {
    core_.on_state("tf1", s, 0.055 + 0.01 * i);
    pushed += static_cast<int>(states_in(core_.take_outgoing()));
  }
  EXPECT_GE(pushed, 19);
  EXPECT_LE(pushed, 22);
  core_.on_state("other", s, 2.0);  // another vehicle: remembered, not shown
  EXPECT_EQ(states_in(core_.take_outgoing()), 0);
}

TEST_F(StationCoreTest, LateralErrorIsTheDistanceToTheCentreLine) {
  core_.on_trajectory(
      "tf1", {1, messages::TrajectoryKind::kCentreLine, 0.0, {Vec3(0, 0, 1), Vec3(6, 0, 1)}});
  messages::StateSample s;
  s.p_world_body = Vec3(2.0, 0.05, 1.0);
  core_.on_state("tf1", s, 1.0);
  const json state = first_of(texts(core_.take_outgoing()), "state");
  EXPECT_NEAR(state["lateral_error_m"].get<double>(), 0.05, 1e-12);
}

TEST_F(StationCoreTest, MapUpdatesBecomeDeltaFramesAndNewcomersGetTheWholeMap) {
  octomap::OcTree tree(0.1);
  map_codec::MapEncoder encoder;
  tree.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);
  core_.on_map("tf1", {0.0, encoder.encode_full(tree)}, 0.0);
  core_.tick(0.0);
  auto f = frames(core_.take_outgoing());
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].added.size(), 1u);

  tree.updateNode(octomap::point3d(0.35f, 0.05f, 0.05f), true);
  const octomap::OcTreeKey k = tree.coordToKey(0.35, 0.05, 0.05);
  core_.on_map("tf1",
               {0.1, encoder.encode_region(
                         tree, {Eigen::Vector3i(k[0] - 32768, k[1] - 32768, k[2] - 32768)})},
               1.0);
  core_.tick(1.0);
  f = frames(core_.take_outgoing());
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].kind, MapFrameKind::kDelta);
  ASSERT_EQ(f[0].added.size(), 1u);
  EXPECT_NEAR(cell_centre(f[0].added[0], f[0].voxel_size_m)[0], 0.35, 1e-6);
  EXPECT_EQ(core_.map_voxel_count(), 2u);
  EXPECT_EQ(core_.map_sequence(), 2u);

  core_.on_client_open(4);
  f = frames(core_.take_outgoing());
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].kind, MapFrameKind::kFull);
  EXPECT_EQ(f[0].added.size(), 2u);
}

TEST_F(StationCoreTest, BrokenChainAsksForAFullMapAndTakesTheReplay) {
  octomap::OcTree tree(0.1);
  map_codec::MapEncoder encoder;
  tree.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);
  const map_codec::MapUpdate full1 = encoder.encode_full(tree);
  const map_codec::MapUpdate region2 = encoder.encode_region(tree, {});
  const map_codec::MapUpdate region3 = encoder.encode_region(tree, {});
  core_.on_map("tf1", {0, full1}, 0.0);
  core_.on_map("tf1", {0, region3}, 0.1);  // region 2 lost
  auto hb = core_.heartbeat_due(0.2);
  ASSERT_TRUE(hb);
  EXPECT_TRUE(hb->map_need_full);
  // The vehicle replays: last full (sequence 1, older than 3) then the regions since.
  core_.on_map("tf1", {0, full1}, 0.3);
  core_.on_map("tf1", {0, region2}, 0.3);
  core_.on_map("tf1", {0, region3}, 0.3);
  hb = core_.heartbeat_due(1.3);
  ASSERT_TRUE(hb);
  EXPECT_FALSE(hb->map_need_full);
  EXPECT_EQ(hb->map_seq, 3u);
}

TEST_F(StationCoreTest, VehicleRestartClearsTheMapAndLinkTracksHeartbeats) {
  EXPECT_TRUE(core_.link_lost(0.0));
  octomap::OcTree tree(0.1);
  map_codec::MapEncoder encoder;
  tree.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);
  core_.on_vehicle_heartbeat(vehicle_hb(1, 1), 0.0);
  core_.on_map("tf1", {0, encoder.encode_full(tree)}, 0.0);
  core_.tick(0.0);
  core_.take_outgoing();
  ASSERT_EQ(core_.map_voxel_count(), 1u);
  EXPECT_FALSE(core_.link_lost(4.9));
  EXPECT_TRUE(core_.link_lost(5.1));

  core_.on_vehicle_heartbeat(vehicle_hb(2, 1), 6.0);  // new session
  EXPECT_EQ(core_.map_voxel_count(), 0u);
  const auto f = frames(core_.take_outgoing());
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].kind, MapFrameKind::kFull);
  EXPECT_TRUE(f[0].added.empty());
}

TEST_F(StationCoreTest, RoundTripTimeFromTheEchoedHeartbeat) {
  const auto hb = core_.heartbeat_due(100.0);
  ASSERT_TRUE(hb);
  EXPECT_EQ(hb->session_id, 0xabcdefull);
  EXPECT_FALSE(core_.heartbeat_due(100.5));  // 1 Hz
  messages::HeartbeatSample echo = vehicle_hb(1, 1);
  echo.echo_seq = hb->seq;
  echo.echo_t_s = 100.0;
  echo.echo_hold_s = 0.004;
  core_.on_vehicle_heartbeat(echo, 100.010);
  core_.tick(100.010);
  const json link = first_of(texts(core_.take_outgoing()), "link");
  ASSERT_FALSE(link.is_null());
  EXPECT_NEAR(link["rtt_ms"].get<double>(), 6.0, 1e-6);
  EXPECT_EQ(link["speed_max_mps"], 2.0);
  EXPECT_FALSE(link["lost"].get<bool>());
}

}  // namespace
}  // namespace tunnelfly::ground
