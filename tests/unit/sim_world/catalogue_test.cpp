// Every built-in world loads from any working directory and has sane geometry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {
namespace {

std::string source_dir() {
  const char* dir = std::getenv("TUNNELFLY_SOURCE_DIR");
  return dir ? dir : ".";
}

TEST(Catalogue, ListsTheSevenWorlds) {
  const std::vector<std::string> expected = {"straight", "curved_1", "curved_2", "curved_3",
                                             "vent_1",   "vent_2",   "open"};
  EXPECT_EQ(catalogue_names(), expected);
}

TEST(Catalogue, EmbeddedTextMatchesTheSourceFiles) {
  for (const std::string& name : catalogue_names()) {
    const WorldSpec built_in = resolve_world(name);
    const std::string path = source_dir() + "/vehicle/sim/worlds/" + name + ".yaml";
    const WorldSpec from_file = resolve_world(path);
    EXPECT_EQ(built_in.name, name);
    EXPECT_EQ(from_file.name, name);
    ASSERT_EQ(built_in.centerline.size(), from_file.centerline.size()) << name;
    for (size_t i = 0; i < built_in.centerline.size(); ++i) {
      EXPECT_EQ(built_in.centerline[i], from_file.centerline[i]) << name;
    }
  }
}

TEST(Catalogue, ResolvesNamesFromAnyWorkingDirectory) {
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(std::filesystem::temp_directory_path());
  EXPECT_EQ(resolve_world("vent_2").name, "vent_2");
  std::filesystem::current_path(cwd);
}

TEST(Catalogue, UnknownNameListsTheBuiltIns) {
  try {
    resolve_world("no_such_world");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_world"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("curved_1"), std::string::npos);
  }
}

struct Expected {
  std::string name;
  double min_length, max_length;
  CrossSection section;
  double size;
};

class CatalogueWorld : public ::testing::TestWithParam<Expected> {};

TEST_P(CatalogueWorld, GeometryIsSane) {
  const Expected& e = GetParam();
  const World world(resolve_world(e.name));
  EXPECT_EQ(world.spec().cross_section, e.section);
  if (e.section != CrossSection::kNone) {
    EXPECT_DOUBLE_EQ(world.spec().size_m, e.size);
  }
  EXPECT_GT(world.length(), e.min_length);
  EXPECT_LT(world.length(), e.max_length);
  // The entrance is the first centre-line point and the tunnel axis passes through the last one.
  EXPECT_LT((world.entrance_center() - world.spec().centerline.front()).norm(), 1e-9);
  EXPECT_LT((world.axis_point(world.length()) - world.spec().centerline.back()).norm(), 1e-9);
  EXPECT_LT((world.axis_point(-1.0) - world.entrance_center()).norm(), 1e-12);  // clamped
  EXPECT_NEAR(world.entrance_normal().norm(), 1.0, 1e-12);

  // Frames are orthonormal, right-handed, with a level left vector; bends are gentle (R >= 1.5 m).
  const double ds = 0.05;
  for (double s = 0.0; s <= world.length(); s += ds) {
    Vec3 t, l, u;
    world.axis_frame(s, &t, &l, &u);
    EXPECT_NEAR(t.norm(), 1.0, 1e-12);
    EXPECT_NEAR(l.norm(), 1.0, 1e-12);
    EXPECT_NEAR(t.dot(l), 0.0, 1e-12);
    EXPECT_NEAR(t.dot(u), 0.0, 1e-12);
    EXPECT_NEAR(t.cross(l).dot(u), 1.0, 1e-12);
    EXPECT_NEAR(l.z(), 0.0, 1e-12);
    EXPECT_GT(u.z(), 0.0);
    if (s + ds <= world.length()) {
      Vec3 t1, l1, u1;
      world.axis_frame(s + ds, &t1, &l1, &u1);
      EXPECT_LT((t1 - t).norm() / ds, 1.0 / 1.5) << e.name << " too sharp at s = " << s;
      EXPECT_NEAR((world.axis_point(s + ds) - world.axis_point(s)).norm(), ds, 1e-4);
    }
  }
  // The start hovers ~2.5 m before the entrance on the axis line, facing the entrance.
  const Vec3 to_entrance = world.entrance_center() - world.spec().start_position;
  EXPECT_NEAR(to_entrance.norm(), 2.5, 0.01) << e.name;
  EXPECT_GT(to_entrance.normalized().dot(world.entrance_normal()), 0.999) << e.name;
  const Vec3 heading(std::cos(world.spec().start_yaw_rad), std::sin(world.spec().start_yaw_rad), 0);
  EXPECT_GT(heading.dot(to_entrance.normalized()), 0.999);
  EXPECT_GT(world.signed_distance(world.spec().start_position), 0.2);
  // The tunnel floor stays above the ground.
  for (double s = 0.0; s <= world.length(); s += ds) {
    Vec3 t, l, u;
    world.axis_frame(s, &t, &l, &u);
    EXPECT_GT(world.axis_point(s).z() - 0.5 * world.spec().size_m * u.z(), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    All, CatalogueWorld,
    ::testing::Values(Expected{"straight", 5.999, 6.001, CrossSection::kSquare, 0.6},
                      Expected{"curved_1", 8.0, 8.5, CrossSection::kSquare, 0.6},
                      Expected{"curved_2", 6.0, 7.0, CrossSection::kSquare, 0.6},
                      Expected{"curved_3", 6.5, 7.5, CrossSection::kSquare, 0.6},
                      Expected{"vent_1", 5.5, 6.5, CrossSection::kCircle, 0.7},
                      Expected{"vent_2", 7.0, 8.0, CrossSection::kCircle, 0.7},
                      Expected{"open", 5.999, 6.001, CrossSection::kNone, 0.0}),
    [](const auto& info) { return info.param.name; });

TEST(Catalogue, CurvedWorldsTurnAndClimbAsDescribed) {
  auto heading_change_deg = [](const World& w) {
    Vec3 t0, t1, l, u;
    w.axis_frame(0.0, &t0, &l, &u);
    w.axis_frame(w.length(), &t1, &l, &u);
    return std::acos(
               std::clamp(t0.head<2>().normalized().dot(t1.head<2>().normalized()), -1.0, 1.0)) *
           180.0 / M_PI;
  };
  EXPECT_NEAR(heading_change_deg(World(resolve_world("curved_2"))), 45.0, 1.0);
  EXPECT_NEAR(heading_change_deg(World(resolve_world("curved_3"))), 0.0, 1.0);
  EXPECT_NEAR(heading_change_deg(World(resolve_world("vent_1"))), 60.0, 1.0);
  const World climb(resolve_world("curved_1"));
  double top = 0.0;
  for (double s = 0.0; s <= climb.length(); s += 0.01) top = std::max(top, climb.axis_point(s).z());
  EXPECT_NEAR(top - climb.entrance_center().z(), 0.5, 0.01);
}

}  // namespace
}  // namespace tunnelfly::sim
