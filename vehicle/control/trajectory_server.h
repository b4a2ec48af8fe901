#pragma once
// Holds the trajectory being executed and turns it into a ReferenceState at each control tick
// (>= 100 Hz). Yaw is a policy of the server, not of the planner: it follows the direction of the
// horizontal reference velocity a preview time ahead on the trajectory when the vehicle moves
// faster than a threshold (so the camera looks down the tunnel, and into a bend rather than at
// its outer wall), rate-limited and smoothed; when slow it holds the last yaw.
#include <memory>

#include "common/math/trajectory.h"
#include "common/math/types.h"
#include "common/params/param_set.h"
#include "common/types/state.h"

namespace tunnelfly::control {

struct TrajectoryServerConfig {
  double yaw_follow_speed_m_s = 0.3;  // horizontal speed above which yaw follows the velocity
  double yaw_follow_fraction = 0.5;   // ... or above this fraction of the cruise speed, if lower
  double yaw_time_constant_s = 0.4;   // first-order smoothing of yaw towards its target
  double yaw_rate_max_rad_s = 1.0;    // rate limit on the reference yaw
  double yaw_preview_s = 0.6;         // how far ahead on the trajectory the heading is read
};

// Declares every field under "control.trajectory.*".
void declare_params(ParamSet& params, TrajectoryServerConfig& config);

class TrajectoryServer {
 public:
  // Starts holding the origin with yaw 0. Throws std::invalid_argument for a bad config.
  explicit TrajectoryServer(const TrajectoryServerConfig& config);

  // Executes trajectory from time t_start_s on (trajectory time 0 = t_start_s). The yaw state
  // continues from where it is. A null trajectory throws std::invalid_argument.
  void set_trajectory(std::shared_ptr<const Trajectory> trajectory, double t_start_s);
  // The speed the trajectories are planned for [m/s] (the operator's setpoint): a slow cruise
  // (0.2 m/s) lowers the speed above which yaw follows the velocity to yaw_follow_fraction of it,
  // so the camera still turns with a bend. 0 (the default): the fixed threshold alone.
  void set_cruise_speed(double v_mps) { cruise_speed_mps_ = v_mps; }
  // Hover at p_world with the given yaw; drops the active trajectory.
  void hold(const Vec3& p_world, double yaw_rad);

  // Reference at time t_s. Advances the yaw filter by the time since the previous call (no advance
  // when time does not move forward), so call it in time order.
  ReferenceState reference(double t_s);

  // True when holding, or when t_s has reached the end of the active trajectory.
  bool finished(double t_s) const;
  // The flat state the vehicle is being asked to follow at t_s (for replanning from it).
  FlatState executing_state(double t_s) const;

  bool has_trajectory() const { return trajectory_ != nullptr; }
  double t_start_s() const { return t_start_s_; }
  double yaw_rad() const { return yaw_rad_; }

 private:
  double follow_speed() const;  // horizontal speed above which yaw follows [m/s]
  double target_yaw(const Vec3& v_world) const;
  Vec3 heading_velocity(double t_s, const Vec3& v_now_world) const;
  double advance_yaw(double target, double dt_s);

  TrajectoryServerConfig config_;
  std::shared_ptr<const Trajectory> trajectory_;
  double t_start_s_ = 0.0;
  Vec3 hold_p_world_ = Vec3::Zero();
  double yaw_rad_ = 0.0;
  double yaw_rate_rad_s_ = 0.0;  // rate applied by the last advance, repeated for dt = 0
  double cruise_speed_mps_ = 0.0;
  double last_t_s_ = 0.0;
  bool has_last_t_ = false;
};

// Wraps an angle to (-pi, pi].
double wrap_angle(double angle_rad);

}  // namespace tunnelfly::control
