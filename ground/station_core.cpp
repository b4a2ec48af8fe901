#include "ground/station_core.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/map_codec/map_decoder.h"
#include "common/params/param_set.h"
#include "ground/map_frame.h"

namespace tunnelfly::ground {
namespace {

using nlohmann::json;

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

json flat(const std::vector<Vec3>& points) {
  json a = json::array();
  for (const Vec3& p : points) {
    a.push_back(p.x());
    a.push_back(p.y());
    a.push_back(p.z());
  }
  return a;
}

std::string_view result_name(CommandResult r) {
  switch (r) {
    case CommandResult::kAccepted:
      return "accepted";
    case CommandResult::kRejected:
      return "rejected";
    case CommandResult::kInProgress:
      return "in_progress";
  }
  return "unknown";
}

std::string_view level_name(messages::EventLevel l) {
  switch (l) {
    case messages::EventLevel::kInfo:
      return "info";
    case messages::EventLevel::kWarning:
      return "warning";
    case messages::EventLevel::kError:
      return "error";
  }
  return "unknown";
}

// Distance from p to the polyline (lateral error to the centre line) [m].
double distance_to_polyline(const Vec3& p, const std::vector<Vec3>& line) {
  if (line.empty()) return 0.0;
  double best = (p - line.front()).norm();
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Vec3 ab = line[i] - line[i - 1];
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - line[i - 1]).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (line[i - 1] + t * ab)).norm());
  }
  return best;
}

std::string error_json(const std::string& code, const std::string& message, uint64_t client_id) {
  json j{{"type", "error"}, {"code", code}, {"message", message}};
  if (client_id != 0) j["client_command_id"] = client_id;
  return j.dump();
}

}  // namespace

void declare_params(ParamSet& params, StationConfig& c) {
  params.add(&c.state_rate_hz, {"ground.state_rate_hz", 1.0, 100.0, "Hz",
                                "Most state pushes per second to each browser (display rate)"});
  params.add(&c.map_rate_hz, {"ground.map_rate_hz", 0.5, 30.0, "Hz",
                              "Most map delta frames per second (each costs a voxel diff)"});
  params.add(&c.link_rate_hz,
             {"ground.link_rate_hz", 0.2, 20.0, "Hz", "Link status pushes per second"});
  params.add(&c.heartbeat_period_s, {"ground.heartbeat_period_s", 0.1, 10.0, "s",
                                     "Ground heartbeat period (MAVLink convention 1 Hz)"});
  params.add(&c.link_loss_timeout_s,
             {"ground.link_loss_timeout_s", 1.0, 60.0, "s",
              "Vehicle heartbeat age after which the link is shown lost (4-5 missed at 1 Hz)"});
  params.add(&c.ack_timeout_s, {"ground.ack_timeout_s", 0.5, 30.0, "s",
                                "A command not acked within this is reported as timed out"});
  params.add(&c.command_rate_per_s, {"ground.command_rate_per_s", 0.1, 100.0, "1/s",
                                     "Commands per second a browser may send on average"});
  params.add(&c.command_burst,
             {"ground.command_burst", 1.0, 100.0, "1", "Commands a browser may send in a burst"});
  params.add_int(&c.history, {"ground.history", 1, 10000, "1",
                              "Events and acks replayed to a browser that connects", true});
}

StationCore::StationCore(const StationConfig& config, std::string token, uint64_t session_id,
                         uint64_t command_id_base)
    : config_(config),
      token_(std::move(token)),
      session_id_(session_id),
      next_command_id_(command_id_base),
      state_limiter_(config.state_rate_hz, 2.0),
      decoder_(std::make_unique<map_codec::MapDecoder>()) {
  if (token_.size() < 16) throw std::invalid_argument("StationCore: token shorter than 16 chars");
}

StationCore::~StationCore() = default;

void StationCore::push_all(std::string json_text) {
  outbox_.push_back({-1, false, std::move(json_text)});
}

void StationCore::push_one(int client_id, std::string json_text) {
  outbox_.push_back({client_id, false, std::move(json_text)});
}

