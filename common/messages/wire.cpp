#include "common/messages/wire.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <type_traits>

#include "tunnelfly_msgs.h"

namespace tunnelfly::messages {
namespace {

constexpr uint32_t kTakeBatch = 32;

const dds_topic_descriptor_t* descriptor(Topic topic) {
  switch (topic) {
    case Topic::kState:
      return &tunnelfly_msg_VehicleState_desc;
    case Topic::kMap:
      return &tunnelfly_msg_MapUpdate_desc;
    case Topic::kTrajectory:
      return &tunnelfly_msg_Trajectory_desc;
    case Topic::kMarkers:
      return &tunnelfly_msg_Markers_desc;
    case Topic::kEntrance:
      return &tunnelfly_msg_Entrance_desc;
    case Topic::kEvent:
      return &tunnelfly_msg_MissionEvent_desc;
    case Topic::kCommand:
      return &tunnelfly_msg_OperatorCommand_desc;
    case Topic::kAck:
      return &tunnelfly_msg_CommandAck_desc;
    case Topic::kVehicleHeartbeat:
    case Topic::kGroundHeartbeat:
      return &tunnelfly_msg_Heartbeat_desc;
  }
  throw std::invalid_argument("unknown topic " + std::to_string(static_cast<int>(topic)));
}

dds_entity_t check_entity(dds_entity_t e, const std::string& what) {
  if (e < 0) throw std::runtime_error(what + " failed: " + retcode_text(e));
  return e;
}

// The one place a TopicQos row becomes a dds_qos_t (used for topic, reader and writer alike so that
// requested and offered QoS always match).
dds_qos_t* make_qos(const TopicQos& row) {
  dds_qos_t* qos = dds_create_qos();
  if (row.reliable) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(row.max_blocking_s));
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  dds_qset_durability(
      qos, row.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, row.history_depth);
  if (row.transient_local) {
    dds_qset_durability_service(qos, 0, DDS_HISTORY_KEEP_LAST, row.history_depth,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
  return qos;
}

tunnelfly_msg_Vec3d to_wire(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 from_wire(const tunnelfly_msg_Vec3d& v) { return {v.x, v.y, v.z}; }
char* c_str(const std::string& s) { return const_cast<char*>(s.c_str()); }
std::string str(const char* s) { return s ? std::string(s) : std::string(); }

// Takes all available samples of one wire type and hands each valid one to fn (loaned buffers),
// with its source timestamp [s since the epoch] when fn takes a second argument.
template <class Wire, class Fn>
void take_each(dds_entity_t reader, Fn&& fn) {
  for (;;) {
    void* samples[kTakeBatch] = {};
    dds_sample_info_t infos[kTakeBatch];
    const dds_return_t n = dds_take(reader, samples, infos, kTakeBatch, kTakeBatch);
    if (n <= 0) return;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const Wire& wire = *static_cast<const Wire*>(samples[i]);
      if constexpr (std::is_invocable_v<Fn, const Wire&, double>) {
        fn(wire, static_cast<double>(infos[i].source_timestamp) * 1e-9);
      } else {
        fn(wire);
      }
    }
    dds_return_loan(reader, samples, n);
    if (static_cast<uint32_t>(n) < kTakeBatch) return;
  }
}

std::vector<tunnelfly_msg_Vec3d> to_wire(const std::vector<Vec3>& points) {
  std::vector<tunnelfly_msg_Vec3d> out;
  out.reserve(points.size());
  for (const Vec3& p : points) out.push_back(to_wire(p));
  return out;
}

std::vector<Vec3> from_wire(const dds_sequence_tunnelfly_msg_Vec3d& seq) {
  std::vector<Vec3> out;
  out.reserve(seq._length);
  for (uint32_t i = 0; i < seq._length; ++i) out.push_back(from_wire(seq._buffer[i]));
  return out;
}

std::vector<int> from_wire(const dds_sequence_int32& seq) {
  return std::vector<int>(seq._buffer, seq._buffer + seq._length);
}

template <class Seq, class T>
Seq borrow(std::vector<T>& v) {
  Seq s{};
  s._maximum = s._length = static_cast<uint32_t>(v.size());
  s._buffer = v.data();
  s._release = false;
  return s;
}

}  // namespace

std::string retcode_text(dds_return_t rc) { return dds_strretcode(rc); }

bool valid_mission_state(uint8_t raw) { return raw <= static_cast<uint8_t>(MissionState::kStuck); }
bool valid_command_kind(uint8_t raw) { return raw <= static_cast<uint8_t>(CommandKind::kResume); }
bool valid_command_result(uint8_t raw) {
  return raw <= static_cast<uint8_t>(CommandResult::kInProgress);
}

Participant::Participant(uint32_t domain_id, DdsIdentity identity)
    : profile_(prepare_dds_profile(identity)) {
  if (!profile_.secure) std::fprintf(stderr, "*** WARNING: %s ***\n", profile_.warning.c_str());
  participant_ = check_entity(dds_create_participant(domain_id, nullptr, nullptr),
                              "dds_create_participant(domain " + std::to_string(domain_id) + ")");
}

Participant::~Participant() { dds_delete(participant_); }

dds_entity_t Participant::topic_entity(Topic topic) {
  dds_entity_t& slot = topics_[static_cast<std::size_t>(topic)];
  if (slot > 0) return slot;
  const TopicQos& row = topic_qos(topic);
  dds_qos_t* qos = make_qos(row);
  slot = dds_create_topic(participant_, descriptor(topic), row.name, qos, nullptr);
  dds_delete_qos(qos);
  return check_entity(slot, std::string("dds_create_topic(") + row.name + ")");
}

dds_entity_t Participant::create_writer(Topic topic) {
  const TopicQos& row = topic_qos(topic);
  dds_qos_t* qos = make_qos(row);
  const dds_entity_t w = dds_create_writer(participant_, topic_entity(topic), qos, nullptr);
  dds_delete_qos(qos);
  return check_entity(w, std::string("dds_create_writer(") + row.name + ")");
}

dds_entity_t Participant::create_reader(Topic topic) {
  const TopicQos& row = topic_qos(topic);
  dds_qos_t* qos = make_qos(row);
  // History is not a request/offer policy: a deeper reader still matches the writer.
  if (row.reader_keep_all) dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t r = dds_create_reader(participant_, topic_entity(topic), qos, nullptr);
  dds_delete_qos(qos);
  return check_entity(r, std::string("dds_create_reader(") + row.name + ")");
}

dds_return_t write_state(dds_entity_t writer, const std::string& vehicle_id, const StateSample& s) {
  tunnelfly_msg_VehicleState m{};
  m.vehicle_id = c_str(vehicle_id);
  m.t_s = s.t_s;
  m.p_world_body = to_wire(s.p_world_body);
  m.v_world = to_wire(s.v_world);
  m.q_world_body = {s.q_world_body.w(), s.q_world_body.x(), s.q_world_body.y(), s.q_world_body.z()};
  m.mission_state = static_cast<uint8_t>(s.mission_state);
  m.speed_setpoint_mps = s.speed_setpoint_mps;
  m.clearance_m = s.clearance_m;
  m.tracked_features = s.tracked_features;
  m.estimator_health = c_str(s.estimator_health);
  m.landmark_observations = s.landmark_observations;
  m.reprojection_rms_px = s.reprojection_rms_px;
  return dds_write(writer, &m);
}

dds_return_t write_map(dds_entity_t writer, const std::string& vehicle_id, const MapSample& s) {
  tunnelfly_msg_MapUpdate m{};
  m.vehicle_id = c_str(vehicle_id);
  m.t_s = s.t_s;
  m.update_seq = s.update.sequence;
  m.full = s.update.full;
  m.resolution_m = s.update.resolution_m;
  m.box_min = to_wire(s.update.box_min);
  m.box_max = to_wire(s.update.box_max);
  m.zstd_bytes = borrow<dds_sequence_octet>(const_cast<std::vector<uint8_t>&>(s.update.zstd_bytes));
  return dds_write(writer, &m);
}

dds_return_t write_trajectory(dds_entity_t writer, const std::string& vehicle_id,
                              const TrajectorySample& s) {
  std::vector<tunnelfly_msg_Vec3d> points = to_wire(s.points);
  tunnelfly_msg_Trajectory m{};
  m.vehicle_id = c_str(vehicle_id);
  m.kind = static_cast<uint8_t>(s.kind);
  m.id = s.id;
  m.t_s = s.t_s;
  m.points = borrow<dds_sequence_tunnelfly_msg_Vec3d>(points);
  return dds_write(writer, &m);
}

dds_return_t write_markers(dds_entity_t writer, const std::string& vehicle_id,
                           const MarkerSample& s) {
  std::vector<int32_t> ids(s.ids.begin(), s.ids.end());
  std::vector<int32_t> counts(s.counts.begin(), s.counts.end());
  std::vector<tunnelfly_msg_Vec3d> points = to_wire(s.p_world);
  tunnelfly_msg_Markers m{};
  m.vehicle_id = c_str(vehicle_id);
  m.t_s = s.t_s;
  m.ids = borrow<dds_sequence_int32>(ids);
  m.p_world = borrow<dds_sequence_tunnelfly_msg_Vec3d>(points);
  m.counts = borrow<dds_sequence_int32>(counts);
  return dds_write(writer, &m);
}

dds_return_t write_entrance(dds_entity_t writer, const std::string& vehicle_id,
                            const EntranceSample& s) {
  tunnelfly_msg_Entrance m{};
  m.vehicle_id = c_str(vehicle_id);
  m.t_s = s.t_s;
  m.center_world = to_wire(s.center_world);
  m.normal_world = to_wire(s.normal_world);
  m.confidence = s.confidence;
  m.status = c_str(s.status);
  return dds_write(writer, &m);
}

dds_return_t write_event(dds_entity_t writer, const std::string& vehicle_id, const EventSample& s) {
  tunnelfly_msg_MissionEvent m{};
  m.vehicle_id = c_str(vehicle_id);
  m.seq = s.seq;
  m.t_s = s.t_s;
  m.from_state = static_cast<uint8_t>(s.from);
  m.to_state = static_cast<uint8_t>(s.to);
  m.level = static_cast<uint8_t>(s.level);
  m.text = c_str(s.text);
  return dds_write(writer, &m);
}

dds_return_t write_command(dds_entity_t writer, const CommandSample& s) {
  tunnelfly_msg_OperatorCommand m{};
  m.vehicle_id = c_str(s.vehicle_id);
  m.command_id = s.command.command_id;
  m.t_s = s.t_s;
  m.kind = static_cast<uint8_t>(s.command.kind);
  m.value = s.command.value;
  m.issuer = c_str(s.command.issuer);
  m.session_id = s.session_id;
  return dds_write(writer, &m);
}

dds_return_t write_ack(dds_entity_t writer, const AckSample& s) {
  tunnelfly_msg_CommandAck m{};
  m.vehicle_id = c_str(s.vehicle_id);
  m.command_id = s.ack.command_id;
  m.t_s = s.t_s;
  m.result = static_cast<uint8_t>(s.ack.result);
  m.reason = c_str(s.ack.reason);
  return dds_write(writer, &m);
}

dds_return_t write_heartbeat(dds_entity_t writer, const HeartbeatSample& s) {
  tunnelfly_msg_Heartbeat m{};
  m.vehicle_id = c_str(s.vehicle_id);
  m.session_id = s.session_id;
  m.seq = s.seq;
  m.t_s = s.t_s;
  m.echo_seq = s.echo_seq;
  m.echo_t_s = s.echo_t_s;
  m.echo_hold_s = s.echo_hold_s;
  m.speed_min_mps = s.speed_min_mps;
  m.speed_max_mps = s.speed_max_mps;
  m.map_seq = s.map_seq;
  m.map_need_full = s.map_need_full;
  return dds_write(writer, &m);
}

std::vector<Keyed<StateSample>> take_states(dds_entity_t reader, int* dropped) {
  std::vector<Keyed<StateSample>> out;
  take_each<tunnelfly_msg_VehicleState>(reader, [&](const tunnelfly_msg_VehicleState& m,
                                                    double source_wall_s) {
    if (!valid_mission_state(m.mission_state)) {
      if (dropped) ++*dropped;
      return;
    }
    StateSample s;
    s.t_s = m.t_s;
    s.p_world_body = from_wire(m.p_world_body);
    s.v_world = from_wire(m.v_world);
    s.q_world_body = Quat(m.q_world_body.w, m.q_world_body.x, m.q_world_body.y, m.q_world_body.z);
    s.mission_state = static_cast<MissionState>(m.mission_state);
    s.speed_setpoint_mps = m.speed_setpoint_mps;
    s.clearance_m = m.clearance_m;
    s.tracked_features = m.tracked_features;
    s.estimator_health = str(m.estimator_health);
    s.landmark_observations = std::max(m.landmark_observations, -1);
    // A non-finite or negative error from the wire means "not measured", never a number shown.
    s.reprojection_rms_px = std::isfinite(m.reprojection_rms_px) && m.reprojection_rms_px >= 0.0
                                ? m.reprojection_rms_px
                                : -1.0;
    out.push_back({str(m.vehicle_id), std::move(s), source_wall_s});
  });
  return out;
}

std::vector<Keyed<MapSample>> take_maps(dds_entity_t reader) {
  std::vector<Keyed<MapSample>> out;
  take_each<tunnelfly_msg_MapUpdate>(reader, [&](const tunnelfly_msg_MapUpdate& m) {
    MapSample s;
    s.t_s = m.t_s;
    s.update.sequence = m.update_seq;
    s.update.full = m.full;
    s.update.resolution_m = m.resolution_m;
    s.update.box_min = from_wire(m.box_min);
    s.update.box_max = from_wire(m.box_max);
    s.update.zstd_bytes.assign(m.zstd_bytes._buffer, m.zstd_bytes._buffer + m.zstd_bytes._length);
    out.push_back({str(m.vehicle_id), std::move(s)});
  });
  return out;
}

std::vector<Keyed<TrajectorySample>> take_trajectories(dds_entity_t reader, int* dropped) {
  std::vector<Keyed<TrajectorySample>> out;
  take_each<tunnelfly_msg_Trajectory>(reader, [&](const tunnelfly_msg_Trajectory& m) {
    if (m.kind > static_cast<uint8_t>(TrajectoryKind::kExecuted)) {
      if (dropped) ++*dropped;
      return;
    }
    TrajectorySample s;
    s.id = m.id;
    s.kind = static_cast<TrajectoryKind>(m.kind);
    s.t_s = m.t_s;
    s.points = from_wire(m.points);
    out.push_back({str(m.vehicle_id), std::move(s)});
  });
  return out;
}

std::vector<Keyed<MarkerSample>> take_markers(dds_entity_t reader) {
  std::vector<Keyed<MarkerSample>> out;
  take_each<tunnelfly_msg_Markers>(reader, [&](const tunnelfly_msg_Markers& m) {
    MarkerSample s;
    s.t_s = m.t_s;
    s.ids = from_wire(m.ids);
    s.p_world = from_wire(m.p_world);
    s.counts = from_wire(m.counts);
    out.push_back({str(m.vehicle_id), std::move(s)});
  });
  return out;
}

std::vector<Keyed<EntranceSample>> take_entrances(dds_entity_t reader) {
  std::vector<Keyed<EntranceSample>> out;
  take_each<tunnelfly_msg_Entrance>(reader, [&](const tunnelfly_msg_Entrance& m) {
    EntranceSample s;
    s.t_s = m.t_s;
    s.center_world = from_wire(m.center_world);
    s.normal_world = from_wire(m.normal_world);
    s.confidence = m.confidence;
    s.status = str(m.status);
    out.push_back({str(m.vehicle_id), std::move(s)});
  });
  return out;
}

std::vector<Keyed<EventSample>> take_events(dds_entity_t reader, int* dropped) {
  std::vector<Keyed<EventSample>> out;
  take_each<tunnelfly_msg_MissionEvent>(reader, [&](const tunnelfly_msg_MissionEvent& m) {
    if (!valid_mission_state(m.from_state) || !valid_mission_state(m.to_state) ||
        m.level > static_cast<uint8_t>(EventLevel::kError)) {
      if (dropped) ++*dropped;
      return;
    }
    EventSample s;
    s.seq = m.seq;
    s.t_s = m.t_s;
    s.from = static_cast<MissionState>(m.from_state);
    s.to = static_cast<MissionState>(m.to_state);
    s.level = static_cast<EventLevel>(m.level);
    s.text = str(m.text);
    out.push_back({str(m.vehicle_id), std::move(s)});
  });
  return out;
}

std::vector<RawCommand> take_commands(dds_entity_t reader) {
  std::vector<RawCommand> out;
  take_each<tunnelfly_msg_OperatorCommand>(reader, [&](const tunnelfly_msg_OperatorCommand& m) {
    RawCommand c;
    c.sample.vehicle_id = str(m.vehicle_id);
    c.sample.t_s = m.t_s;
    c.sample.command.command_id = m.command_id;
    c.raw_kind = m.kind;
    c.kind_valid = valid_command_kind(m.kind);
    if (c.kind_valid) c.sample.command.kind = static_cast<CommandKind>(m.kind);
    c.sample.command.value = m.value;
    c.sample.command.issuer = str(m.issuer);
    c.sample.session_id = m.session_id;
    out.push_back(std::move(c));
  });
  return out;
}

std::vector<AckSample> take_acks(dds_entity_t reader, int* dropped) {
  std::vector<AckSample> out;
  take_each<tunnelfly_msg_CommandAck>(reader, [&](const tunnelfly_msg_CommandAck& m) {
    if (!valid_command_result(m.result)) {
      if (dropped) ++*dropped;
      return;
    }
    AckSample s;
    s.vehicle_id = str(m.vehicle_id);
    s.t_s = m.t_s;
    s.ack.command_id = m.command_id;
    s.ack.result = static_cast<CommandResult>(m.result);
    s.ack.reason = str(m.reason);
    out.push_back(std::move(s));
  });
  return out;
}

std::vector<HeartbeatSample> take_heartbeats(dds_entity_t reader) {
  std::vector<HeartbeatSample> out;
  take_each<tunnelfly_msg_Heartbeat>(reader, [&](const tunnelfly_msg_Heartbeat& m) {
    HeartbeatSample s;
    s.vehicle_id = str(m.vehicle_id);
    s.session_id = m.session_id;
    s.seq = m.seq;
    s.t_s = m.t_s;
    s.echo_seq = m.echo_seq;
    s.echo_t_s = m.echo_t_s;
    s.echo_hold_s = m.echo_hold_s;
    s.speed_min_mps = m.speed_min_mps;
    s.speed_max_mps = m.speed_max_mps;
    s.map_seq = m.map_seq;
    s.map_need_full = m.map_need_full;
    out.push_back(std::move(s));
  });
  return out;
}

}  // namespace tunnelfly::messages
