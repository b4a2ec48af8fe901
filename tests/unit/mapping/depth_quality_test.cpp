// A smooth surface with the sensor's own noise is mapped; the same surface under noise ~100x the
// L515's (what sim.fault.depth_noise_factor=100 produces) is not; a frame with too few returns
// has nothing to judge and is mapped.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vehicle/mapping/depth_quality.h"

namespace tunnelfly::mapping {
namespace {

// A wall tilted across the image (z grows along the rows) with Gaussian noise sigma(z).
DepthFrame tilted_wall(double sigma_1m, uint64_t seed) {
  DepthFrame f;
  f.intrinsics = {320, 240, 228.0, 231.0, 160.0, 120.0};
  f.depth_m.resize(320 * 240);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int row = 0; row < 240; ++row) {
    for (int col = 0; col < 320; ++col) {
      const double z = 0.5 + 3.0 * col / 320.0;
      f.depth_m[row * 320 + col] = float(z + sigma_1m * std::pow(z, 0.8) * n(rng));
    }
  }
  return f;
}

TEST(DepthQuality, TheSensorsOwnNoiseIsMapped) {
  const DepthFrame f = tilted_wall(0.0025, 1);
  EXPECT_LT(depth_roughness(f), 0.01);
  EXPECT_TRUE(depth_frame_usable(f, DepthQualityConfig{}));
}

TEST(DepthQuality, NoiseAHundredTimesTheSensorsIsNotMapped) {
  const DepthFrame f = tilted_wall(0.25, 2);
  EXPECT_GT(depth_roughness(f), 0.2);
  EXPECT_FALSE(depth_frame_usable(f, DepthQualityConfig{}));
  EXPECT_TRUE(depth_frame_usable(f, DepthQualityConfig{0.0})) << "0 turns the gate off";
}

TEST(DepthQuality, AFrameWithoutReturnsIsNotJudged) {
  DepthFrame f = tilted_wall(0.25, 3);
  std::fill(f.depth_m.begin(), f.depth_m.end(), 0.0f);
  EXPECT_TRUE(std::isnan(depth_roughness(f)));
  EXPECT_TRUE(depth_frame_usable(f, DepthQualityConfig{}));
}

}  // namespace
}  // namespace tunnelfly::mapping
