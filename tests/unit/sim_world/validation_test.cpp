// Each bad world file is rejected with a message naming the file and the offending key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {
namespace {

const std::string kValid = R"(name: test
cross_section: square
size: 0.60
wall_thickness: 0.05
centerline:
  - [0.0, 0.0, 0.50]
  - [3.0, 0.0, 0.50]
  - [6.0, 1.0, 0.50]
markers:
  dictionary: DICT_4X4_50
  ids: [0, 1, 2, 3]
  side: 0.10
start:
  position: [-2.5, 0.0, 0.50]
  yaw_deg: 0
texture_seed: 7
)";

std::string replaced(const std::string& from, const std::string& to) {
  std::string text = kValid;
  const size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test setup: '" + from + "' not in kValid");
  return text.replace(at, from.size(), to);
}

// Returns the error message, or "" if the text was accepted.
std::string error_of(const std::string& text) {
  try {
    parse_world_spec(text, "bad_world.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

void expect_rejected(const std::string& text, const std::vector<std::string>& fragments) {
  const std::string message = error_of(text);
  ASSERT_FALSE(message.empty()) << "accepted:\n" << text;
  EXPECT_NE(message.find("bad_world.yaml"), std::string::npos) << message;
  for (const std::string& f : fragments) {
    EXPECT_NE(message.find(f), std::string::npos) << "'" << f << "' missing in: " << message;
  }
}

TEST(WorldSpec, ParsesTheSchema) {
  const WorldSpec spec = parse_world_spec(kValid, "good.yaml");
  EXPECT_EQ(spec.name, "test");
  EXPECT_EQ(spec.cross_section, CrossSection::kSquare);
  EXPECT_DOUBLE_EQ(spec.size_m, 0.6);
  EXPECT_DOUBLE_EQ(spec.wall_thickness_m, 0.05);
  ASSERT_EQ(spec.centerline.size(), 3u);
  EXPECT_EQ(spec.centerline[2], Vec3(6.0, 1.0, 0.5));
  ASSERT_TRUE(spec.markers.has_value());
  EXPECT_EQ(spec.markers->ids, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(spec.start_position, Vec3(-2.5, 0.0, 0.5));
  EXPECT_EQ(spec.texture_seed, 7u);
  const WorldSpec defaults =
      parse_world_spec(replaced("wall_thickness: 0.05\n", "").replace(0, 0, ""), "defaults.yaml");
  EXPECT_DOUBLE_EQ(defaults.wall_thickness_m, 0.05);
  const WorldSpec yawed = parse_world_spec(replaced("yaw_deg: 0", "yaw_deg: 90"), "yaw.yaml");
  EXPECT_NEAR(yawed.start_yaw_rad, M_PI / 2, 1e-12);
}

// wind: the world's gusts; absent means still air, and every bound is named when exceeded.
TEST(WorldSpec, WindParsesAndOutOfRangeValuesAreRefused) {
  auto with = [](const std::string& wind) {
    return replaced("texture_seed: 7\n", "texture_seed: 7\nwind: " + wind + "\n");
  };
  EXPECT_EQ(parse_world_spec(kValid, "still.yaml").wind.gust_std_mps, 0.0);
  const WorldSpec spec = parse_world_spec(with("{gust_std: 0.3, length: 5}"), "wind.yaml");
  EXPECT_DOUBLE_EQ(spec.wind.gust_std_mps, 0.3);
  EXPECT_DOUBLE_EQ(spec.wind.length_m, 5.0);
  EXPECT_DOUBLE_EQ(spec.wind.advection_mps, 1.0);  // the default
  EXPECT_DOUBLE_EQ(resolve_world("open").wind.gust_std_mps, 0.2);
  expect_rejected(with("{gust_std: 6}"), {"'wind.gust_std'", "outside [0.000000, 5.000000] m/s"});
  expect_rejected(with("{gust_std: -0.1}"), {"'wind.gust_std'"});
  expect_rejected(with("{gust_std: 0.2, length: 0.01}"), {"'wind.length'", "[0.100000"});
  expect_rejected(with("{gust_std: 0.2, advection: 31}"), {"'wind.advection'", "30.000000] m/s"});
  expect_rejected(with("{gust_std: 0.2, speed: 1}"), {"speed"});
  expect_rejected(with("{length: 3}"), {"wind.gust_std"});
  expect_rejected(with("0.2"), {"'wind'", "map"});
}

// plain_walls: [s_start, s_end] ranges on the axis; anything else is refused, naming the range.
TEST(WorldSpec, PlainWallRangesParseAndBadOnesAreRefused) {
  auto with = [](const std::string& ranges) {
    return replaced("texture_seed: 7\n", "texture_seed: 7\nplain_walls: " + ranges + "\n");
  };
  const WorldSpec spec = parse_world_spec(with("[[1.0, 2.5], [4.0, 5.0]]"), "plain.yaml");
  ASSERT_EQ(spec.plain_walls.size(), 2u);
  EXPECT_DOUBLE_EQ(spec.plain_walls[1][0], 4.0);
  EXPECT_DOUBLE_EQ(spec.plain_walls[1][1], 5.0);
  EXPECT_TRUE(parse_world_spec(kValid, "good.yaml").plain_walls.empty());
  const WorldSpec file =
      load_world_spec_file(std::string(TUNNELFLY_SIM_WORLD_TEST_WORLDS) +
                           "/plain_section.yaml");  // docs/estimation.md flies it
  ASSERT_EQ(file.plain_walls.size(), 1u);
  EXPECT_DOUBLE_EQ(file.plain_walls[0][0], 2.0);
  expect_rejected(with("[[2.0, 1.0]]"), {"'plain_walls[0]'", "s_start < s_end"});
  expect_rejected(with("[[-0.5, 1.0]]"), {"'plain_walls[0]'", "0 <= s_start"});
  expect_rejected(with("[[1.0, 2.0], [5.0, 99.0]]"), {"'plain_walls[1]'", "axis length"});
  expect_rejected(with("[[1.0, .nan]]"), {"'plain_walls[0]'"});
  expect_rejected(with("[[1.0, 2.0, 3.0]]"), {"'plain_walls[0]'", "[s_start, s_end]"});
  expect_rejected(with("1.5"), {"'plain_walls'", "list"});
  std::string many = "[";
  for (int i = 0; i < 17; ++i) many += std::string(i ? ", " : "") + "[0.1, 0.2]";
  expect_rejected(with(many + "]"), {"'plain_walls'", "at most 16"});
}

TEST(WorldSpec, RejectsUnknownKeysAtEveryLevel) {
  expect_rejected(replaced("texture_seed: 7", "texture_seed: 7\ncolour: red"), {"'colour'"});
  expect_rejected(replaced("side: 0.10", "side: 0.10\n  colour: red"), {"'markers.colour'"});
  expect_rejected(replaced("yaw_deg: 0", "yaw_deg: 0\n  pitch_deg: 3"), {"'start.pitch_deg'"});
}

TEST(WorldSpec, RejectsMissingRequiredKeys) {
  expect_rejected(replaced("name: test\n", ""), {"'name'", "missing"});
  expect_rejected(replaced("size: 0.60\n", ""), {"'size'", "missing"});
  expect_rejected(replaced("cross_section: square\n", ""), {"'cross_section'"});
  expect_rejected(replaced("  position: [-2.5, 0.0, 0.50]\n", ""), {"'start.position'"});
  expect_rejected(replaced("  side: 0.10\n", ""), {"'markers.side'"});
  expect_rejected("name: x\n", {"'cross_section'"});
  expect_rejected("", {"'(document)'"});
}

TEST(WorldSpec, RejectsBadCentrelines) {
  expect_rejected(replaced("  - [3.0, 0.0, 0.50]\n  - [6.0, 1.0, 0.50]\n", ""),
                  {"'centerline'", "at least 2"});
  expect_rejected(replaced("  - [3.0, 0.0, 0.50]\n", "  - [0.0, 0.0, 0.50]\n"),
                  {"'centerline[1]'", "duplicate"});
  expect_rejected(replaced("[3.0, 0.0, 0.50]", "[3.0, .inf, 0.50]"), {"'centerline[1]'", "finite"});
  expect_rejected(replaced("[3.0, 0.0, 0.50]", "[3.0, 0.0]"), {"'centerline[1]'"});
  expect_rejected(replaced("[3.0, 0.0, 0.50]", "[3.0, zero, 0.50]"), {"'centerline[1]'", "number"});
}

TEST(WorldSpec, RejectsBadNumbersAndNames) {
  expect_rejected(replaced("size: 0.60", "size: 0"), {"'size'", "0 m is outside [0.3, 5] m"});
  expect_rejected(replaced("size: 0.60", "size: -0.6"), {"'size'"});
  expect_rejected(replaced("size: 0.60", "size: .nan"), {"'size'", "finite"});
  expect_rejected(replaced("size: 0.60", "size: wide"), {"'size'", "number"});
  expect_rejected(replaced("wall_thickness: 0.05", "wall_thickness: 0"), {"'wall_thickness'"});
  expect_rejected(replaced("cross_section: square", "cross_section: hexagon"),
                  {"'cross_section'", "hexagon"});
  expect_rejected(replaced("texture_seed: 7", "texture_seed: -1"), {"'texture_seed'"});
  expect_rejected(replaced("texture_seed: 7", "texture_seed: 1.5"), {"'texture_seed'"});
  expect_rejected(replaced("yaw_deg: 0", "yaw_deg: .inf"), {"'start.yaw_deg'"});
}

// Rules no other test pinned (tests/mutation/world.rules: with each removed every test stayed
// green). Names, the start's yaw, a near-vertical axis; and for specs made in code (the world
// generator, the sweep), where the file reader's finiteness check never ran: NaN numbers and
// points.
TEST(WorldSpec, RejectsEmptyAndOverlongNames) {
  expect_rejected(replaced("name: test", "name: ''"), {"'name'", "must not be empty"});
  expect_rejected(replaced("name: test", "name: " + std::string(101, 'n')),
                  {"'name'", "101 characters, over the limit of 100"});
  EXPECT_TRUE(error_of(replaced("name: test", "name: " + std::string(100, 'n'))).empty());
}

TEST(WorldSpec, RejectsAStartYawBeyondOneTurn) {
  expect_rejected(replaced("yaw_deg: 0", "yaw_deg: 400"), {"'start.yaw_deg'", "[-360, 360] deg"});
  expect_rejected(replaced("yaw_deg: 0", "yaw_deg: -361"), {"'start.yaw_deg'"});
  EXPECT_TRUE(error_of(replaced("yaw_deg: 0", "yaw_deg: -360")).empty());
}

TEST(WorldSpec, RejectsAnAxisTooSteepForTheLevelSectionFrame) {
  // 3 m up over 0.3 m along: ~84 deg.
  expect_rejected(replaced("[6.0, 1.0, 0.50]", "[3.3, 0.0, 3.50]"), {"'centerline'", "too steep"});
}

TEST(WorldSpec, HandMadeSpecsWithNaNAreRefused) {
  WorldSpec spec = parse_world_spec(kValid, "good.yaml");
  spec.size_m = std::nan("");
  EXPECT_THROW(World{spec}, std::invalid_argument);
  // A NaN point is named as such (not as one coordinate out of range).
  const auto error_building = [](const WorldSpec& s) -> std::string {
    try {
      World world{s};
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  spec = parse_world_spec(kValid, "good.yaml");
  spec.centerline[1].y() = std::nan("");
  std::string message = error_building(spec);
  EXPECT_NE(message.find("'centerline[1]'"), std::string::npos) << message;
  EXPECT_NE(message.find("non-finite point"), std::string::npos) << message;
  spec = parse_world_spec(kValid, "good.yaml");
  spec.start_position.z() = std::nan("");
  message = error_building(spec);
  EXPECT_NE(message.find("'start.position'"), std::string::npos) << message;
  EXPECT_NE(message.find("non-finite point"), std::string::npos) << message;
}

TEST(WorldSpec, RejectsBadMarkers) {
  expect_rejected(replaced("DICT_4X4_50", "DICT_9X9_50"), {"'markers.dictionary'", "DICT_9X9_50"});
  expect_rejected(replaced("ids: [0, 1, 2, 3]", "ids: [0, 1, 2]"), {"'markers.ids'", "4"});
  expect_rejected(replaced("ids: [0, 1, 2, 3]", "ids: [0, 1, 2, 2]"),
                  {"'markers.ids'", "duplicate"});
  expect_rejected(replaced("ids: [0, 1, 2, 3]", "ids: [0, 1, 2, 50]"), {"'markers.ids'", "0..49"});
  expect_rejected(replaced("side: 0.10", "side: 0"), {"'markers.side'"});
  expect_rejected(replaced("side: 0.10", "side: 0.60"),
                  {"'markers.side'", "0.6 m is outside [0.02, 0.5] m"});
  // Inside the limits but cut by the ground (the axis is 0.5 m up), or too low above the ground.
  expect_rejected(replaced("side: 0.10", "side: 0.45"), {"'markers.side'", "do not fit"});
  std::string low = kValid;
  for (size_t at; (at = low.find("0.50]")) != std::string::npos;) low.replace(at, 5, "0.36]");
  expect_rejected(low, {"'markers.side'", "do not fit"});
  std::string open = replaced("cross_section: square", "cross_section: none");
  expect_rejected(open, {"'markers'", "none"});
}

TEST(WorldSpec, RejectsSelfIntersectingAxes) {
  // A circle of radius 2 m (gentle) that comes back within 0.52 m of its start.
  std::string loop = "  - [2.0, 0.0, 0.50]\n";
  for (int deg = 15; deg <= 345; deg += 15) {
    const double a = deg * M_PI / 180.0;
    loop += "  - [" + std::to_string(2.0 * std::cos(a)) + ", " + std::to_string(2.0 * std::sin(a)) +
            ", 0.50]\n";
  }
  std::string text =
      replaced("  - [0.0, 0.0, 0.50]\n  - [3.0, 0.0, 0.50]\n  - [6.0, 1.0, 0.50]\n", loop);
  text = text.replace(text.find("[-2.5, 0.0, 0.50]"), 17, "[2.0, -2.5, 0.50]");
  expect_rejected(text, {"'centerline'", "self-intersects", "0.7"});
}

TEST(WorldSpec, RejectsBendsSharperThanTheSection) {
  const std::string sharp =
      replaced("  - [6.0, 1.0, 0.50]\n", "  - [3.1, 0.1, 0.50]\n  - [3.1, 1.1, 0.50]\n");
  expect_rejected(sharp, {"'centerline'", "radius of curvature", "0.6"});
}

TEST(WorldSpec, RejectsTubesBelowTheGroundAndStartsInsideWalls) {
  std::string buried = kValid;
  for (size_t at; (at = buried.find("0.50]")) != std::string::npos;) buried.replace(at, 5, "0.30]");
  buried =
      buried.replace(buried.find("markers:"), buried.find("start:") - buried.find("markers:"), "");
  expect_rejected(buried, {"'centerline'", "ground"});
  // Inside the entrance plate (x in [0, 0.05]) above the opening.
  expect_rejected(replaced("[-2.5, 0.0, 0.50]", "[0.025, 0.0, 0.88]"),
                  {"'start.position'", "inside"});
  expect_rejected(replaced("[-2.5, 0.0, 0.50]", "[-2.5, 0.0, -0.10]"), {"'start.position'"});
}

TEST(WorldSpec, RejectsATubeThatBlocksTheWayFromTheStartToItsEntrance) {
  // Three left bends of ~90 deg bring the tube back across the line from the start to its own
  // entrance: the vehicle could neither see the markers nor fly there.
  const std::string path = std::string(TUNNELFLY_SIM_WORLD_TEST_WORLDS) + "/looped_in_front.yaml";
  try {
    load_world_spec_file(path);
    FAIL() << "accepted " << path;
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'start.position'"), std::string::npos) << message;
    EXPECT_NE(message.find("passes through a solid"), std::string::npos) << message;
  }
}

TEST(WorldSpec, FileErrorsNameThePath) {
  try {
    load_world_spec_file("/nonexistent/dir/world.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/world.yaml"), std::string::npos);
  }
  const std::string path = ::testing::TempDir() + "sim_world_bad.yaml";
  std::ofstream(path) << replaced("size: 0.60", "size: -1");
  try {
    load_world_spec_file(path);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'size'"), std::string::npos);
  }
}

TEST(WorldSpec, WorldConstructorValidatesHandMadeSpecs) {
  WorldSpec spec = parse_world_spec(kValid, "good.yaml");
  spec.size_m = -1.0;
  EXPECT_THROW(World{spec}, std::invalid_argument);
  spec = parse_world_spec(kValid, "good.yaml");
  spec.centerline.resize(1);
  try {
    World world(spec);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'centerline'"), std::string::npos);
  }
}

}  // namespace
}  // namespace tunnelfly::sim
