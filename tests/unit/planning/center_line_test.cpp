// Algorithm 1 on analytic tunnels: the centre line must lie on the true axis, and the search must
// stop for the right reason where the tunnel ends, the map ends or the geometry gives no direction.
#include "vehicle/planning/center_line.h"

#include <gtest/gtest.h>

#include <numbers>

#include "common/math/plane_fit.h"
#include "tests/support/analytic_tube.h"

namespace tunnelfly::planning {
namespace {

using testing::AnalyticTube;
constexpr double kPi = std::numbers::pi;
constexpr double kVoxel = 0.05;

CenterLineInput input_at(const Vec3& p, const Vec3& v, double dimension = 0.6) {
  return {p, v, dimension, 1.0};
}

double max_axis_error(const CenterLine& line, const AnalyticTube& tube, size_t from = 1) {
  double worst = 0.0;
  for (size_t i = from; i < line.waypoints_world.size(); ++i) {
    worst = std::max(worst, tube.distance_to_axis(line.waypoints_world[i]));
  }
  return worst;
}

TEST(CenterLine, StraightSquareTubeFollowsAxisToPlanRange) {
  const AnalyticTube tube = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
  CenterLineExtractor extractor({});
  const CenterLine line = extractor.extract(input_at(Vec3::Zero(), Vec3(1, 0, 0)), tube);
  EXPECT_EQ(line.stop, CenterLineStop::kRangeReached) << line.detail;
  ASSERT_GE(line.waypoints_world.size(), 30u);
  EXPECT_LT(max_axis_error(line, tube, 0), kVoxel);
  EXPECT_GT(line.length_m, 1.85);
  EXPECT_LE(line.length_m, 1.9);
  for (size_t i = 1; i < line.waypoints_world.size(); ++i) {
    EXPECT_NEAR((line.waypoints_world[i] - line.waypoints_world[i - 1]).norm(), 0.05, 1e-3);
    EXPECT_NEAR(line.distance_m[i], 0.3, 1e-3);
  }
  ASSERT_TRUE(line.spline.has_value());
  EXPECT_DOUBLE_EQ(line.spline->knot_span(), 0.05);  // S / v_des
  EXPECT_NEAR(line.spline->duration(), 0.05 * (line.waypoints_world.size() - 1), 1e-12);
  EXPECT_EQ(line.samples_drawn, 32 * static_cast<int>(line.waypoints_world.size() - 1));
}

TEST(CenterLine, OffCentreSkewedStartIsPulledOntoTheAxis) {
  const AnalyticTube tube = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
  CenterLineExtractor extractor({});
  const CenterLine line =
      extractor.extract(input_at(Vec3(0.0, 0.12, -0.08), Vec3(1.0, 0.25, 0.1)), tube);
  EXPECT_EQ(line.stop, CenterLineStop::kRangeReached) << line.detail;
  EXPECT_NEAR(line.waypoints_world.front().y(), 0.12, 1e-12);  // W_0 is P itself
  EXPECT_LT(max_axis_error(line, tube), kVoxel);
  EXPECT_LT(line.end_direction_world.cross(Vec3::UnitX()).norm(), 0.05);
}

TEST(CenterLine, CircularPipeFollowsAxis) {
  const AnalyticTube pipe = AnalyticTube::straight_pipe(-0.5, 6.0, 0.35);
  CenterLineExtractor extractor({});
  const CenterLine line =
      extractor.extract(input_at(Vec3(0.0, -0.1, 0.05), Vec3(1, 0, 0), 0.7), pipe);
  EXPECT_EQ(line.stop, CenterLineStop::kRangeReached) << line.detail;
  EXPECT_LT(max_axis_error(line, pipe), kVoxel);
}

void expect_follows_bend(const AnalyticTube& tube, double range) {
  CenterLineConfig config;
  config.plan_range_m = range;
  CenterLineExtractor extractor(config);
  const CenterLine line = extractor.extract(input_at(Vec3::Zero(), Vec3(1, 0, 0)), tube);
  EXPECT_EQ(line.stop, CenterLineStop::kRangeReached) << line.detail;
  EXPECT_GT(line.length_m, range - 0.1);
  EXPECT_LT(max_axis_error(line, tube), kVoxel);
  // Every fitted direction is the axis tangent at its waypoint (the paper's arrows).
  ASSERT_EQ(line.direction_world.size(), line.waypoints_world.size());
  for (size_t i = 0; i < line.waypoints_world.size(); ++i) {
    const testing::AxisPoint ap = tube.closest_axis_point(line.waypoints_world[i]);
    EXPECT_GT(line.direction_world[i].dot(ap.tangent), std::cos(0.05)) << "waypoint " << i;
  }
  EXPECT_EQ(line.end_direction_world, line.direction_world.back());
}

TEST(CenterLine, TorusSectionBendFollowsAxis) {
  // 90 deg lateral bend of radius 1.5 m after 0.5 m straight: the 3 m range covers all of it.
  expect_follows_bend(
      AnalyticTube::lateral_bend(AnalyticTube::Section::kCircle, 0.3, -0.5, 0.5, 1.5, kPi / 2, 2.0),
      3.0);
}

TEST(CenterLine, SquareDuctBendFollowsAxis) {
  expect_follows_bend(
      AnalyticTube::lateral_bend(AnalyticTube::Section::kSquare, 0.3, -0.5, 0.5, 1.5, kPi / 2, 2.0),
      3.0);
}

TEST(CenterLine, AltitudeChangeBendFollowsAxis) {
  expect_follows_bend(AnalyticTube::vertical_bend(AnalyticTube::Section::kCircle, 0.3, -0.5, 0.5,
                                                  1.2, kPi / 4, 2.0),
                      2.5);
}

TEST(CenterLine, ExitIsDetectedWhereTheTubeEnds) {
  const AnalyticTube tube = AnalyticTube::straight_square(-0.5, 1.2, 0.3);
  CenterLineExtractor extractor({});
  const CenterLine line = extractor.extract(input_at(Vec3::Zero(), Vec3(1, 0, 0)), tube);
  EXPECT_EQ(line.stop, CenterLineStop::kExitReached) << line.detail;
  // Exit when EDF > D/2 + exit_margin = 0.375 m: hypot(e, 0.3) > 0.375 beyond the end, e > 0.225
  // m (the ring where the walls would be is free by then); the line ends a step before that.
  EXPECT_GT(line.waypoints_world.back().x(), 1.2 + 0.225 - 0.05 - 0.001);
  EXPECT_LT(line.waypoints_world.back().x(), 1.2 + 0.225 + 0.001);
  for (const Vec3& w : line.waypoints_world) EXPECT_LT(std::hypot(w.y(), w.z()), kVoxel);
}

TEST(CenterLine, ExitOfABendIsDetected) {
  const AnalyticTube tube =
      AnalyticTube::lateral_bend(AnalyticTube::Section::kCircle, 0.3, -0.5, 0.3, 1.5, kPi / 3, 0.3);
  CenterLineConfig config;
  config.plan_range_m = 4.0;
  CenterLineExtractor extractor(config);
  const CenterLine line = extractor.extract(input_at(Vec3::Zero(), Vec3(1, 0, 0)), tube);
  EXPECT_EQ(line.stop, CenterLineStop::kExitReached) << line.detail;
  const testing::AxisPiece& last = tube.axis().back();
  const double beyond = (line.waypoints_world.back() - last.end).dot(last.tangent(1.0));
  EXPECT_GT(beyond, 0.225 - 0.05 - 0.01);  // a step before hypot(e, 0.3) > 0.375, as above
  EXPECT_LT(beyond, 0.225 + 0.01);
}

// Past the open end of a tube, a camera inside sees only what lies in the view through the
// opening, a cone widening from the rim (slope 0.5: a camera 0.6 m behind the end); beside the rim
// and behind it all stays unknown. The tunnel-sized cross-section just past the end is seen.
class RimUnseen : public mapping::DistanceField {
 public:
  double distance(const Vec3& p) const override { return tube_.distance(p); }
  Vec3 gradient(const Vec3& p) const override { return tube_.gradient(p); }
  bool is_known(const Vec3& p) const override {
    const double seen_m = 0.31 + 0.5 * (p.x() - 1.5);
    return !(p.x() > 1.5 && std::max(std::abs(p.y()), std::abs(p.z())) > seen_m);
  }
  double max_distance() const override { return tube_.max_distance(); }

