#pragma once
// The simulated quadrotor: rigid body + four first-order motors integrated with RK4 (1 ms steps by
// default), with rotor thrust and reaction torque, linear rotor drag, gravity, confined-space
// aerodynamics (aero.h, held over a step) and spring-damper contacts against the world (contact.h).
// This is the only holder of the true vehicle state.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "common/math/types.h"
#include "common/types/state.h"
#include "vehicle/sim/physics/aero.h"
#include "vehicle/sim/physics/contact.h"
#include "vehicle/sim/physics/quadrotor_params.h"

namespace tunnelfly::sim {

class World;

struct MotorCommand {
  std::array<double, 4> w_rad_s{};  // commanded rotor speeds, clamped to the motor range
};

struct ContactEvent {
  double t_s = 0.0;
  Vec3 p_world = Vec3::Zero();    // deepest point of the touching part at contact start
  double normal_speed_mps = 0.0;  // approach speed into the surface (>0)
  bool hard = false;              // above the part's hard threshold: the flight ends
  int part = 0;                   // 0 central body, 1..4 propeller disk of rotor part-1
};

class QuadrotorSim {
 public:
  // world may be null: free air without any surface (no ground either). Throws
  // std::invalid_argument (via validate) for inconsistent parameters.
  QuadrotorSim(const QuadrotorParams& params, const AeroParams& aero, const World* world,
               uint64_t seed);

  void reset(const RigidBodyState& initial);  // motors spun up to hover speed
  void reset(const RigidBodyState& initial, const std::array<double, 4>& rotor_speeds_rad_s);
  // One RK4 step. dt_s must be in (0, kMaxStep_s]; otherwise std::invalid_argument naming it.
  // Non-finite motor commands are treated as motor_speed_min (a failsafe, not a throw).
  void step(double dt_s, const MotorCommand& cmd);

  const RigidBodyState& state() const { return state_; }
  const std::array<double, 4>& rotor_speeds() const { return rotor_speeds_; }
  // Specific force (F_total - m g)/m in body frame, averaged over the last step (accelerometer).
  Vec3 specific_force_body() const { return specific_force_body_; }
  // Minimum signed distance of the body geometry to the solids at the end of the last step [m];
  // +inf without a world.
  double clearance() const { return clearance_m_; }
  const std::vector<ContactEvent>& contacts() const { return contacts_; }
  bool crashed() const { return crashed_; }
  const AeroForces& last_aero() const { return aero_.last(); }
  const QuadrotorParams& params() const { return params_; }
  bool in_contact() const;  // some part touches now

  static constexpr double kMaxStep_s = 0.005;  // contact stiffness and 30 ms motor lag need <= 5 ms

 private:
  using StateVector = Eigen::Matrix<double, 17, 1>;  // p v q(wxyz) w_body rotor speeds
  struct StepInputs {
    std::array<double, 4> w_cmd{};
    std::array<double, 4> thrust_factor{};
    Vec3 f_world_external = Vec3::Zero();  // proximity + turbulence
    Vec3 tau_body_external = Vec3::Zero();
  };
  StateVector pack() const;
  void unpack(const StateVector& x);
  // Time derivative; *specific_force_world receives the non-gravity acceleration [m/s^2].
  StateVector derivative(const StateVector& x, const StepInputs& in,
                         Vec3* specific_force_world) const;
  void detect_contacts();

  QuadrotorParams params_;
  Mat3 inertia_;
  Mat3 inertia_inv_;
  Mat3 drag_;
  ContactModel contact_;
  AeroModel aero_;
  RigidBodyState state_;
  std::array<double, 4> rotor_speeds_{};
  Vec3 specific_force_body_ = Vec3::Zero();
  double clearance_m_ = 0.0;
  std::vector<ContactEvent> contacts_;
  std::array<bool, kNumContactParts> touching_{};
  bool crashed_ = false;
};

}  // namespace tunnelfly::sim
