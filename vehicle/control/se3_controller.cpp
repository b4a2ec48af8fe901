#include "vehicle/control/se3_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tunnelfly::control {
namespace {

// Smallest vertical component of the thrust vector we let the attitude follow [m/s^2]: below it the
// demanded attitude would approach (or pass) horizontal, which no tilt limit can make safe.
constexpr double kMinVerticalAccel = 0.1 * kGravity;

Vec3 clamp_each(const Vec3& v, double limit_xy, double limit_z) {
  return {std::clamp(v.x(), -limit_xy, limit_xy), std::clamp(v.y(), -limit_xy, limit_xy),
          std::clamp(v.z(), -limit_z, limit_z)};
}

// Rotates z_b towards world z, about the horizontal axis, until its tilt equals max_tilt.
Vec3 limit_tilt(const Vec3& z_b, double max_tilt) {
  const double horizontal = std::hypot(z_b.x(), z_b.y());
  if (horizontal < 1e-12) return Vec3::UnitZ();
  return {std::sin(max_tilt) * z_b.x() / horizontal, std::sin(max_tilt) * z_b.y() / horizontal,
          std::cos(max_tilt)};
}

// Attitude with the given body z whose body x lies in the vertical plane of the heading yaw.
Mat3 attitude_from_z_and_yaw(const Vec3& z_b, double yaw_rad) {
  const Vec3 y_c(-std::sin(yaw_rad), std::cos(yaw_rad), 0.0);
  const Vec3 x_b = y_c.cross(z_b).normalized();
  Mat3 R;
  R.col(0) = x_b;
  R.col(1) = z_b.cross(x_b);
  R.col(2) = z_b;
  return R;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("Se3ControllerConfig: " + what);
}

}  // namespace

void declare_params(ParamSet& params, Se3ControllerConfig& c) {
  const std::string p = "control.se3.";
  // Outer loop: natural frequency 2.2 rad/s horizontally, 3 rad/s vertically, damping ~0.95, well
  // below the ~8 rad/s attitude loop so the cascade stays separated.
  params.add(&c.kp_xy, {p + "kp_xy", 0.0, 100.0, "1/s^2",
                        "Horizontal position gain (omega_n^2, omega_n ~2.2 rad/s)."});
  params.add(&c.kv_xy,
             {p + "kv_xy", 0.0, 50.0, "1/s",
              "Horizontal velocity gain (2 zeta omega_n, zeta ~0.95: no step overshoot)."});
  params.add(&c.ki_xy,
             {p + "ki_xy", 0.0, 20.0, "1/s^3",
              "Horizontal position integral gain. Drag is fed forward; what the integral is for "
              "is the tunnel's wall suction, a negative spring (5.6 N/m on the axis at 2 m/s "
              "against the 6.2 N/m of kp_xy) that amplifies any steady offset of the command, "
              "such as a centre line 2.5 cm (half a voxel) off, about tenfold: without it the "
              "straight tunnel at 2 m/s touched on 2 of 10 seeds, with it on none. Routh bound "
              "with the suction: ki < kv_xy (kp_xy - k_wall/m) = 1.9 at 2 m/s."});
  params.add(&c.kp_z, {p + "kp_z", 0.0, 100.0, "1/s^2",
                       "Vertical position gain (omega_n^2, omega_n = 3 rad/s)."});
  params.add(&c.kv_z, {p + "kv_z", 0.0, 50.0, "1/s",
                       "Vertical velocity gain (2 zeta omega_n, zeta = 1)."});
  params.add(&c.ki_z, {p + "ki_z", 0.0, 20.0, "1/s^3",
                       "Vertical position integral gain: absorbs mass and thrust-constant errors; "
                       "must stay below kp_z*kv_z for stability (Routh)."});
  params.add(&c.integral_limit_xy, {p + "integral_limit_xy", 0.0, 5.0, "m/s^2",
                                    "Anti-windup bound on the horizontal integral acceleration."});
  params.add(&c.integral_limit_z, {p + "integral_limit_z", 0.0, 5.0, "m/s^2",
                                   "Anti-windup bound on the vertical integral acceleration "
                                   "(~15% of g covers thrust-constant errors)."});
  params.add(&c.integral_window_m,
             {p + "integral_window", 0.0, 10.0, "m",
              "Per-axis position error beyond which the integral pauses: steady offsets are "
              "centimetres, a 1 m step would only wind it up and overshoot."});
  params.add(&c.max_tilt_rad, {p + "max_tilt", 0.05, 1.2, "rad",
                               "Largest commanded tilt; 0.6 rad keeps 82% of thrust vertical."});
  params.add(&c.thrust_min_N,
             {p + "thrust_min", 0.0, 50.0, "N",
              "Smallest collective thrust: keeps the rotors spinning for authority."});
  params.add(&c.thrust_max_N,
             {p + "thrust_max", 1.0, 200.0, "N",
              "Largest collective thrust: ~90% of the 27.9 N the four rotors give at full speed, "
              "leaving headroom for attitude torque."});
  params.add(&c.mass_kg,
             {p + "mass", 0.05, 20.0, "kg", "Nominal vehicle mass (paper: 1.23 kg)."});
  params.add(&c.drag_x, {p + "drag_x", 0.0, 2.0, "1/s",
                         "Nominal mass-normalised rotor drag along body x: g*tan(0.041) from the "
                         "paper's 0.041 rad per m/s pitch slope (racing quads: 0.39-0.54)."});
  params.add(&c.drag_y, {p + "drag_y", 0.0, 2.0, "1/s",
                         "Nominal mass-normalised rotor drag along body y (symmetric frame)."});
  params.add(&c.drag_z,
             {p + "drag_z", 0.0, 2.0, "1/s",
              "Nominal mass-normalised drag along body z (identified ~0, Faessler 2018)."});
}

