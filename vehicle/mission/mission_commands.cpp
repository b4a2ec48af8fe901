// The operator inbox of the mission: confirm, set speed, hold, resume, abort (policy in mission.h).
#include <cmath>
#include <stdexcept>

#include "common/text/number_format.h"
#include "vehicle/mission/maneuvers.h"
#include "vehicle/mission/mission.h"

namespace tunnelfly::mission {
namespace {

// Command ids remembered for duplicate detection (a flight issues a few dozen).
constexpr size_t kRememberedAcks = 4096;

CommandAck accepted(std::string reason) { return {0, CommandResult::kAccepted, std::move(reason)}; }
CommandAck rejected(std::string reason) { return {0, CommandResult::kRejected, std::move(reason)}; }

std::string in_state(MissionState s) {
  return std::string(" in state ") + std::string(to_string(s));
}

}  // namespace

CommandAck Mission::handle(const OperatorCommand& command, double t_s) {
  const auto key = std::make_pair(command.issuer, command.command_id);
  if (const auto it = acks_.find(key); it != acks_.end()) {
    ++stats_.commands_duplicate;
    CommandAck ack = it->second;
    ack.reason = "duplicate; first ack: " + it->second.reason;
    return ack;
  }
  CommandAck ack = execute(command, t_s);
  ack.command_id = command.command_id;
  remember_ack(command, ack);
  const bool ok = ack.result == CommandResult::kAccepted;
  ++(ok ? stats_.commands_accepted : stats_.commands_rejected);
  event(ok ? MissionEvent::Kind::kInfo : MissionEvent::Kind::kWarning, t_s,
        std::string(to_string(command.kind)) + " #" + std::to_string(command.command_id) +
            " from '" + command.issuer + "' " + (ok ? "accepted: " : "rejected: ") + ack.reason);
  return ack;
}

void Mission::remember_ack(const OperatorCommand& command, const CommandAck& ack) {
  const auto key = std::make_pair(command.issuer, command.command_id);
  acks_.emplace(key, ack);
  ack_order_.push_back(key);
  if (ack_order_.size() > kRememberedAcks) {
    acks_.erase(ack_order_.front());
    ack_order_.pop_front();
  }
}

CommandAck Mission::execute(const OperatorCommand& command, double t_s) {
  switch (command.kind) {
    case CommandKind::kConfirmEntrance:
      return confirm(command, t_s);
    case CommandKind::kSetSpeed:
      return set_speed(command, t_s);
    case CommandKind::kHold:
      return hold(command, t_s);
    case CommandKind::kResume:
      return resume(command, t_s);
    case CommandKind::kAbort:
      return abort(command, t_s);
  }
  return rejected("unknown command kind " + std::to_string(static_cast<int>(command.kind)));
}

CommandAck Mission::confirm(const OperatorCommand& command, double t_s) {
  if (state_ != MissionState::kAwaitOperator) {
    return rejected("confirm rejected" + in_state(state_) + ": only accepted in AWAIT_OPERATOR");
  }
  if (held_) return rejected("confirm rejected while held: resume first");
  if (!estimate_healthy_)
    return rejected("confirm rejected: pose estimate unhealthy (" + estimate_health_ + ")");
  try {
    start_approach(t_s);
  } catch (const std::invalid_argument& e) {
    return rejected(std::string("confirm rejected: approach planning failed: ") + e.what());
  }
  const double t_arrive_s = executing_->duration() - config_.approach_run_in_s;
  transition(MissionState::kApproach, t_s,
             "entrance confirmed by '" + command.issuer + "'; approach at " +
                 text::significant3(v_des_mps_) + " m/s, " + text::significant3(t_arrive_s) +
                 " s to the entrance");
  return accepted("approaching the entrance at " + text::significant3(v_des_mps_) + " m/s");
}

CommandAck Mission::set_speed(const OperatorCommand& command, double t_s) {
  const double v = command.value;
  if (!std::isfinite(v) || v < config_.speed_min_mps || v > config_.speed_max_mps) {
    return rejected("speed " + text::significant3(v) + " m/s outside the allowed range [" +
                    text::significant3(config_.speed_min_mps) + ", " +
                    text::significant3(config_.speed_max_mps) + "] m/s");
  }
  if (state_ == MissionState::kExit || state_ == MissionState::kHover ||
      state_ == MissionState::kAbort) {
    return rejected("set-speed rejected" + in_state(state_) + ": the tunnel flight is over");
  }
  const double previous = v_des_mps_;
  v_des_mps_ = v;
  if (inside_tunnel()) {
    return accepted("speed " + text::significant3(v) + " m/s applied at the next replan (within " +
                    text::significant3(config_.replan_period_s) + " s)");
  }
  if (state_ == MissionState::kApproach && !held_) {
    try {
      start_approach(t_s);
    } catch (const std::invalid_argument& e) {
      v_des_mps_ = previous;
      return rejected(std::string("set-speed rejected: approach re-planning failed: ") + e.what());
    }
    return accepted("approach re-planned for " + text::significant3(v) + " m/s");
  }
  return accepted("speed set to " + text::significant3(v) + " m/s");
}

CommandAck Mission::hold(const OperatorCommand&, double t_s) {
  if (inside_tunnel()) {
    return rejected("hold rejected" + in_state(state_) +
                    ": hovering inside the tunnel is unsafe (recirculating downwash, paper Sec. "
                    "III-C); send abort for a controlled stop along the centre line");
  }
  if (state_ == MissionState::kHover || state_ == MissionState::kAbort) {
    return accepted("already hovering" + in_state(state_));
  }
  if (held_) return accepted("already held");
  if (state_ == MissionState::kApproach) {
    const FlatState s = server_.executing_state(t_s);
    const double to_plane_m = (entrance_->center_world - s.p).dot(entrance_->normal_world);
    const double braking_m = stopping_distance(s.v.norm(), config_.deceleration_mps2);
    if (braking_m >= to_plane_m) {
      return rejected("hold rejected: " + text::significant3(to_plane_m) +
                      " m from the entrance, braking needs " + text::significant3(braking_m) +
                      " m and would stop inside; send abort for a controlled stop");
    }
  }
  held_ = true;
  brake_and_hold(t_s);
  return accepted("holding" + in_state(state_) + "; resume continues");
}

CommandAck Mission::resume(const OperatorCommand&, double t_s) {
  if (state_ == MissionState::kStuck) {
    retry_recovery(t_s);
    return accepted("recovering again for up to " + text::significant3(config_.recovery_timeout_s) +
                    " s");
  }
  if (!held_) return rejected("resume rejected: not held" + in_state(state_));
  if (!estimate_healthy_) {
    return rejected("resume rejected: pose estimate unhealthy (" + estimate_health_ + ")");
  }
  held_ = false;
  switch (state_) {
    case MissionState::kTakeoffHover:
    case MissionState::kLocaliseEntrance:
      t_state_entered_s_ = t_s;  // settle / localisation timers restart
      break;
    case MissionState::kApproach:
      try {
        start_approach(t_s);
      } catch (const std::invalid_argument& e) {  // as in confirm: the vehicle keeps holding
        held_ = true;
        return rejected(std::string("resume rejected: approach re-planning failed: ") + e.what());
      }
      break;
    default:
      break;
  }
  return accepted("resumed" + in_state(state_));
}

CommandAck Mission::abort(const OperatorCommand& command, double t_s) {
  const std::string why = "operator abort from '" + command.issuer + "'";
  switch (state_) {
    case MissionState::kAbort:
      return accepted("already aborted");
    case MissionState::kInTunnel:
    case MissionState::kRecover:
    case MissionState::kStuck:
      safe_stop(t_s, why);
      return accepted("decelerating along the centre line to a stop");
    case MissionState::kExit:
      stats_.abort_reason = why;
      transition(MissionState::kAbort, t_s,
                 why + " during the exit; the exit deceleration continues");
      return accepted("the exit deceleration continues to a stop");
    default:
      stats_.abort_reason = why;
      held_ = false;
      brake_and_hold(t_s);
      transition(MissionState::kAbort, t_s, why + "; holding");
      return accepted("holding in place");
  }
}

}  // namespace tunnelfly::mission
