#include "vehicle/sim/physics/imu.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tunnelfly::sim {
namespace {

ImuParams noise_only() {
  ImuParams p;
  p.accel_bias_random_walk = p.gyro_bias_random_walk = 0.0;
  p.accel_bias_initial_std = p.gyro_bias_initial_std = 0.0;
  return p;
}

TEST(Imu, WhiteNoiseStdMatchesTheDensityAtTheRate) {
  const ImuParams p = noise_only();
  ImuModel imu(p, 3);
  const Vec3 f_true(0.1, -0.2, kGravity), w_true(0.01, 0.02, -0.03);
  Vec3 sa = Vec3::Zero(), sg = Vec3::Zero();
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    const ImuSample s = imu.sample(i * imu.period_s(), f_true, w_true);
    sa += (s.specific_force_body - f_true).cwiseAbs2();
    sg += (s.w_body - w_true).cwiseAbs2();
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(std::sqrt(sa[k] / n) / (p.accel_noise_density * std::sqrt(400.0)), 1.0, 0.03);
    EXPECT_NEAR(std::sqrt(sg[k] / n) / (p.gyro_noise_density * std::sqrt(400.0)), 1.0, 0.03);
  }
}

TEST(Imu, BiasRandomWalkVarianceGrowsLinearlyInTime) {
  ImuParams p;
  p.accel_noise_density = p.gyro_noise_density = 0.0;
  p.accel_bias_initial_std = p.gyro_bias_initial_std = 0.0;
  const double duration = 10.0;
  double va = 0.0, vg = 0.0;
  const int runs = 200;
  for (int r = 0; r < runs; ++r) {
    ImuModel imu(p, 100 + r);
    ImuSample s;
    for (int i = 1; i * imu.period_s() <= duration + 1e-9; ++i) {
      s = imu.sample(i * imu.period_s(), Vec3::Zero(), Vec3::Zero());
    }
    va += s.specific_force_body.squaredNorm();
    vg += s.w_body.squaredNorm();
    EXPECT_EQ(s.specific_force_body, imu.accel_bias());
  }
  const double n = 3.0 * runs;
  EXPECT_NEAR(va / n / (p.accel_bias_random_walk * p.accel_bias_random_walk * duration), 1.0, 0.2);
  EXPECT_NEAR(vg / n / (p.gyro_bias_random_walk * p.gyro_bias_random_walk * duration), 1.0, 0.2);
}

TEST(Imu, SameSeedSameSamplesDifferentSeedDifferent) {
  ImuModel a(ImuParams{}, 5), b(ImuParams{}, 5), c(ImuParams{}, 6);
  const ImuSample sa = a.sample(0.0025, Vec3::UnitZ(), Vec3::Zero());
  const ImuSample sb = b.sample(0.0025, Vec3::UnitZ(), Vec3::Zero());
  const ImuSample sc = c.sample(0.0025, Vec3::UnitZ(), Vec3::Zero());
  EXPECT_EQ(sa.specific_force_body, sb.specific_force_body);
  EXPECT_EQ(sa.w_body, sb.w_body);
  EXPECT_NE(sa.specific_force_body, sc.specific_force_body);
  EXPECT_DOUBLE_EQ(sa.t_s, 0.0025);
}

TEST(Imu, SaturatesAtTheSensorRange) {
  ImuModel imu(noise_only(), 1);
  const ImuSample s = imu.sample(0.0, Vec3(1000, 0, 0), Vec3(0, 0, -100));
  EXPECT_DOUBLE_EQ(s.specific_force_body.x(), ImuParams{}.accel_range);
  EXPECT_DOUBLE_EQ(s.w_body.z(), -ImuParams{}.gyro_range);
}

TEST(Imu, DeclareParamsRejectsARateBelow200Hz) {
  ParamSet set;
  ImuParams p;
  declare_params(set, p);
  EXPECT_DOUBLE_EQ(p.rate_hz, 400.0);
  EXPECT_THROW(set.set("imu.rate_hz", 100.0), std::invalid_argument);
}

}  // namespace
}  // namespace tunnelfly::sim
