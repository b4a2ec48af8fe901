#include "vehicle/sim/sensors/pose_sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "vehicle/sim/sensors/pixel_noise.h"

namespace tunnelfly::sim {
namespace {

TEST(PoseSampling, ExtrapolateMovesWithTheVelocities) {
  RigidBodyState s;
  s.t_s = 1.0;
  s.p_world_body = Vec3(1, 2, 3);
  s.v_world = Vec3(2, 0, 0);
  s.w_body = Vec3(0, 0, 1.0);  // yaw rate 1 rad/s
  const RigidBodyState e = extrapolate(s, 1.01);
  EXPECT_NEAR(e.p_world_body.x(), 1.02, 1e-12);
  const Vec3 x_world = e.q_world_body * Vec3::UnitX();
  EXPECT_NEAR(std::atan2(x_world.y(), x_world.x()), 0.01, 1e-12);
}

TEST(PoseSampling, InterpolatesBetweenAndExtrapolatesBeyondTheList) {
  RigidBodyState a, b;
  a.t_s = 0.0;
  b.t_s = 0.1;
  b.p_world_body = Vec3(0.2, 0, 0);
  b.v_world = Vec3(2, 0, 0);
  b.q_world_body = Quat(Eigen::AngleAxisd(0.2, Vec3::UnitZ()));
  const PoseAtTime at = interpolate_states({a, b});
  EXPECT_NEAR(at(0.05).p_world_body.x(), 0.1, 1e-12);
  EXPECT_NEAR(at(0.05).q_world_body.angularDistance(Quat::Identity()), 0.1, 1e-12);
  EXPECT_NEAR(at(0.2).p_world_body.x(), 0.4, 1e-12);  // from b with b's velocity
}

TEST(PoseSampling, RejectsEmptyAndUnsortedLists) {
  EXPECT_THROW(interpolate_states({}), std::invalid_argument);
  RigidBodyState a, b;
  a.t_s = 1.0;
  b.t_s = 0.5;
  EXPECT_THROW(interpolate_states({a, b}), std::invalid_argument);
}

TEST(PixelNoise, StandardNormalStatisticsAndIndependentStreams) {
  const PixelNoise noise(42, 1, 0);
  double sum = 0, sum2 = 0, cross = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    double a, b;
    noise.normals(uint64_t(i), &a, &b);
    sum += a;
    sum2 += a * a;
    cross += a * b;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.02);
  EXPECT_NEAR(cross / n, 0.0, 0.01);
  // Same key, same value; another frame, another value.
  EXPECT_EQ(noise.normal(17), PixelNoise(42, 1, 0).normal(17));
  EXPECT_NE(noise.normal(17), PixelNoise(42, 1, 1).normal(17));
  EXPECT_NE(noise.normal(17), PixelNoise(43, 1, 0).normal(17));
}

// The depth camera's per-pixel normal: moments and tails of a standard normal, and neighbouring
// pixels uncorrelated.
TEST(PixelNoise, NormalHasTheMomentsAndTailsOfAStandardNormal) {
  const PixelNoise noise(7, 1, 3);
  const int n = 400000;
  double sum = 0, sum2 = 0, sum4 = 0, lag = 0, previous = 0;
  int beyond_2 = 0, beyond_3 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = noise.normal(uint64_t(i));
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    lag += x * previous;
    previous = x;
    beyond_2 += std::abs(x) > 2.0;
    beyond_3 += std::abs(x) > 3.0;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.006);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  EXPECT_NEAR(sum4 / n, 3.0, 0.06);  // kurtosis: a bounded or flattened noise would miss it
  EXPECT_NEAR(lag / n, 0.0, 0.006);
  EXPECT_NEAR(double(beyond_2) / n, 0.0455, 0.0015);
  EXPECT_NEAR(double(beyond_3) / n, 0.0027, 0.0004);
}

}  // namespace
}  // namespace tunnelfly::sim