void StationCore::remember(std::deque<std::string>* log, std::string json_text) {
  log->push_back(std::move(json_text));
  while (log->size() > static_cast<std::size_t>(config_.history)) log->pop_front();
}

std::vector<Outgoing> StationCore::take_outgoing() {
  std::vector<Outgoing> out;
  out.swap(outbox_);
  return out;
}

void StationCore::on_state(const std::string& vehicle_id, const messages::StateSample& s,
                           double now_s, double sent_wall_s) {
  last_state_rx_by_vehicle_[vehicle_id] = now_s;
  if (vehicle_id != config_.vehicle_id) return;
  state_ = s;
  state_sent_wall_s_ = sent_wall_s;
  lateral_error_m_ = distance_to_polyline(s.p_world_body, centre_line_);
  state_pending_ = true;
  push_state(now_s);  // sends now unless the rate limit says later (tick() sends it then)
}

std::string StationCore::state_json() const {
  const messages::StateSample& s = *state_;
  return json{{"type", "state"},
              {"vehicle_id", config_.vehicle_id},
              {"t_s", s.t_s},
              {"sent_wall_s", state_sent_wall_s_},
              {"p", vec(s.p_world_body)},
              {"v", vec(s.v_world)},
              {"q", json::array({s.q_world_body.w(), s.q_world_body.x(), s.q_world_body.y(),
                                 s.q_world_body.z()})},
              {"mission_state", to_string(s.mission_state)},
              {"speed_mps", s.v_world.norm()},
              {"speed_setpoint_mps", s.speed_setpoint_mps},
              {"clearance_m", s.clearance_m},
              {"lateral_error_m", lateral_error_m_},
              {"tracked_features", s.tracked_features},
              {"landmark_observations", s.landmark_observations},
              {"reprojection_rms_px", s.reprojection_rms_px},
              {"estimator_health", s.estimator_health}}
      .dump();
}

void StationCore::push_state(double now_s) {
  // A token bucket rather than a minimum spacing: states arriving at (or below) the rate with
  // jitter go out at once instead of waiting for the next slot; faster input is thinned out.
  if (!state_pending_ || !state_limiter_.allow(now_s)) return;
  push_all(state_json());
  state_pending_ = false;
  last_state_push_s_ = now_s;
}

void StationCore::on_map(const std::string& vehicle_id, const messages::MapSample& m,
                         double now_s) {
  if (vehicle_id != config_.vehicle_id) return;
  map_rx_bytes_ += m.update.zstd_bytes.size();
  map_codec::ApplyResult r = decoder_->apply(m.update);
  // A decoder waiting for a full snapshot refuses an older one as stale; the vehicle's replay
  // starts from its last full snapshot, so start over from it with a fresh decoder.
  if (r.status == map_codec::ApplyStatus::kStale && m.update.full &&
      decoder_->needs_full_snapshot()) {
    decoder_ = std::make_unique<map_codec::MapDecoder>();
    r = decoder_->apply(m.update);
  }
  last_map_message_ = r.message;
  if (r.applied()) {
    map_dirty_ = true;
  } else if (r.status != map_codec::ApplyStatus::kStale) {
    ++map_rejected_;
  }
}

void StationCore::push_map(double now_s) {
  if (!map_dirty_ || now_s - last_map_push_s_ < 1.0 / config_.map_rate_hz) return;
  const map_codec::VoxelCloud cloud = decoder_->occupied_voxels();
  const MapFrame frame = voxels_.update(decoder_->last_sequence(), cloud.size_m, cloud.centers);
  map_dirty_ = false;
  last_map_push_s_ = now_s;
  if (frame.kind == MapFrameKind::kDelta && frame.added.empty() && frame.removed.empty()) return;
  push_frame(-1, frame);
}

void StationCore::push_frame(int client_id, const MapFrame& frame) {
  try {
    outbox_.push_back({client_id, true, encode_map_frame(frame)});
  } catch (const std::invalid_argument& e) {
    // Only a map beyond the frame's limits (map_frame.h) gets here: browsers keep what they have
    // and the operator reads why in the link status.
    ++map_frames_refused_;
    last_map_message_ = std::string("browser map frame not sent: ") + e.what();
  }
}