 private:
  AnalyticTube tube_ = AnalyticTube::straight_square(-0.5, 1.5, 0.3);
};

TEST(CenterLine, ExitIsDetectedThoughTheSpaceBesideTheEndRimIsUnseen) {
  CenterLineExtractor extractor({});
  const CenterLine line = extractor.extract(input_at(Vec3::Zero(), Vec3(1, 0, 0)), RimUnseen());
  EXPECT_EQ(line.stop, CenterLineStop::kExitReached) << line.detail;
  EXPECT_LT(line.waypoints_world.back().x(), 1.5 + 0.4);
}

// The end of a climb seen from inside: past the rim everything below the floor's level is hidden
// by the floor, so the ring where the walls would be (a voxel beyond D/2) is never all observed,
// while the EDF to the rim grows. Open space for a whole tunnel dimension is the exit; the line
// must not run on through it to the plan range (the vehicle flew away that way, gen_31337_26).
class FloorHidesWhatLiesBelowTheEnd : public mapping::DistanceField {
 public:
  double distance(const Vec3& p) const override { return tube_.distance(p); }
  Vec3 gradient(const Vec3& p) const override { return tube_.gradient(p); }
  bool is_known(const Vec3& p) const override { return !(p.x() > 1.0 && p.z() < -0.31); }
  double max_distance() const override { return tube_.max_distance(); }

