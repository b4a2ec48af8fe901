// Intra- and post-tunnel part of the mission: 10 Hz peri-replanning, exit detection, the safe stop
// and the post-planning deceleration (paper Sec. III-A).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/text/number_format.h"
#include "vehicle/mission/maneuvers.h"
#include "vehicle/mission/mission.h"

namespace tunnelfly::mission {
namespace {

KinematicState kinematic(const FlatState& s) { return {s.p, s.v, s.a}; }

// Replanning is due at or after this instant; absorbs the rounding of t = k * dt.
constexpr double kScheduleSlack = 1e-9;

}  // namespace

void Mission::step_in_tunnel(const MissionInputs& in) {
  const double t = in.t_s;
  if (!executing_) {
    begin_recovery(t, "no executing trajectory inside the tunnel");
    return;
  }
  if (!check_clearance(in)) return;
  std::string why;
  if (exit_reached(in, &why)) {
    begin_exit(t, why);
    return;
  }
  extend_trail(t);
  replan_if_due(in);
  if (state_ == MissionState::kInTunnel) check_horizon(t);
}

bool Mission::replan_if_due(const MissionInputs& in) {
  const double t = in.t_s;
  if (t + kScheduleSlack < next_replan_s_) return false;
  while (next_replan_s_ <= t + kScheduleSlack) next_replan_s_ += config_.replan_period_s;
  return replan(in);
}

bool Mission::replan(const MissionInputs& in) {
  const double t = in.t_s;
  ++stats_.replans;
  planning::PlanResult result;
  if (!in.field) {
    result.detail = "no distance field";
  } else {
    // While hovering (RECOVER) there is no executing trajectory: plan from the hover point.
    const FlatState start = executing_ ? planner_.start_for_replan(*executing_, t - executing_t0_s_)
                                       : server_.executing_state(t);
    try {
      result =
          planner_.plan(start, v_des_mps_, in.tunnel_dimension_m, *in.field, travel_dir_world_);
    } catch (const std::invalid_argument& e) {
      result.detail = std::string("planner rejected its input: ") + e.what();
    }
  }
  record_plan_time(result);
  if (result.center_line.stop == planning::CenterLineStop::kExitReached)
    note_exit(result.center_line, in.tunnel_dimension_m);
  last_attempt_ = result;

  if (result.ok() && executing_reaches_further(result, in, t)) {
    ++stats_.shorter_plans_skipped;
    consecutive_failures_ = 0;  // the planner works; the map ahead is just short for now
    return false;
  }
  if (result.ok()) {
    take_plan(std::move(result), t);
    return true;
  }
  if (result.status == planning::PlanStatus::kExitAhead) return false;  // the plan runs there
  ++consecutive_failures_;
  ++stats_.replan_failures;
  stats_.max_consecutive_failures =
      std::max(stats_.max_consecutive_failures, consecutive_failures_);
  last_failure_ = std::string(planning::to_string(result.status)) + ": " + result.detail;
  if (consecutive_failures_ == 1 && state_ == MissionState::kInTunnel) {
    event(MissionEvent::Kind::kWarning, t,
          "replan failed, flying on the last trajectory (stops in known space if the horizon "
          "runs out): " +
              last_failure_);
  }
  return false;
}

void Mission::take_plan(planning::PlanResult result, double t_s) {
  auto planned = std::make_shared<const PiecewiseQuintic>(*result.trajectory);
  if (executing_) {  // the plan starts at the commit point (TunnelPlanner::start_for_replan)
    execute_trajectory(SplicedTrajectory::make(executing_, t_s - executing_t0_s_,
                                               planner_.commit_time_s(), planned),
                       t_s);
    last_plan_start_s_ = planner_.replan_start_time(t_s);
  } else {  // from a hover: the plan starts at the hover point now
    execute_trajectory(planned, t_s);
    last_plan_start_s_ = t_s;
  }
  note_travel_direction(result.center_line);
  consecutive_failures_ = 0;
  ++stats_.replans_ok;
  const double v = result.v_plan_mps;
  if (!(stats_.min_plan_speed_mps <= v)) stats_.min_plan_speed_mps = v;
  const bool governed = v < v_des_mps_ - 1e-9;
  if (governed && !governed_) {
    ++stats_.governor_slowdowns;
    event(MissionEvent::Kind::kInfo, t_s,
          "known horizon " + text::significant3(result.horizon_m) + " m: slowing to " +
              text::significant3(v) + " m/s (v_des " + text::significant3(v_des_mps_) + ")");
  } else if (!governed && governed_) {
    event(MissionEvent::Kind::kInfo, t_s,
          "horizon clear again: back to " + text::significant3(v) + " m/s");
  }
  governed_ = governed;
  last_plan_ = std::move(result);
}

double Mission::remaining_path_m(double t_s) const {
  if (!executing_) return 0.0;
  constexpr double kStepS = 0.05;
  const double end = executing_->duration();
  double tau = std::clamp(t_s - executing_t0_s_, 0.0, end), length = 0.0;
  Vec3 p = executing_->sample(tau).p;
  while (tau < end) {
    tau = std::min(end, tau + kStepS);
    const Vec3 q = executing_->sample(tau).p;
    length += (q - p).norm();
    p = q;
  }
  return length;
}

void Mission::check_horizon(double t_s) {
  const planning::SpeedGovernorConfig& g = planner_.config().governor;
  const double speed = server_.executing_state(t_s).v.norm();
  const double braking_m = speed * speed / (2.0 * g.braking_mps2) + g.stop_margin_m;
  const double left_m = remaining_path_m(t_s);
  if (left_m > braking_m) return;
  if (exit_point_dir_) {
    begin_exit(t_s, "executing trajectory ends at the exit found by the centre line");
    return;
  }
  std::string why = "the executing trajectory has " + text::significant3(left_m) +
                    " m of known path left, the braking distance from " +
                    text::significant3(speed) + " m/s";
  if (consecutive_failures_ > 0) {
    why += "; " + std::to_string(consecutive_failures_) + " replans failed, last: " + last_failure_;
  }
  begin_recovery(t_s, why);
}

bool Mission::executing_reaches_further(const planning::PlanResult& planned,
                                        const MissionInputs& in, double t_s) const {
  if (!executing_ || !in.field) return false;
  if (planned.center_line.stop == planning::CenterLineStop::kExitReached) return false;
  // Compared as path: a governed plan is slower, so its duration says nothing of its reach.
  const double from_s = planner_.replan_start_time(t_s - executing_t0_s_);
  const double executing_left_m = remaining_path_m(executing_t0_s_ + from_s);
  if (planned.center_line.length_m + config_.keep_horizon_margin_m > executing_left_m) {
    return false;
  }
  constexpr double kCheckStepS = 0.05;
  for (double tau = from_s; tau <= executing_->duration(); tau += kCheckStepS) {
    const Vec3 p = executing_->sample(tau).p;
    if (!in.field->is_known(p) || in.field->distance(p) < config_.min_clearance_m) return false;
  }
  return true;
}

void Mission::record_plan_time(const planning::PlanResult& result) {
  const double dt = result.timings.total_s;
  replan_times_s_.push_back(dt);
  if (dt > config_.replan_overrun_budget_s) {
    ++stats_.replan_overruns;
    event(MissionEvent::Kind::kWarning, t_now_s_,
          "replan took " + text::significant3(dt * 1e3) + " ms, over the " +
              text::significant3(config_.replan_overrun_budget_s * 1e3) + " ms budget");
  }
}

void Mission::note_exit(const planning::CenterLine& line, double tunnel_dimension_m) {
  if (line.waypoints_world.empty()) return;
  const Vec3& p_exit = line.waypoints_world.back();
  if (!exit_point_dir_) {
    event(MissionEvent::Kind::kInfo, t_now_s_,
          "centre line reached the exit at " + text::vec3(p_exit) + ": " + line.detail);
    first_exit_world_ = p_exit;
  } else if ((p_exit - first_exit_world_).norm() > tunnel_dimension_m) {
    // Later lines refine the exit; one found a tunnel dimension beyond the first is a target
    // moving with the vehicle (each line starting in the open finds the open a little further
    // on), and following it flew the vehicle away (gen_31337_26 at 15 Hz mapping).
    return;
  }
  exit_point_dir_ = std::make_pair(p_exit, line.end_direction_world.normalized());
}

bool Mission::exit_reached(const MissionInputs& /*in*/, std::string* why) const {
  if (exit_point_dir_) {
    const auto& [p_exit, dir] = *exit_point_dir_;
    const double along_m = (p_vehicle_world_ - p_exit).dot(dir);
    if (along_m >= -config_.exit_margin_m) {
      *why = "vehicle " + text::significant3(-along_m) + " m before the exit point " +
             text::vec3(p_exit) + " of the centre line";
      return true;
    }
  }
  // Only the centre line decides: a wide EDF at the vehicle alone may be a hole in the map's
  // wall, which the line's exit confirmation (an observed ring beyond the walls) tells apart.
  return false;
}

void Mission::begin_exit(double t_s, const std::string& why) {
  stats_.t_exit_s = t_s;
  stats_.exit_reason = why;
  const FlatState s = server_.executing_state(t_s);
  Vec3 dir = entrance_->normal_world;
  if (exit_point_dir_) {
    dir = exit_point_dir_->second;
  } else if (s.v.norm() > 0.05) {
    dir = s.v.normalized();
  }
  // Level out: past the exit there is no floor or ceiling to follow, and the centre line's last
  // direction out of a descending tube (noisy, steeper than the tube: measured 25 deg out of a
  // 14 deg descent) aimed the 1 m run-out and the braking at the ground.
  if (dir.head<2>().norm() > 0.1) dir = Vec3(dir.x(), dir.y(), 0.0).normalized();
  auto stop = stop_along_path(kinematic(s), {s.p, s.p + dir}, config_.exit_runout_m,
                              config_.deceleration_mps2);
  if (stop) {
    execute_trajectory(std::move(stop), t_s);
  } else {
    hold_at(s.p);
  }
  transition(MissionState::kExit, t_s,
             "exit: " + why + "; running out " + text::significant3(config_.exit_runout_m) +
                 " m along " + text::vec3(dir) + ", braking at " +
                 text::significant3(config_.deceleration_mps2) + " m/s^2");
}

void Mission::safe_stop(double t_s, const std::string& why) {
  stats_.abort_reason = why;
  held_ = false;
  const FlatState s = server_.executing_state(t_s);
  const std::vector<Vec3> path =
      last_plan_ ? last_plan_->center_line.waypoints_world : std::vector<Vec3>{};
  auto stop = stop_along_path(kinematic(s), path, 0.0, config_.deceleration_mps2);
  if (stop) {
    execute_trajectory(std::move(stop), t_s);
  } else {
    hold_at(s.p);
  }
  transition(MissionState::kAbort, t_s,
             "safe stop inside the tunnel: " + why + "; decelerating along the centre line");
}

}  // namespace tunnelfly::mission
