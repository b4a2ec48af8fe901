// signed_distance() and surface_normal() against analytic values for the walls, the face and the
// ground.
#include <gtest/gtest.h>

#include <cmath>

#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {
namespace {

Vec3 at(const World& w, double s, double lateral, double vertical) {
  Vec3 t, l, u;
  w.axis_frame(s, &t, &l, &u);
  return w.axis_point(s) + lateral * l + vertical * u;
}

// Straight tunnel: axis x in [0, 6] at y = 0, z = 0.5; inner half side 0.3, outer 0.35; entrance
// plate x in [0, 0.05], y in [-1, 1], z in [0, 1.3].
class StraightDistance : public ::testing::Test {
 protected:
  World w{resolve_world("straight")};
};

TEST_F(StraightDistance, InsideTheTubeIsTheDistanceToTheNearestInnerWall) {
  EXPECT_NEAR(w.signed_distance(Vec3(3.0, 0.1, 0.45)), 0.20, 1e-9);  // left wall 0.2 away
  EXPECT_NEAR(w.signed_distance(Vec3(3.0, 0.0, 0.27)), 0.07, 1e-9);  // floor 0.07 away
  EXPECT_NEAR(w.signed_distance(Vec3(0.02, 0.0, 0.5)), 0.30, 1e-9);  // inside the opening
}

TEST_F(StraightDistance, InsideTheWallIsNegative) {
  EXPECT_NEAR(w.signed_distance(Vec3(3.0, 0.32, 0.5)), -0.02, 1e-9);
  EXPECT_NEAR(w.signed_distance(Vec3(3.0, 0.0, 0.84)), -0.01, 1e-9);  // roof: outer surface at 0.85
}

TEST_F(StraightDistance, OutsideTheTubeAndAtTheOpenExit) {
  EXPECT_NEAR(w.signed_distance(Vec3(3.0, 0.5, 0.5)), 0.15, 1e-9);
  EXPECT_NEAR(w.signed_distance(Vec3(3.0, 0.0, 1.05)), 0.20, 1e-9);
  EXPECT_NEAR(w.signed_distance(Vec3(6.1, 0.325, 0.5)), 0.10, 1e-9);  // facing the rim
  EXPECT_NEAR(w.signed_distance(Vec3(6.1, 0.4, 0.5)), std::hypot(0.1, 0.05), 1e-9);  // rim edge
  EXPECT_NEAR(w.signed_distance(Vec3(6.2, 0.0, 0.5)), std::hypot(0.2, 0.3), 1e-9);   // exit open
}

TEST_F(StraightDistance, BeforeTheEntranceFace) {
  EXPECT_NEAR(w.signed_distance(Vec3(-0.2, 0.6, 0.5)), 0.20, 1e-9);  // facing the plate
  EXPECT_NEAR(w.signed_distance(Vec3(-0.2, 0.0, 0.5)), std::hypot(0.2, 0.3), 1e-9);  // opening rim
  EXPECT_NEAR(w.signed_distance(Vec3(0.02, 0.7, 0.5)), -0.02, 1e-9);  // inside the plate
  EXPECT_NEAR(w.signed_distance(Vec3(0.025, 0.0, 1.4)), 0.10, 1e-9);  // above its top edge (1.3 m)
  EXPECT_NEAR(w.signed_distance(Vec3(0.025, 1.2, 0.6)), 0.20, 1e-9);  // beside its side edge
}

TEST_F(StraightDistance, UnderTheGround) {
  EXPECT_NEAR(w.signed_distance(Vec3(-3.0, 0.0, -0.1)), -0.1, 1e-12);
  EXPECT_NEAR(w.signed_distance(Vec3(-3.0, 0.0, 0.4)), 0.4, 1e-12);
}

TEST_F(StraightDistance, NormalsPointIntoFreeSpace) {
  auto expect_normal = [&](const Vec3& p, const Vec3& n) {
    EXPECT_LT((w.surface_normal(p) - n).norm(), 1e-6) << p.transpose();
  };
  expect_normal(Vec3(3.0, 0.25, 0.5), -Vec3::UnitY());   // near the left inner wall
  expect_normal(Vec3(3.0, 0.0, 0.24), Vec3::UnitZ());    // near the floor
  expect_normal(Vec3(3.0, 0.0, 0.86), Vec3::UnitZ());    // above the roof
  expect_normal(Vec3(-0.1, 0.8, 0.5), -Vec3::UnitX());   // in front of the plate
  expect_normal(Vec3(6.05, 0.325, 0.5), Vec3::UnitX());  // facing the exit rim
  expect_normal(Vec3(-3.0, 0.0, 0.1), Vec3::UnitZ());    // above the ground
  expect_normal(Vec3(3.0, 0.33, 0.5), Vec3::UnitY());    // in the wall, nearer the outer surface
}

TEST(RoundDistance, PipeWallsAreExactInTheStraightPart) {
  const World w(resolve_world("vent_1"));
  const Vec3 radial = Vec3(0.0, 0.6, 0.8);  // unit, in the section plane of the straight part
  EXPECT_NEAR(w.signed_distance(at(w, 1.0, 0.2 * radial.y(), 0.2 * radial.z())), 0.15, 1e-9);
  EXPECT_NEAR(w.signed_distance(at(w, 1.0, 0.37 * radial.y(), 0.37 * radial.z())), -0.02, 1e-9);
  EXPECT_NEAR(w.signed_distance(at(w, 1.0, 0.5 * radial.y(), 0.5 * radial.z())), 0.10, 1e-9);
  Vec3 t, l, u;
  w.axis_frame(1.0, &t, &l, &u);
  EXPECT_LT((w.surface_normal(at(w, 1.0, 0.3 * radial.y(), 0.3 * radial.z())) +
             (radial.y() * l + radial.z() * u))
                .norm(),
            1e-4);
}

TEST(CurvedDistance, WallDistanceHoldsInBends) {
  for (const std::string name : {"curved_2", "curved_3", "vent_2"}) {
    const World w(resolve_world(name));
    const double a = 0.5 * w.spec().size_m;
    for (double s = 1.0; s < w.length() - 0.5; s += 0.37) {
      for (double lateral : {-0.2, 0.0, 0.2}) {
        EXPECT_NEAR(w.signed_distance(at(w, s, lateral, 0.0)), a - std::abs(lateral), 1e-3)
            << name << " s=" << s;
        // In the wall, 1 cm from the inner surface; outside, 5 cm from the outer surface.
        const double side = lateral >= 0.0 ? 1.0 : -1.0;
        EXPECT_NEAR(w.signed_distance(at(w, s, side * (a + 0.01), 0.0)), -0.01, 1e-3);
        EXPECT_NEAR(w.signed_distance(at(w, s, side * (a + 0.10), 0.0)), 0.05, 1e-3);
      }
    }
  }
}

TEST(CurvedDistance, NormalIsTheGradientOfTheDistance) {
  const World w(resolve_world("curved_2"));
  for (double s = 0.5; s < w.length(); s += 0.5) {
    const Vec3 p = at(w, s, 0.22, -0.1);
    const Vec3 n = w.surface_normal(p);
    EXPECT_NEAR(n.norm(), 1.0, 1e-9);
    const double h = 1e-3;
    EXPECT_NEAR(w.signed_distance(p + h * n) - w.signed_distance(p), h, 1e-5) << "s=" << s;
  }
}

TEST(OpenDistance, OnlyTheGroundIsSolid) {
  const World w(resolve_world("open"));
  EXPECT_DOUBLE_EQ(w.signed_distance(Vec3(0.0, 0.0, 1.0)), 1.0);
  EXPECT_DOUBLE_EQ(w.signed_distance(Vec3(3.0, 5.0, -0.2)), -0.2);
  EXPECT_LT((w.surface_normal(Vec3(1.0, 1.0, 0.5)) - Vec3::UnitZ()).norm(), 1e-12);
  EXPECT_TRUE(w.marker_corners().empty());
}

}  // namespace
}  // namespace tunnelfly::sim
