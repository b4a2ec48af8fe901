#include "common/math/plane_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tunnelfly {
namespace {

// Points on the plane through centre with unit normal n, spread over a 2 m x 1 m patch, with
// Gaussian noise of sigma [m] along the normal.
std::vector<Vec3> plane_points(const Vec3& centre, const Vec3& n, double sigma, int count,
                               uint64_t seed) {
  const Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<Vec3> pts;
  for (int i = 0; i < count; ++i) {
    pts.push_back(centre + uni(rng) * e1 + 0.5 * uni(rng) * e2 + noise(rng) * n);
  }
  return pts;
}

TEST(PlaneFit, RecoversNormalAndCentroidFromNoisyPoints) {
  const Vec3 n = Vec3(1.0, 2.0, 3.0).normalized(), centre(0.4, -1.0, 2.0);
  const double sigma = 0.005;
  const auto pts = plane_points(centre, n, sigma, 2000, 17);
  const PlaneFit fit = fit_plane(pts);
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(std::abs(fit.normal.dot(n)), 1.0, 1e-5);
  EXPECT_NEAR(fit.normal.norm(), 1.0, 1e-12);
  // The centroid is the sample mean: within a few standard errors of the patch centre in-plane.
  EXPECT_LT((fit.centroid - centre).norm(), 0.05);
  EXPECT_NEAR(std::abs((fit.centroid - centre).dot(n)), 0.0, 5.0 * sigma / std::sqrt(2000.0));
  EXPECT_NEAR(fit.rms_residual, sigma, 0.1 * sigma);
  EXPECT_GE(fit.singular_values(0), fit.singular_values(1));
  EXPECT_GE(fit.singular_values(1), fit.singular_values(2));
  EXPECT_NEAR(fit.conditioning, 0.5, 0.05);  // patch is twice as long as it is wide
}

TEST(PlaneFit, ExactlyCoplanarPointsHaveZeroResidual) {
  const auto pts = plane_points(Vec3(1, 1, 1), Vec3(0, 0, 1), 0.0, 50, 5);
  const PlaneFit fit = fit_plane(pts);
  ASSERT_TRUE(fit.ok);
  EXPECT_LT(fit.rms_residual, 1e-12);
  EXPECT_LT(fit.singular_values(2), 1e-12);
  EXPECT_NEAR(std::abs(fit.normal.z()), 1.0, 1e-12);
}

TEST(PlaneFit, CollinearPointsAreRejected) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 10; ++i) pts.push_back(Vec3(1, 2, 3) + i * Vec3(0.3, -0.1, 0.2));
  const PlaneFit fit = fit_plane(pts);
  EXPECT_FALSE(fit.ok);
  EXPECT_LT(fit.conditioning, 1e-6);
}

TEST(PlaneFit, ThreePointsGiveTheirPlane) {
  const std::vector<Vec3> pts{Vec3(0, 0, 0), Vec3(1, 0, 0.5), Vec3(0, 1, -0.25)};
  const PlaneFit fit = fit_plane(pts);
  ASSERT_TRUE(fit.ok);
  const Vec3 expected = (pts[1] - pts[0]).cross(pts[2] - pts[0]).normalized();
  EXPECT_NEAR(std::abs(fit.normal.dot(expected)), 1.0, 1e-12);
  EXPECT_LT((fit.centroid - Vec3(1.0 / 3, 1.0 / 3, 0.25 / 3)).norm(), 1e-12);
  EXPECT_LT(fit.rms_residual, 1e-12);
}

TEST(PlaneFit, TooFewOrNonFinitePointsAreRejected) {
  EXPECT_FALSE(fit_plane({}).ok);
  EXPECT_FALSE(fit_plane({Vec3(0, 0, 0), Vec3(1, 0, 0)}).ok);
  EXPECT_FALSE(fit_plane({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, NAN, 0)}).ok);
  EXPECT_FALSE(fit_plane({Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3(1, 1, 1)}).ok);
}

}  // namespace
}  // namespace tunnelfly
