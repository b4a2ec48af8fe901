// docs/security.md, "World and parameter files": each attack file of worlds/attacks/ is refused
// with an error naming the file, the key and the limit, before any geometry is built (the giant
// sizes used to crash check_self_intersection), and no error quotes the content of a file that is
// not a world.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "vehicle/sim/world/world.h"
#include "vehicle/sim/world/world_limits.h"

namespace tunnelfly::sim {
namespace {

const std::string kAttacks = std::string(TUNNELFLY_SIM_WORLD_TEST_WORLDS) + "/attacks/";

std::string error_loading(const std::string& path) {
  try {
    load_world_spec_file(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

void expect_attack_refused(const std::string& file, const std::vector<std::string>& fragments) {
  const std::string path = kAttacks + file;
  const std::string message = error_loading(path);
  ASSERT_FALSE(message.empty()) << "accepted " << path;
  EXPECT_NE(message.find(path), std::string::npos) << message;
  for (const std::string& f : fragments) {
    EXPECT_NE(message.find(f), std::string::npos) << "'" << f << "' missing in: " << message;
  }
}

std::string points_world(std::size_t n) {
  std::string text = "name: many\ncross_section: square\nsize: 0.6\ncenterline:\n";
  for (std::size_t i = 0; i < n; ++i) text += "  - [" + std::to_string(0.01 * i) + ", 0, 0.5]\n";
  return text + "start:\n  position: [-2.5, 0.0, 0.50]\n";
}

std::string error_parsing(const std::string& text) {
  try {
    parse_world_spec(text, "attack.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(WorldInputLimits, GiantSectionIsRefusedBeforeGeometry) {
  expect_attack_refused("size_5e7.yaml", {"key 'size'", "5e+07 m is outside [0.3, 5] m"});
}

TEST(WorldInputLimits, GiantWallIsRefusedBeforeGeometry) {
  expect_attack_refused("wall_thickness_1e8.yaml",
                        {"key 'wall_thickness'", "1e+08 m is outside [0.001, 1] m"});
}

TEST(WorldInputLimits, HandMadeSpecWithGiantNumbersIsRefusedNotCrashed) {
  WorldSpec spec = resolve_world("straight");
  spec.size_m = 5e7;
  EXPECT_THROW(World{spec}, std::invalid_argument);
  spec = resolve_world("straight");
  spec.wall_thickness_m = 1e8;
  EXPECT_THROW(World{spec}, std::invalid_argument);
  spec = resolve_world("straight");
  spec.centerline.assign(limits::kMaxCenterlinePoints + 1, Vec3::Zero());
  EXPECT_THROW(World{spec}, std::invalid_argument);
}

TEST(WorldInputLimits, DuplicateKeyIsRefused) {
  expect_attack_refused("duplicate_key.yaml", {"key 'size'", "duplicate key (first at line 4)"});
}

TEST(WorldInputLimits, MarkerIdBeyondTheDictionaryIsRefused) {
  expect_attack_refused("marker_id_4294967299.yaml",
                        {"key 'markers.ids'", "id 4294967299 is outside DICT_4X4_50 (0..49)"});
}

TEST(WorldInputLimits, CoordinatesLengthAndStartDistanceAreBounded) {
  expect_attack_refused("far_coordinate.yaml",
                        {"key 'centerline[1]'", "1e+09 m is outside [-1000, 1000] m"});
  expect_attack_refused("long_tunnel.yaml", {"key 'centerline'", "150 m", "limit of 100 m"});
  expect_attack_refused("far_start.yaml", {"key 'start.position'", "30 m", "limit of 20 m"});
}

TEST(WorldInputLimits, PointCountIsBounded) {
  const std::string message = error_parsing(points_world(limits::kMaxCenterlinePoints + 1));
  EXPECT_NE(message.find("key 'centerline': 2001 points, over the limit of 2000"),
            std::string::npos)
      << message;
  // 10^6 points (12 MB of text; 2.3 GB once built as YAML nodes) stop at the size cap.
  const std::string million = points_world(1000000);
  const std::string huge = error_parsing(million);
  EXPECT_NE(huge.find("over the limit of 1048576 bytes"), std::string::npos) << huge;
  const std::string path = ::testing::TempDir() + "sim_world_million_points.yaml";
  std::ofstream(path) << million;
  const std::string file_error = error_loading(path);
  EXPECT_NE(file_error.find(path), std::string::npos) << file_error;
  EXPECT_NE(file_error.find("over the limit of 1048576 bytes"), std::string::npos) << file_error;
}

TEST(WorldInputLimits, AnchorsAliasesAndMergeKeysAreRefused) {
  expect_attack_refused("alias_bomb.yaml", {"key 'name'", "anchors (&name) are not allowed"});
  expect_attack_refused("merge_key.yaml",
                        {"key 'start.<<'", "merge keys (<<) are not allowed", "line 9"});
  // An alias of an undefined anchor is a syntax error, reported by line and column.
  const std::string undefined = error_parsing("name: x\ncross_section: *a\n");
  EXPECT_NE(undefined.find("not a YAML world file (syntax error at line 2, column 16: the "
                           "referenced anchor is not defined)"),
            std::string::npos)
      << undefined;
}

TEST(WorldInputLimits, NonWorldFilesAreNotEchoed) {
  // /etc/shadow parses as a map whose keys are its lines ("root:*:...::" then ':'): the old error
  // quoted the first one as an unknown key.
  const std::string shadow = error_loading(kAttacks + "shadow_like.txt");
  EXPECT_NE(shadow.find("not a YAML world file"), std::string::npos) << shadow;
  EXPECT_EQ(shadow.find("root"), std::string::npos) << shadow;
  const std::string secrets = error_parsing("DB_PASSWORD: hunter2\nAPI_KEY: abc123\n");
  EXPECT_NE(secrets.find("not a YAML world file"), std::string::npos) << secrets;
  EXPECT_EQ(secrets.find("PASSWORD"), std::string::npos) << secrets;
  // An ELF header with NULs inside: the length is the literal's (ASan caught a read past it).
  constexpr char kElf[] =
      "\x7f"
      "ELF\x02\x01\x01\0\0\0[{\"";
  const std::string binary = error_parsing(std::string(kElf, sizeof kElf - 1));
  EXPECT_NE(binary.find("attack.yaml"), std::string::npos) << binary;
  EXPECT_EQ(binary.find("ELF"), std::string::npos) << binary;
  const std::string scalar = error_parsing("just some text line\n");
  EXPECT_NE(scalar.find("not a YAML world file"), std::string::npos) << scalar;
  EXPECT_EQ(scalar.find("some text"), std::string::npos) << scalar;
  // Not a regular file, or missing: "cannot read" with the path.
  for (const std::string& path : {std::string("/nonexistent/world.yaml"), ::testing::TempDir()}) {
    const std::string message = error_loading(path);
    EXPECT_NE(message.find("cannot read"), std::string::npos) << message;
    EXPECT_NE(message.find(path), std::string::npos) << message;
  }
}

TEST(WorldInputLimits, AWorldWithATypoStillNamesTheUnknownKey) {
  // Unknown keys are named when the file is recognisably a world (it has world keys).
  const std::string message = error_parsing(points_world(3) + "colour: red\n");
  EXPECT_NE(message.find("'colour'"), std::string::npos) << message;
}

TEST(WorldInputLimits, AWorldAtTheLimitsIsAccepted) {
  // 2000 points over 99 m (a gentle weave), the widest section and thickest wall, the start 19 m
  // before the entrance: every bound reached, none crossed (0.3 s in a Release build).
  std::string text = "name: " + std::string(limits::kMaxNameChars, 'w') +
                     "\ncross_section: circle\nsize: 5\nwall_thickness: 1\ncenterline:\n";
  for (std::size_t i = 0; i < limits::kMaxCenterlinePoints; ++i) {
    const double x = 0.048 * static_cast<double>(i);
    text += "  - [" + std::to_string(x) + ", " + std::to_string(3.0 * std::sin(x / 8.0)) + ", 8]\n";
  }
  text += "start:\n  position: [-19, 0, 8]\n  yaw_deg: 360\n";
  const WorldSpec spec = parse_world_spec(text, "at_the_limits.yaml");
  EXPECT_EQ(spec.centerline.size(), limits::kMaxCenterlinePoints);
  EXPECT_GT(World(spec).length(), 95.0);
}

TEST(WorldInputLimits, CatalogueWorldsAreInsideTheLimits) {
  for (const std::string& name : catalogue_names()) EXPECT_NO_THROW(World{resolve_world(name)});
}

}  // namespace
}  // namespace tunnelfly::sim
