// section() and clearances() against points placed at known section coordinates.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Vec3 at(const World& w, double s, double lateral, double vertical) {
  Vec3 t, l, u;
  w.axis_frame(s, &t, &l, &u);
  return w.axis_point(s) + lateral * l + vertical * u;
}

void expect_recovers_offsets(const std::string& name, double tol_offset, double tol_s) {
  const World w(resolve_world(name));
  std::mt19937_64 rng(42);
  const double half = 0.5 * w.spec().size_m - 0.02;
  std::uniform_real_distribution<double> s_dist(0.0, w.length()), off(-half, half);
  for (int i = 0; i < 2000; ++i) {
    const double s = s_dist(rng), lateral = off(rng), vertical = off(rng);
    if (w.spec().cross_section == CrossSection::kCircle && std::hypot(lateral, vertical) > half) {
      continue;
    }
    const SectionQuery q = w.section(at(w, s, lateral, vertical));
    ASSERT_NEAR(q.s, s, tol_s) << name << " s=" << s;
    EXPECT_NEAR(q.lateral, lateral, tol_offset) << name << " s=" << s;
    EXPECT_NEAR(q.vertical, vertical, tol_offset) << name << " s=" << s;
    EXPECT_EQ(q.along, 0.0);
    EXPECT_TRUE(q.inside) << name << " s=" << s;
    EXPECT_LT((q.p_axis - w.axis_point(q.s)).norm(), 1e-9);
  }
}

TEST(Section, RecoversOffsetsInTheStraightTunnel) {
  expect_recovers_offsets("straight", 1e-9, 1e-9);
}
TEST(Section, RecoversOffsetsInLateralBends) { expect_recovers_offsets("curved_3", 1e-4, 1e-3); }
TEST(Section, RecoversOffsetsWhileClimbing) { expect_recovers_offsets("curved_1", 1e-4, 1e-3); }
TEST(Section, RecoversOffsetsInARoundPipe) { expect_recovers_offsets("vent_2", 1e-4, 1e-3); }

TEST(Section, ReportsOffsetsBeyondBothEnds) {
  const World w(resolve_world("curved_2"));
  Vec3 t0, l0, u0, t1, l1, u1;
  w.axis_frame(0.0, &t0, &l0, &u0);
  w.axis_frame(w.length(), &t1, &l1, &u1);
  const SectionQuery before = w.section(w.entrance_center() - 1.2 * t0 + 0.1 * l0);
  EXPECT_EQ(before.s, 0.0);
  EXPECT_NEAR(before.along, -1.2, 1e-9);
  EXPECT_NEAR(before.lateral, 0.1, 1e-9);
  EXPECT_FALSE(before.inside);
  const SectionQuery after = w.section(w.axis_point(w.length()) + 0.5 * t1 - 0.05 * u1);
  EXPECT_NEAR(after.s, w.length(), 1e-9);
  EXPECT_NEAR(after.along, 0.5, 1e-9);
  EXPECT_NEAR(after.vertical, -0.05, 1e-9);
  EXPECT_FALSE(after.inside);
}

TEST(Section, OutsideTheSectionIsNotInside) {
  const World w(resolve_world("straight"));
  EXPECT_FALSE(w.section(Vec3(3.0, 0.31, 0.5)).inside);  // in the wall
  EXPECT_TRUE(w.section(Vec3(3.0, 0.29, 0.5)).inside);
  const World round(resolve_world("vent_1"));
  EXPECT_FALSE(
      round.section(at(round, 1.0, 0.26, 0.26)).inside);  // inside the square, not the circle
}

TEST(Section, DoesNotDependOnCallHistory) {
  const World w(resolve_world("vent_1"));
  const Vec3 p = at(w, 4.0, 0.1, -0.2);
  const SectionQuery first = w.section(p);
  for (double s = 0.0; s < w.length(); s += 0.3) w.section(at(w, s, 0.0, 0.0));
  const SectionQuery again = w.section(p);
  EXPECT_EQ(first.s, again.s);
  EXPECT_EQ(first.lateral, again.lateral);
  EXPECT_EQ(first.vertical, again.vertical);
}

TEST(Clearances, SquareTunnelMatchesAnalyticValues) {
  const World w(resolve_world("straight"));
  const Clearances c = w.clearances(Vec3(3.0, 0.1, 0.45));  // lateral +0.1, vertical -0.05
  EXPECT_TRUE(c.in_tunnel);
  EXPECT_NEAR(c.ground, 0.25, 1e-12);
  EXPECT_NEAR(c.ceiling, 0.35, 1e-12);
  EXPECT_NEAR(c.wall_left, 0.20, 1e-12);
  EXPECT_NEAR(c.wall_right, 0.40, 1e-12);
  EXPECT_NEAR(c.nearest_wall, 0.20, 1e-12);
  EXPECT_LT((c.nearest_wall_dir - Vec3::UnitY()).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(c.section_size, 0.6);
  const Clearances right = w.clearances(Vec3(2.0, -0.25, 0.5));
  EXPECT_NEAR(right.nearest_wall, 0.05, 1e-12);
  EXPECT_LT((right.nearest_wall_dir + Vec3::UnitY()).norm(), 1e-12);
}

TEST(Clearances, RoundPipeMatchesAnalyticValues) {
  const World w(resolve_world("vent_1"));
  const double r = 0.35, lateral = 0.1, vertical = 0.2;
  const Clearances c = w.clearances(at(w, 1.0, lateral, vertical));
  EXPECT_TRUE(c.in_tunnel);
  EXPECT_NEAR(c.ground, std::sqrt(r * r - lateral * lateral) + vertical, 1e-9);
  EXPECT_NEAR(c.ceiling, std::sqrt(r * r - lateral * lateral) - vertical, 1e-9);
  EXPECT_NEAR(c.wall_left, std::sqrt(r * r - vertical * vertical) - lateral, 1e-9);
  EXPECT_NEAR(c.wall_right, std::sqrt(r * r - vertical * vertical) + lateral, 1e-9);
  EXPECT_NEAR(c.nearest_wall, r - std::hypot(lateral, vertical), 1e-9);
  Vec3 t, l, u;
  w.axis_frame(1.0, &t, &l, &u);
  const Vec3 radial = (lateral * l + vertical * u).normalized();
  EXPECT_LT((c.nearest_wall_dir - radial).norm(), 1e-6);
  EXPECT_DOUBLE_EQ(c.section_size, 0.7);
}

TEST(Clearances, OutsideTunnelsOnlyTheGroundCounts) {
  const World w(resolve_world("straight"));
  const Clearances c = w.clearances(Vec3(-1.0, 0.0, 0.5));
  EXPECT_FALSE(c.in_tunnel);
  EXPECT_DOUBLE_EQ(c.ground, 0.5);
  EXPECT_EQ(c.ceiling, kInf);
  EXPECT_EQ(c.wall_left, kInf);
  EXPECT_EQ(c.wall_right, kInf);
  EXPECT_EQ(c.nearest_wall, kInf);
  EXPECT_EQ(c.section_size, 0.0);
  const World open(resolve_world("open"));
  const Clearances o = open.clearances(Vec3(3.0, 0.0, 1.0));
  EXPECT_FALSE(o.in_tunnel);
  EXPECT_DOUBLE_EQ(o.ground, 1.0);
  EXPECT_EQ(o.ceiling, kInf);
  EXPECT_FALSE(open.section(Vec3(3.0, 0.0, 1.0)).inside);
  EXPECT_NEAR(open.section(Vec3(3.0, 0.2, 1.1)).lateral, 0.2, 1e-12);
}

}  // namespace
}  // namespace tunnelfly::sim
