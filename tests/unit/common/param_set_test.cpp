#include "common/params/param_set.h"

#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>

#include "tests/unit/common/demo_params.h"

namespace tunnelfly {
namespace {

using testing::Demo;
using testing::error_of;
using testing::make;

// The member initialiser is the default, written nowhere else: the ParamSet reports it, the field
// keeps it, and a default outside its own range is a programming error naming the key.
TEST(ParamSet, TheMemberInitialiserIsTheDefault) {
  Demo d;
  ParamSet ps = make(&d);
  EXPECT_DOUBLE_EQ(d.mass, 1.23);
  EXPECT_EQ(d.count, 32);
  EXPECT_DOUBLE_EQ(ps.get("physics.mass"), 1.23);
  EXPECT_DOUBLE_EQ(ps.specs()[1].default_value, 1.0);
  EXPECT_DOUBLE_EQ(ps.specs()[2].default_value, 32.0);
  double out_of_range = 20.0;
  try {
    ps.add(&out_of_range, {"physics.arm", 0.1, 1.0, "m", "arm length"});
    ADD_FAILURE() << "a default outside its range was accepted";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("physics.arm (20)"), std::string::npos) << e.what();
  }
}

// A key given a value by a file, an override or set() is known as set, even to its default's value
// (the app refuses a set marker parameter that contradicts the world, not an unset default).
TEST(ParamSet, KnowsWhichKeysWereGivenAValue) {
  Demo d;
  ParamSet ps = make(&d);
  EXPECT_FALSE(ps.was_set("physics.mass"));
  ps.apply_override("physics.mass=1.23");  // its default
  EXPECT_TRUE(ps.was_set("physics.mass"));
  EXPECT_FALSE(ps.was_set("mission.speed"));
  ps.apply_yaml_text("mission:\n  speed: 2.0\n", "t.yaml");
  EXPECT_TRUE(ps.was_set("mission.speed"));
  EXPECT_THROW(ps.was_set("no.such.key"), std::invalid_argument);
}

TEST(ParamSet, NestedYamlSetsFields) {
  Demo d;
  ParamSet ps = make(&d);
  ps.apply_yaml_text("physics:\n  mass: 2.0\nplanning:\n  samples: 16\n", "test.yaml");
  EXPECT_DOUBLE_EQ(d.mass, 2.0);
  EXPECT_EQ(d.count, 16);
  EXPECT_DOUBLE_EQ(d.speed, 1.0);
}

TEST(ParamSet, OutOfRangeNamesKeyValueAndLimit) {
  Demo d;
  ParamSet ps = make(&d);
  const std::string msg = error_of([&] { ps.apply_yaml_text("mission:\n  speed: 3.0\n", "f.yaml"); });
  EXPECT_NE(msg.find("mission.speed"), std::string::npos) << msg;
  EXPECT_NE(msg.find("3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("2.5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("f.yaml"), std::string::npos) << msg;
}

TEST(ParamSet, UnknownKeyRejected) {
  Demo d;
  ParamSet ps = make(&d);
  const std::string msg = error_of([&] { ps.apply_yaml_text("physics:\n  masss: 1.0\n", "f.yaml"); });
  EXPECT_NE(msg.find("physics.masss"), std::string::npos) << msg;
}

TEST(ParamSet, BadFileChangesNothing) {
  Demo d;
  ParamSet ps = make(&d);
  EXPECT_THROW(ps.apply_yaml_text("physics:\n  mass: 2.0\nmission:\n  speed: -1\n", "f.yaml"),
               std::invalid_argument);
  EXPECT_DOUBLE_EQ(d.mass, 1.23);
}

TEST(ParamSet, NonNumberAndNonIntegerRejected) {
  Demo d;
  ParamSet ps = make(&d);
  EXPECT_NE(error_of([&] { ps.apply_yaml_text("physics:\n  mass: heavy\n", "f"); }).find("not a number"),
            std::string::npos);
  EXPECT_NE(error_of([&] { ps.set("planning.samples", 16.5); }).find("whole number"),
            std::string::npos);
}

TEST(ParamSet, CommandLineOverride) {
  Demo d;
  ParamSet ps = make(&d);
  ps.apply_override("mission.speed=1.5");
  EXPECT_DOUBLE_EQ(d.speed, 1.5);
  EXPECT_THROW(ps.apply_override("mission.speed"), std::invalid_argument);
  EXPECT_THROW(ps.apply_override("nothing=1"), std::invalid_argument);
}

TEST(ParamSet, HelpTableListsEveryParameterWithUnitAndRange) {
  Demo d;
  ParamSet ps = make(&d);
  const std::string table = ps.help_table();
  for (const auto& s : ps.specs()) {
    EXPECT_NE(table.find(s.key), std::string::npos);
    EXPECT_NE(table.find(s.description), std::string::npos);
  }
  EXPECT_NE(table.find("[0.1, 2.5]"), std::string::npos);
  EXPECT_NE(table.find("m/s"), std::string::npos);
}

TEST(ParamSet, DuplicateDeclarationIsAProgrammingError) {
  Demo d;
  ParamSet ps = make(&d);
  EXPECT_THROW(ps.add(&d.mass, {"physics.mass", 0.0, 2.0, "kg", "again"}), std::logic_error);
}

}  // namespace
}  // namespace tunnelfly