void validate(const Se3ControllerConfig& c) {
  require(c.mass_kg > 0.0, "mass_kg=" + std::to_string(c.mass_kg) + " must be > 0");
  require(c.thrust_min_N >= 0.0 && c.thrust_min_N < c.thrust_max_N,
          "thrust_min_N=" + std::to_string(c.thrust_min_N) +
              " must be in [0, thrust_max_N=" + std::to_string(c.thrust_max_N) + ")");
  require(c.thrust_max_N > c.mass_kg * kGravity, "thrust_max_N=" + std::to_string(c.thrust_max_N) +
                                                     " must exceed hover thrust " +
                                                     std::to_string(c.mass_kg * kGravity));
  require(c.max_tilt_rad > 0.0 && c.max_tilt_rad < 1.5,
          "max_tilt_rad=" + std::to_string(c.max_tilt_rad) + " must be in (0, 1.5)");
  require(c.integral_limit_xy >= 0.0 && c.integral_limit_z >= 0.0, "integral limits must be >= 0");
  for (double g : {c.kp_xy, c.kv_xy, c.ki_xy, c.kp_z, c.kv_z, c.ki_z, c.drag_x, c.drag_y, c.drag_z})
    require(std::isfinite(g) && g >= 0.0, "gains and drag coefficients must be finite and >= 0");
}

Mat3 attitude_from_flat_outputs(const Vec3& alpha_world, const Vec3& beta_world, double yaw_rad) {
  // Faessler 2018, eq. (35)-(37): x_b orthogonal to y_c and alpha, y_b orthogonal to x_b and beta.
  const Vec3 y_c(-std::sin(yaw_rad), std::cos(yaw_rad), 0.0);
  const Vec3 x_b = y_c.cross(alpha_world).normalized();
  const Vec3 y_b = beta_world.cross(x_b).normalized();
  Mat3 R;
  R.col(0) = x_b;
  R.col(1) = y_b;
  R.col(2) = x_b.cross(y_b);
  return R;
}

double tilt_of(const Mat3& R_world_body) {
  return std::acos(std::clamp(R_world_body(2, 2), -1.0, 1.0));
}

Se3Controller::Se3Controller(const Se3ControllerConfig& config) : config_(config) {
  validate(config_);
}

Vec3 Se3Controller::feedback_acceleration(const Vec3& e_p, const Vec3& e_v) const {
  const Vec3 kp(config_.kp_xy, config_.kp_xy, config_.kp_z);
  const Vec3 kv(config_.kv_xy, config_.kv_xy, config_.kv_z);
  return kp.cwiseProduct(e_p) + kv.cwiseProduct(e_v) + integral_world_;
}

void Se3Controller::update_integral(const Vec3& e_p, double dt_s) {
  // Conditional integration: while the previous command saturated, the loop is open and the
  // integral would only wind up.
  if (!(dt_s > 0.0) || !std::isfinite(dt_s) || diag_.tilt_limited || diag_.thrust_limited) return;
  const Vec3 ki(config_.ki_xy, config_.ki_xy, config_.ki_z);
  const Vec3 e_in_window =
      (e_p.array().abs() <= config_.integral_window_m).select(e_p, Vec3::Zero());
  integral_world_ = clamp_each(integral_world_ + ki.cwiseProduct(e_in_window) * dt_s,
                               config_.integral_limit_xy, config_.integral_limit_z);
}

