#include "vehicle/sim/physics/contact.h"

#include <gtest/gtest.h>

#include <cmath>

#include "vehicle/sim/physics/quadrotor_sim.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {
namespace {

constexpr double kDt = 0.001;
// Straight tunnel: axis at z = 0.5 m, inner walls at y = +-0.3 m, floor z = 0.2, ceiling z = 0.8.
constexpr double kWallY = 0.30;

RigidBodyState at(const Vec3& p, const Vec3& v = Vec3::Zero()) {
  RigidBodyState s;
  s.p_world_body = p;
  s.v_world = v;
  return s;
}

// Lateral reach of the vehicle: rotor hub offset plus the prop radius.
double lateral_reach(const QuadrotorParams& p) {
  return rotor_position_body(p, 0).y() + p.rotor_radius_m;
}

AeroParams still_air() {
  AeroParams a;
  a.enabled = 0;  // contacts only: no turbulence pushing the vehicle around
  return a;
}

MotorCommand hover(const QuadrotorParams& p) {
  const double w = hover_rotor_speed(p);
  return {{w, w, w, w}};
}

TEST(Contact, GeometryCoversBodyCornersAndPropRims) {
  const QuadrotorParams p;
  const ContactGeometry g = make_contact_geometry(p);
  EXPECT_EQ(g.points_body.size(), 14u + 4u * p.rim_points);
  EXPECT_NEAR(g.bounding_radius_m, std::hypot(p.arm_length_m + p.rotor_radius_m, p.rotor_height_m),
              1e-12);
}

TEST(Contact, ClearanceOnTheAxisIsTheGapBetweenPropTipsAndWalls) {
  const World straight(resolve_world("straight"));
  const QuadrotorParams p;
  QuadrotorSim sim(p, still_air(), &straight, 1);
  sim.reset(at(Vec3(3.0, 0.0, 0.5)));
  EXPECT_NEAR(sim.clearance(), kWallY - lateral_reach(p), 1e-9);
  EXPECT_FALSE(sim.in_contact());
}

TEST(Contact, PlacedTouchingAWallIsDetectedOnceAndPushedBack) {
  const World straight(resolve_world("straight"));
  const QuadrotorParams p;
  QuadrotorSim sim(p, still_air(), &straight, 1);
  const double y = kWallY - lateral_reach(p) + 0.003;  // left prop rims 3 mm into the wall
  sim.reset(at(Vec3(3.0, y, 0.5)));
  EXPECT_LT(sim.clearance(), 0.0);
  sim.step(kDt, hover(p));
  ASSERT_EQ(sim.contacts().size(), 2u);  // both left propeller disks
  EXPECT_EQ(sim.contacts()[0].part, 1);  // rotor 0, front-left
  EXPECT_EQ(sim.contacts()[1].part, 4);  // rotor 3, rear-left
  EXPECT_NEAR(sim.contacts()[0].p_world.y(), kWallY + 0.003, 1e-3);
  EXPECT_FALSE(sim.contacts()[0].hard);
  EXPECT_FALSE(sim.crashed());
  for (int i = 0; i < 300; ++i) sim.step(kDt, hover(p));
  EXPECT_EQ(sim.contacts().size(), 2u);     // one event per contact start, not per step
  EXPECT_LT(sim.state().v_world.y(), 0.0);  // pushed away from the wall
  EXPECT_FALSE(sim.crashed());
}

TEST(Contact, SlowTouchBouncesWithoutCrashing) {
  const World straight(resolve_world("straight"));
  const QuadrotorParams p;
  QuadrotorSim sim(p, still_air(), &straight, 1);
  sim.reset(at(Vec3(3.0, 0.0, 0.5), Vec3(0, 0.3, 0)));
  bool touched = false;
  double vy_at_release = 0.0;
  for (int i = 0; i < 1000 && vy_at_release == 0.0; ++i) {
    sim.step(kDt, hover(p));
    touched = touched || sim.in_contact();
    if (touched && !sim.in_contact()) vy_at_release = sim.state().v_world.y();
  }
  ASSERT_FALSE(sim.contacts().empty());
  const ContactEvent& e = sim.contacts()[0];
  // Rotor drag slows the drift before the touch: v(t) = v0 exp(-d_y t).
  const double v_impact = 0.3 * std::exp(-p.drag_y_per_s * e.t_s);
  EXPECT_NEAR(e.normal_speed_mps, v_impact, 0.01);
  EXPECT_FALSE(e.hard);
  EXPECT_FALSE(sim.crashed());
  EXPECT_LT(vy_at_release, -0.3 * v_impact);  // it came back off the wall
  EXPECT_GT(vy_at_release, -v_impact);        // losing energy (restitution < 1)
}

TEST(Contact, FastImpactEndsTheFlight) {
  const World straight(resolve_world("straight"));
  const QuadrotorParams p;
  QuadrotorSim sim(p, still_air(), &straight, 1);
  sim.reset(at(Vec3(3.0, 0.0, 0.5), Vec3(0, 3.0, 0)));
  for (int i = 0; i < 200 && !sim.crashed(); ++i) sim.step(kDt, hover(p));
  ASSERT_TRUE(sim.crashed());
  ASSERT_FALSE(sim.contacts().empty());
  EXPECT_TRUE(sim.contacts()[0].hard);
  const ContactEvent& e = sim.contacts()[0];
  EXPECT_NEAR(e.normal_speed_mps, 3.0 * std::exp(-p.drag_y_per_s * e.t_s), 0.05);
}

TEST(Contact, LandingGentlyOnTheFloorSettlesOnTheBody) {
  const World straight(resolve_world("straight"));
  QuadrotorParams p;
  p.motor_speed_min_rad_s = 0.0;
  QuadrotorSim sim(p, still_air(), &straight, 1);
  sim.reset(at(Vec3(3.0, 0.0, 0.2 + 0.5 * p.body_height_m + 0.01), Vec3(0, 0, -0.3)),
            {0.0, 0.0, 0.0, 0.0});
  for (int i = 0; i < 2000; ++i) sim.step(kDt, MotorCommand{{0, 0, 0, 0}});
  EXPECT_FALSE(sim.crashed());
  EXPECT_EQ(sim.contacts().at(0).part, 0);
  EXPECT_LT(sim.state().v_world.norm(), 0.01);  // at rest
  EXPECT_NEAR(sim.clearance(), -p.mass_kg * kGravity / (4.0 * p.contact.stiffness_N_per_m), 5e-4);
}

}  // namespace
}  // namespace tunnelfly::sim
