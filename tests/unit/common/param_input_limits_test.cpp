// docs/security.md, "World and parameter files", for --params: every attack file of attacks/ is refused
// with the file, the key and the rule, before a YAML node tree is built; nothing is changed.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

#include "common/params/param_set.h"
#include "tests/unit/common/demo_params.h"

namespace tunnelfly {
namespace {

const std::string kAttacks = std::string(TUNNELFLY_COMMON_TEST_ATTACKS) + "/";

using testing::Demo;
using testing::error_of;
using testing::make;

void expect_file_refused(const std::string& path, const std::vector<std::string>& fragments) {
  Demo d;
  ParamSet ps = make(&d);
  const std::string message = error_of([&] { ps.apply_yaml_file(path); });
  ASSERT_FALSE(message.empty()) << "accepted " << path;
  EXPECT_NE(message.find(path), std::string::npos) << message;
  for (const std::string& f : fragments) {
    EXPECT_NE(message.find(f), std::string::npos) << "'" << f << "' missing in: " << message;
  }
  EXPECT_DOUBLE_EQ(d.mass, 1.23) << "a refused file changed a parameter";
}

TEST(ParamInputLimits, AliasBombIsRefusedBeforeExpansion) {
  expect_file_refused(kAttacks + "alias_bomb.yaml", {"key 'a'", "anchors (&name) are not allowed"});
}

TEST(ParamInputLimits, DuplicateKeyIsRefused) {
  expect_file_refused(kAttacks + "duplicate_key.yaml",
                      {"key 'physics.mass'", "duplicate key (first at line 3)"});
  // The same parameter nested and dotted is one key given twice.
  Demo d;
  ParamSet ps = make(&d);
  const std::string message = error_of(
      [&] { ps.apply_yaml_text("physics:\n  mass: 2.0\nphysics.mass: 3.0\n", "twice.yaml"); });
  EXPECT_NE(message.find("'physics.mass' is given twice"), std::string::npos) << message;
}

TEST(ParamInputLimits, MergeKeyIsRefused) {
  expect_file_refused(kAttacks + "merge_key.yaml", {"anchors (&name) are not allowed"});
  Demo d;
  ParamSet ps = make(&d);
  const std::string message =
      error_of([&] { ps.apply_yaml_text("physics:\n  <<: {mass: 2.0}\n", "merge.yaml"); });
  EXPECT_NE(message.find("merge keys (<<) are not allowed"), std::string::npos) << message;
}

TEST(ParamInputLimits, FileSizeIsCappedBeforeReading) {
  const std::string path = ::testing::TempDir() + "params_too_big.yaml";
  std::ofstream(path) << "# " << std::string(2 << 20, 'x') << "\nphysics:\n  mass: 2.0\n";
  expect_file_refused(path, {"over the limit of 1048576 bytes"});
}

TEST(ParamInputLimits, NonParameterFilesAreNotEchoed) {
  Demo d;
  ParamSet ps = make(&d);
  const std::string path = kAttacks + "shadow_like.txt";
  const std::string message = error_of([&] { ps.apply_yaml_file(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("not a YAML parameter file"), std::string::npos) << message;
  EXPECT_EQ(message.find("root"), std::string::npos) << message;
  const std::string missing = error_of([&] { ps.apply_yaml_file("/nonexistent/p.yaml"); });
  EXPECT_NE(missing.find("cannot read"), std::string::npos) << missing;
  EXPECT_NE(missing.find("/nonexistent/p.yaml"), std::string::npos) << missing;
  const std::string dir = error_of([&] { ps.apply_yaml_file(::testing::TempDir()); });
  EXPECT_NE(dir.find("cannot read"), std::string::npos) << dir;
  const std::string syntax = error_of([&] { ps.apply_yaml_text("a: [1, 2\n", "broken.yaml"); });
  EXPECT_NE(syntax.find("not a YAML parameter file (syntax error at line"), std::string::npos)
      << syntax;
}

TEST(ParamInputLimits, TyposAreStillNamed) {
  Demo d;
  ParamSet ps = make(&d);
  const std::string message =
      error_of([&] { ps.apply_yaml_text("physics:\n  masss: 1.0\n", "typo.yaml"); });
  EXPECT_NE(message.find("unknown parameter 'physics.masss'"), std::string::npos) << message;
}

TEST(ParamInputLimits, OverrideValuesAreStrictNumbers) {
  Demo d;
  ParamSet ps = make(&d);
  for (const char* bad : {"physics.mass=nan", "physics.mass= 2", "physics.mass=0x2",
                          "physics.mass=inf", "physics.mass=2kg"}) {
    EXPECT_FALSE(error_of([&] { ps.apply_override(bad); }).empty()) << bad;
  }
  EXPECT_DOUBLE_EQ(d.mass, 1.23);
  ps.apply_override("physics.mass=2e0");
  EXPECT_DOUBLE_EQ(d.mass, 2.0);
}

}  // namespace
}  // namespace tunnelfly
