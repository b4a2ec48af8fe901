#pragma once
// Static initialisation of a visual-inertial estimator from a still (or hovering) vehicle, as
// VINS-Mono does before its visual initialisation: over a window of IMU samples the mean specific
// force is gravity seen from the body, which gives roll and pitch; the mean body rate is the gyro
// bias; the accelerometer bias is observable only along gravity (its horizontal part cannot be
// told from a tilt). Yaw is unobservable from the IMU: the caller gives it (the estimator's world
// frame is anchored at start-up). The window is refused while the vehicle rotates or shakes, or
// while the specific force is not gravity's size. A steady horizontal acceleration is not seen
// (|f| grows only by a^2 / 2g): the caller must know the vehicle holds its position (before
// take-off, or hovering on a position hold), as VINS-Mono's static start assumes.
// The visual-inertial odometry runs it before its first frame; its settings are declared under
// estimation.vio.init_* (vio_config.cpp).
#include <deque>
#include <string>

#include "common/math/types.h"
#include "common/types/state.h"

namespace tunnelfly::estimation {

struct StaticInitConfig {
  double window_s = 1.0;                // samples averaged [s]
  double max_gyro_std_radps = 0.05;     // stillness: gyro std per axis below this [rad/s]
  double max_accel_std_mps2 = 0.5;      // stillness: accel std per axis below this [m/s^2] (hover
                                        // vibration and tunnel turbulence pass, a manoeuvre not)
  double max_gravity_error_mps2 = 0.5;  // | |mean f| - g | above this: not gravity (accelerating)
};

struct StaticInitResult {
  bool ready = false;
  std::string why_not;                   // empty when ready
  Quat q_world_body = Quat::Identity();  // roll and pitch from gravity, the given yaw
  Vec3 gyro_bias = Vec3::Zero();         // [rad/s]
  Vec3 accel_bias = Vec3::Zero();        // along gravity only [m/s^2]
};

class StaticInitializer {
 public:
  explicit StaticInitializer(const StaticInitConfig& config = {});
  // Samples in time order; the window keeps the last window_s of them. A sample not later than
  // the last, or not finite, throws std::invalid_argument and changes nothing.
  void add(const ImuSample& sample);
  StaticInitResult result(double yaw_rad) const;

 private:
  StaticInitConfig config_;
  std::deque<ImuSample> window_;
};

}  // namespace tunnelfly::estimation
