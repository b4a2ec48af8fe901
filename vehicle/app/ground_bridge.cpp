#include "vehicle/app/ground_bridge.h"

#include <chrono>
#include <cmath>
#include <thread>

#include "common/log/log.h"

namespace tunnelfly::app {
namespace {

messages::EventLevel level_of(mission::MissionEvent::Kind kind) {
  return kind == mission::MissionEvent::Kind::kWarning ? messages::EventLevel::kWarning
                                                       : messages::EventLevel::kInfo;
}

}  // namespace

void declare_params(ParamSet& p, GroundBridgeConfig& c) {
  p.add(&c.state_rate_hz,
        {"bridge.state_rate_hz", 1.0, 100.0, "Hz",
         "vehicle state to the ground (best effort; the dashboard plots at this)"});
  p.add(&c.map_rate_hz, {"bridge.map_rate_hz", 0.2, 15.0, "Hz",
                         "compressed map updates: region updates are ~0.5 KB, so 2 Hz keeps the "
                         "operator's map current at a few KB/s"});
  p.add(&c.entrance_rate_hz, {"bridge.entrance_rate_hz", 0.2, 30.0, "Hz",
                              "markers and entrance estimate while localising"});
  p.add(&c.executed_sample_s,
        {"bridge.executed_sample_s", 0.01, 1.0, "s",
         "time between points of the executed trajectory sent to the ground"});
  p.add(&c.service_rate_hz, {"bridge.service_rate_hz", 10.0, 1000.0, "Hz",
                             "commands are read and telemetry sent this often (simulated time)"});
  p.add(&c.linger_s, {"bridge.linger_s", 0.0, 60.0, "s",
                      "keep publishing after the flight so the last samples reach the ground "
                      "(a writer that exits at once may not deliver to late joiners)"});
}

GroundBridge::GroundBridge(const GroundBridgeConfig& config, transport::VehicleLink& link,
                           const std::string& vehicle_id)
    : config_(config), link_(link), vehicle_id_(vehicle_id) {}

void GroundBridge::service(onboard::OnboardStack& flight) {
  const double t = flight.now_s();
  // The link is judged before this tick's heartbeats are read: a restarted ground's first
  // heartbeat after the timeout re-pairs at once, and read first it would hide the loss (no hold
  // before the tunnel, no event). Both use the same timeout, so a re-pair always follows a loss
  // seen here.
  watch_link(flight, t);
  link_.heartbeat(t);
  take_commands(flight);
  publish_events(flight);
  if (t >= next_state_s_) publish_state(flight, t);
  if (t >= next_map_s_) publish_map(flight, t);
  if (t >= next_entrance_s_) publish_entrance(flight, t);
  publish_plan(flight, t);
}

void GroundBridge::publish_state(onboard::OnboardStack& flight, double t) {
  next_state_s_ = t + 1.0 / config_.state_rate_hz;
  const PoseEstimate& e = flight.estimate();
  messages::StateSample s;
  s.t_s = t;
  s.p_world_body = e.state.p_world_body;
  s.v_world = e.state.v_world;
  s.q_world_body = e.state.q_world_body;
  s.mission_state = flight.mission().state();
  s.speed_setpoint_mps = flight.mission().speed_setpoint();
  const mapping::DistanceField& field = flight.mapping().distance_field();
  s.clearance_m = field.is_known(s.p_world_body) ? field.distance(s.p_world_body) : -1.0;
  s.tracked_features = e.tracked_features;
  s.landmark_observations = e.landmark_observations;
  s.reprojection_rms_px = e.reprojection_rms_px;
  s.estimator_health = e.health;  // "degraded: ..." is healthy, and the operator must see it
  link_.publish_state(s);
}

void GroundBridge::publish_map(onboard::OnboardStack& flight, double t) {
  next_map_s_ = t + 1.0 / config_.map_rate_hz;
  map_codec::MapUpdate update = flight.mapping().next_map_update(link_.full_snapshot_wanted());
  if (!update.full && update.zstd_bytes.empty()) return;
  link_.publish_map(update, t);
}

void GroundBridge::publish_entrance(const onboard::OnboardStack& flight, double t) {
  next_entrance_s_ = t + 1.0 / config_.entrance_rate_hz;
  const EntranceEstimate& e = flight.entrance();
  if (e.markers.empty() && e.status.empty()) return;
  messages::MarkerSample m;
  m.t_s = t;
  for (const MarkerObservation& o : e.markers) {
    m.ids.push_back(o.id);
    m.p_world.push_back(o.p_world);
    m.counts.push_back(o.detections);
  }
  link_.publish_markers(m);
  messages::EntranceSample s;
  s.t_s = t;
  s.center_world = e.center_world;
  s.normal_world = e.normal_world;
  s.confidence = e.valid ? e.confidence : 0.0;
  s.status = e.status;
  link_.publish_entrance(s);
}

void GroundBridge::publish_plan(const onboard::OnboardStack& flight, double t) {
  const planning::PlanResult* plan = flight.mission().last_plan();
  if (!plan || flight.mission().last_plan_start_s() == published_plan_start_s_) return;
  published_plan_start_s_ = flight.mission().last_plan_start_s();
  ++trajectory_id_;
  messages::TrajectorySample centre;
  centre.id = trajectory_id_;
  centre.kind = messages::TrajectoryKind::kCentreLine;
  centre.t_s = t;
  centre.points = plan->center_line.waypoints_world;
  link_.publish_trajectory(centre);
  if (!plan->trajectory) return;
  messages::TrajectorySample executed;
  executed.id = trajectory_id_;
  executed.kind = messages::TrajectoryKind::kExecuted;
  executed.t_s = t;
  const double duration = plan->trajectory->duration();
  for (double tau = 0.0; tau < duration; tau += config_.executed_sample_s) {
    executed.points.push_back(plan->trajectory->sample(tau).p);
  }
  executed.points.push_back(plan->trajectory->sample(duration).p);
  link_.publish_trajectory(executed);
}

void GroundBridge::publish_events(onboard::OnboardStack& flight) {
  const MissionState state = flight.mission().state();
  for (const transport::LinkEvent& e : link_.take_events()) {
    messages::EventSample s;
    s.t_s = flight.now_s();
    s.from = s.to = state;
    s.level = e.warning ? messages::EventLevel::kWarning : messages::EventLevel::kInfo;
    s.text = e.text;
    if (e.warning) {
      log::warn(e.text);
    } else {
      log::info(e.text);
    }
    link_.publish_event(s);
  }
  for (const mission::MissionEvent& e : flight.take_events()) {
    messages::EventSample s;
    s.t_s = e.t_s;
    s.from = e.from;
    s.to = e.to;
    s.level = level_of(e.kind);
    s.text = e.text;
    link_.publish_event(s);
  }
}

void GroundBridge::take_commands(onboard::OnboardStack& flight) {
  for (const OperatorCommand& c : link_.poll_commands()) {
    const CommandAck ack = flight.handle_command(c);
    log::info("command #" + std::to_string(c.command_id) + " from '" + c.issuer +
              "': " + (ack.result == CommandResult::kAccepted ? "accepted" : "rejected") + " (" +
              ack.reason + ")");
    link_.ack(ack);
  }
}

// Link loss: before the tunnel keep (or start) holding; in the tunnel finish the traversal and
// hover after the exit, which is what the mission does on its own. Both are logged as events.
void GroundBridge::watch_link(onboard::OnboardStack& flight, double t) {
  const bool lost = link_.link_lost(t);
  if (!lost) link_ever_up_ = true;
  if (!link_ever_up_ || lost == link_was_lost_) return;
  link_was_lost_ = lost;
  const MissionState s = flight.mission().state();
  messages::EventSample e;
  e.t_s = t;
  e.from = e.to = s;
  e.level = lost ? messages::EventLevel::kWarning : messages::EventLevel::kInfo;
  if (!lost) {
    e.text = "ground link restored";
  } else if (mission::pre_tunnel(s)) {
    e.text = "ground link lost before the tunnel: holding";
    if (s == MissionState::kApproach) {
      OperatorCommand hold;
      hold.command_id = ++link_command_id_;
      hold.kind = CommandKind::kHold;
      hold.issuer = std::string(kIssuerLinkLoss);
      flight.handle_command(hold);
    }
  } else {
    e.text = "ground link lost in the tunnel: finishing the traversal, hovering after the exit";
  }
  log::warn(e.text);
  link_.publish_event(e);
}

}  // namespace tunnelfly::app
