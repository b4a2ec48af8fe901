// Algorithm 1 where the onboard map made it fail: square tunnels entered a little off the axis, the
// entrance of a tunnel cut into a wall plate, and the quantised field of a voxel map (trilinear
// between voxel centres, walls inset, a flat top a voxel wide in a square tunnel). The centre line
// must still run within a voxel of the axis, and every fallback must be reported in its notes.
#include <gtest/gtest.h>

#include <numbers>

#include "tests/support/analytic_tube.h"
#include "vehicle/planning/center_line.h"

namespace tunnelfly::planning {
namespace {

using testing::AnalyticTube;
using testing::QuantisedField;
constexpr double kPi = std::numbers::pi;
constexpr double kVoxel = 0.05;
// The real map's walls: occupied voxel centres half a voxel inside the true surface.
constexpr double kMapInset = 0.025;

CenterLineInput input_at(const Vec3& p, const Vec3& v, double dimension = 0.6) {
  return {p, v, dimension, 1.0};
}

double max_axis_error(const CenterLine& line, const AnalyticTube& tube) {
  double worst = 0.0;
  for (size_t i = 1; i < line.waypoints_world.size(); ++i) {
    worst = std::max(worst, tube.distance_to_axis(line.waypoints_world[i]));
  }
  return worst;
}

const std::vector<Vec3>& start_offsets() {
  // 1-3 cm vertically, laterally and diagonally: the vehicle's tracking error at the entrance.
  static const std::vector<Vec3> offsets = {
      Vec3(0, 0, 0),     Vec3(0, 0, 0.01),      Vec3(0, 0, -0.02),   Vec3(0, 0.03, 0),
      Vec3(0, -0.01, 0), Vec3(0, 0.015, 0.015), Vec3(0, -0.02, 0.03)};
  return offsets;
}

void expect_runs_to_range_on_axis(const mapping::DistanceField& field, const AnalyticTube& tube,
                                  const Vec3& p0, const std::string& what) {
  for (const Vec3& offset : start_offsets()) {
    CenterLineExtractor extractor({});
    const CenterLine line = extractor.extract(input_at(p0 + offset, Vec3(1, 0, 0)), field);
    const std::string where = what + ", start offset " + std::to_string(offset.y()) + ", " +
                              std::to_string(offset.z()) + ": " + line.detail + " | " + line.notes;
    EXPECT_EQ(line.stop, CenterLineStop::kRangeReached) << where;
    EXPECT_GT(line.length_m, 1.85) << where;
    EXPECT_LT(max_axis_error(line, tube), kVoxel) << where;
  }
}

TEST(CenterLineRobustness, SquareTubeEnteredOffAxis) {
  const AnalyticTube tube = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
  expect_runs_to_range_on_axis(tube, tube, Vec3(0.5, 0, 0), "exact square tube");
}

TEST(CenterLineRobustness, QuantisedSquareTubeEnteredOffAxis) {
  // The axis on voxel boundaries: the EDF reads 0.25 m on a flat top 5 cm wide, and a sphere of
  // radius EDF(p) around a point a little off the axis reaches only the nearest wall.
  const AnalyticTube tube = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
  const QuantisedField map(tube, kVoxel, kMapInset);
  expect_runs_to_range_on_axis(map, tube, Vec3(0.5, 0, 0), "quantised square tube");
}

TEST(CenterLineRobustness, QuantisedSquareTubeOffTheVoxelGrid) {
  // Walls through voxel centres instead of boundaries: a ridge-free peak, other rounding.
  AnalyticTube tube({testing::AxisPiece::segment(Vec3(-0.5, 0.025, 0.51), Vec3(6.0, 0.025, 0.51))},
                    AnalyticTube::Section::kSquare, 0.3);
  const QuantisedField map(tube, kVoxel, kMapInset);
  expect_runs_to_range_on_axis(map, tube, Vec3(0.5, 0.025, 0.51), "shifted quantised tube");
}

TEST(CenterLineRobustness, StartJustInsideAnEntranceInAWallPlate) {
  // The first replans start 0.1 m inside the mouth: the rear half of the sphere lies in front of
  // the entrance face, outside the tube, where the samples find the plate or nothing.
  AnalyticTube tube = AnalyticTube::straight_square(0.0, 6.0, 0.3);
  tube.set_entrance_plate();
  const QuantisedField map(tube, kVoxel, kMapInset);
  for (const double inside : {0.0, 0.05, 0.1}) {
    const std::string at = std::to_string(inside).append(" m inside");
    expect_runs_to_range_on_axis(tube, tube, Vec3(inside, 0, 0), "exact plate, " + at);
    expect_runs_to_range_on_axis(map, tube, Vec3(inside, 0, 0), "quantised plate, " + at);
  }
}

TEST(CenterLineRobustness, OldConfigurationFailsOnTheQuantisedMap) {
  // The failure seen in flight: sphere of radius exactly EDF(p), half-voxel tolerance. Kept as
  // the reason for sphere_margin and the voxel tolerance.
  const AnalyticTube tube = AnalyticTube::straight_square(-0.5, 6.0, 0.3);
  const QuantisedField map(tube, kVoxel, kMapInset);
  CenterLineConfig config;
  config.sphere_margin_m = 0.0;
  config.descent_tolerance_m = 0.025;
  config.max_consecutive_fallbacks = 0;
  CenterLineExtractor extractor(config);
  const CenterLine line = extractor.extract(input_at(Vec3(0.5, 0, 0.01), Vec3(1, 0, 0)), map);
  EXPECT_EQ(line.stop, CenterLineStop::kDegenerate) << line.detail;
  EXPECT_LT(line.length_m, 0.25) << line.detail;
}

void expect_quantised_bend(const AnalyticTube& tube, double range, const std::string& what) {
  const QuantisedField map(tube, kVoxel, kMapInset);
  for (const Vec3& offset : {Vec3(0, 0, 0), Vec3(0, 0.02, -0.01)}) {
    CenterLineConfig config;
    config.plan_range_m = range;
    CenterLineExtractor extractor(config);
    const CenterLine line = extractor.extract(input_at(offset, Vec3(1, 0, 0)), map);
    EXPECT_EQ(line.stop, CenterLineStop::kRangeReached) << what << ": " << line.detail;
    EXPECT_GT(line.length_m, range - 0.1) << what;
    EXPECT_LT(max_axis_error(line, tube), kVoxel) << what << " | " << line.notes;
  }
}

TEST(CenterLineRobustness, QuantisedBendsFollowTheAxis) {
  expect_quantised_bend(
      AnalyticTube::lateral_bend(AnalyticTube::Section::kSquare, 0.3, -0.5, 0.5, 1.5, kPi / 2, 2.0),
      3.0, "square duct bend");
  expect_quantised_bend(AnalyticTube::lateral_bend(AnalyticTube::Section::kCircle, 0.35, -0.5, 0.5,
                                                   1.5, kPi / 2, 2.0),
                        3.0, "pipe bend");
  expect_quantised_bend(AnalyticTube::vertical_bend(AnalyticTube::Section::kSquare, 0.3, -0.5, 0.5,
                                                    2.0, kPi / 6, 2.0),
                        2.5, "altitude change");
}

TEST(CenterLineRobustness, QuantisedExitIsDetected) {
  const AnalyticTube tube = AnalyticTube::straight_square(-0.5, 1.2, 0.3);
  const QuantisedField map(tube, kVoxel, kMapInset);
  CenterLineExtractor extractor({});
  const CenterLine line = extractor.extract(input_at(Vec3(0, 0.01, 0), Vec3(1, 0, 0)), map);
  EXPECT_EQ(line.stop, CenterLineStop::kExitReached) << line.detail << " | " << line.notes;
  EXPECT_GT(line.waypoints_world.back().x(), 1.2);
  EXPECT_LT(line.waypoints_world.back().x(), 1.2 + 0.35);
}

TEST(CenterLineRobustness, CollinearContactsAreResolvedAndReported) {
  // Between two walls the contacts lie on a line across the slot: the direction along the slot
  // closest to the previous one is used, noted, and the line stops after the allowed number of
  // such steps, since nothing but the previous direction defines it.
  const testing::SlotField slot(0.3);
  CenterLineConfig config;
  config.sphere_margin_m = 0.0;  // contacts exactly at the two wall points
  CenterLineExtractor extractor(config);
  const CenterLine line =
      extractor.extract(input_at(Vec3::Zero(), Vec3(1, 0.1, 0).normalized()), slot);
  EXPECT_EQ(line.stop, CenterLineStop::kDegenerate);
  EXPECT_NE(line.detail.find("collinear"), std::string::npos) << line.detail;
  EXPECT_NE(line.notes.find("collinear fit resolved"), std::string::npos) << line.notes;
  EXPECT_EQ(line.fallback_steps, config.max_consecutive_fallbacks + 1);
  EXPECT_EQ(line.waypoints_world.size(), 2u);  // those on borrowed directions dropped
  // The resolved direction is the previous one without its component across the slot.
  EXPECT_LT(std::abs(line.direction_world[1].y()), 5e-3);  // contacts within ~1 mm of the poles
  EXPECT_NEAR(line.direction_world[1].x(), 1.0, 1e-4);
}

// Open space whose distance grows along +x (walls receding out of reach, as past a real exit where
// the rim is not mapped): no sample on the sphere reaches a wall.
class RecedingWalls : public mapping::DistanceField {
 public:
  double distance(const Vec3& p) const override { return std::max(0.0, 0.25 + 0.1 * p.x()); }
  Vec3 gradient(const Vec3&) const override { return Vec3(0.1, 0, 0); }
  bool is_known(const Vec3&) const override { return true; }
  double max_distance() const override { return 2.0; }
};

TEST(CenterLineRobustness, WallsFallingAwayAreAnExit) {
  const RecedingWalls open;
  CenterLineExtractor extractor({});
  const CenterLine line = extractor.extract(input_at(Vec3::Zero(), Vec3(1, 0, 0)), open);
  EXPECT_EQ(line.stop, CenterLineStop::kExitReached) << line.detail;
  EXPECT_NE(line.detail.find("walls fell away"), std::string::npos) << line.detail;
  // The EDF rule alone (> 0.325 m) would need 0.75 m; the walls are gone after the fallbacks.
  EXPECT_EQ(line.waypoints_world.size(),
            static_cast<size_t>(extractor.config().max_consecutive_fallbacks + 2));
  EXPECT_LT(line.distance_m.back(), 0.325);
  // A flat field without walls is no exit: its EDF does not grow.
  const testing::ConstantField flat(0.2);
  EXPECT_EQ(extractor.extract(input_at(Vec3::Zero(), Vec3(1, 0, 0)), flat).stop,
            CenterLineStop::kDegenerate);
}

TEST(CenterLineRobustness, CleanFitsCarryNoNotes) {
  const AnalyticTube pipe = AnalyticTube::straight_pipe(-0.5, 6.0, 0.35);
  CenterLineExtractor extractor({});
  const CenterLine line = extractor.extract(input_at(Vec3::Zero(), Vec3(1, 0, 0), 0.7), pipe);
  EXPECT_EQ(line.stop, CenterLineStop::kRangeReached);
  EXPECT_EQ(line.fallback_steps, 0) << line.notes;
  EXPECT_TRUE(line.notes.empty()) << line.notes;
}

}  // namespace
}  // namespace tunnelfly::planning
