#pragma once
// Geometric tracking controller on SE(3) (Lee, Leok & McClamroch 2010) with the
// differential-flatness feed-forward of Mellinger & Kumar 2011 and the rotor-drag compensation of
// Faessler, Franchi & Scaramuzza 2018. The outer loop turns a position/velocity error into a
// desired acceleration; the attitude is then built so that thrust plus the nominal rotor drag at
// the reference velocity produce that acceleration. Pitch at constant speed therefore comes from
// the drag model, not from a tracking error. The output goes to a FlightController (attitude +
// collective thrust).
//
// Pure function of its inputs plus the integral state; knows nothing of the simulator.
#include "common/math/types.h"
#include "common/params/param_set.h"
#include "common/types/state.h"

namespace tunnelfly::control {

struct Se3ControllerConfig {
  // Outer-loop gains, horizontal (x, y world) and vertical (z world).
  double kp_xy = 5.0;  // [1/s^2]
  double kv_xy = 4.2;  // [1/s]
  double ki_xy = 1.0;  // [1/s^3]
  double kp_z = 9.0;   // [1/s^2]
  double kv_z = 6.0;   // [1/s]
  double ki_z = 3.0;   // [1/s^3]
  // Anti-windup: bound on the integral's acceleration contribution [m/s^2].
  double integral_limit_xy = 1.0;
  double integral_limit_z = 1.5;
  // The integral only accumulates while an axis' position error is inside this window: it is for
  // steady offsets (mass, thrust constant), not for the transient of a large step [m].
  double integral_window_m = 0.1;
  double max_tilt_rad = 0.6;  // angle between body z and world z
  double thrust_min_N = 1.0;
  double thrust_max_N = 25.0;
  double mass_kg = 1.23;
  // Nominal mass-normalised linear rotor drag in body axes (Faessler 2018) [1/s].
  double drag_x = 0.402;
  double drag_y = 0.402;
  double drag_z = 0.0;
};

// Declares every field under "control.se3.*" with its default, range, unit and reasoning.
void declare_params(ParamSet& params, Se3ControllerConfig& config);

// Throws std::invalid_argument naming the field when the config is inconsistent (e.g. min > max).
void validate(const Se3ControllerConfig& config);

// What the last compute() did, for telemetry and tests.
struct Se3Diagnostics {
  Vec3 e_p_world = Vec3::Zero();        // reference minus estimate [m]
  Vec3 e_v_world = Vec3::Zero();        // [m/s]
  Vec3 a_cmd_world = Vec3::Zero();      // commanded acceleration, feed-forward + feedback [m/s^2]
  Vec3 a_drag_ff_world = Vec3::Zero();  // nominal drag acceleration at the reference velocity
  Vec3 integral_world = Vec3::Zero();   // integral contribution [m/s^2]
  double tilt_rad = 0.0;                // of the commanded attitude
  bool tilt_limited = false;
  bool thrust_limited = false;
};

class Se3Controller {
 public:
  explicit Se3Controller(const Se3ControllerConfig& config);

  // One control tick. dt_s is the time since the previous tick, used only by the integral term
  // (pass 0 to leave it unchanged). Never throws; non-finite dt is treated as 0.
  AttitudeThrustCommand compute(const RigidBodyState& estimate, const ReferenceState& reference,
                                double dt_s);

  void reset_integral() { integral_world_.setZero(); }
  const Se3Diagnostics& diagnostics() const { return diag_; }
  const Se3ControllerConfig& config() const { return config_; }

 private:
  struct Attitude {
    Mat3 R_world_body;  // commanded attitude
    Mat3 D_world;       // nominal drag matrix rotated into world [1/s]
    Vec3 f_required;    // mass-normalised thrust vector the attitude must carry [m/s^2]
    bool tilt_limited;
  };
  Vec3 feedback_acceleration(const Vec3& e_p, const Vec3& e_v) const;
  Attitude desired_attitude(const Vec3& a_cmd, const ReferenceState& ref) const;
  Vec3 rate_feed_forward(const Attitude& attitude, const ReferenceState& ref) const;
  void update_integral(const Vec3& e_p, double dt_s);

  Se3ControllerConfig config_;
  Vec3 integral_world_ = Vec3::Zero();  // acceleration contribution of the integral [m/s^2]
  Se3Diagnostics diag_;
};

// Attitude whose body x axis heads along yaw_rad and whose body axes satisfy the flatness relations
// with linear drag: x_b is orthogonal to alpha = a + g e3 + d_x v, y_b to beta = a + g e3 + d_y v.
// Exposed for tests and for the trajectory preview; alpha and beta must have positive z.
Mat3 attitude_from_flat_outputs(const Vec3& alpha_world, const Vec3& beta_world, double yaw_rad);

// Tilt of a body z axis from world z [rad].
double tilt_of(const Mat3& R_world_body);

}  // namespace tunnelfly::control
