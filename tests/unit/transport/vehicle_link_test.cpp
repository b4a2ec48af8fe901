// VehicleLink over real DDS in one process (loopback profile, a domain of its own): the "ground"
// end is built from the same wire helpers the ground station uses.
#include "vehicle/transport/vehicle_link.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <thread>

#include "common/messages/wire.h"
#include "common/params/param_set.h"
#include "tunnelfly_msgs.h"

namespace tunnelfly::transport {
namespace {

using messages::Topic;

int test_domain() { return 1 + static_cast<int>((getpid() * 31u + 7u) % 200u); }

bool eventually(const std::function<bool()>& pred, double timeout_s = 5.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

class VehicleLinkTest : public ::testing::Test {
 protected:
  VehicleLinkTest()
      : ground_(static_cast<uint32_t>(test_domain()), messages::DdsIdentity::kGround) {
    config_.vehicle_id = "unit" + std::to_string(getpid());
    config_.domain_id = test_domain();
  }
  messages::Participant ground_;
  VehicleLinkConfig config_;
};

TEST_F(VehicleLinkTest, StateArrivesKeyedByVehicleId) {
  const dds_entity_t reader = ground_.create_reader(Topic::kState);
  VehicleLink link(config_);
  StateSample s;
  s.t_s = 12.5;
  s.p_world_body = Vec3(1, 2, 3);
  s.mission_state = MissionState::kInTunnel;
  s.estimator_health = "ok";
  std::vector<messages::Keyed<StateSample>> got;
  ASSERT_TRUE(eventually([&] {
    link.publish_state(s);
    got = messages::take_states(reader);
    return !got.empty();
  }));
  EXPECT_EQ(got[0].vehicle_id, config_.vehicle_id);
  EXPECT_DOUBLE_EQ(got[0].sample.t_s, 12.5);
  EXPECT_EQ(got[0].sample.p_world_body, Vec3(1, 2, 3));
  EXPECT_EQ(got[0].sample.mission_state, MissionState::kInTunnel);
  EXPECT_EQ(got[0].sample.estimator_health, "ok");
  EXPECT_EQ(link.stats().write_failures, 0u);
}

// The VIO's evidence crosses the link as sent; a reprojection error that is not a finite,
// non-negative number (a corrupt or hostile writer) arrives as "not measured" (-1), never as NaN.
TEST_F(VehicleLinkTest, EstimatorEvidenceArrivesAndNonsenseBecomesNotMeasured) {
  const dds_entity_t reader = ground_.create_reader(Topic::kState);
  VehicleLink link(config_);
  auto round_trip = [&](int observations, double rms_px) {
    StateSample s;
    s.estimator_health = "degraded: 9 landmark observations (fewer than 12)";
    s.landmark_observations = observations;
    s.reprojection_rms_px = rms_px;
    std::vector<messages::Keyed<StateSample>> got;
    EXPECT_TRUE(eventually([&] {
      link.publish_state(s);
      got = messages::take_states(reader);
      return !got.empty();
    }));
    return got.empty() ? StateSample{} : got.back().sample;
  };
  const StateSample ok = round_trip(9, 0.75);
  EXPECT_EQ(ok.landmark_observations, 9);
  EXPECT_DOUBLE_EQ(ok.reprojection_rms_px, 0.75);
  EXPECT_EQ(ok.estimator_health, "degraded: 9 landmark observations (fewer than 12)");
  const StateSample bad = round_trip(-7, std::nan(""));
  EXPECT_EQ(bad.landmark_observations, -1);
  EXPECT_DOUBLE_EQ(bad.reprojection_rms_px, -1.0);
  EXPECT_DOUBLE_EQ(round_trip(5, -3.0).reprojection_rms_px, -1.0);
  EXPECT_DOUBLE_EQ(round_trip(5, std::numeric_limits<double>::infinity()).reprojection_rms_px,
                   -1.0);
}

// The link passes a repeated command id through: the mission owns the duplicate policy (it re-acks
// with the first answer), so a ground that resends after a lost ack still gets its ack.
TEST_F(VehicleLinkTest, CommandsAreFilteredByVehicleSessionAndKind) {
  constexpr uint64_t kSession = 0x1234, kOtherGround = 0x9999;
  const dds_entity_t writer = ground_.create_writer(Topic::kCommand);
  const dds_entity_t hb_writer = ground_.create_writer(Topic::kGroundHeartbeat);
  const dds_entity_t acks = ground_.create_reader(Topic::kAck);
  VehicleLink link(config_);
  ASSERT_TRUE(eventually([&] {
    dds_publication_matched_status_t st;
    dds_get_publication_matched_status(writer, &st);
    return st.current_count > 0;
  }));
  // The ground's heartbeat pairs the vehicle with its session.
  messages::HeartbeatSample hb;
  hb.vehicle_id = config_.vehicle_id;
  hb.session_id = kSession;
  hb.seq = 1;
  ASSERT_EQ(messages::write_heartbeat(hb_writer, hb), DDS_RETCODE_OK);
  ASSERT_TRUE(eventually([&] {
    link.heartbeat(0.0);
    return link.stats().ground_sessions == 1;
  }));
  auto send = [&](const std::string& vid, uint64_t id, uint8_t kind, uint64_t session) {
    tunnelfly_msg_OperatorCommand m{};
    m.vehicle_id = const_cast<char*>(vid.c_str());
    m.command_id = id;
    m.kind = kind;
    m.value = 1.0;
    m.issuer = const_cast<char*>("test");
    m.session_id = session;
    ASSERT_EQ(dds_write(writer, &m), DDS_RETCODE_OK);
  };
  send(config_.vehicle_id, 1, static_cast<uint8_t>(CommandKind::kHold), kSession);
  send(config_.vehicle_id, 1, static_cast<uint8_t>(CommandKind::kHold), kSession);
  send("someone_else", 2, static_cast<uint8_t>(CommandKind::kAbort), kSession);
  send(config_.vehicle_id, 3, 99, kSession);
  send(config_.vehicle_id, 4, static_cast<uint8_t>(CommandKind::kAbort), kOtherGround);
  std::vector<OperatorCommand> got;
  ASSERT_TRUE(eventually([&] {
    for (auto& c : link.poll_commands()) got.push_back(c);
    return link.stats().invalid_commands == 1 && link.stats().refused_commands == 1 &&
           got.size() == 2;
  }));
  ASSERT_EQ(got.size(), 2u);
  for (const OperatorCommand& c : got) {
    EXPECT_EQ(c.command_id, 1u);
    EXPECT_EQ(c.kind, CommandKind::kHold);
  }
  EXPECT_EQ(link.stats().commands_received, 4u);  // not the one for someone_else
  std::vector<messages::AckSample> a;
  ASSERT_TRUE(eventually([&] {
    for (auto& x : messages::take_acks(acks)) a.push_back(x);
    return a.size() >= 2;
  }));
  EXPECT_EQ(a[0].ack.command_id, 3u);
  EXPECT_EQ(a[0].ack.result, CommandResult::kRejected);
  EXPECT_EQ(a[0].ack.reason, "unknown command kind 99");
  EXPECT_EQ(a[1].ack.command_id, 4u);
  EXPECT_EQ(a[1].ack.result, CommandResult::kRejected);
  EXPECT_NE(a[1].ack.reason.find("paired with session 0000000000001234"), std::string::npos)
      << a[1].ack.reason;
  // The refusal is an event for the operator, once.
  const std::vector<LinkEvent> events = link.take_events();
  bool reported = false;
  for (const LinkEvent& e : events)
    reported |= e.warning && e.text.find("9999") != std::string::npos;
  EXPECT_TRUE(reported);
}

TEST_F(VehicleLinkTest, GroundHeartbeatsDriveLinkLossAndMapReplay) {
  const dds_entity_t hb_writer = ground_.create_writer(Topic::kGroundHeartbeat);
  const dds_entity_t hb_reader = ground_.create_reader(Topic::kVehicleHeartbeat);
  VehicleLink link(config_);
  EXPECT_TRUE(link.link_lost(0.0));
  EXPECT_FALSE(link.full_snapshot_wanted());

  auto update = [](uint64_t seq, bool full) {
    map_codec::MapUpdate u;
    u.sequence = seq;
    u.full = full;
    u.resolution_m = 0.04;
    u.zstd_bytes.assign(100 + seq, static_cast<uint8_t>(seq));
    return u;
  };
  ASSERT_TRUE(link.publish_map(update(1, true), 0.0));
  ASSERT_TRUE(link.publish_map(update(2, false), 0.1));
  ASSERT_TRUE(link.publish_map(update(3, false), 0.2));

  // A ground joins late: its map reader first gets the transient-local history...
  const dds_entity_t map_reader = ground_.create_reader(Topic::kMap);
  std::vector<uint64_t> seqs;
  auto collect = [&] {
    for (auto& m : messages::take_maps(map_reader)) seqs.push_back(m.sample.update.sequence);
  };
  ASSERT_TRUE(eventually([&] {
    collect();
    return seqs.size() >= 3;
  }));
  EXPECT_EQ(seqs, (std::vector<uint64_t>{1, 2, 3}));

  // ...then its first heartbeat (a new session) makes the vehicle replay full + regions again.
  seqs.clear();
  messages::HeartbeatSample hb;
  hb.vehicle_id = config_.vehicle_id;
  hb.session_id = 777;
  hb.seq = 1;
  hb.t_s = 50.0;
  double now = 10.0;
  ASSERT_TRUE(eventually([&] {
    messages::write_heartbeat(hb_writer, hb);
    link.heartbeat(now);
    now += 0.01;
    collect();
    return seqs.size() >= 3;
  }));
  EXPECT_EQ(seqs, (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_EQ(link.stats().map_replays, 1u);
  EXPECT_EQ(link.stats().ground_sessions, 1u);
  EXPECT_FALSE(link.link_lost(now));
  EXPECT_TRUE(link.link_lost(now + 5.1));

  // The vehicle echoes the ground heartbeat for the round-trip time.
  std::vector<messages::HeartbeatSample> echoes;
  ASSERT_TRUE(eventually([&] {
    link.heartbeat(now);
    for (auto& e : messages::take_heartbeats(hb_reader)) echoes.push_back(e);
    return !echoes.empty() && echoes.back().echo_seq == 1;
  }));
  EXPECT_DOUBLE_EQ(echoes.back().echo_t_s, 50.0);
  EXPECT_DOUBLE_EQ(echoes.back().speed_max_mps, config_.speed_max_mps);

  // A second ground's heartbeats do not keep the link alive (only the paired ground's do), but
  // it may watch: the map is replayed to it.
  hb.session_id = 888;
  const double t_paired = now;
  ASSERT_TRUE(eventually([&] {
    messages::write_heartbeat(hb_writer, hb);
    now += 0.01;
    link.heartbeat(now);
    return link.stats().foreign_heartbeats >= 1 && link.stats().map_replays == 2;
  }));
  EXPECT_TRUE(link.link_lost(t_paired + 5.1));
  EXPECT_EQ(link.stats().ground_sessions, 2u);
}

TEST(VehicleLinkConfigTest, BadConfigurationIsRefused) {
  VehicleLinkConfig no_id;
  no_id.vehicle_id.clear();
  EXPECT_THROW(VehicleLink{no_id}, std::invalid_argument);
  VehicleLinkConfig short_timeout;
  short_timeout.link_loss_timeout_s = 0.5;
  EXPECT_THROW(VehicleLink{short_timeout}, std::invalid_argument);
}

// The advertised speed range is the mission's (the app copies mission.speed.min/max into the
// config), so it is not a transport parameter of its own.
TEST(VehicleLinkConfigTest, SpeedRangeIsNotAParameter) {
  ParamSet params;
  VehicleLinkConfig c;
  declare_params(params, c);
  EXPECT_DOUBLE_EQ(params.get("transport.link.heartbeat_period_s"), 1.0);
  EXPECT_THROW(params.get("transport.link.speed_max_mps"), std::invalid_argument);
  EXPECT_THROW(params.get("transport.link.speed_min_mps"), std::invalid_argument);
}

}  // namespace
}  // namespace tunnelfly::transport
