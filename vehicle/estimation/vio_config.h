#pragma once
// Settings of the visual-inertial odometry (visual_inertial_odometry.h), declared once under
// "estimation.vio.*" with default, range, unit and reasoning.
#include "common/params/param_set.h"
#include "vehicle/estimation/imu_preintegration.h"
#include "vehicle/estimation/static_initializer.h"

namespace tunnelfly::estimation {

struct VioConfig {
  // Sliding window of keyframes (VINS-Mono keeps 10; its keyframe rule below).
  int window_size = 10;
  double keyframe_parallax_px = 5.0;     // mean feature motion that makes a keyframe [px]
  double keyframe_max_interval_s = 0.5;  // a keyframe at least this often [s]
  int max_iterations = 6;                // Levenberg-Marquardt iterations per frame (VINS-Mono: 8)
  double function_tolerance = 1e-4;      // stop when an iteration lowers the cost by less [1]
  // Measurement noise.
  double pixel_sigma_px = 1.5;     // feature position (KLT + blur) [px]
  double depth_sigma_1m_m = 0.01;  // feature depth at 1 m (range noise + registration) [m]
  double huber_sigmas = 2.0;       // Huber loss knee, in sigmas of the visual residual
  double outlier_sigmas = 6.0;     // an observation further off after a solve is dropped
  double min_depth_m = 0.25, max_depth_m = 6.0;  // landmarks initialised only within
  double triangulation_min_angle_rad = 0.035;    // rays of a depth-less feature meet at least
  // IMU calibration: the BMI088 datasheet's white noise x10 for rotor vibration, its bias walks.
  ImuNoise imu{1.7e-2, 2.44e-3, 2.0e-4, 2.0e-5};
  // Static initialisation while holding still before the mission.
  StaticInitConfig init;
  // Health.
  int min_features = 12;               // fewer visual constraints in a frame: degraded (IMU only)
  double lost_after_s = 0.5;           // degraded for longer: lost (the mission stops or holds)
  double frame_timeout_s = 0.3;        // no camera frame for longer: degraded
  double imu_timeout_s = 0.05;         // no IMU sample for longer: lost
  double consistency_chi2 = 20.0;      // window IMU chi2 above, and a placed frame moved more than
  double consistency_shift_m = 0.005;  // this: the camera is not believed (lost)
  double consistency_reproj_px = 3.0;  // or the newest frame's reprojection RMS above, likewise
  double distrust_rewind_s = 0.2;      // then dead-reckon from the believed state this long before
  double rejoin_after_s = 1.0;         // a restarted window consistent this long is believed again
};

void declare_params(ParamSet& params, VioConfig& config);

}  // namespace tunnelfly::estimation
