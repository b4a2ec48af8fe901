#include "vehicle/estimation/robust_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tunnelfly::estimation {
namespace {

TEST(RobustStats, MedianOfOddAndEvenSets) {
  EXPECT_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(median({}), 0.0);
}

// GIVEN noisy samples and one gross outlier THEN the outlier is dropped and the mean is the mean
// of the rest.
TEST(RobustStats, DropsAGrossOutlier) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::vector<Vec3> samples;
  Vec3 sum = Vec3::Zero();
  for (int i = 0; i < 9; ++i) {
    samples.push_back(Vec3(1.0 + noise(rng), 2.0 + noise(rng), 0.5 + noise(rng)));
    sum += samples.back();
  }
  samples.insert(samples.begin() + 4, Vec3(1.0, 2.1, 0.5));  // 0.1 m off along y
  const RobustPoint r = robust_mean(samples, 3.0, 0.005);
  EXPECT_EQ(r.inliers, 9);
  EXPECT_FALSE(r.is_inlier[4]);
  EXPECT_LT((r.mean - sum / 9.0).norm(), 1e-12);
  EXPECT_GT(r.spread_m, 0.0005);
  EXPECT_LT(r.spread_m, 0.01);
}

// GIVEN samples that agree to a few mm, two of them identical THEN the floor keeps them all;
// without it the MAD is 0 and only the identical two survive (the gate collapse the floor exists
// for).
TEST(RobustStats, FloorKeepsTightlyAgreeingSamples) {
  const std::vector<Vec3> samples = {Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(0.0001, 0, 0),
                                     Vec3(0, 0.003, 0)};
  EXPECT_EQ(robust_mean(samples, 3.0, 0.005).inliers, 4);
  EXPECT_EQ(robust_mean(samples, 3.0, 0.0).inliers, 2);
}

// A first-order Gauss-Markov series: x_k = rho x_(k-1) + sqrt(1 - rho^2) sigma w_k.
std::vector<Vec3> ar1_series(int n, double rho, double sigma, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> w(0.0, 1.0);
  std::vector<Vec3> out;
  Vec3 x = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    x = rho * x + std::sqrt(1.0 - rho * rho) * sigma * Vec3(w(rng), w(rng), w(rng));
    out.push_back(x);
  }
  return out;
}

// GIVEN white samples THEN nearly every sample counts; GIVEN the pose error of a VIO hovering
// (correlation time 0.5 s at 30 Hz: rho = exp(-1/15)) THEN 150 frames are worth only a handful,
// n (1 - rho) / (1 + rho) = 5.0.
TEST(RobustStats, EffectiveSampleCountSeesCorrelation) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const double white = effective_sample_count(ar1_series(150, 0.0, 0.01, seed));
    EXPECT_GT(white, 100.0) << "seed " << seed;
    EXPECT_LE(white, 150.0);
    const double correlated =
        effective_sample_count(ar1_series(150, std::exp(-1.0 / 15.0), 0.01, seed));
    EXPECT_GT(correlated, 1.5) << "seed " << seed;
    EXPECT_LT(correlated, 15.0) << "seed " << seed;
  }
}

// GIVEN a series too short to measure its correlation THEN it is one look, never n.
TEST(RobustStats, ShortSeriesCountOnce) {
  EXPECT_EQ(effective_sample_count(ar1_series(5, 0.0, 0.01, 3)), 1.0);
  EXPECT_EQ(effective_sample_count({}), 0.0);
}

TEST(RobustStats, EmptyInput) {
  const RobustPoint r = robust_mean({}, 3.0, 0.005);
  EXPECT_EQ(r.inliers, 0);
  EXPECT_TRUE(r.is_inlier.empty());
}

}  // namespace
}  // namespace tunnelfly::estimation
