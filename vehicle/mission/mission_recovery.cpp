// RECOVER and STUCK: what the mission does when the known centre line ahead is too short to fly
// on. The vehicle brakes along its executing trajectory to a stop in known free space, hovers
// facing the travel direction (then a little to either side, so the camera sees past a bend
// wall that hides the tunnel), keeps mapping and replanning, and flies on as soon as a plan
// succeeds. A bounded time without one is STUCK: hovering, with the reason, for the operator.
#include <cmath>

#include "common/text/number_format.h"
#include "vehicle/mission/maneuvers.h"
#include "vehicle/mission/mission.h"

namespace tunnelfly::mission {
namespace {

KinematicState kinematic(const FlatState& s) { return {s.p, s.v, s.a}; }

// Positions of `trajectory` from tau to its end every 0.05 s: the path a stop brakes along.
std::vector<Vec3> path_from(const Trajectory& trajectory, double tau) {
  std::vector<Vec3> path;
  for (double t = tau; t < trajectory.duration(); t += 0.05) path.push_back(trajectory.sample(t).p);
  path.push_back(trajectory.sample(trajectory.duration()).p);
  return path;
}

double yaw_towards(const Vec3& dir_world, double fallback) {
  return dir_world.head<2>().norm() > 0.1 ? std::atan2(dir_world.y(), dir_world.x()) : fallback;
}

}  // namespace

void Mission::note_travel_direction(const planning::CenterLine& line) {
  // Along the tunnel as the centre line found it, where the plan starts: never the instantaneous
  // velocity, which a stop's last wobble or a start from rest can point backwards.
  const std::vector<Vec3>& dirs = line.direction_world;
  const Vec3 d = dirs.size() >= 2 ? dirs[1] : line.end_direction_world;
  if (d.norm() > 0.5) travel_dir_world_ = d.normalized();
}

void Mission::extend_trail(double t_s) {
  constexpr double kSpacingM = 0.05;
  constexpr size_t kMaxPoints = 60;
  const Vec3 p = server_.executing_state(t_s).p;
  if (!trail_.empty() && (p - trail_.back()).norm() < kSpacingM) return;
  trail_.push_back(p);
  if (trail_.size() > kMaxPoints) trail_.erase(trail_.begin());
}

bool Mission::start_retreat(double t_s) {
  if (config_.recovery_retreat_m <= 0.0) return false;
  // Walking pace, well below the speed at which the reference yaw starts following the
  // velocity, so the camera keeps facing the way on while backing off.
  constexpr double kRetreatSpeedMps = 0.1;
  auto back = retreat_along(trail_, server_.executing_state(t_s).p, config_.recovery_retreat_m,
                            kRetreatSpeedMps, planner_.config().governor.accel_mps2);
  if (!back) return false;
  retreated_ = retreating_ = true;
  execute_trajectory(std::move(back), t_s);
  event(MissionEvent::Kind::kInfo, t_s,
        "backing off " + text::significant3(config_.recovery_retreat_m) +
            " m along the path flown to see the space right ahead (closer than the depth "
            "camera's minimum range)");
  return true;
}

void Mission::begin_recovery(double t_s, const std::string& why) {
  ++stats_.recovery_stops;
  retreated_ = retreating_ = false;
  look_index_ = 0;
  next_look_s_ = t_s;
  const FlatState s = server_.executing_state(t_s);
  const bool progressed =
      !recovery_origin_ || (s.p - *recovery_origin_).norm() > config_.recovery_min_progress_m;
  if (progressed) {
    recovery_origin_ = s.p;
    recovery_since_s_ = t_s;
  }
  const planning::SpeedGovernorConfig& g = planner_.config().governor;
  std::shared_ptr<const PiecewiseQuintic> stop;
  if (executing_) {
    stop = stop_along_path(kinematic(s), path_from(*executing_, t_s - executing_t0_s_), 0.0,
                           g.braking_mps2);
  }
  if (stop) {
    execute_trajectory(std::move(stop), t_s);
  } else {
    hold_at(s.p);
  }
  next_replan_s_ = t_s + config_.replan_period_s;
  const double left_s = config_.recovery_timeout_s - (t_s - recovery_since_s_);
  transition(MissionState::kRecover, t_s,
             "stopping in known free space: " + why +
                 "; hovering, mapping and replanning to fly on (STUCK in " +
                 text::significant3(left_s) + " s" +
                 (progressed ? std::string() : " unless it gets past this stop") + ")");
}

void Mission::retry_recovery(double t_s) {
  recovery_since_s_ = t_s;
  recovery_origin_ = server_.executing_state(t_s).p;
  retreated_ = false;
  look_index_ = 0;
  next_look_s_ = t_s;
  next_replan_s_ = t_s;
  transition(MissionState::kRecover, t_s, "operator resume: recovering again");
}

void Mission::step_recover(const MissionInputs& in) {
  const double t = in.t_s;
  if (!check_clearance(in)) return;
  std::string why;
  if (exit_reached(in, &why)) {
    begin_exit(t, why);
    return;
  }
  if (executing_ && server_.finished(t)) {
    hold_at(server_.executing_state(t).p);
    retreating_ = false;
  }
  if (!executing_) look_around(t);
  if (retreating_) return;  // a plan spliced onto the way back would start moving backwards
  if (replan_if_due(in)) {
    ++stats_.recoveries;
    transition(MissionState::kInTunnel, t,
               "flying on after " + text::significant3(t - t_state_entered_s_) +
                   " s: " + text::significant3(last_plan_->center_line.length_m) +
                   " m of centre line at " + text::significant3(last_plan_->v_plan_mps) + " m/s");
    return;
  }
  if (t - recovery_since_s_ < config_.recovery_timeout_s) return;
  // The stop's own reason is in its event; the replan that kept failing says why it stays.
  stats_.stuck_reason = "no progress past " + text::significant3(config_.recovery_min_progress_m) +
                        " m for " + text::significant3(t - recovery_since_s_) +
                        " s after stopping (" + std::to_string(stats_.recovery_stops) +
                        " stops); last replan: " +
                        (last_failure_.empty() ? std::string("none failed") : last_failure_);
  if (executing_) hold_at(server_.executing_state(t).p);
  transition(MissionState::kStuck, t,
             "stuck: " + stats_.stuck_reason + "; hovering, send resume to retry or abort");
}

void Mission::look_around(double t_s) {
  // Facing the travel direction, then look_angle to the left, then to the right, and again.
  if (t_s + 1e-9 < next_look_s_) return;
  next_look_s_ = t_s + config_.recovery_look_period_s;
  if (look_index_ == 1 && !retreated_ && start_retreat(t_s)) return;
  static constexpr double kSides[] = {0.0, 1.0, -1.0};
  const double yaw = yaw_towards(travel_dir_world_, server_.yaw_rad()) +
                     kSides[look_index_ % 3] * config_.recovery_look_angle_rad;
  ++look_index_;
  server_.hold(server_.executing_state(t_s).p, yaw);
}

}  // namespace tunnelfly::mission
