#pragma once
// State and command types at the seams between onboard modules and drivers (sim or hardware).
#include "common/math/types.h"

namespace tunnelfly {

// Rigid-body state of the vehicle. True state inside the simulator; estimated state onboard.
struct RigidBodyState {
  double t_s = 0.0;                         // sample time [s]
  Vec3 p_world_body = Vec3::Zero();         // position of the body origin (centre of mass) [m]
  Vec3 v_world = Vec3::Zero();              // velocity in world [m/s]
  Quat q_world_body = Quat::Identity();     // rotates body vectors into world
  Vec3 w_body = Vec3::Zero();               // angular velocity in body [rad/s]
};

// Inertial sample as the IMU reports it (body frame = IMU frame here).
struct ImuSample {
  double t_s = 0.0;
  Vec3 specific_force_body = Vec3::Zero();  // accelerometer [m/s^2] (a - g, at hover ~ +9.81 z)
  Vec3 w_body = Vec3::Zero();               // gyroscope [rad/s]
};

// What the high-level controller sends to a flight controller (simulated or real).
struct AttitudeThrustCommand {
  double t_s = 0.0;
  Quat q_world_body_des = Quat::Identity();  // desired attitude
  Vec3 w_body_ff = Vec3::Zero();             // body-rate feed-forward [rad/s]
  double collective_thrust_N = 0.0;          // sum of rotor thrusts along body z [N]
};

// The actuation seam: a real flight controller driver implements this as the simulated one does.
class FlightController {
 public:
  virtual ~FlightController() = default;
  virtual void send(const AttitudeThrustCommand& command) = 0;
};

// Reference the trajectory server hands the controller at each control tick.
struct ReferenceState {
  double t_s = 0.0;
  Vec3 p_world = Vec3::Zero();   // [m]
  Vec3 v_world = Vec3::Zero();   // [m/s]
  Vec3 a_world = Vec3::Zero();   // [m/s^2]
  Vec3 j_world = Vec3::Zero();   // [m/s^3]
  double yaw_rad = 0.0;
  double yaw_rate_rad_s = 0.0;
};

}  // namespace tunnelfly
