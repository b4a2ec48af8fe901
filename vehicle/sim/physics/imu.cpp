#include "vehicle/sim/physics/imu.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tunnelfly::sim {
namespace {

Vec3 saturate(const Vec3& v, double range) {
  return v.cwiseMax(Vec3::Constant(-range)).cwiseMin(Vec3::Constant(range));
}

}  // namespace

void declare_params(ParamSet& params, ImuParams& c) {
  const std::string p = "imu.";
  params.add(&c.rate_hz, {p + "rate_hz", 200.0, 2000.0, "Hz",
                          "IMU output rate fed to the estimator; BMI088 ODR choices include "
                          "400 Hz, VINS-Mono runs with 200-400 Hz."});
  params.add(&c.accel_noise_density,
             {p + "accel_noise_density", 0.0, 0.1, "m/s^2/sqrt(Hz)",
              "BMI088 datasheet accelerometer noise density, ~175 ug/sqrt(Hz) = 1.7e-3."});
  params.add(&c.gyro_noise_density,
             {p + "gyro_noise_density", 0.0, 0.01, "rad/s/sqrt(Hz)",
              "BMI088 datasheet gyro rate noise density 0.014 deg/s/sqrt(Hz) = 2.44e-4."});
  params.add(&c.accel_bias_random_walk,
             {p + "accel_bias_random_walk", 0.0, 0.1, "m/s^3/sqrt(Hz)",
              "Accelerometer bias random walk; not in the datasheet, order of Allan-variance "
              "fits of BMI088-class parts in Kalibr/VINS configs (1e-4..4e-4)."});
  params.add(&c.gyro_bias_random_walk,
             {p + "gyro_bias_random_walk", 0.0, 0.01, "rad/s^2/sqrt(Hz)",
              "Gyro bias random walk, order of Allan-variance fits of BMI088-class parts "
              "(1e-5..4e-5)."});
  params.add(&c.accel_bias_initial_std,
             {p + "accel_bias_initial_std", 0.0, 1.0, "m/s^2",
              "Residual accelerometer offset per axis after factory/level calibration (~2 mg)."});
  params.add(&c.gyro_bias_initial_std,
             {p + "gyro_bias_initial_std", 0.0, 0.1, "rad/s",
              "Residual gyro offset after the at-rest start-up calibration (datasheet raw "
              "offset is +-1 deg/s = 0.017 rad/s before it)."});
  params.add(&c.accel_range, {p + "accel_range", 20.0, 500.0, "m/s^2",
                              "Accelerometer saturation: BMI088 +-24 g range."});
  params.add(&c.gyro_range, {p + "gyro_range", 1.0, 100.0, "rad/s",
                             "Gyro saturation: BMI088 +-2000 deg/s range."});
}

ImuModel::ImuModel(const ImuParams& params, uint64_t seed) : params_(params), rng_(seed) {
  if (!(params_.rate_hz > 0.0)) {
    throw std::invalid_argument("ImuModel: imu.rate_hz = " + std::to_string(params_.rate_hz) +
                                " must be > 0");
  }
  accel_bias_ = params_.accel_bias_initial_std * normal3();
  gyro_bias_ = params_.gyro_bias_initial_std * normal3();
}

double ImuModel::accel_white_std() const {
  return params_.accel_noise_density * std::sqrt(params_.rate_hz);
}

double ImuModel::gyro_white_std() const {
  return params_.gyro_noise_density * std::sqrt(params_.rate_hz);
}

Vec3 ImuModel::normal3() {
  const double x = normal_(rng_);
  const double y = normal_(rng_);
  const double z = normal_(rng_);
  return {x, y, z};
}

ImuSample ImuModel::sample(double t_s, const Vec3& specific_force_body, const Vec3& w_body) {
  // Bias: Wiener process, variance grows as sigma_b^2 * elapsed time.
  const double elapsed = has_sample_ ? std::max(0.0, t_s - last_t_s_) : period_s();
  const double sqrt_dt = std::sqrt(elapsed);
  accel_bias_ += params_.accel_bias_random_walk * sqrt_dt * normal3();
  gyro_bias_ += params_.gyro_bias_random_walk * sqrt_dt * normal3();
  last_t_s_ = t_s;
  has_sample_ = true;

  ImuSample s;
  s.t_s = t_s;
  s.specific_force_body = saturate(
      specific_force_body + accel_bias_ + accel_white_std() * normal3(), params_.accel_range);
  s.w_body = saturate(w_body + gyro_bias_ + gyro_white_std() * normal3(), params_.gyro_range);
  return s;
}

}  // namespace tunnelfly::sim
