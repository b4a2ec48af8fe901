#pragma once
// Control allocation for a quadrotor: collective thrust and body torques -> rotor thrusts -> rotor
// speeds. Rotor thrust f = k_f w^2 along body z, drag torque k_m w^2 about body z. When the request
// does not fit the rotors' speed range, roll/pitch torque is kept first (it holds the vehicle
// upright and on its path), then the collective is shifted, and yaw torque is what gives way.
#include <array>

#include "common/math/types.h"

namespace tunnelfly::sim {

struct MixerGeometry {
  std::array<Vec3, 4> rotor_position_body;  // rotor hubs relative to the centre of mass [m]
  std::array<double, 4> yaw_torque_sign;    // +1 when the rotor's drag torque on the body is +z
  double k_f = 0.0;                         // thrust constant [N/(rad/s)^2]
  double k_m = 0.0;                         // drag-torque constant [N m/(rad/s)^2]
  double w_min_rad_s = 0.0;                 // rotor speed range
  double w_max_rad_s = 0.0;
};

struct MixerResult {
  std::array<double, 4> w_rad_s{};     // rotor speed commands
  std::array<double, 4> thrust_N{};    // the rotor thrusts they produce
  double collective_thrust_N = 0.0;    // achieved (after saturation)
  Vec3 torque_body_Nm = Vec3::Zero();  // achieved
  bool saturated = false;              // anything had to give way
  bool roll_pitch_scaled = false;      // even roll/pitch torque did not fit
};

class Mixer {
 public:
  // Throws std::invalid_argument naming the field for a geometry that cannot be inverted.
  explicit Mixer(const MixerGeometry& geometry);

  MixerResult mix(double collective_thrust_N, const Vec3& torque_body_Nm) const;

  // Forward map: what the rotors produce at these speeds (thrust, torque).
  void wrench_from_speeds(const std::array<double, 4>& w_rad_s, double* collective_thrust_N,
                          Vec3* torque_body_Nm) const;

  double rotor_thrust_min_N() const { return f_min_; }
  double rotor_thrust_max_N() const { return f_max_; }
  const MixerGeometry& geometry() const { return geometry_; }

 private:
  using Vec4 = Eigen::Vector4d;
  Vec4 thrusts_within_limits(double collective_thrust_N, const Vec3& torque_body_Nm,
                             bool* saturated, bool* roll_pitch_scaled) const;

  MixerGeometry geometry_;
  Eigen::Matrix4d wrench_from_thrusts_;  // [T; tau_x; tau_y; tau_z] = A f
  Eigen::Matrix4d thrusts_from_wrench_;  // A^-1
  double f_min_ = 0.0, f_max_ = 0.0;
};

}  // namespace tunnelfly::sim