void StationCore::reset_map() {
  decoder_ = std::make_unique<map_codec::MapDecoder>();
  voxels_.clear();
  map_dirty_ = false;
  push_frame(-1, voxels_.full_frame());
}

void StationCore::on_trajectory(const std::string& vehicle_id,
                                const messages::TrajectorySample& t) {
  if (vehicle_id != config_.vehicle_id) return;
  const bool centre = t.kind == messages::TrajectoryKind::kCentreLine;
  if (centre) centre_line_ = t.points;
  std::string j = json{{"type", "trajectory"},
                       {"kind", centre ? "centre_line" : "executed"},
                       {"id", t.id},
                       {"t_s", t.t_s},
                       {"points", flat(t.points)}}
                      .dump();
  trajectory_json_[static_cast<int>(t.kind)] = j;
  push_all(std::move(j));
}

void StationCore::on_markers(const std::string& vehicle_id, const messages::MarkerSample& m) {
  if (vehicle_id != config_.vehicle_id) return;
  markers_json_ = json{
      {"type", "markers"},
      {"t_s", m.t_s},
      {"ids", m.ids},
      {"p_world", flat(m.p_world)},
      {"counts",
       m.counts}}.dump();
  push_all(markers_json_);
}

void StationCore::on_entrance(const std::string& vehicle_id, const messages::EntranceSample& e) {
  if (vehicle_id != config_.vehicle_id) return;
  entrance_json_ = json{
      {"type", "entrance"},
      {"t_s", e.t_s},
      {"center", vec(e.center_world)},
      {"normal", vec(e.normal_world)},
      {"confidence", e.confidence},
      {"status",
       e.status}}.dump();
  push_all(entrance_json_);
}

void StationCore::on_event(const std::string& vehicle_id, const messages::EventSample& e) {
  if (vehicle_id != config_.vehicle_id) return;
  std::string j = json{{"type", "event"},       {"seq", e.seq},
                       {"t_s", e.t_s},          {"from", to_string(e.from)},
                       {"to", to_string(e.to)}, {"level", level_name(e.level)},
                       {"text", e.text}}
                      .dump();
  remember(&event_log_, j);
  push_all(std::move(j));
}

void StationCore::on_ack(const messages::AckSample& a, double now_s) {
  if (a.vehicle_id != config_.vehicle_id) return;
  const auto it = pending_.find(a.ack.command_id);
  if (it == pending_.end()) return;  // another ground's command, or already timed out
  const Pending p = it->second;
  if (a.ack.result != CommandResult::kInProgress) pending_.erase(it);
  std::string j = json{{"type", "ack"},
                       {"command_id", a.ack.command_id},
                       {"client_id", p.client_id},
                       {"client_command_id", p.client_command_id},
                       {"kind", command_kind_name(p.kind)},
                       {"result", result_name(a.ack.result)},
                       {"reason", a.ack.reason},
                       {"latency_ms", 1e3 * (now_s - p.sent_s)}}
                      .dump();
  remember(&ack_log_, j);
  push_all(std::move(j));
}

void StationCore::on_vehicle_heartbeat(const messages::HeartbeatSample& hb, double now_s) {
  if (hb.vehicle_id != config_.vehicle_id) return;
  if (vehicle_seen_ && hb.session_id != vehicle_session_) {
    // The vehicle restarted: its map sequence starts again, so drop the old map.
    reset_map();
    push_all(json{{"type", "event"},
                  {"seq", 0},
                  {"t_s", hb.t_s},
                  {"from", "INIT"},
                  {"to", "INIT"},
                  {"level", "warning"},
                  {"text", "vehicle restarted (new session)"}}
                 .dump());
  }
  vehicle_seen_ = true;
  vehicle_session_ = hb.session_id;
  last_vehicle_hb_rx_s_ = now_s;
  last_vehicle_hb_ = hb;
  speed_min_mps_ = hb.speed_min_mps;
  speed_max_mps_ = hb.speed_max_mps;
  if (hb.echo_seq != 0 && hb.echo_seq == heartbeat_seq_) {
    rtt_s_ = std::max(0.0, now_s - hb.echo_t_s - hb.echo_hold_s);
  }
}

