#include "vehicle/sim/physics/quadrotor_sim.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tunnelfly::sim {
namespace {

const QuadrotorParams& validated(const QuadrotorParams& p) {
  validate(p);
  return p;
}

double clamp_command(double w, const QuadrotorParams& p) {
  if (!std::isfinite(w)) return p.motor_speed_min_rad_s;
  return std::clamp(w, p.motor_speed_min_rad_s, p.motor_speed_max_rad_s);
}

}  // namespace

QuadrotorSim::QuadrotorSim(const QuadrotorParams& params, const AeroParams& aero,
                           const World* world, uint64_t seed)
    : params_(validated(params)),
      inertia_(inertia_matrix(params)),
      inertia_inv_(inertia_.inverse()),
      drag_(drag_matrix(params)),
      contact_(params, world),
      aero_(params, aero, world, seed) {
  reset(RigidBodyState{});
}

void QuadrotorSim::reset(const RigidBodyState& initial) {
  const double w = hover_rotor_speed(params_);
  reset(initial, {w, w, w, w});
}

void QuadrotorSim::reset(const RigidBodyState& initial,
                         const std::array<double, 4>& rotor_speeds_rad_s) {
  state_ = initial;
  state_.q_world_body.normalize();
  for (int i = 0; i < kNumRotors; ++i) {
    rotor_speeds_[i] = std::clamp(rotor_speeds_rad_s[i], 0.0, params_.motor_speed_max_rad_s);
  }
  aero_.reset();
  contacts_.clear();
  touching_.fill(false);
  crashed_ = false;
  StepInputs still;
  still.w_cmd = rotor_speeds_;
  still.thrust_factor = {1.0, 1.0, 1.0, 1.0};
  Vec3 a_specific_world;
  derivative(pack(), still, &a_specific_world);
  specific_force_body_ = state_.q_world_body.conjugate() * a_specific_world;
  clearance_m_ = contact_.scan(state_.p_world_body, state_.q_world_body).clearance_m;
}

