#include "vehicle/sim/flight_controller/sim_flight_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace tunnelfly::sim {
namespace {

Vec3 clamp_each(const Vec3& v, const Vec3& limit) { return v.cwiseMax(-limit).cwiseMin(limit); }

// Attitude error split into tilt and yaw (Brescianini & D'Andrea 2018, tilt-prioritised): the tilt
// part is the shortest rotation taking body z to the desired z, expressed in the body frame (its
// axis is perpendicular to body z); the yaw part is the remaining rotation about z. Rates built
// from them move the thrust axis straight to its target whatever the yaw error; a plain quaternion
// error with unequal roll/pitch and yaw gains swings the thrust axis during a large yaw change.
struct AttitudeError {
  Vec3 tilt_body = Vec3::Zero();  // 2 * vector part of the tilt error quaternion (~ axis * angle)
  double yaw_rad = 0.0;           // about body z, in (-pi, pi]
};

AttitudeError attitude_error(const Quat& q, const Quat& q_des) {
  const Vec3 z = q * Vec3::UnitZ();
  const Vec3 z_des = q_des * Vec3::UnitZ();
  // Opposite axes have no unique shortest rotation: tilt about body x, a choice that is as good as
  // any.
  const Quat q_tilt_world = z.dot(z_des) > -0.999999
                                ? Quat::FromTwoVectors(z, z_des)
                                : Quat(Eigen::AngleAxisd(std::numbers::pi, q * Vec3::UnitX()));
  Quat q_tilt_body = q.conjugate() * q_tilt_world * q;
  if (q_tilt_body.w() < 0.0) q_tilt_body.coeffs() *= -1.0;
  Quat q_yaw = (q_tilt_world * q).conjugate() * q_des;  // pure rotation about the tilted body z
  if (q_yaw.w() < 0.0) q_yaw.coeffs() *= -1.0;
  return {2.0 * q_tilt_body.vec(), 2.0 * std::atan2(q_yaw.z(), q_yaw.w())};
}

void require_positive(double value, const char* name) {
  if (!(value > 0.0))
    throw std::invalid_argument(std::string("SimFlightControllerConfig: ") + name + "=" +
                                std::to_string(value) + " must be > 0");
}

}  // namespace

void declare_params(ParamSet& params, SimFlightControllerConfig& c) {
  const std::string p = "sim.flight_controller.";
  params.add(&c.rate_hz, {p + "rate_hz", 50.0, 4000.0, "Hz",
                          "Inner-loop rate; hobby and DJI flight controllers run attitude/rate at "
                          "400-1000 Hz."});
  params.add(&c.att_gain_rp,
             {p + "att_gain_rp", 0.0, 50.0, "1/s",
              "Roll/pitch attitude-error to rate gain: ~8 rad/s attitude bandwidth, "
              "3-4x the position loop."});
  params.add(&c.att_gain_yaw,
             {p + "att_gain_yaw", 0.0, 50.0, "1/s",
              "Yaw attitude gain, lower because yaw authority (drag torque) is small."});
  params.add(&c.rate_kp_rp,
             {p + "rate_kp_rp", 0.0, 200.0, "1/s",
              "Roll/pitch rate gain (times inertia): below 1/tau of a 20-35 ms motor."});
  params.add(&c.rate_ki_rp,
             {p + "rate_ki_rp", 0.0, 500.0, "1/s^2",
              "Roll/pitch rate integral: removes torque offsets (CoM, motor mismatch)."});
  params.add(&c.rate_kd_rp, {p + "rate_kd_rp", 0.0, 5.0, "1",
                             "Roll/pitch rate derivative on the measurement; off by default."});
  params.add(&c.rate_kp_yaw,
             {p + "rate_kp_yaw", 0.0, 200.0, "1/s", "Yaw rate gain (times inertia)."});
  params.add(&c.rate_ki_yaw,
             {p + "rate_ki_yaw", 0.0, 500.0, "1/s^2", "Yaw rate integral gain."});
  params.add(&c.rate_integral_limit,
             {p + "rate_integral_limit", 0.0, 500.0, "rad/s^2",
              "Anti-windup bound on the rate integral's angular acceleration."});
  params.add(&c.d_cutoff_hz,
             {p + "d_cutoff_hz", 1.0, 500.0, "Hz",
              "Low-pass cutoff on the measured angular acceleration of the D term."});
  params.add(&c.max_rate_rp, {p + "max_rate_rp", 0.1, 30.0, "rad/s",
                              "Roll/pitch rate limit of the attitude loop."});
  params.add(&c.max_rate_yaw,
             {p + "max_rate_yaw", 0.1, 30.0, "rad/s", "Yaw rate limit of the attitude loop."});
}