 private:
  AnalyticTube tube_ = AnalyticTube::straight_square(-0.5, 1.0, 0.3);
};

TEST(CenterLine, OpenSpaceForATunnelDimensionIsTheExitThoughItsWallRingIsUnseen) {
  CenterLineExtractor extractor({});
  CenterLineInput input = input_at(Vec3::Zero(), Vec3(1, 0, 0));
  input.plan_range_m = 4.0;
  const CenterLine line = extractor.extract(input, FloorHidesWhatLiesBelowTheEnd());
  EXPECT_EQ(line.stop, CenterLineStop::kExitReached) << line.detail;
  EXPECT_NE(line.detail.find("open space"), std::string::npos) << line.detail;
  // D past where the EDF first exceeds D/2 + margin (0.2 m past the rim): far short of 4 m.
  EXPECT_LT(line.waypoints_world.back().x(), 1.0 + 0.3 + 0.6 + 0.05) << line.detail;
}

// A stretch where the map lost a wall (grazing rays, or a hole the camera has not filled yet):
// the EDF reads wider than the tunnel there, but the tube goes on, so the ring where its walls
// would be is not free. The line passes it straight and carries on to the real exit.
class TubeWithAHoleInItsWall : public mapping::DistanceField {
 public:
  double distance(const Vec3& p) const override {
    return in_hole(p) ? std::max(tube_.distance(p), 0.4) : tube_.distance(p);
  }
  Vec3 gradient(const Vec3& p) const override {
    return in_hole(p) ? Vec3::Zero() : tube_.gradient(p);
  }
  bool is_known(const Vec3&) const override { return true; }
  double max_distance() const override { return tube_.max_distance(); }

