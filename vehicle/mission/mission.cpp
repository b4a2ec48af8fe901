#include "vehicle/mission/mission.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/text/number_format.h"
#include "vehicle/mission/maneuvers.h"

namespace tunnelfly::mission {
namespace {

KinematicState kinematic(const FlatState& s) { return {s.p, s.v, s.a}; }

double yaw_of(const Quat& q_world_body) {
  const Mat3 R = q_world_body.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

// Nearest-rank percentile of an unsorted sample.
double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const size_t rank = static_cast<size_t>(std::ceil(q * values.size()));
  return values[std::clamp<size_t>(rank, 1, values.size()) - 1];
}

}  // namespace

const char* to_string(MissionEvent::Kind kind) {
  switch (kind) {
    case MissionEvent::Kind::kStateChange:
      return "state";
    case MissionEvent::Kind::kInfo:
      return "info";
    case MissionEvent::Kind::kWarning:
      return "warning";
  }
  return "unknown";
}

Mission::Mission(const MissionConfig& config, planning::TunnelPlanner& planner,
                 control::TrajectoryServer& server)
    : config_(config), planner_(planner), server_(server), v_des_mps_(config.speed_default_mps) {
  validate(config_);
}

// ---- The loop ----

void Mission::update(const MissionInputs& in) {
  if (!(in.tunnel_dimension_m > 0.0) || !std::isfinite(in.tunnel_dimension_m)) {
    throw std::invalid_argument(
        "MissionInputs.tunnel_dimension_m = " + text::significant3(in.tunnel_dimension_m) +
        " must be finite and > 0");
  }
  t_now_s_ = in.t_s;
  p_vehicle_world_ = in.estimate.state.p_world_body;
  has_estimate_ = true;
  check_estimate(in);
  check_map_age(in);
  if (!commanded_ && state_ == MissionState::kAbort && in.estimate.healthy) {
    hold_at(p_vehicle_world_);  // aborted before the first update: take the hover where it is
  }
  switch (state_) {
    case MissionState::kInit:
      step_init(in);
      break;
    case MissionState::kTakeoffHover:
      step_takeoff(in);
      break;
    case MissionState::kLocaliseEntrance:
      step_localise(in);
      break;
    case MissionState::kApproach:
      step_approach(in);
      break;
    case MissionState::kInTunnel:
      step_in_tunnel(in);
      break;
    case MissionState::kRecover:
      step_recover(in);
      break;
    case MissionState::kExit:
    case MissionState::kAbort:
      step_stopping(in);
      break;
    case MissionState::kAwaitOperator:
    case MissionState::kHover:
    case MissionState::kStuck:
      break;
  }
  if (state_ == MissionState::kAwaitOperator && auto_confirm_ && !held_) {
    handle(
        {++auto_command_id_, CommandKind::kConfirmEntrance, 0.0, std::string(kIssuerAutoConfirm)},
        in.t_s);
  }
}

void Mission::check_estimate(const MissionInputs& in) {
  const bool healthy = in.estimate.healthy;
  if (healthy == estimate_healthy_) return;
  estimate_healthy_ = healthy;
  estimate_health_ = in.estimate.health;
  const double t = in.t_s;
  if (healthy) {
    event(MissionEvent::Kind::kInfo, t,
          std::string("pose estimate healthy again") + (held_ ? "; send resume to continue" : ""));
    return;
  }
  const std::string why = "pose estimate unhealthy (" + in.estimate.health + ")";
  if (state_ == MissionState::kInTunnel || state_ == MissionState::kRecover ||
      state_ == MissionState::kStuck) {
    safe_stop(t, why);
  } else if (pre_tunnel() && state_ != MissionState::kInit) {
    if (!held_) brake_and_hold(t);
    held_ = true;
    event(MissionEvent::Kind::kWarning, t, why + ": holding; resume once it is healthy");
  } else {
    event(MissionEvent::Kind::kWarning, t, why);
  }
}

void Mission::step_init(const MissionInputs& in) {
  if (!in.estimate.healthy) return;
  server_.hold(p_vehicle_world_, yaw_of(in.estimate.state.q_world_body));
  executing_.reset();
  commanded_ = true;
  transition(MissionState::kTakeoffHover, in.t_s,
             "holding at " + text::vec3(p_vehicle_world_) + " to settle");
}

void Mission::step_takeoff(const MissionInputs& in) {
  if (held_ || in.t_s - t_state_entered_s_ < config_.takeoff_settle_s) return;
  transition(MissionState::kLocaliseEntrance, in.t_s,
             "settled for " + text::significant3(config_.takeoff_settle_s) +
                 " s; localising the entrance");
}

void Mission::step_localise(const MissionInputs& in) {
  if (held_) return;
  const EntranceEstimate& e = in.entrance;
  const bool usable = e.valid && e.normal_world.norm() > 0.5 && e.center_world.allFinite();
  if (usable && e.confidence >= config_.min_entrance_confidence) {
    entrance_ = e;
    entrance_->normal_world.normalize();
    transition(MissionState::kAwaitOperator, in.t_s,
               "entrance at " + text::vec3(e.center_world) + ", normal " +
                   text::vec3(entrance_->normal_world) + ", confidence " +
                   text::significant3(e.confidence) + "; awaiting confirmation");
    return;
  }
  if (usable) {
    last_entrance_status_ = "entrance confidence " + text::significant3(e.confidence) + " below " +
                            text::significant3(config_.min_entrance_confidence) + " (" + e.status +
                            ")";
  } else if (!e.status.empty()) {
    last_entrance_status_ = e.status;
  }
  if (in.t_s - t_state_entered_s_ >= config_.localisation_timeout_s) {
    stats_.abort_reason = "no confident entrance estimate after " +
                          text::significant3(config_.localisation_timeout_s) +
                          " s: " + last_entrance_status_;
    brake_and_hold(in.t_s);
    transition(MissionState::kAbort, in.t_s, stats_.abort_reason + "; holding");
  }
}

void Mission::step_approach(const MissionInputs& in) {
  if (held_) {
    if (executing_ && server_.finished(in.t_s)) hold_at(server_.executing_state(in.t_s).p);
    return;
  }
  if (!check_clearance(in)) return;
  const Vec3& c = entrance_->center_world;
  const Vec3& n = entrance_->normal_world;
  const double to_plane_m = (c - p_vehicle_world_).dot(n);
  if (to_plane_m <= config_.entrance_tolerance_m) {
    stats_.t_tunnel_entered_s = in.t_s;
    travel_dir_world_ = n;
    consecutive_failures_ = 0;
    next_replan_s_ = in.t_s;
    transition(
        MissionState::kInTunnel, in.t_s,
        "entrance plane reached at " + text::vec3(p_vehicle_world_) + " (" +
            text::significant3((p_vehicle_world_ - c - (p_vehicle_world_ - c).dot(n) * n).norm()) +
            " m off axis); replanning every " + text::significant3(config_.replan_period_s) + " s");
    step_in_tunnel(in);
    return;
  }
  if (server_.finished(in.t_s)) {
    stats_.abort_reason =
        "approach ended " + text::significant3(to_plane_m) + " m before the entrance plane";
    brake_and_hold(in.t_s);
    transition(MissionState::kAbort, in.t_s, stats_.abort_reason + "; holding");
  }
}

bool Mission::check_clearance(const MissionInputs& in) {
  if (!std::isfinite(in.clearance_m) || in.clearance_m >= config_.min_clearance_m) {
    low_clearance_since_s_.reset();
    return true;
  }
  const std::string why = "clearance " + text::significant3(in.clearance_m) +
                          " m below the bound " + text::significant3(config_.min_clearance_m) +
                          " m";
  if (state_ == MissionState::kInTunnel || state_ == MissionState::kRecover) {
    // Inside, stopping in the downwash is no refuge: keep flying the last valid trajectory while
    // the 10 Hz replanning re-centres the vehicle, and stop only if that does not recover.
    if (!low_clearance_since_s_) {
      low_clearance_since_s_ = in.t_s;
      event(MissionEvent::Kind::kWarning, in.t_s, why + "; continuing while replanning re-centres");
    }
    if (in.t_s - *low_clearance_since_s_ < config_.clearance_recovery_s) return true;
    safe_stop(in.t_s, why + " for " + text::significant3(in.t_s - *low_clearance_since_s_) + " s");
  } else {
    stats_.abort_reason = why;
    held_ = false;
    brake_and_hold(in.t_s);
    transition(MissionState::kAbort, in.t_s, why + "; braking to a hold");
  }
  return false;
}

void Mission::step_stopping(const MissionInputs& in) {
  if (!executing_ || !server_.finished(in.t_s)) return;
  const Vec3 p_stop = server_.executing_state(in.t_s).p;
  hold_at(p_stop);
  if (state_ == MissionState::kExit) {
    transition(MissionState::kHover, in.t_s,
               "stopped after the exit; hovering at " + text::vec3(p_stop));
  } else {
    event(MissionEvent::Kind::kInfo, in.t_s, "stopped; holding at " + text::vec3(p_stop));
  }
}

// ---- Trajectories ----

void Mission::execute_trajectory(std::shared_ptr<const Trajectory> trajectory, double t_start_s) {
  commanded_ = true;
  executing_ = trajectory;
  executing_t0_s_ = t_start_s;
  server_.set_cruise_speed(v_des_mps_);
  server_.set_trajectory(std::move(trajectory), t_start_s);
}

void Mission::hold_at(const Vec3& p_world) {
  commanded_ = true;
  executing_.reset();
  server_.hold(p_world, server_.yaw_rad());
}

void Mission::brake_and_hold(double t_s) {
  if (state_ == MissionState::kInit) {  // the server is not ours yet: hold where the vehicle is
    if (has_estimate_) hold_at(p_vehicle_world_);
    return;
  }
  const FlatState s = server_.executing_state(t_s);
  auto stop = stop_along_path(kinematic(s), {}, 0.0, config_.deceleration_mps2);
  if (stop) {
    execute_trajectory(std::move(stop), t_s);
  } else {
    hold_at(s.p);
  }
}

void Mission::start_approach(double t_s) {
  ApproachRequest request;
  request.start = kinematic(server_.executing_state(t_s));
  request.entrance_center_world = entrance_->center_world;
  request.entrance_normal_world = entrance_->normal_world;
  request.v_des_mps = v_des_mps_;
  request.standoff_m = config_.approach_standoff_m;
  request.max_accel_mps2 = config_.approach_max_accel_mps2;
  auto approach = std::make_shared<const PiecewiseQuintic>(approach_trajectory(request));
  // The run-in is the first trajectory inside: long enough that the vehicle can still stop on it
  // if the first replans find no horizon (the governor's stopping length at v_des).
  const double run_in_s =
      std::max(config_.approach_run_in_s,
               planning::stopping_length(v_des_mps_, planner_.config().governor) / v_des_mps_);
  execute_trajectory(std::make_shared<const RunOnTrajectory>(approach, run_in_s), t_s);
}

bool pre_tunnel(MissionState s) {
  return s == MissionState::kInit || s == MissionState::kTakeoffHover ||
         s == MissionState::kLocaliseEntrance || s == MissionState::kAwaitOperator ||
         s == MissionState::kApproach;
}

bool inside_tunnel(MissionState s) {
  return s == MissionState::kInTunnel || s == MissionState::kRecover || s == MissionState::kStuck ||
         s == MissionState::kExit;
}

bool Mission::pre_tunnel() const { return mission::pre_tunnel(state_); }

bool Mission::inside_tunnel() const { return mission::inside_tunnel(state_); }

// ---- Events and stats ----

void Mission::transition(MissionState to, double t_s, const std::string& text) {
  events_.push_back({t_s, MissionEvent::Kind::kStateChange, state_, to, text});
  state_ = to;
  t_state_entered_s_ = t_s;
}

void Mission::event(MissionEvent::Kind kind, double t_s, const std::string& text) {
  events_.push_back({t_s, kind, state_, state_, text});
}

std::vector<MissionEvent> Mission::take_events() {
  std::vector<MissionEvent> out;
  out.swap(events_);
  return out;
}

MissionStats Mission::stats() const {
  MissionStats s = stats_;
  s.replan_time_p50_s = percentile(replan_times_s_, 0.50);
  s.replan_time_p99_s = percentile(replan_times_s_, 0.99);
  s.replan_time_max_s = replan_times_s_.empty()
                            ? 0.0
                            : *std::max_element(replan_times_s_.begin(), replan_times_s_.end());
  return s;
}

}  // namespace tunnelfly::mission
