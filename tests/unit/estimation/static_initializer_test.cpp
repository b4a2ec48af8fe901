// Static initialisation on synthetic IMU samples of a still, tilted vehicle (known biases, white
// noise at the IMU's densities): roll, pitch and biases come back; motion is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "vehicle/estimation/imu_preintegration.h"
#include "vehicle/estimation/static_initializer.h"

namespace tunnelfly::estimation {
namespace {

constexpr double kRateHz = 400.0;
const Vec3 kAccelBias(0.03, -0.02, 0.05), kGyroBias(1e-3, -2e-3, 5e-4);

Quat attitude(double roll, double pitch, double yaw) {
  return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
              Eigen::AngleAxisd(roll, Vec3::UnitX()));
}

double yaw_of(const Quat& q) {
  const Mat3 R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

// Still at q_world_body for `seconds`, with a body-rate wobble of amplitude wobble_radps at 2 Hz.
StaticInitializer still(const Quat& q, double seconds, double wobble_radps = 0.0,
                        double extra_accel_mps2 = 0.0) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const ImuNoise noise;
  const double sa = noise.accel_noise_density * std::sqrt(kRateHz);
  const double sg = noise.gyro_noise_density * std::sqrt(kRateHz);
  StaticInitializer init;
  for (int k = 0; k <= std::lround(seconds * kRateHz); ++k) {
    ImuSample s;
    s.t_s = k / kRateHz;
    s.specific_force_body = q.conjugate() * (-gravity_world() + Vec3(extra_accel_mps2, 0, 0)) +
                            kAccelBias + sa * Vec3(n(rng), n(rng), n(rng));
    s.w_body = kGyroBias + sg * Vec3(n(rng), n(rng), n(rng)) +
               wobble_radps * std::sin(2.0 * M_PI * 2.0 * s.t_s) * Vec3(1, 1, 0);
    init.add(s);
  }
  return init;
}

TEST(StaticInitializer, RollPitchAndBiasesOfAStillTiltedVehicle) {
  const Quat truth = attitude(0.1, -0.05, 0.7);
  const StaticInitResult r = still(truth, 1.5).result(0.7);
  ASSERT_TRUE(r.ready) << r.why_not;
  // The horizontal accelerometer bias reads as a tilt of |b_h| / g (unobservable): ~4 mrad here.
  EXPECT_LT(r.q_world_body.angularDistance(truth), 0.006);
  EXPECT_NEAR(yaw_of(r.q_world_body), 0.7, 0.006);
  EXPECT_LT((r.gyro_bias - kGyroBias).norm(), 1e-3);
  const Vec3 up_body = truth.conjugate() * Vec3::UnitZ();
  EXPECT_NEAR(r.accel_bias.dot(up_body), kAccelBias.dot(up_body), 0.01);
  EXPECT_LT((r.accel_bias - r.accel_bias.dot(up_body) * up_body).norm(), 0.01)
      << "only the part along gravity is estimated";
}

TEST(StaticInitializer, TheYawIsTheOneGiven) {
  const StaticInitResult r = still(attitude(0.0, 0.0, 0.0), 1.5).result(-2.0);
  ASSERT_TRUE(r.ready) << r.why_not;
  EXPECT_NEAR(yaw_of(r.q_world_body), -2.0, 1e-9);
}

TEST(StaticInitializer, AMovingOrAcceleratingVehicleOrAShortWindowIsRefused) {
  const StaticInitResult wobbling = still(attitude(0.1, 0.0, 0.0), 1.5, 0.5).result(0.0);
  EXPECT_FALSE(wobbling.ready);
  EXPECT_NE(wobbling.why_not.find("moving"), std::string::npos) << wobbling.why_not;
  const StaticInitResult accelerating = still(attitude(0.0, 0.0, 0.0), 1.5, 0.0, 5.0).result(0.0);
  EXPECT_FALSE(accelerating.ready);
  EXPECT_NE(accelerating.why_not.find("not gravity"), std::string::npos) << accelerating.why_not;
  const StaticInitResult short_window = still(attitude(0.0, 0.0, 0.0), 0.5).result(0.0);
  EXPECT_FALSE(short_window.ready);
  EXPECT_NE(short_window.why_not.find("window"), std::string::npos) << short_window.why_not;
}

TEST(StaticInitializer, SamplesOutOfOrderOrNotFiniteAreRefused) {
  StaticInitializer init;
  ImuSample s;
  s.t_s = 1.0;
  init.add(s);
  EXPECT_THROW(init.add(s), std::invalid_argument);
  s.t_s = 1.1;
  s.w_body.y() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(init.add(s), std::invalid_argument);
}

}  // namespace
}  // namespace tunnelfly::estimation
