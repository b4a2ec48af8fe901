#include "vehicle/transport/vehicle_link.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <unordered_set>
#include <utility>

#include "common/messages/wire.h"
#include "common/params/param_set.h"
#include "vehicle/transport/ground_pairing.h"

namespace tunnelfly::transport {

using messages::Topic;

void declare_params(ParamSet& params, VehicleLinkConfig& config) {
  params.add_int(&config.domain_id, {"transport.link.domain_id", 0, 230, "1",
                                     "DDS domain id shared with the ground station", true});
  params.add(&config.heartbeat_period_s, {"transport.link.heartbeat_period_s", 0.1, 10.0, "s",
                                          "Vehicle heartbeat period; MAVLink convention is 1 Hz"});
  params.add(&config.link_loss_timeout_s,
             {"transport.link.link_loss_timeout_s", 1.0, 60.0, "s",
              "Ground heartbeat age after which the link counts as lost (MAVLink: 4-5 missed "
              "1 Hz heartbeats)"});
  params.add(&config.map_cache_max_bytes,
             {"transport.link.map_cache_max_bytes", 1e5, 1e9, "B",
              "Region updates kept since the last full snapshot for replay to a new ground; past "
              "this the app is asked for a fresh full snapshot"});
}

struct VehicleLink::Impl {
  explicit Impl(const VehicleLinkConfig& c)
      : config(c),
        participant(c.domain_id, messages::DdsIdentity::kVehicle),
        pairing(c.link_loss_timeout_s) {
    for (Topic t : {Topic::kState, Topic::kMap, Topic::kTrajectory, Topic::kMarkers,
                    Topic::kEntrance, Topic::kEvent, Topic::kAck, Topic::kVehicleHeartbeat}) {
      writers[static_cast<int>(t)] = participant.create_writer(t);
    }
    command_reader = participant.create_reader(Topic::kCommand);
    ground_heartbeat_reader = participant.create_reader(Topic::kGroundHeartbeat);
    std::random_device rd;
    session_id = (static_cast<uint64_t>(rd()) << 32) | rd();
  }

  dds_entity_t writer(Topic t) const { return writers[static_cast<int>(t)]; }

  bool check(dds_return_t rc, Topic t) {
    if (rc == DDS_RETCODE_OK) {
      ++stats.writes_ok;
      return true;
    }
    ++stats.write_failures;
    stats.last_write_error =
        std::string(messages::topic_qos(t).name) + ": " + messages::retcode_text(rc);
    return false;
  }

  bool write_map(const MapSample& m) {
    return check(messages::write_map(writer(Topic::kMap), config.vehicle_id, m), Topic::kMap);
  }

  // A replay asked for is remembered until it can start: at most one per heartbeat period, none
  // while one runs, and only with a full snapshot to start from (regions alone cannot rebuild a
  // map: full_snapshot_wanted() asks for one). A request inside the period is deferred, not lost,
  // so a second ground that appears right after the first still gets its map.
  void request_replay() { replay_wanted = true; }
  void start_replay_if_due(double now_s) {
    if (!replay_wanted || replay_next >= 0 || !have_full) return;
    if (now_s - last_replay_request_s < config.heartbeat_period_s) return;
    replay_wanted = false;
    last_replay_request_s = now_s;
    replay_next = 0;
  }

  // Republishes the last full snapshot and every region update since, from replay_next on; a
  // failed write leaves replay_next there so the next heartbeat() continues.
  void continue_replay() {
    if (replay_next < 0) return;
    if (replay_next == 0 && have_full) {
      if (!write_map(last_full)) return;
    }
    for (std::size_t i = static_cast<std::size_t>(std::max(replay_next - 1, 0));
         i < regions_since_full.size(); ++i) {
      if (!write_map(regions_since_full[i])) {
        replay_next = static_cast<int>(i) + 1;
        return;
      }
    }
    replay_next = -1;
    ++stats.map_replays;
  }