 private:
  static bool in_hole(const Vec3& p) { return p.x() > 0.8 && p.x() < 0.9 && p.y() > -0.05; }
  AnalyticTube tube_ = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
};

TEST(CenterLine, AHoleInTheMapsWallIsNotTheExit) {
  CenterLineExtractor extractor({});
  const CenterLine line =
      extractor.extract(input_at(Vec3::Zero(), Vec3(1, 0, 0)), TubeWithAHoleInItsWall());
  EXPECT_EQ(line.stop, CenterLineStop::kRangeReached) << line.detail << " | " << line.notes;
  EXPECT_GT(line.length_m, 1.5);
}

TEST(CenterLine, MapFrontierStopsTheSearch) {
  AnalyticTube tube = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
  tube.set_frontier(Vec3(1.0, 0, 0), Vec3::UnitX());
  CenterLineExtractor extractor({});
  const CenterLine line = extractor.extract(input_at(Vec3::Zero(), Vec3(1, 0, 0)), tube);
  EXPECT_EQ(line.stop, CenterLineStop::kMapFrontier) << line.detail;
  for (const Vec3& w : line.waypoints_world) EXPECT_LE(w.x(), 1.0);
  // It goes as far as the known samples allow: within a sphere radius plus a step of the frontier.
  EXPECT_GT(line.waypoints_world.back().x(), 1.0 - 0.35);
  EXPECT_LT(max_axis_error(line, tube), kVoxel);
}

TEST(CenterLine, SlotBetweenTwoWallsIsDegenerate) {
  const testing::SlotField slot(0.3);
  CenterLineExtractor extractor({});
  const CenterLine line = extractor.extract(input_at(Vec3::Zero(), Vec3(1, 0, 0)), slot);
  // Nothing but the previous direction defines a direction along the slot: every step is a
  // fallback, and the search stops once max_consecutive_fallbacks of them came in a row.
  EXPECT_EQ(line.stop, CenterLineStop::kDegenerate);
  EXPECT_NE(line.detail.find("fallback steps in a row"), std::string::npos) << line.detail;
  EXPECT_EQ(line.fallback_steps, extractor.config().max_consecutive_fallbacks + 1);
  EXPECT_FALSE(line.notes.empty());
  // The waypoints placed on borrowed directions are dropped: W_0 = P and the first step remain.
  EXPECT_EQ(line.waypoints_world.size(), 2u);
  EXPECT_NEAR(line.length_m, 0.05, 1e-9);
}

TEST(CenterLine, FieldWithoutGradientIsDegenerate) {
  const testing::ConstantField flat(0.2);
  CenterLineExtractor extractor({});
  const CenterLine line = extractor.extract(input_at(Vec3::Zero(), Vec3(1, 0, 0)), flat);
  EXPECT_EQ(line.stop, CenterLineStop::kDegenerate);
  EXPECT_NE(line.detail.find("reached a wall"), std::string::npos) << line.detail;
}

TEST(CenterLine, StandingStartHasNoDirection) {
  const AnalyticTube tube = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
  CenterLineExtractor extractor({});
  const CenterLine line = extractor.extract(input_at(Vec3::Zero(), Vec3(0.01, 0, 0)), tube);
  EXPECT_EQ(line.stop, CenterLineStop::kDegenerate);
  EXPECT_NE(line.detail.find("start speed"), std::string::npos) << line.detail;
  EXPECT_FALSE(line.spline.has_value());
}

// A square tube whose walls past x = 1 are mapped only on the right (y = -0.3): the left half of
// the section (from x = 0.7) is unobserved, so the EDF (distance to observed walls) grows towards
// it, as on the inner side of a bend not yet seen. That is a map frontier, not the tunnel's end.
class OneWallSeen : public mapping::DistanceField {
 public:
  double distance(const Vec3& p) const override {
    return p.x() <= 1.0 ? tube_.distance(p) : std::min(p.y() + 0.3, tube_.max_distance());
  }
  Vec3 gradient(const Vec3& p) const override {
    return p.x() <= 1.0 ? tube_.gradient(p) : Vec3::UnitY();
  }
  bool is_known(const Vec3& p) const override {
    // Observed less deep on the left than the right wall's contacts reach.
    return tube_.is_known(p) && (p.x() <= 0.7 || p.y() < 0.05);
  }
  double max_distance() const override { return tube_.max_distance(); }

 private:
  AnalyticTube tube_ = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
};

TEST(CenterLine, GrowingDistanceNextToUnknownSpaceIsAFrontierNotTheExit) {
  const OneWallSeen field;
  CenterLineExtractor extractor({});
  const CenterLine line = extractor.extract(input_at(Vec3::Zero(), Vec3(1, 0, 0)), field);
  EXPECT_EQ(line.stop, CenterLineStop::kMapFrontier)
      << line.detail << " end dir " << line.end_direction_world.transpose() << " last "
      << line.waypoints_world.back().transpose();
  // The ascent does not climb into the unobserved half: the waypoints stay near the true axis.
  for (const Vec3& w : line.waypoints_world) EXPECT_LT(std::abs(w.y()), kVoxel) << w.transpose();
}

// A square tube whose right wall (y = -0.3) is unobserved past x = 1, together with the band of
// the section next to it (y < -0.15), as the inner wall just past a bend is before the camera has
// looked into it. The EDF (distance to observed walls) there leans toward the unseen side: its
// ridge past x = 1 is at y = -0.15, half-way to a wall that is really there. A line following it
// runs into that wall; the search must end at the frontier, with its waypoints on the axis.
class OneSideUnseen : public mapping::DistanceField {
 public:
  double distance(const Vec3& p) const override {
    if (p.x() <= 1.0) return tube_.distance(p);
    return std::min(0.3 - p.y(), 0.3 - std::abs(p.z()));
  }
  Vec3 gradient(const Vec3& p) const override {
    if (p.x() <= 1.0) return tube_.gradient(p);
    return 0.3 - p.y() < 0.3 - std::abs(p.z()) ? Vec3(0, -1, 0)
                                                : Vec3(0, 0, p.z() > 0.0 ? -1.0 : 1.0);
  }
  bool is_known(const Vec3& p) const override {
    return tube_.is_known(p) && !(p.x() > 1.0 && p.y() < -0.15);
  }
  double max_distance() const override { return tube_.max_distance(); }

