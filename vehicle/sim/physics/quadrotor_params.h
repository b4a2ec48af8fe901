#pragma once
// Physical description of the simulated quadrotor: a 1.23 kg, 5-inch, X-configuration vehicle like
// the one in the paper. Field initialisers are the defaults; declare_params() declares every field
// once (default taken from a default-constructed struct) with range, unit and the reasoning.
//
// Frames: body x forward, y left, z up; rotor plane parallel to body x-y.
// Rotor order (seen from above):      0 front-left (CW)    1 front-right (CCW)
//                                      3 rear-left (CCW)    2 rear-right (CW)
// CCW means spinning positively about +z_body; its reaction torque on the body is -k_m w^2 about z.
#include <array>

#include <Eigen/Core>

#include "common/math/types.h"
#include "common/params/param_set.h"

namespace tunnelfly::sim {

constexpr int kNumRotors = 4;
// +1: rotor spins counter-clockwise seen from above (about +z_body), -1: clockwise.
constexpr std::array<int, kNumRotors> kRotorSpinDirection = {-1, +1, -1, +1};

// Stiff spring-damper contact between the body geometry and the world's solids.
struct ContactParams {
  double stiffness_N_per_m = 2000.0;      // per penetrating sample point
  double damping_N_s_per_m = 10.0;        // per penetrating sample point
  double friction_coefficient = 0.4;      // Coulomb, plastic/carbon on concrete or PVC
  double friction_slip_speed_mps = 0.01;  // regularisation speed of the friction law
  double hard_impact_speed_mps = 1.5;     // body normal speed that ends the flight
  double prop_strike_speed_mps = 1.0;     // propeller-rim normal speed that ends the flight
  double max_penetration_m = 0.02;        // deeper than this counts as a crash too
  double release_clearance_m = 0.001;     // a contact ends when every point is this far out
};

struct QuadrotorParams {
  double mass_kg = 1.23;
  double inertia_xx_kg_m2 = 0.0075;
  double inertia_yy_kg_m2 = 0.0075;
  double inertia_zz_kg_m2 = 0.013;
  double arm_length_m = 0.1365;        // centre to rotor hub along the diagonal
  double rotor_radius_m = 0.0635;      // 5-inch propeller
  double rotor_height_m = 0.015;       // rotor plane above the centre of mass
  double thrust_coefficient = 8.9e-7;  // k_f: T = k_f w^2 [N s^2/rad^2]
  double torque_coefficient = 8.9e-9;  // k_m: Q = k_m w^2 [N m s^2/rad^2]
  double motor_tau_up_s = 0.030;
  double motor_tau_down_s = 0.040;
  double motor_speed_min_rad_s = 150.0;
  double motor_speed_max_rad_s = 2800.0;
  // Mass-normalised linear rotor drag in body axes [1/s]: F = -m R D R^T v_world.
  double drag_x_per_s = 0.402;
  double drag_y_per_s = 0.402;
  double drag_z_per_s = 0.0;
  double rate_damping_N_m_s = 2.0e-4;  // body-rate drag torque -c w_body
  // Central body as a box (contact geometry) [m].
  double body_length_m = 0.12;
  double body_width_m = 0.08;
  double body_height_m = 0.05;
  int rim_points = 16;  // contact samples on each propeller disk rim
  ContactParams contact;
};

// Declares every field under "physics." (and "physics.contact.") with default, range, unit, source.
void declare_params(ParamSet& params, QuadrotorParams& config);
// Checks relations a single range cannot (hover within the motor range, min < max speed).
void validate(const QuadrotorParams& config);

Mat3 inertia_matrix(const QuadrotorParams& p);
Mat3 drag_matrix(const QuadrotorParams& p);  // diag(dx, dy, dz) [1/s]
// Rotor hub in body frame (in the rotor plane).
Vec3 rotor_position_body(const QuadrotorParams& p, int rotor);
// Rotor speed whose four thrusts carry the weight out of any proximity effect [rad/s].
double hover_rotor_speed(const QuadrotorParams& p);
double max_rotor_thrust(const QuadrotorParams& p);  // [N]
// Maps squared rotor speeds to [collective thrust N, tau_x, tau_y, tau_z N m] in body frame, open
// air (no proximity factor). The motor mixer inverts this.
Eigen::Matrix4d allocation_matrix(const QuadrotorParams& p);

}  // namespace tunnelfly::sim
