#pragma once
// The simulated flight controller: stands in for the vehicle's real one (the paper flew a DJI N3).
// It takes the attitude/thrust command of the high-level controller and closes the inner loops at
// its own rate: attitude error on SO(3) -> desired body rates -> PID on body rates scaled by the
// inertia
// -> body torques -> mixer -> rotor speed commands for the physics.
#include <optional>

#include "common/params/param_set.h"
#include "common/types/state.h"
#include "vehicle/sim/flight_controller/mixer.h"
#include "vehicle/sim/physics/quadrotor_sim.h"

namespace tunnelfly::sim {

struct SimFlightControllerConfig {
  double rate_hz = 500.0;     // inner-loop rate
  double att_gain_rp = 8.0;   // attitude error -> roll/pitch rate [1/s]
  double att_gain_yaw = 3.0;  // attitude error -> yaw rate [1/s]
  double rate_kp_rp = 25.0;    // rate error -> angular acceleration [1/s]
  double rate_ki_rp = 10.0;    // [1/s^2]
  double rate_kd_rp = 0.0;    // [1], on the measured rate, low-passed
  double rate_kp_yaw = 10.0;
  double rate_ki_yaw = 3.0;
  double rate_integral_limit = 20.0;  // bound on the integral's angular acceleration [rad/s^2]
  double d_cutoff_hz = 40.0;          // low-pass on the rate derivative
  double max_rate_rp = 6.0;          // [rad/s]
  double max_rate_yaw = 3.0;         // [rad/s]
};

// Declares every field under "sim.flight_controller.*".
void declare_params(ParamSet& params, SimFlightControllerConfig& config);

// Mixer geometry of the simulated airframe (rotor positions, spin directions, k_f, k_m, limits).
MixerGeometry mixer_geometry(const QuadrotorParams& params);

class SimFlightController : public FlightController {
 public:
  // Throws std::invalid_argument for a bad config or airframe.
  SimFlightController(const SimFlightControllerConfig& config, const QuadrotorParams& airframe);

  // Stores the latest command; it is used from the next inner-loop tick on.
  void send(const AttitudeThrustCommand& command) override;

  // Advances the inner loops by dt_s with the measured attitude and rates (gyro + attitude filter;
  // the true state in simulation). The loops run at rate_hz: between ticks the previous rotor
  // command is held. Before the first command the rotors idle at their minimum speed.
  MotorCommand update(const RigidBodyState& measured, double dt_s);

  void reset();
  const MixerResult& last_mix() const { return last_mix_; }
  const Vec3& w_body_des() const { return w_body_des_; }
  const Mixer& mixer() const { return mixer_; }

 private:
  Vec3 desired_rates(const Quat& q_world_body) const;
  Vec3 rate_loop(const Vec3& w_body, double dt_s);
  void run_tick(const RigidBodyState& measured, double dt_s);

  SimFlightControllerConfig config_;
  Mat3 inertia_body_;
  Mixer mixer_;
  std::optional<AttitudeThrustCommand> command_;
  MotorCommand motor_command_;
  MixerResult last_mix_;
  Vec3 w_body_des_ = Vec3::Zero();
  Vec3 rate_integral_ = Vec3::Zero();  // angular-acceleration contribution [rad/s^2]
  Vec3 w_body_previous_ = Vec3::Zero();
  Vec3 dw_body_filtered_ = Vec3::Zero();  // low-passed angular acceleration [rad/s^2]
  bool have_previous_rate_ = false;
  double time_since_tick_s_ = 0.0;
  bool ticked_once_ = false;
};

}  // namespace tunnelfly::sim
