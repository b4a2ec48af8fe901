// wall_albedo: deterministic for a seed, different across seeds, textured at the scales a camera
// needs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {
namespace {

WorldSpec with_seed(uint32_t seed) {
  WorldSpec spec = resolve_world("straight");
  spec.texture_seed = seed;
  return spec;
}

std::vector<Vec3> wall_points(int n) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(0.0, 6.0), z(0.2, 0.8);
  std::vector<Vec3> points;
  for (int i = 0; i < n; ++i) points.emplace_back(x(rng), 0.3, z(rng));  // left inner wall
  return points;
}

// A plain_walls range is one uniform albedo (nothing a feature tracker could hold on to); the walls
// outside it keep their texture.
TEST(WallAlbedo, PlainWallSectionsAreUniformAndTheRestTextured) {
  WorldSpec spec = with_seed(7);
  spec.plain_walls = {{2.0, 4.0}};
  const World plain(spec), textured(with_seed(7));
  int inside = 0;
  for (const Vec3& p : wall_points(2000)) {
    if (p.x() >= 2.0 && p.x() <= 4.0) {
      EXPECT_EQ(plain.wall_albedo(p), kPlainWallAlbedo) << p.transpose();
      ++inside;
    } else {
      EXPECT_EQ(plain.wall_albedo(p), textured.wall_albedo(p)) << p.transpose();
    }
  }
  EXPECT_GT(inside, 500);
}

TEST(WallAlbedo, SameSeedSameTexture) {
  const World a(with_seed(7)), b(with_seed(7));
  for (const Vec3& p : wall_points(2000)) EXPECT_EQ(a.wall_albedo(p), b.wall_albedo(p));
}

TEST(WallAlbedo, DifferentSeedsDiffer) {
  const World a(with_seed(7)), b(with_seed(8));
  int same = 0;
  for (const Vec3& p : wall_points(2000))
    same += std::abs(a.wall_albedo(p) - b.wall_albedo(p)) < 1e-3;
  EXPECT_LT(same, 100);
}

TEST(WallAlbedo, HasContrastSpecklesAndSpatialStructure) {
  const World w(with_seed(1));
  const std::vector<Vec3> points = wall_points(20000);
  double sum = 0.0, sum2 = 0.0, near_diff = 0.0, far_diff = 0.0;
  int speckles = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const double v = w.wall_albedo(points[i]);
    ASSERT_GE(v, 0.0);
    ASSERT_LE(v, 1.0);
    sum += v;
    sum2 += v * v;
    speckles += (v == 0.06 || v == 0.92);
    near_diff += std::abs(v - w.wall_albedo(points[i] + Vec3(0.002, 0.0, 0.0)));
    far_diff += std::abs(v - w.wall_albedo(points[(i + 1) % points.size()]));
  }
  const double n = static_cast<double>(points.size());
  const double mean = sum / n, stddev = std::sqrt(sum2 / n - mean * mean);
  EXPECT_GT(stddev, 0.12);  // enough contrast for corner features
  EXPECT_GT(mean, 0.3);
  EXPECT_LT(mean, 0.7);
  EXPECT_GT(speckles / n, 0.01);         // sharp dots exist ...
  EXPECT_LT(speckles / n, 0.10);         // ... but do not dominate
  EXPECT_LT(near_diff, 0.5 * far_diff);  // smooth at 2 mm, varied across the wall
}

}  // namespace
}  // namespace tunnelfly::sim