  void read_ground_heartbeats(double now_s) {
    for (const messages::HeartbeatSample& hb : messages::take_heartbeats(ground_heartbeat_reader)) {
      if (hb.vehicle_id != config.vehicle_id) continue;
      const PairingVerdict v = pairing.on_heartbeat(hb.session_id, now_s);
      note(v);
      // Telemetry is for every authorised ground (a second one may watch): a new session, or one
      // whose map chain broke, gets the whole map again, rate-limited (start_replay_if_due). Only
      // the paired ground keeps the link alive and is echoed.
      constexpr std::size_t kMaxSessions = 256;  // bounds memory against made-up session ids
      const bool new_session = known_ground_sessions.size() < kMaxSessions &&
                               known_ground_sessions.insert(hb.session_id).second;
      if (new_session) ++stats.ground_sessions;
      if (new_session || hb.map_need_full) request_replay();
      if (!v.accept) {
        ++stats.foreign_heartbeats;
        continue;
      }
      last_ground_rx_s = now_s;
      have_ground = true;
      echo_seq = hb.seq;
      echo_t_s = hb.t_s;
      echo_rx_s = now_s;
      echo_pending = true;
    }
  }

  void send_heartbeat(double now_s) {
    messages::HeartbeatSample hb;
    hb.vehicle_id = config.vehicle_id;
    hb.session_id = session_id;
    hb.seq = ++heartbeat_seq;
    hb.t_s = now_s;
    hb.echo_seq = echo_seq;
    hb.echo_t_s = echo_t_s;
    hb.echo_hold_s = echo_seq != 0 ? now_s - echo_rx_s : 0.0;
    hb.speed_min_mps = config.speed_min_mps;
    hb.speed_max_mps = config.speed_max_mps;
    check(messages::write_heartbeat(writer(Topic::kVehicleHeartbeat), hb),
          Topic::kVehicleHeartbeat);
    last_heartbeat_tx_s = now_s;
    echo_pending = false;
  }

  VehicleLinkConfig config;
  messages::Participant participant;
  dds_entity_t writers[messages::kTopicCount] = {};
  dds_entity_t command_reader = 0;
  dds_entity_t ground_heartbeat_reader = 0;
  uint64_t session_id = 0;
  LinkStats stats;

  uint64_t event_seq = 0;
  uint64_t heartbeat_seq = 0;
  double last_now_s = 0.0;
  double last_heartbeat_tx_s = -std::numeric_limits<double>::infinity();
  bool have_ground = false;
  double last_ground_rx_s = 0.0;
  uint64_t echo_seq = 0;
  double echo_t_s = 0.0;
  double echo_rx_s = 0.0;
  bool echo_pending = false;
  std::unordered_set<uint64_t> known_ground_sessions;
  GroundPairing pairing;
  std::vector<LinkEvent> events;

  void note(const PairingVerdict& v) {
    constexpr std::size_t kMaxQueued = 32;  // taken every tick; a bound, not a working size
    if (!v.event.empty() && events.size() < kMaxQueued) events.push_back({v.warning, v.event});
  }

