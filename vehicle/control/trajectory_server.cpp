#include "vehicle/control/trajectory_server.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace tunnelfly::control {

double wrap_angle(double angle_rad) {
  const double two_pi = 2.0 * std::numbers::pi;
  double a = std::fmod(angle_rad + std::numbers::pi, two_pi);
  if (a < 0.0) a += two_pi;
  a -= std::numbers::pi;
  return a == -std::numbers::pi ? std::numbers::pi : a;
}

void declare_params(ParamSet& params, TrajectoryServerConfig& c) {
  const std::string p = "control.trajectory.";
  params.add(&c.yaw_follow_speed_m_s,
             {p + "yaw_follow_speed", 0.01, 5.0, "m/s",
              "Horizontal reference speed above which yaw follows the velocity; below it the "
              "heading is ill-defined (hover, climb) and the last yaw is held."});
  params.add(
      &c.yaw_follow_fraction,
      {p + "yaw_follow_fraction", 0.05, 1.0, "1",
       "Yaw also follows above this fraction of the cruise speed when that is lower than "
       "yaw_follow_speed: at a 0.2 m/s cruise the fixed 0.3 m/s never let the camera turn "
       "into a bend, and the vehicle flew curved tunnels sideways into their walls (8 of 12 "
       "flights at 0.2 m/s in curved_2 and curved_3, tunnelfly-sweep, session 15). 0.5 keeps "
       "the 0.3 m/s threshold for cruises of 0.6 m/s and up."});
  params.add(&c.yaw_time_constant_s,
             {p + "yaw_time_constant", 0.01, 5.0, "s",
              "First-order smoothing of yaw towards the velocity heading: removes steps when the "
              "heading appears or the planner's path kinks."});
  params.add(&c.yaw_rate_max_rad_s,
             {p + "yaw_rate_max", 0.05, 6.0, "rad/s",
              "Reference yaw-rate limit: keeps camera motion blur and VIO feature loss bounded."});
  params.add(&c.yaw_preview_s,
             {p + "yaw_preview", 0.0, 2.0, "s",
              "The heading is read from the reference velocity this far ahead on the trajectory. "
              "A first-order filter of time constant tau trails a turning heading by tau, so in a "
              "bend yaw lagged by omega * tau (about 14 deg at 1 m/s, r = 1.6 m) and the camera "
              "watched the outer wall while the inner wall ahead stayed unmapped. A preview of "
              "tau cancels the lag; 1.5 tau turns the camera omega * tau / 2 (7 deg) into the "
              "bend, toward the inner wall that hides the way on, as a driver looks into a "
              "corner. 0.4 s still let 4 of 208 generated worlds touch or stop in tight bends "
              "(r/D 1.2-1.6) that 0.6 s flies clean. 0 follows the velocity now."});
}

TrajectoryServer::TrajectoryServer(const TrajectoryServerConfig& config) : config_(config) {
  if (!(config_.yaw_time_constant_s > 0.0))
    throw std::invalid_argument("TrajectoryServerConfig: yaw_time_constant_s=" +
                                std::to_string(config_.yaw_time_constant_s) + " must be > 0");
  if (!(config_.yaw_rate_max_rad_s > 0.0))
    throw std::invalid_argument("TrajectoryServerConfig: yaw_rate_max_rad_s=" +
                                std::to_string(config_.yaw_rate_max_rad_s) + " must be > 0");
  if (!(config_.yaw_preview_s >= 0.0))
    throw std::invalid_argument("TrajectoryServerConfig: yaw_preview_s=" +
                                std::to_string(config_.yaw_preview_s) + " must be >= 0");
  if (!(config_.yaw_follow_speed_m_s >= 0.0))
    throw std::invalid_argument("TrajectoryServerConfig: yaw_follow_speed_m_s=" +
                                std::to_string(config_.yaw_follow_speed_m_s) + " must be >= 0");
}

void TrajectoryServer::set_trajectory(std::shared_ptr<const Trajectory> trajectory,
                                      double t_start_s) {
  if (!trajectory) throw std::invalid_argument("TrajectoryServer::set_trajectory: null trajectory");
  if (!std::isfinite(t_start_s))
    throw std::invalid_argument("TrajectoryServer::set_trajectory: t_start_s is not finite");
  trajectory_ = std::move(trajectory);
  t_start_s_ = t_start_s;
}

void TrajectoryServer::hold(const Vec3& p_world, double yaw_rad) {
  trajectory_.reset();
  hold_p_world_ = p_world;
  yaw_rad_ = wrap_angle(yaw_rad);
  yaw_rate_rad_s_ = 0.0;
}

FlatState TrajectoryServer::executing_state(double t_s) const {
  if (!trajectory_) {
    FlatState hover;
    hover.p = hold_p_world_;
    return hover;
  }
  return trajectory_->sample(t_s - t_start_s_);
}

bool TrajectoryServer::finished(double t_s) const {
  return !trajectory_ || t_s - t_start_s_ >= trajectory_->duration();
}

double TrajectoryServer::follow_speed() const {
  const double relative = config_.yaw_follow_fraction * cruise_speed_mps_;
  return relative > 0.0 ? std::min(config_.yaw_follow_speed_m_s, relative)
                        : config_.yaw_follow_speed_m_s;
}

double TrajectoryServer::target_yaw(const Vec3& v_world) const {
  const double horizontal_speed = std::hypot(v_world.x(), v_world.y());
  if (horizontal_speed <= follow_speed()) return yaw_rad_;
  return std::atan2(v_world.y(), v_world.x());
}

double TrajectoryServer::advance_yaw(double target, double dt_s) {
  // Exact discretisation of the first-order filter, then the rate limit; returns the rate applied.
  if (dt_s <= 0.0) return yaw_rate_rad_s_;
  const double error = wrap_angle(target - yaw_rad_);
  const double step_filter = error * (1.0 - std::exp(-dt_s / config_.yaw_time_constant_s));
  const double step_max = config_.yaw_rate_max_rad_s * dt_s;
  const double step = std::clamp(step_filter, -step_max, step_max);
  yaw_rad_ = wrap_angle(yaw_rad_ + step);
  yaw_rate_rad_s_ = step / dt_s;
  return yaw_rate_rad_s_;
}

Vec3 TrajectoryServer::heading_velocity(double t_s, const Vec3& v_now_world) const {
  if (!trajectory_ || config_.yaw_preview_s <= 0.0) return v_now_world;
  // Clamped to the trajectory's end, where a stop has no heading: then the velocity now.
  const double tau = std::min(t_s - t_start_s_ + config_.yaw_preview_s, trajectory_->duration());
  const Vec3 v_ahead = trajectory_->sample(tau).v;
  return std::hypot(v_ahead.x(), v_ahead.y()) > follow_speed() ? v_ahead : v_now_world;
}

ReferenceState TrajectoryServer::reference(double t_s) {
  const double dt_s = has_last_t_ ? t_s - last_t_s_ : 0.0;
  if (!has_last_t_ || dt_s > 0.0) {
    last_t_s_ = t_s;
    has_last_t_ = true;
  }
  const FlatState flat = executing_state(t_s);
  ReferenceState ref;
  ref.t_s = t_s;
  ref.p_world = flat.p;
  ref.v_world = flat.v;
  ref.a_world = flat.a;
  ref.j_world = flat.j;
  ref.yaw_rate_rad_s = advance_yaw(target_yaw(heading_velocity(t_s, flat.v)), dt_s);
  ref.yaw_rad = yaw_rad_;
  return ref;
}

}  // namespace tunnelfly::control