Se3Controller::Attitude Se3Controller::desired_attitude(const Vec3& a_cmd,
                                                        const ReferenceState& ref) const {
  // Thrust-direction vectors of the drag-aware flatness map (Faessler 2018).
  const Vec3 g_e3(0.0, 0.0, kGravity);
  Vec3 alpha = a_cmd + g_e3 + config_.drag_x * ref.v_world;
  Vec3 beta = a_cmd + g_e3 + config_.drag_y * ref.v_world;
  alpha.z() = std::max(alpha.z(), kMinVerticalAccel);
  beta.z() = std::max(beta.z(), kMinVerticalAccel);
  Attitude out{attitude_from_flat_outputs(alpha, beta, ref.yaw_rad), Mat3::Zero(), Vec3::Zero(),
               false};
  // Tilt limit: keep the heading, lean no further than max_tilt.
  out.tilt_limited = tilt_of(out.R_world_body) > config_.max_tilt_rad;
  if (out.tilt_limited) {
    out.R_world_body = attitude_from_z_and_yaw(
        limit_tilt(out.R_world_body.col(2), config_.max_tilt_rad), ref.yaw_rad);
  }
  // Required mass-normalised thrust vector: gravity, acceleration and the nominal drag in the
  // commanded attitude.
  const Vec3 drag_body(config_.drag_x, config_.drag_y, config_.drag_z);
  out.D_world = out.R_world_body * drag_body.asDiagonal() * out.R_world_body.transpose();
  out.f_required = a_cmd + g_e3 + out.D_world * ref.v_world;
  if (out.tilt_limited) {
    // Altitude first: keep the vertical part, shrink the horizontal part to the limited lean.
    const double f_z = std::max(out.f_required.z(), kMinVerticalAccel);
    out.f_required = out.R_world_body.col(2) * (f_z / out.R_world_body(2, 2));
  }
  return out;
}

Vec3 Se3Controller::rate_feed_forward(const Attitude& att, const ReferenceState& ref) const {
  // Mellinger 2011: the thrust axis turns with the jerk; with drag, d/dt (D v) = D a adds to it.
  const Vec3 x_b = att.R_world_body.col(0), y_b = att.R_world_body.col(1),
             z_b = att.R_world_body.col(2);
  Vec3 w_ff = Vec3::Zero();
  if (!att.tilt_limited) {  // a limited attitude does not follow the reference's derivatives
    const double c = std::max(att.f_required.dot(z_b), kMinVerticalAccel);
    const Vec3 j_eff = ref.j_world + att.D_world * ref.a_world;
    const Vec3 h_w = (j_eff - z_b.dot(j_eff) * z_b) / c;
    w_ff.x() = -h_w.dot(y_b);
    w_ff.y() = h_w.dot(x_b);
  }
  w_ff.z() = ref.yaw_rate_rad_s * z_b.z();
  return w_ff;
}

AttitudeThrustCommand Se3Controller::compute(const RigidBodyState& estimate,
                                             const ReferenceState& ref, double dt_s) {
  const Vec3 e_p = ref.p_world - estimate.p_world_body;
  const Vec3 e_v = ref.v_world - estimate.v_world;
  update_integral(e_p, dt_s);
  const Vec3 a_cmd = ref.a_world + feedback_acceleration(e_p, e_v);
  const Attitude att = desired_attitude(a_cmd, ref);

  // Thrust: the required force projected on the current body z (Lee 2010), so a large attitude
  // error does not push the vehicle sideways.
  const Vec3 z_b_est = estimate.q_world_body.normalized() * Vec3::UnitZ();
  const double thrust_raw = config_.mass_kg * att.f_required.dot(z_b_est);
  const double thrust = std::clamp(thrust_raw, config_.thrust_min_N, config_.thrust_max_N);

  diag_.e_p_world = e_p;
  diag_.e_v_world = e_v;
  diag_.a_cmd_world = a_cmd;
  diag_.a_drag_ff_world = -att.D_world * ref.v_world;
  diag_.integral_world = integral_world_;
  diag_.tilt_rad = tilt_of(att.R_world_body);
  diag_.tilt_limited = att.tilt_limited;
  diag_.thrust_limited = thrust != thrust_raw;

  AttitudeThrustCommand cmd;
  cmd.t_s = estimate.t_s;
  cmd.q_world_body_des = Quat(att.R_world_body).normalized();
  cmd.w_body_ff = rate_feed_forward(att, ref);
  cmd.collective_thrust_N = thrust;
  return cmd;
}

}  // namespace tunnelfly::control