bool StationCore::link_lost(double now_s) const {
  return !vehicle_seen_ || now_s - last_vehicle_hb_rx_s_ > config_.link_loss_timeout_s;
}

std::string StationCore::link_json(double now_s) const {
  json vehicles = json::array();
  for (const auto& [id, t] : last_state_rx_by_vehicle_) {
    vehicles.push_back({{"vehicle_id", id}, {"state_age_s", now_s - t}});
  }
  char session[20];
  std::snprintf(session, sizeof(session), "%016llx",
                static_cast<unsigned long long>(vehicle_session_));
  return json{{"type", "link"},
              {"vehicle_id", config_.vehicle_id},
              {"vehicle_seen", vehicle_seen_},
              {"lost", link_lost(now_s)},
              {"heartbeat_age_s", vehicle_seen_ ? now_s - last_vehicle_hb_rx_s_ : -1.0},
              {"rtt_ms", rtt_s_ >= 0.0 ? 1e3 * rtt_s_ : -1.0},
              {"vehicle_session", session},
              {"speed_min_mps", speed_min_mps_},
              {"speed_max_mps", speed_max_mps_},
              {"map_seq", voxels_.sequence()},
              {"map_voxels", voxels_.voxel_count()},
              {"map_need_full", decoder_->needs_full_snapshot()},
              {"map_rejected", map_rejected_},
              {"map_frames_refused", map_frames_refused_},
              {"map_rx_bytes", map_rx_bytes_},
              {"map_status", last_map_message_},
              {"vehicles", vehicles}}
      .dump();
}

void StationCore::push_link(double now_s) {
  if (now_s - last_link_push_s_ < 1.0 / config_.link_rate_hz) return;
  push_all(link_json(now_s));
  last_link_push_s_ = now_s;
}

void StationCore::on_client_open(int client_id) {
  clients_.emplace(client_id,
                   Client{RateLimiter(config_.command_rate_per_s, config_.command_burst), {}});
  push_one(client_id, json{{"type", "hello"},
                           {"client_id", client_id},
                           {"vehicle_id", config_.vehicle_id},
                           {"state_rate_hz", config_.state_rate_hz},
                           {"ack_timeout_s", config_.ack_timeout_s}}
                          .dump());
  for (const auto& [kind, j] : trajectory_json_) push_one(client_id, j);
  if (!markers_json_.empty()) push_one(client_id, markers_json_);
  if (!entrance_json_.empty()) push_one(client_id, entrance_json_);
  for (const std::string& j : event_log_) push_one(client_id, j);
  for (const std::string& j : ack_log_) push_one(client_id, j);
  if (state_) push_one(client_id, state_json());
  push_frame(client_id, voxels_.full_frame());
}

void StationCore::on_client_close(int client_id) { clients_.erase(client_id); }

void StationCore::refuse_client_message(int client_id, const std::string& code,
                                        const std::string& message) {
  push_one(client_id, error_json(code, message, 0));
}

std::optional<messages::CommandSample> StationCore::on_client_text(int client_id,
                                                                   std::string_view text,
                                                                   double now_s) {
  auto client = clients_.find(client_id);
  if (client == clients_.end()) return std::nullopt;
  const CommandParseResult parsed = parse_command(text, token_);
  if (parsed.error) {
    push_one(client_id, error_json(parsed.error->code, parsed.error->message,
                                   parsed.error->client_command_id));
    return std::nullopt;
  }
  const ParsedCommand& c = *parsed.command;
  if (!client->second.limiter.allow(now_s)) {
    push_one(client_id, error_json("rate_limited",
                                   "more than " + std::to_string(config_.command_rate_per_s) +
                                       " commands/s from this connection",
                                   c.client_command_id));
    return std::nullopt;
  }
  if (client->second.client_to_ground_id.count(c.client_command_id)) {
    push_one(client_id, error_json("duplicate_command_id",
                                   "command_id " + std::to_string(c.client_command_id) +
                                       " was already sent on this connection",
                                   c.client_command_id));
    return std::nullopt;
  }
  const uint64_t ground_id = next_command_id_++;
  client->second.client_to_ground_id[c.client_command_id] = ground_id;
  pending_[ground_id] = {client_id, c.client_command_id, c.kind, now_s};

  messages::CommandSample s;
  s.vehicle_id = config_.vehicle_id;
  s.t_s = now_s;
  s.session_id = session_id_;
  s.command.command_id = ground_id;
  s.command.kind = c.kind;
  s.command.value = c.value;
  char issuer[64];
  std::snprintf(issuer, sizeof(issuer), "ground:%016llx/client %d",
                static_cast<unsigned long long>(session_id_), client_id);
  s.command.issuer = issuer;
  return s;
}