  bool have_full = false;
  MapSample last_full;
  std::vector<MapSample> regions_since_full;
  double region_bytes = 0.0;
  int replay_next = -1;  // -1 none; 0 full first; k>0 region k-1 next
  bool replay_wanted = false;
  double last_replay_request_s = -std::numeric_limits<double>::infinity();
};

VehicleLink::VehicleLink(const VehicleLinkConfig& config) {
  if (config.vehicle_id.empty()) throw std::invalid_argument("VehicleLink: vehicle_id is empty");
  if (!(config.heartbeat_period_s > 0.0) ||
      !(config.link_loss_timeout_s > config.heartbeat_period_s)) {
    throw std::invalid_argument(
        "VehicleLink: link_loss_timeout_s = " + std::to_string(config.link_loss_timeout_s) +
        " must exceed heartbeat_period_s = " + std::to_string(config.heartbeat_period_s) + " > 0");
  }
  if (!(config.speed_min_mps > 0.0) || !(config.speed_min_mps <= config.speed_max_mps)) {
    throw std::invalid_argument("VehicleLink: speed range [" +
                                std::to_string(config.speed_min_mps) + ", " +
                                std::to_string(config.speed_max_mps) + "] m/s is invalid");
  }
  impl_ = std::make_unique<Impl>(config);
}

VehicleLink::~VehicleLink() = default;

bool VehicleLink::publish_state(const StateSample& state) {
  return impl_->check(
      messages::write_state(impl_->writer(Topic::kState), impl_->config.vehicle_id, state),
      Topic::kState);
}

bool VehicleLink::publish_map(const map_codec::MapUpdate& map_update, double t_s) {
  Impl& m = *impl_;
  const MapSample update{t_s, map_update};
  if (map_update.full) {
    m.have_full = true;
    m.last_full = update;
    m.regions_since_full.clear();
    m.region_bytes = 0.0;
    if (m.replay_next >= 0) m.replay_next = -1;  // the new full snapshot supersedes the replay
  } else {
    m.regions_since_full.push_back(update);
    m.region_bytes += static_cast<double>(map_update.zstd_bytes.size());
  }
  return m.write_map(update);
}

bool VehicleLink::publish_trajectory(const TrajectorySample& trajectory) {
  return impl_->check(messages::write_trajectory(impl_->writer(Topic::kTrajectory),
                                                 impl_->config.vehicle_id, trajectory),
                      Topic::kTrajectory);
}

bool VehicleLink::publish_markers(const MarkerSample& markers) {
  return impl_->check(
      messages::write_markers(impl_->writer(Topic::kMarkers), impl_->config.vehicle_id, markers),
      Topic::kMarkers);
}

bool VehicleLink::publish_entrance(const EntranceSample& entrance) {
  return impl_->check(
      messages::write_entrance(impl_->writer(Topic::kEntrance), impl_->config.vehicle_id, entrance),
      Topic::kEntrance);
}

bool VehicleLink::publish_event(const EventSample& event) {
  EventSample e = event;
  e.seq = ++impl_->event_seq;
  return impl_->check(
      messages::write_event(impl_->writer(Topic::kEvent), impl_->config.vehicle_id, e),
      Topic::kEvent);
}

std::vector<OperatorCommand> VehicleLink::poll_commands() {
  Impl& m = *impl_;
  std::vector<OperatorCommand> out;
  for (messages::RawCommand& raw : messages::take_commands(m.command_reader)) {
    if (raw.sample.vehicle_id != m.config.vehicle_id) continue;
    ++m.stats.commands_received;
    const CommandAdmission a = admit_command(m.pairing, raw.sample.session_id, raw.sample.command,
                                             raw.raw_kind, raw.kind_valid);
    m.note(a.pairing);
    if (a.refusal) {
      ++(a.unknown_kind ? m.stats.invalid_commands : m.stats.refused_commands);
      ack(*a.refusal);
      continue;
    }
    out.push_back(std::move(raw.sample.command));
  }
  return out;
}

bool VehicleLink::ack(const CommandAck& ack) {
  messages::AckSample s{impl_->config.vehicle_id, impl_->last_now_s, ack};
  return impl_->check(messages::write_ack(impl_->writer(Topic::kAck), s), Topic::kAck);
}

void VehicleLink::heartbeat(double now_s) {
  Impl& m = *impl_;
  m.last_now_s = now_s;
  m.read_ground_heartbeats(now_s);
  if (m.echo_pending || now_s - m.last_heartbeat_tx_s >= m.config.heartbeat_period_s) {
    m.send_heartbeat(now_s);
  }
  m.start_replay_if_due(now_s);
  m.continue_replay();
}

double VehicleLink::ground_heartbeat_age_s(double now_s) const {
  if (!impl_->have_ground) return std::numeric_limits<double>::infinity();
  return now_s - impl_->last_ground_rx_s;
}

bool VehicleLink::link_lost(double now_s) const {
  return ground_heartbeat_age_s(now_s) > impl_->config.link_loss_timeout_s;
}

bool VehicleLink::full_snapshot_wanted() const {
  const Impl& m = *impl_;
  if (m.region_bytes > m.config.map_cache_max_bytes) return true;
  return m.have_ground && !m.have_full;
}

std::vector<LinkEvent> VehicleLink::take_events() { return std::exchange(impl_->events, {}); }

const LinkStats& VehicleLink::stats() const { return impl_->stats; }
const VehicleLinkConfig& VehicleLink::config() const { return impl_->config; }

}  // namespace tunnelfly::transport