 private:
  AnalyticTube tube_ = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
};

TEST(CenterLine, AWallNotYetSeenEndsTheLineInsteadOfPullingItOffTheAxis) {
  const OneSideUnseen field;
  CenterLineExtractor extractor({});
  const CenterLine line = extractor.extract(input_at(Vec3::Zero(), Vec3(1, 0, 0)), field);
  EXPECT_EQ(line.stop, CenterLineStop::kMapFrontier) << line.detail;
  EXPECT_NE(line.detail.find("unobserved"), std::string::npos) << line.detail;
  for (const Vec3& w : line.waypoints_world) EXPECT_LT(std::abs(w.y()), kVoxel) << w.transpose();
  EXPECT_LE(line.waypoints_world.back().x(), 1.0 + 0.05);
  EXPECT_GT(line.waypoints_world.back().x(), 1.0 - 0.35);  // up to the unseen patch, not short of it
}

TEST(CenterLine, StartInUnknownSpaceIsAFrontier) {
  AnalyticTube tube = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
  tube.set_frontier(Vec3(-0.1, 0, 0), Vec3::UnitX());
  CenterLineExtractor extractor({});
  const CenterLine line = extractor.extract(input_at(Vec3::Zero(), Vec3(1, 0, 0)), tube);
  EXPECT_EQ(line.stop, CenterLineStop::kMapFrontier);
  EXPECT_TRUE(line.waypoints_world.empty());
}

TEST(CenterLine, SameSeedSameLineOtherSeedOtherSamples) {
  const AnalyticTube tube =
      AnalyticTube::lateral_bend(AnalyticTube::Section::kSquare, 0.3, -0.5, 0.5, 1.5, kPi / 2, 2.0);
  CenterLineConfig config;
  config.seed = 42;
  CenterLineExtractor a(config), b(config);
  config.seed = 43;
  CenterLineExtractor c(config);
  const CenterLineInput in = input_at(Vec3::Zero(), Vec3(1, 0, 0));
  const CenterLine la = a.extract(in, tube), lb = b.extract(in, tube), lc = c.extract(in, tube);
  ASSERT_EQ(la.waypoints_world.size(), lb.waypoints_world.size());
  bool differs = la.waypoints_world.size() != lc.waypoints_world.size();
  for (size_t i = 0; i < la.waypoints_world.size(); ++i) {
    EXPECT_EQ(la.waypoints_world[i], lb.waypoints_world[i]);
    if (!differs && i < lc.waypoints_world.size()) {
      differs = la.waypoints_world[i] != lc.waypoints_world[i];
    }
  }
  EXPECT_TRUE(differs);
}

TEST(CenterLineSteps, GradientAscentStaysInTheNormalPlaneAndCentres) {
  const AnalyticTube pipe = AnalyticTube::straight_pipe(-0.5, 6.0, 0.35);
  CenterLineExtractor extractor({});
  const auto ascent = extractor.gradient_ascend(Vec3(1.0, 0.2, -0.15), Vec3::UnitX(), pipe);
  EXPECT_TRUE(ascent.known);
  EXPECT_DOUBLE_EQ(ascent.p_world.x(), 1.0);
  EXPECT_LT(pipe.distance_to_axis(ascent.p_world), 1e-3);
  EXPECT_NEAR(ascent.distance_m, pipe.distance(ascent.p_world), 1e-15);
}

TEST(CenterLineSteps, SphereSamplesOnePerOctantPerRound) {
  for (int min_samples : {8, 32, 33}) {
    CenterLineConfig config;
    config.min_samples = min_samples;
    CenterLineExtractor extractor(config);
    const Vec3 p(1, 2, 3), dir = Vec3(1, 1, 0).normalized();
    const std::vector<Vec3> s = extractor.sphere_random_sample(p, dir, 0.3);
    EXPECT_EQ(static_cast<int>(s.size()), 8 * ((min_samples + 7) / 8));
    for (size_t round = 0; round < s.size() / 8; ++round) {
      int ahead = 0;
      for (int k = 0; k < 8; ++k) {
        const Vec3& q = s[8 * round + k];
        EXPECT_NEAR((q - p).norm(), 0.3, 1e-12);
        EXPECT_NEAR(std::abs((q - p).dot(dir)), 0.3 / std::sqrt(3.0), 1e-12);
        ahead += (q - p).dot(dir) > 0.0;
      }
      EXPECT_EQ(ahead, 4);
    }
  }
}

TEST(CenterLineSteps, OnSphereDescentGathersSamplesOnTheCrossSection) {
  const AnalyticTube bend =
      AnalyticTube::lateral_bend(AnalyticTube::Section::kCircle, 0.3, -0.5, 0.5, 1.5, kPi / 2, 2.0);
  CenterLineExtractor extractor({});
  // A sphere on the axis a quarter of the way round the bend, touching the walls.
  const testing::AxisPiece& arc = bend.axis()[1];
  const Vec3 c = arc.point(0.25), t = arc.tangent(0.25);
  const double r = bend.distance(c);
  ASSERT_NEAR(r, 0.3, 1e-9);
  for (const Vec3& start : extractor.sphere_random_sample(c, t, r)) {
    Vec3 q = start;
    ASSERT_EQ(extractor.sphere_gradient_descend(&q, c, r, bend),
              CenterLineExtractor::Descent::kOnSurface);
    EXPECT_NEAR((q - c).norm(), r, 1e-12);      // stayed on the sphere
    EXPECT_LT(bend.distance(q), 1e-3);          // where it touches the wall
    EXPECT_LT(std::abs((q - c).dot(t)), 0.03);  // which is the cross-section through c
  }
}

// GIVEN contacts on the floor, the ceiling and one side wall of a straight square tube, the side
// one 5 cm further along the tube (a voxel staircase's tooth; the other side wall unseen) WHEN the
// axis is taken from them THEN the plane fit through the points tilts by ~9 deg, while the axis
// from the wall normals (perpendicular to all three walls) is the tube's; floor and ceiling alone
// leave it undetermined.
TEST(CenterLineSteps, WallNormalsGiveTheAxisWhenTheContactsSpanNoCrossSection) {
  const AnalyticTube tube = AnalyticTube::straight_square(-1.0, 3.0, 0.3);
  CenterLineExtractor extractor({});
  const Vec3 center(1.0, 0.0, 0.0);
  const double radius = 0.3;
  std::vector<Vec3> three_walls;
  for (int i = 0; i < 4; ++i) {
    three_walls.push_back(center + Vec3(0.0, 0.0, -0.3));
    three_walls.push_back(center + Vec3(0.0, 0.0, 0.3));
  }
  for (int i = 0; i < 4; ++i) three_walls.push_back(center + Vec3(0.05, -0.3, 0.0));
  const PlaneFit fit = fit_plane(three_walls);
  EXPECT_LT(std::abs(fit.normal.dot(Vec3::UnitX())), std::cos(5.0 * kPi / 180.0));
  const std::optional<Vec3> axis =
      extractor.axis_from_wall_normals(three_walls, center, radius, tube);
  ASSERT_TRUE(axis.has_value());
  EXPECT_GT(std::abs(axis->dot(Vec3::UnitX())), std::cos(0.5 * kPi / 180.0)) << axis->transpose();

  std::vector<Vec3> floor_and_ceiling(three_walls.begin(), three_walls.begin() + 8);
  EXPECT_FALSE(extractor.axis_from_wall_normals(floor_and_ceiling, center, radius, tube));
}

TEST(CenterLineConfigTest, BadInputAndConfigNameTheKey) {
  CenterLineConfig config;
  config.step_length_m = 0.0;
  try {
    CenterLineExtractor bad(config);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("planning.center_line.step_length"), std::string::npos)
        << e.what();
  }
  CenterLineExtractor extractor({});
  const AnalyticTube tube = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
  EXPECT_THROW(extractor.extract(input_at(Vec3::Zero(), Vec3(1, 0, 0), 0.0), tube),
               std::invalid_argument);
}

}  // namespace
}  // namespace tunnelfly::planning
