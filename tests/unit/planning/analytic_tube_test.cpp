// The test fields must be right before the planner is judged on them: distances at known points and
// analytic gradients against central differences.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "tests/support/analytic_tube.h"

namespace tunnelfly::testing {
namespace {

constexpr double kPi = std::numbers::pi;

Vec3 numeric_gradient(const mapping::DistanceField& f, const Vec3& p) {
  const double h = 1e-6;
  Vec3 g;
  for (int i = 0; i < 3; ++i) {
    Vec3 d = Vec3::Zero();
    d[i] = h;
    g[i] = (f.distance(p + d) - f.distance(p - d)) / (2 * h);
  }
  return g;
}

TEST(AnalyticTube, StraightSquareDistancesAtKnownPoints) {
  const AnalyticTube tube = AnalyticTube::straight_square(0.0, 2.0, 0.3);
  EXPECT_NEAR(tube.distance(Vec3(1.0, 0.0, 0.0)), 0.3, 1e-12);
  EXPECT_NEAR(tube.distance(Vec3(1.0, 0.1, -0.05)), 0.2, 1e-12);
  EXPECT_NEAR(tube.distance(Vec3(1.0, 0.0, 0.25)), 0.05, 1e-12);
  // 0.4 m beyond the open end on the axis: distance to the rim, hypot(0.4, 0.3).
  EXPECT_NEAR(tube.distance(Vec3(2.4, 0.0, 0.0)), 0.5, 1e-12);
  EXPECT_TRUE((tube.gradient(Vec3(1.0, 0.1, -0.05)) - Vec3(0, -1, 0)).norm() < 1e-12);
}

TEST(AnalyticTube, BendDistanceIsClearanceToTheBentWalls) {
  const AnalyticTube bend =
      AnalyticTube::lateral_bend(AnalyticTube::Section::kCircle, 0.3, 0.0, 1.0, 1.5, kPi / 2, 1.0);
  // Halfway round the arc (centre (1, 1.5)), 0.1 m towards the bend centre.
  const double a = kPi / 4;
  const Vec3 on_axis(1.0 + 1.5 * std::sin(a), 1.5 - 1.5 * std::cos(a), 0.0);
  const Vec3 inward = (Vec3(1.0, 1.5, 0.0) - on_axis).normalized();
  EXPECT_NEAR(bend.distance(on_axis + 0.1 * inward), 0.2, 1e-9);
  EXPECT_NEAR(bend.distance_to_axis(on_axis + 0.1 * inward), 0.1, 1e-9);
}

TEST(AnalyticTube, GradientsMatchCentralDifferences) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const std::vector<AnalyticTube> fields = {
      AnalyticTube::straight_pipe(0.0, 3.0, 0.35),
      AnalyticTube::lateral_bend(AnalyticTube::Section::kCircle, 0.3, 0.0, 1.0, 1.5, kPi / 2, 1.0),
      AnalyticTube::vertical_bend(AnalyticTube::Section::kCircle, 0.3, 0.0, 1.0, 2.0, kPi / 6, 1.0),
      AnalyticTube::lateral_bend(AnalyticTube::Section::kSquare, 0.3, 0.0, 1.0, 1.5, kPi / 2, 1.0)};
  int checked = 0;
  for (const AnalyticTube& field : fields) {
    for (int i = 0; i < 400; ++i) {
      const Vec3 p(0.3 + 2.2 * (unit(rng) + 1.0), 0.25 * unit(rng), 0.25 * unit(rng));
      const AxisPoint ap = field.closest_axis_point(p);
      if ((p - ap.point).norm() > 0.25 || (p - ap.point).norm() < 1e-3) continue;
      const Vec3 g = field.gradient(p);
      const Vec3 g_num = numeric_gradient(field, p);
      // The square section's diagonal ridge is non-differentiable: a difference straddling it has
      // norm < 1, skip those.
      if (std::abs(g_num.norm() - 1.0) > 1e-4) continue;
      EXPECT_LT((g - g_num).norm(), 1e-5) << "at " << p.transpose();
      ++checked;
    }
  }
  EXPECT_GT(checked, 400);
}

TEST(AnalyticTube, FrontierMarksSpaceBeyondAsUnknown) {
  AnalyticTube tube = AnalyticTube::straight_square(0.0, 5.0, 0.3);
  tube.set_frontier(Vec3(1.0, 0, 0), Vec3::UnitX());
  EXPECT_TRUE(tube.is_known(Vec3(0.99, 0.1, 0)));
  EXPECT_FALSE(tube.is_known(Vec3(1.01, 0.1, 0)));
}

TEST(AnalyticTube, EntrancePlateClosesTheFaceAroundTheOpening) {
  AnalyticTube tube = AnalyticTube::straight_square(0.0, 3.0, 0.3);
  const Vec3 beside(-0.1, 0.5, 0.0);  // in front of the face, outside the opening
  EXPECT_NEAR(tube.distance(beside), std::hypot(0.1, 0.2), 1e-12);  // open end: the rim
  tube.set_entrance_plate();
  EXPECT_NEAR(tube.distance(beside), 0.1, 1e-12);  // the plate
  EXPECT_TRUE((tube.gradient(beside) - Vec3(-1, 0, 0)).norm() < 1e-12);
  // In front of the opening the nearest plate point is its rim, as for the open end.
  EXPECT_NEAR(tube.distance(Vec3(-0.1, 0.2, 0.0)), std::hypot(0.1, 0.1), 1e-12);
  EXPECT_NEAR(tube.distance(Vec3(1.0, 0.1, 0.0)), 0.2, 1e-12);  // inside: unchanged
}

TEST(QuantisedField, MatchesTheExactFieldAtNodesAndInterpolatesBetween) {
  const AnalyticTube tube = AnalyticTube::straight_square(-0.5, 3.0, 0.3);
  const QuantisedField grid(tube, 0.05), inset(tube, 0.05, 0.025);
  const Vec3 node(1.025, 0.125, -0.075);  // a voxel centre
  EXPECT_NEAR(grid.distance(node), tube.distance(node), 1e-12);
  EXPECT_NEAR(inset.distance(node), tube.distance(node) - 0.025, 1e-12);
  // The axis y = z = 0 lies on voxel boundaries: a flat top between the centres at +-0.025 m,
  // 0.275 m (0.25 m with the walls inset by half a voxel, as the real map reads there).
  EXPECT_NEAR(grid.distance(Vec3(1.0, 0.0, 0.0)), 0.275, 1e-12);
  EXPECT_NEAR(grid.distance(Vec3(1.0, 0.02, -0.01)), 0.275, 1e-12);
  EXPECT_NEAR(inset.distance(Vec3(1.0, 0.0, 0.0)), 0.25, 1e-12);
  EXPECT_LT(grid.gradient(Vec3(1.0, 0.01, 0.01)).norm(), 1e-12);
}

TEST(QuantisedField, GradientIsTheInterpolantsDerivative) {
  const AnalyticTube bend =
      AnalyticTube::lateral_bend(AnalyticTube::Section::kCircle, 0.3, 0.0, 1.0, 1.5, kPi / 2, 1.0);
  const QuantisedField grid(bend, 0.05, 0.025);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p(1.0 + unit(rng), 0.5 + 0.5 * unit(rng), 0.2 * unit(rng));
    // Within a cell the interpolant is smooth; keep the difference off the cell faces.
    const Vec3 v = p / 0.05 - Vec3::Constant(0.5);
    const Vec3 frac = v - v.array().floor().matrix();
    if ((frac.array() < 1e-4).any() || (frac.array() > 1.0 - 1e-4).any()) continue;
    EXPECT_LT((grid.gradient(p) - numeric_gradient(grid, p)).norm(), 1e-6) << p.transpose();
  }
}

}  // namespace
}  // namespace tunnelfly::testing
