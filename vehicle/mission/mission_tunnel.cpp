// Intra- and post-tunnel part of the mission: 10 Hz peri-replanning, exit detection, the safe stop
// and the post-planning deceleration (paper Sec. III-A).
#include <cmath>
#include <stdexcept>

#include "vehicle/mission/maneuvers.h"
#include "vehicle/mission/mission.h"
#include "vehicle/mission/text.h"

namespace tunnelfly::mission {
namespace {

KinematicState kinematic(const FlatState& s) { return {s.p, s.v, s.a}; }

// Replanning is due at or after this instant; absorbs the rounding of t = k * dt.
constexpr double kScheduleSlack = 1e-9;

}  // namespace

void Mission::step_in_tunnel(const MissionInputs& in) {
  const double t = in.t_s;
  if (!executing_) {
    safe_stop(t, "no executing trajectory inside the tunnel");
    return;
  }
  if (!check_clearance(in)) return;
  std::string why;
  if (exit_reached(in, &why)) {
    begin_exit(t, why);
    return;
  }
  if (t + kScheduleSlack >= next_replan_s_) {
    replan(in);
    if (state_ != MissionState::kInTunnel) return;
    while (next_replan_s_ <= t + kScheduleSlack) next_replan_s_ += config_.replan_period_s;
  }
  const double remaining_s = executing_t0_s_ + executing_->duration() - t;
  if (remaining_s >= config_.trajectory_reserve_s) return;
  if (exit_point_dir_) {
    begin_exit(t, "executing trajectory ends at the exit found by the centre line");
  } else {
    safe_stop(t, "executing trajectory ends in " + text::num(remaining_s) +
                     " s without a new plan (" + std::to_string(consecutive_failures_) +
                     " consecutive replan failures)");
  }
}

void Mission::replan(const MissionInputs& in) {
  const double t = in.t_s;
  ++stats_.replans;
  planning::PlanResult result;
  if (!in.field) {
    result.detail = "no distance field";
  } else {
    const FlatState start = planner_.start_for_replan(*executing_, t - executing_t0_s_);
    try {
      result = planner_.plan(start, v_des_mps_, in.tunnel_dimension_m, *in.field);
    } catch (const std::invalid_argument& e) {
      result.detail = std::string("planner rejected its input: ") + e.what();
    }
  }
  record_plan_time(result);
  if (result.center_line.stop == planning::CenterLineStop::kExitReached)
    note_exit(result.center_line);
  last_attempt_ = result;

  if (result.ok() && executing_reaches_further(result, in, t)) {
    ++stats_.shorter_plans_skipped;
    consecutive_failures_ = 0;  // the planner works; the map ahead is just short for now
    return;
  }
  if (result.ok()) {
    const double commit_s = planner_.config().commit_time_s;
    auto planned = std::make_shared<const PiecewiseQuintic>(*result.trajectory);
    execute_trajectory(SplicedTrajectory::make(executing_, t - executing_t0_s_, commit_s, planned),
                       t);
    consecutive_failures_ = 0;
    ++stats_.replans_ok;
    last_plan_ = std::move(result);
    last_plan_start_s_ = t + commit_s;
    return;
  }
  const bool exit_ahead = result.status == planning::PlanStatus::kTooShort &&
                          result.center_line.stop == planning::CenterLineStop::kExitReached;
  if (exit_ahead) return;  // not a failure: the last plan already runs to the exit
  ++consecutive_failures_;
  ++stats_.replan_failures;
  stats_.max_consecutive_failures =
      std::max(stats_.max_consecutive_failures, consecutive_failures_);
  const std::string what = std::string(planning::to_string(result.status)) + ": " + result.detail;
  event(MissionEvent::Kind::kWarning, t,
        "replan failed (" + std::to_string(consecutive_failures_) + "/" +
            std::to_string(config_.max_replan_failures) +
            "), keeping the last trajectory: " + what);
  if (consecutive_failures_ >= config_.max_replan_failures) {
    safe_stop(
        t, std::to_string(consecutive_failures_) + " consecutive replan failures, last: " + what);
  }
}

bool Mission::executing_reaches_further(const planning::PlanResult& planned,
                                        const MissionInputs& in, double t_s) const {
  if (!executing_ || !in.field) return false;
  if (planned.center_line.stop == planning::CenterLineStop::kExitReached) return false;
  const double from_s = t_s - executing_t0_s_ + planner_.config().commit_time_s;
  const double executing_left_s = executing_->duration() - from_s;
  if (planned.trajectory->duration() + config_.keep_horizon_margin_s > executing_left_s) {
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
          "replan took " + text::num(dt * 1e3) + " ms, over the " +
              text::num(config_.replan_overrun_budget_s * 1e3) + " ms budget");
  }
}

void Mission::note_exit(const planning::CenterLine& line) {
  if (line.waypoints_world.empty()) return;
  if (!exit_point_dir_) {
    event(MissionEvent::Kind::kInfo, t_now_s_,
          "centre line reached the exit at " + text::vec(line.waypoints_world.back()) + ": " +
              line.detail);
  }
  exit_point_dir_ =
      std::make_pair(line.waypoints_world.back(), line.end_direction_world.normalized());
}

bool Mission::exit_reached(const MissionInputs& in, std::string* why) const {
  if (exit_point_dir_) {
    const auto& [p_exit, dir] = *exit_point_dir_;
    const double along_m = (p_vehicle_world_ - p_exit).dot(dir);
    if (along_m >= -config_.exit_margin_m) {
      *why = "vehicle " + text::num(-along_m) + " m before the exit point " + text::vec(p_exit) +
             " of the centre line";
      return true;
    }
  }
  // Algorithm 1's own stop rule at the vehicle, once clear of the entrance mouth.
  const double open_m = 0.5 * in.tunnel_dimension_m + config_.exit_clearance_margin_m;
  const double travelled_m = (p_vehicle_world_ - entrance_->center_world).norm();
  if (std::isfinite(in.clearance_m) && in.clearance_m > open_m &&
      travelled_m > in.tunnel_dimension_m) {
    *why = "EDF at the vehicle " + text::num(in.clearance_m) +
           " m exceeds D/2 + margin = " + text::num(open_m) + " m";
    return true;
  }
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
  auto stop = stop_along_path(kinematic(s), {s.p, s.p + dir}, config_.exit_runout_m,
                              config_.deceleration_mps2);
  if (stop) {
    execute_trajectory(std::move(stop), t_s);
  } else {
    hold_at(s.p);
  }
  transition(MissionState::kExit, t_s,
             "exit: " + why + "; running out " + text::num(config_.exit_runout_m) + " m along " +
                 text::vec(dir) + ", braking at " + text::num(config_.deceleration_mps2) +
                 " m/s^2");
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