void StationCore::on_command_published(const messages::CommandSample& s, const std::string& error) {
  const auto it = pending_.find(s.command.command_id);
  if (it == pending_.end()) return;  // acked or timed out already (cannot be before the write)
  const Pending p = it->second;
  if (!error.empty()) {
    pending_.erase(it);  // no ack will come: the browser hears it now, not at the ack timeout
    // Nothing went out, so the browser may send the same command id again.
    if (const auto client = clients_.find(p.client_id); client != clients_.end())
      client->second.client_to_ground_id.erase(p.client_command_id);
    push_one(p.client_id, error_json("send_failed",
                                     "command " + std::to_string(s.command.command_id) +
                                         " was not published on DDS: " + error,
                                     p.client_command_id));
    return;
  }
  push_one(p.client_id, json{{"type", "sent"},
                             {"command_id", s.command.command_id},
                             {"client_command_id", p.client_command_id},
                             {"kind", command_kind_name(p.kind)},
                             {"value", s.command.value}}
                            .dump());
}

void StationCore::expire_pending(double now_s) {
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (now_s - it->second.sent_s < config_.ack_timeout_s) {
      ++it;
      continue;
    }
    std::string j = json{
        {"type", "ack"},
        {"command_id", it->first},
        {"client_id", it->second.client_id},
        {"client_command_id", it->second.client_command_id},
        {"kind", command_kind_name(it->second.kind)},
        {"result", "timeout"},
        {"reason",
         "no ack from the vehicle within " + std::to_string(config_.ack_timeout_s).substr(0, 4) +
             " s"}}.dump();
    remember(&ack_log_, j);
    push_all(std::move(j));
    it = pending_.erase(it);
  }
}

void StationCore::tick(double now_s) {
  push_state(now_s);
  push_map(now_s);
  push_link(now_s);
  expire_pending(now_s);
}

std::optional<messages::HeartbeatSample> StationCore::heartbeat_due(double now_s) {
  if (now_s - last_heartbeat_tx_s_ < config_.heartbeat_period_s) return std::nullopt;
  last_heartbeat_tx_s_ = now_s;
  messages::HeartbeatSample hb;
  hb.vehicle_id = config_.vehicle_id;
  hb.session_id = session_id_;
  hb.seq = ++heartbeat_seq_;
  hb.t_s = now_s;
  if (vehicle_seen_) {
    hb.echo_seq = last_vehicle_hb_.seq;
    hb.echo_t_s = last_vehicle_hb_.t_s;
    hb.echo_hold_s = now_s - last_vehicle_hb_rx_s_;
  }
  hb.map_seq = decoder_->last_sequence();
  hb.map_need_full = decoder_->needs_full_snapshot();
  return hb;
}

double StationCore::next_due_s(double now_s) const {
  double due = last_heartbeat_tx_s_ + config_.heartbeat_period_s;
  due = std::min(due, last_link_push_s_ + 1.0 / config_.link_rate_hz);
  if (state_pending_) due = std::min(due, now_s + 0.25 / config_.state_rate_hz);
  if (map_dirty_) due = std::min(due, last_map_push_s_ + 1.0 / config_.map_rate_hz);
  return std::max(0.0, due - now_s);
}

}  // namespace tunnelfly::ground