MixerGeometry mixer_geometry(const QuadrotorParams& params) {
  MixerGeometry g;
  for (int i = 0; i < kNumRotors; ++i) {
    g.rotor_position_body[i] = rotor_position_body(params, i);
    // A rotor spinning counter-clockwise (+z_body) pushes the body the other way round.
    g.yaw_torque_sign[i] = -static_cast<double>(kRotorSpinDirection[i]);
  }
  g.k_f = params.thrust_coefficient;
  g.k_m = params.torque_coefficient;
  g.w_min_rad_s = params.motor_speed_min_rad_s;
  g.w_max_rad_s = params.motor_speed_max_rad_s;
  return g;
}

SimFlightController::SimFlightController(const SimFlightControllerConfig& config,
                                         const QuadrotorParams& airframe)
    : config_(config), inertia_body_(inertia_matrix(airframe)), mixer_(mixer_geometry(airframe)) {
  require_positive(config_.rate_hz, "rate_hz");
  require_positive(config_.d_cutoff_hz, "d_cutoff_hz");
  require_positive(config_.max_rate_rp, "max_rate_rp");
  require_positive(config_.max_rate_yaw, "max_rate_yaw");
  reset();
}

void SimFlightController::reset() {
  command_.reset();
  motor_command_.w_rad_s.fill(mixer_.geometry().w_min_rad_s);
  last_mix_ = MixerResult{};
  w_body_des_.setZero();
  rate_integral_.setZero();
  dw_body_filtered_.setZero();
  have_previous_rate_ = false;
  time_since_tick_s_ = 0.0;
  ticked_once_ = false;
}

void SimFlightController::send(const AttitudeThrustCommand& command) { command_ = command; }

Vec3 SimFlightController::desired_rates(const Quat& q_world_body) const {
  const Quat q = q_world_body.normalized();
  const Quat q_des = command_->q_world_body_des.normalized();
  const AttitudeError error = attitude_error(q, q_des);
  // The feed-forward is given in the desired body frame; map it into the current one.
  const Vec3 w_ff_body = (q.conjugate() * q_des) * command_->w_body_ff;
  const Vec3 w_des = config_.att_gain_rp * error.tilt_body +
                     config_.att_gain_yaw * error.yaw_rad * Vec3::UnitZ() + w_ff_body;
  return clamp_each(w_des, Vec3(config_.max_rate_rp, config_.max_rate_rp, config_.max_rate_yaw));
}

Vec3 SimFlightController::rate_loop(const Vec3& w_body, double dt_s) {
  const Vec3 e_w = w_body_des_ - w_body;
  if (have_previous_rate_) {
    const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * config_.d_cutoff_hz * dt_s);
    dw_body_filtered_ += alpha * ((w_body - w_body_previous_) / dt_s - dw_body_filtered_);
  }
  w_body_previous_ = w_body;
  have_previous_rate_ = true;
  const Vec3 ki(config_.rate_ki_rp, config_.rate_ki_rp, config_.rate_ki_yaw);
  if (!last_mix_.saturated) {  // conditional integration: no windup while the rotors saturate
    const Vec3 limit = Vec3::Constant(config_.rate_integral_limit);
    rate_integral_ = clamp_each(rate_integral_ + ki.cwiseProduct(e_w) * dt_s, limit);
  }
  const Vec3 kp(config_.rate_kp_rp, config_.rate_kp_rp, config_.rate_kp_yaw);
  const Vec3 kd(config_.rate_kd_rp, config_.rate_kd_rp, 0.0);
  const Vec3 dw_des = kp.cwiseProduct(e_w) + rate_integral_ - kd.cwiseProduct(dw_body_filtered_);
  // Euler's equation: torque for the wanted angular acceleration plus the gyroscopic term.
  return inertia_body_ * dw_des + w_body.cross(inertia_body_ * w_body);
}

void SimFlightController::run_tick(const RigidBodyState& measured, double dt_s) {
  w_body_des_ = desired_rates(measured.q_world_body);
  const Vec3 torque_body = rate_loop(measured.w_body, dt_s);
  last_mix_ = mixer_.mix(command_->collective_thrust_N, torque_body);
  motor_command_.w_rad_s = last_mix_.w_rad_s;
}

MotorCommand SimFlightController::update(const RigidBodyState& measured, double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return motor_command_;
  if (!command_) return motor_command_;  // idle until commanded
  const double period_s = 1.0 / config_.rate_hz;
  time_since_tick_s_ += dt_s;
  // First tick at once; afterwards each time a period has elapsed (tolerating rounding).
  if (ticked_once_ && time_since_tick_s_ < period_s - 1e-9) return motor_command_;
  const double loop_dt_s = ticked_once_ ? time_since_tick_s_ : dt_s;
  time_since_tick_s_ = 0.0;
  ticked_once_ = true;
  run_tick(measured, loop_dt_s);
  return motor_command_;
}

}  // namespace tunnelfly::sim
