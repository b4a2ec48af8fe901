#pragma once
// Simulated MEMS IMU (BMI088-class): true specific force and body rate plus a bias that
// random-walks and white noise, discretised for the sample rate. Body frame = IMU frame.
#include <cstdint>
#include <random>

#include "common/math/types.h"
#include "common/params/param_set.h"
#include "common/types/state.h"

namespace tunnelfly::sim {

struct ImuParams {
  double rate_hz = 400.0;
  double accel_noise_density = 1.7e-3;     // [m/s^2/sqrt(Hz)]
  double gyro_noise_density = 2.44e-4;     // [rad/s/sqrt(Hz)]
  double accel_bias_random_walk = 2.0e-4;  // [m/s^3/sqrt(Hz)]
  double gyro_bias_random_walk = 2.0e-5;   // [rad/s^2/sqrt(Hz)]
  double accel_bias_initial_std = 0.02;    // [m/s^2] per axis at power-up, after calibration
  double gyro_bias_initial_std = 1.0e-3;   // [rad/s]
  double accel_range = 235.0;              // [m/s^2] saturation (+-24 g)
  double gyro_range = 34.9;                // [rad/s] saturation (+-2000 deg/s)
};

// "imu.*".
void declare_params(ParamSet& params, ImuParams& config);

class ImuModel {
 public:
  ImuModel(const ImuParams& params, uint64_t seed);
  // One sample at t_s (call at rate_hz). The bias walks over the time since the previous sample
  // (one period for the first); white noise has std density * sqrt(rate_hz).
  ImuSample sample(double t_s, const Vec3& specific_force_body, const Vec3& w_body);
  double period_s() const { return 1.0 / params_.rate_hz; }
  double accel_white_std() const;  // per-sample std [m/s^2]
  double gyro_white_std() const;   // per-sample std [rad/s]
  // True biases (simulator truth, for tests and logs).
  const Vec3& accel_bias() const { return accel_bias_; }
  const Vec3& gyro_bias() const { return gyro_bias_; }
  const ImuParams& params() const { return params_; }

 private:
  Vec3 normal3();
  ImuParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Vec3 accel_bias_ = Vec3::Zero();
  Vec3 gyro_bias_ = Vec3::Zero();
  double last_t_s_ = 0.0;
  bool has_sample_ = false;
};

}  // namespace tunnelfly::sim