void QuadrotorSim::step(double dt_s, const MotorCommand& cmd) {
  if (!(dt_s > 0.0 && dt_s <= kMaxStep_s)) {
    throw std::invalid_argument("QuadrotorSim::step: dt_s = " + std::to_string(dt_s) +
                                " outside (0, " + std::to_string(kMaxStep_s) + "]");
  }
  StepInputs in;
  for (int i = 0; i < kNumRotors; ++i) in.w_cmd[i] = clamp_command(cmd.w_rad_s[i], params_);
  const AeroForces& aero = aero_.update(state_, rotor_speeds_, dt_s);
  in.thrust_factor = aero.thrust_factor;
  in.f_world_external = aero.f_world_proximity + aero.f_world_turbulence + aero.f_world_gust;
  in.tau_body_external = aero.tau_body_turbulence;

  const StateVector x0 = pack();
  Vec3 a1, a2, a3, a4;
  const StateVector k1 = derivative(x0, in, &a1);
  const StateVector k2 = derivative(x0 + 0.5 * dt_s * k1, in, &a2);
  const StateVector k3 = derivative(x0 + 0.5 * dt_s * k2, in, &a3);
  const StateVector k4 = derivative(x0 + dt_s * k3, in, &a4);
  unpack(x0 + dt_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
  state_.t_s += dt_s;
  const Vec3 a_specific_world = (a1 + 2.0 * a2 + 2.0 * a3 + a4) / 6.0;
  specific_force_body_ = state_.q_world_body.conjugate() * a_specific_world;
  detect_contacts();
}

bool QuadrotorSim::in_contact() const {
  return std::any_of(touching_.begin(), touching_.end(), [](bool t) { return t; });
}

QuadrotorSim::StateVector QuadrotorSim::pack() const {
  StateVector x;
  const Quat& q = state_.q_world_body;
  x << state_.p_world_body, state_.v_world, q.w(), q.x(), q.y(), q.z(), state_.w_body,
      rotor_speeds_[0], rotor_speeds_[1], rotor_speeds_[2], rotor_speeds_[3];
  return x;
}

void QuadrotorSim::unpack(const StateVector& x) {
  state_.p_world_body = x.segment<3>(0);
  state_.v_world = x.segment<3>(3);
  state_.q_world_body = Quat(x[6], x[7], x[8], x[9]).normalized();
  state_.w_body = x.segment<3>(10);
  for (int i = 0; i < kNumRotors; ++i) {
    rotor_speeds_[i] = std::clamp(x[13 + i], 0.0, params_.motor_speed_max_rad_s);
  }
}

QuadrotorSim::StateVector QuadrotorSim::derivative(const StateVector& x, const StepInputs& in,
                                                   Vec3* specific_force_world) const {
  const Vec3 p = x.segment<3>(0);
  const Vec3 v = x.segment<3>(3);
  const Quat q = Quat(x[6], x[7], x[8], x[9]).normalized();
  const Vec3 w = x.segment<3>(10);
  const Mat3 R_world_body = q.toRotationMatrix();

  double thrust_N = 0.0;
  Vec3 tau_body = Vec3::Zero();
  StateVector dx;
  for (int i = 0; i < kNumRotors; ++i) {
    const double w_i = x[13 + i];
    const double t_i = in.thrust_factor[i] * params_.thrust_coefficient * w_i * w_i;
    const Vec3 r = rotor_position_body(params_, i);
    thrust_N += t_i;
    tau_body += Vec3(r.y() * t_i, -r.x() * t_i,
                     -kRotorSpinDirection[i] * params_.torque_coefficient * w_i * w_i);
    const double tau_motor = in.w_cmd[i] > w_i ? params_.motor_tau_up_s : params_.motor_tau_down_s;
    dx[13 + i] = (in.w_cmd[i] - w_i) / tau_motor;
  }
  const ContactWrench contact = contact_.wrench(p, q, v, w);
  const Vec3 f_drag_world = -params_.mass_kg * R_world_body * drag_ * R_world_body.transpose() * v;
  const Vec3 f_world = R_world_body * Vec3(0.0, 0.0, thrust_N) + f_drag_world +
                       in.f_world_external + contact.f_world;
  *specific_force_world = f_world / params_.mass_kg;
  tau_body += in.tau_body_external + contact.tau_body - params_.rate_damping_N_m_s * w;

  dx.segment<3>(0) = v;
  dx.segment<3>(3) = *specific_force_world - Vec3(0.0, 0.0, kGravity);
  const Vec3 qv(x[7], x[8], x[9]);
  dx[6] = -0.5 * qv.dot(w);
  dx.segment<3>(7) = 0.5 * (x[6] * w + qv.cross(w));
  dx.segment<3>(10) = inertia_inv_ * (tau_body - w.cross(inertia_ * w));
  return dx;
}

void QuadrotorSim::detect_contacts() {
  const ContactScan scan = contact_.scan(state_.p_world_body, state_.q_world_body);
  clearance_m_ = scan.clearance_m;
  const ContactParams& c = params_.contact;
  for (int part = 0; part < kNumContactParts; ++part) {
    const double d = scan.part_clearance_m[part];
    if (d < -c.max_penetration_m) crashed_ = true;
    if (touching_[part]) {
      if (d > c.release_clearance_m) touching_[part] = false;
      continue;
    }
    if (!(d < 0.0)) continue;
    touching_[part] = true;
    const int k = scan.deepest_point[part];
    ContactEvent e;
    e.t_s = state_.t_s;
    e.part = part;
    e.p_world = state_.p_world_body + state_.q_world_body * contact_.geometry().points_body[k];
    e.normal_speed_mps = contact_.approach_speed(k, state_.p_world_body, state_.q_world_body,
                                                 state_.v_world, state_.w_body);
    const double limit = part == 0 ? c.hard_impact_speed_mps : c.prop_strike_speed_mps;
    e.hard = e.normal_speed_mps > limit;
    crashed_ = crashed_ || e.hard;
    contacts_.push_back(e);
  }
}

}  // namespace tunnelfly::sim
