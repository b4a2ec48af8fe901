#include "vehicle/sim/physics/aero.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "vehicle/sim/physics/quadrotor_sim.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {
namespace {

constexpr double kR = 0.0635;
constexpr double kDt = 0.001;

RigidBodyState at(const Vec3& p, const Vec3& v = Vec3::Zero()) {
  RigidBodyState s;
  s.p_world_body = p;
  s.v_world = v;
  return s;
}

std::array<double, 4> hover_speeds() {
  const double w = hover_rotor_speed(QuadrotorParams{});
  return {w, w, w, w};
}

TEST(Aero, GroundEffectMatchesCheesemanBennettFigures) {
  const double min_clear = AeroParams{}.min_clearance_m;
  EXPECT_NEAR(ground_effect_factor(0.30, kR, min_clear) - 1.0, 0.003, 0.0005);
  EXPECT_NEAR(ground_effect_factor(0.15, kR, min_clear) - 1.0, 0.011, 0.0005);
  EXPECT_NEAR(ground_effect_factor(0.10, kR, min_clear) - 1.0, 0.026, 0.0005);
  // Clamped near the surface instead of diverging at z = R/4.
  EXPECT_DOUBLE_EQ(ground_effect_factor(0.0, kR, min_clear),
                   ground_effect_factor(min_clear, kR, min_clear));
  EXPECT_LT(ground_effect_factor(0.0, kR, min_clear), 1.5);
}

TEST(Aero, CeilingEffectGrowsSharplyAsTheCeilingNears) {
  const AeroParams a;
  auto f = [&](double z) {
    return ceiling_effect_factor(z, kR, a.ceiling_k, a.ceiling_offset_over_R * kR,
                                 a.min_clearance_m);
  };
  EXPECT_GT(f(0.3), 1.0);
  EXPECT_LT(f(0.3), 1.01);
  EXPECT_GT(f(0.1) - 1.0, 4.0 * (f(0.3) - 1.0));
  EXPECT_GT(f(kR), 1.05);
  EXPECT_LT(f(0.0), 1.5);
}

TEST(Aero, SimulatorAppliesGroundEffectFromEachRotorHub) {
  const World open(resolve_world("open"));
  const QuadrotorParams p;
  const AeroParams a;
  QuadrotorSim sim(p, a, &open, 1);
  sim.reset(at(Vec3(0, 0, 0.15 - p.rotor_height_m)));  // hubs 0.15 m above the ground
  sim.step(kDt, MotorCommand{hover_speeds()});
  for (double f : sim.last_aero().thrust_factor) {
    EXPECT_NEAR(f, ground_effect_factor(0.15, kR, a.min_clearance_m), 1e-9);
  }
  EXPECT_GT(sim.state().v_world.z(), 0.0);  // the ground pushes the hovering vehicle up
}

TEST(Aero, EverythingIsZeroFarFromSurfacesInTheOpen) {
  const World open(resolve_world("open"));
  for (const World* world : {&open, static_cast<const World*>(nullptr)}) {
    AeroModel model(QuadrotorParams{}, AeroParams{}, world, 5);
    for (int i = 0; i < 100; ++i) {
      const AeroForces& f =
          model.update(at(Vec3(3.0, 0.0, 5.0), Vec3(0.2, 0, 0)), hover_speeds(), kDt);
      for (double t : f.thrust_factor) EXPECT_EQ(t, 1.0);
      EXPECT_EQ(f.f_world_proximity.norm(), 0.0);
      EXPECT_EQ(f.f_world_turbulence.norm(), 0.0);
      EXPECT_EQ(f.tau_body_turbulence.norm(), 0.0);
      EXPECT_EQ(f.turbulence_intensity_N, 0.0);
    }
  }
}

// The world's wind: rotor drag on Dryden gusts of the stated std (vertical half), felt in the open
// and sheltered inside the tube; still air draws nothing.
TEST(Aero, WindGustsHaveTheirStdInTheOpenAndNoneInsideTheTube) {
  const World open(resolve_world("open"));
  const QuadrotorParams p;
  const AeroParams a;
  const auto gust_std = [&](const World& world, const Vec3& where) {
    AeroModel model(p, a, &world, 3);
    Vec3 sum_sq = Vec3::Zero();
    const int n = 200000;  // 200 s: ~70 correlation times of 3 m / 1 m/s
    for (int i = 0; i < n; ++i) {
      const Vec3 f = model.update(at(where), hover_speeds(), kDt).f_world_gust;
      sum_sq += f.cwiseProduct(f);
    }
    return Vec3((sum_sq / n).cwiseSqrt());
  };
  const double expected_N = p.mass_kg * a.gust_drag_per_s * 0.2;  // open.yaml: gust_std 0.2
  const Vec3 s = gust_std(open, Vec3(3.0, 0.0, 5.0));
  EXPECT_NEAR(s.x(), expected_N, 0.25 * expected_N);
  EXPECT_NEAR(s.y(), expected_N, 0.25 * expected_N);
  EXPECT_NEAR(s.z(), 0.5 * expected_N, 0.25 * 0.5 * expected_N);
  WorldSpec windy_tunnel = resolve_world("straight");
  windy_tunnel.wind = open.spec().wind;
  const World tunnel(windy_tunnel);
  EXPECT_EQ(gust_std(tunnel, tunnel.spec().centerline.front() + Vec3(3.0, 0, 0)).norm(), 0.0);
  const World still(resolve_world("straight"));
  EXPECT_EQ(gust_std(still, Vec3(-2.0, 0.0, 1.0)).norm(), 0.0);  // outside, but still air
}

TEST(Aero, DisabledModelIsZeroInsideTheTunnel) {
  const World straight(resolve_world("straight"));
  AeroParams a;
  a.enabled = 0;
  AeroModel model(QuadrotorParams{}, a, &straight, 5);
  const AeroForces& f = model.update(at(Vec3(3.0, 0.1, 0.5)), hover_speeds(), kDt);
  EXPECT_EQ(f.f_world_proximity.norm() + f.f_world_turbulence.norm(), 0.0);
  EXPECT_EQ(f.thrust_factor[0], 1.0);
}

// Steady part of the near-wall pull (the unsteady part is tested on its own below).
double lateral_pull(const World& world, double y, double v) {
  AeroModel model(QuadrotorParams{}, AeroParams{}, &world, 5);
  return model.update(at(Vec3(3.0, y, 0.5), Vec3(v, 0, 0)), hover_speeds(), kDt)
      .f_world_wall_steady.y();
}

TEST(Aero, NearWallAttractionPullsTowardTheCloserWallAndFeedsItself) {
  const World straight(resolve_world("straight"));
  EXPECT_NEAR(lateral_pull(straight, 0.0, 1.0), 0.0, 1e-12);  // balanced on the axis
  EXPECT_GT(lateral_pull(straight, 0.03, 1.0), 0.0);
  EXPECT_LT(lateral_pull(straight, -0.03, 1.0), 0.0);
  // Super-linear in the offset: the pull per metre of offset grows toward the wall.
  EXPECT_GT(lateral_pull(straight, 0.12, 1.0) / 0.12,
            1.5 * lateral_pull(straight, 0.03, 1.0) / 0.03);
  // Grows with the airflow along the tunnel as 1 + (|v| / v_blockage)^n, either direction.
  const AeroParams a;
  const double vb = a.wall_blockage_speed_mps, n = a.wall_blockage_exponent;
  const double expected = (1.0 + std::pow(2.5 / vb, n)) / (1.0 + std::pow(0.5 / vb, n));
  EXPECT_NEAR(lateral_pull(straight, 0.05, 2.5) / lateral_pull(straight, 0.05, 0.5), expected,
              1e-6);
  EXPECT_NEAR(lateral_pull(straight, 0.05, -2.5), lateral_pull(straight, 0.05, 2.5), 1e-12);
}

// On the axis of the straight tunnel, the destabilising stiffness d(pull)/d(offset) of the steady
// near-wall pull stays below the 6.15 N/m of the reference position loop (m kp = 1.23 * 5) up to
// 2.0 m/s and exceeds it by 2.5 m/s: the calibration that puts the paper's onset of divert-and-
// contact failures just above 2.0 m/s (docs/speed-selection.md).
TEST(Aero, NearWallStiffnessCrossesThePositionLoopBetweenTwoAndTwoAndAHalfMetresPerSecond) {
  const World straight(resolve_world("straight"));
  auto stiffness = [&](double v) {
    return (lateral_pull(straight, 0.005, v) - lateral_pull(straight, -0.005, v)) / 0.01;
  };
  const double loop_stiffness = 1.23 * 5.0;
  EXPECT_LT(stiffness(1.5), 0.5 * loop_stiffness);
  EXPECT_LT(stiffness(2.0), loop_stiffness);
  EXPECT_GT(stiffness(2.5), 1.5 * loop_stiffness);
  EXPECT_LT(stiffness(0.0), 0.1 * loop_stiffness);  // the hover wall effect alone is weak
}

// Unsteady near-wall force at the middle of the straight tunnel: its sampled std over 20 s.
double wall_unsteady_std(double y, double v, uint64_t seed, double* model_std) {
  const World straight(resolve_world("straight"));
  AeroModel model(QuadrotorParams{}, AeroParams{}, &straight, seed);
  double sum2 = 0.0;
  int n = 0;
  for (double t = 0.0; t < 20.0; t += kDt) {
    const AeroForces& f = model.update(at(Vec3(3.0, y, 0.5), Vec3(v, 0, 0)), hover_speeds(), kDt);
    EXPECT_NEAR(f.f_world_wall_unsteady.x(), 0.0, 1e-12);  // lateral only in a straight tunnel
    EXPECT_NEAR(f.f_world_wall_unsteady.z(), 0.0, 1e-12);
    EXPECT_EQ(f.f_world_proximity, f.f_world_wall_steady + f.f_world_wall_unsteady);
    if (t < 1.0) continue;
    sum2 += f.f_world_wall_unsteady.squaredNorm();
    *model_std = f.wall_unsteady_std_N;
    ++n;
  }
  return std::sqrt(sum2 / n);
}

TEST(Aero, UnsteadyWallForceGrowsWithSpeedAndTowardTheWallAndIsZeroAtRest) {
  double m0 = 0, m15 = 0, m25 = 0, m25_off = 0;
  EXPECT_EQ(wall_unsteady_std(0.0, 0.0, 3, &m0), 0.0);  // no airflow, no gap-flow fluctuation
  EXPECT_EQ(m0, 0.0);
  const double s15 = wall_unsteady_std(0.0, 1.5, 3, &m15);
  const double s25 = wall_unsteady_std(0.0, 2.5, 3, &m25);
  const double s25_off = wall_unsteady_std(0.06, 2.5, 3, &m25_off);
  EXPECT_GT(s15, 0.0);  // the two sides fluctuate independently: no cancellation on the axis
  EXPECT_GT(s25, 3.0 * s15);
  EXPECT_GT(s25_off, 1.2 * s25);  // model: 1.41x at 6 cm off the axis
  // The sampled std follows the model's instantaneous std (Dryden filter of unit variance).
  EXPECT_NEAR(s25 / m25, 1.0, 0.2);
  EXPECT_NEAR(s25_off / m25_off, 1.0, 0.2);
}

TEST(Aero, UnsteadyWallForceIsRepeatableForASeedAndLeavesTheRecirculationStreamAlone) {
  const World straight(resolve_world("straight"));
  auto run = [&](uint64_t seed, double intensity, std::vector<double>* turbulence) {
    AeroParams a;
    a.wall_unsteady_intensity = intensity;
    AeroModel model(QuadrotorParams{}, a, &straight, seed);
    std::vector<double> wall;
    for (int i = 0; i < 300; ++i) {
      const AeroForces& f =
          model.update(at(Vec3(3.0, 0.02, 0.5), Vec3(2.0, 0, 0)), hover_speeds(), kDt);
      wall.push_back(f.f_world_wall_unsteady.y());
      turbulence->push_back(f.f_world_turbulence.y());
    }
    return wall;
  };
  std::vector<double> ta, tb, tc, t_off;
  EXPECT_EQ(run(4, 0.1, &ta), run(4, 0.1, &tb));
  EXPECT_NE(run(4, 0.1, &ta), run(5, 0.1, &tc));
  run(4, 0.0, &t_off);
  EXPECT_EQ(tb, t_off);  // the recirculation turbulence is the same with or without it
}

TEST(Aero, NearWallAttractionAlsoActsInRoundPipes) {
  const World vent(resolve_world("vent_1"));
  const Vec3 p_axis = vent.axis_point(1.5);
  Vec3 t, l, u;
  vent.axis_frame(1.5, &t, &l, &u);
  AeroModel model(QuadrotorParams{}, AeroParams{}, &vent, 5);
  const AeroForces& f = model.update(at(p_axis + 0.06 * l, t), hover_speeds(), kDt);
  EXPECT_GT(f.f_world_proximity.dot(l), 0.0);
}

// Standard deviation of the turbulent force per axis at the middle of the straight tunnel with
// airspeed v along the axis (the model reads the position only for the tunnel geometry, so the
// vehicle can stay put and the statistics cover 20 s at every speed).
double turbulence_std(double v, uint64_t seed, double* intensity) {
  const World straight(resolve_world("straight"));
  AeroModel model(QuadrotorParams{}, AeroParams{}, &straight, seed);
  double sum2 = 0.0;
  int n = 0;
  for (double t = 0.0; t < 20.0; t += kDt) {
    const AeroForces& f = model.update(at(Vec3(3.0, 0.0, 0.5), Vec3(v, 0, 0)), hover_speeds(), kDt);
    if (t < 1.0) continue;  // filter start-up from rest
    sum2 += f.f_world_turbulence.squaredNorm();
    *intensity = f.turbulence_intensity_N;
    n += 3;
  }
  return std::sqrt(sum2 / n);
}

TEST(Aero, TurbulenceInTheStraightTunnelWeakensWithSpeed) {
  double i02 = 0, i10 = 0, i20 = 0;
  const double s02 = turbulence_std(0.2, 11, &i02);
  const double s10 = turbulence_std(1.0, 11, &i10);
  const double s20 = turbulence_std(2.0, 11, &i20);
  EXPECT_GT(s02, 1.3 * s10);
  EXPECT_GT(s10, 1.3 * s20);
  // The sampled std follows the intensity model sigma = F_ref * n(v, 0.6 m).
  const double f_ref = AeroParams{}.turbulence.force_ref_over_weight * 1.23 * kGravity;
  EXPECT_NEAR(i02, f_ref * normalised_disturbance(0.2, 0.6, 0.3), 1e-9);
  EXPECT_NEAR(s02 / i02, 1.0, 0.15);
  EXPECT_NEAR(s10 / i10, 1.0, 0.15);
  EXPECT_NEAR(s20 / i20, 1.0, 0.15);
}

TEST(Aero, TurbulenceFadesWithinAboutOneDiameterOutsideTheTunnel) {
  const World straight(resolve_world("straight"));
  const double decay = AeroParams{}.turbulence.outside_decay_over_D;
  EXPECT_DOUBLE_EQ(tunnel_confinement(straight, Vec3(3.0, 0.1, 0.5), decay), 1.0);
  const double near_mouth = tunnel_confinement(straight, Vec3(-0.2, 0.0, 0.5), decay);
  EXPECT_GT(near_mouth, 0.2);
  EXPECT_LT(near_mouth, 1.0);
  EXPECT_DOUBLE_EQ(tunnel_confinement(straight, Vec3(-0.7, 0.0, 0.5), decay), 0.0);
  EXPECT_DOUBLE_EQ(tunnel_confinement(straight, Vec3(3.0, 0.0, 2.0), decay), 0.0);  // far above
}

TEST(Aero, TurbulenceIsRepeatableForASeedAndDiffersAcrossSeeds) {
  const World straight(resolve_world("straight"));
  auto sequence = [&](uint64_t seed) {
    AeroModel model(QuadrotorParams{}, AeroParams{}, &straight, seed);
    std::vector<double> out;
    for (int i = 0; i < 200; ++i) {
      out.push_back(model.update(at(Vec3(2.0, 0.0, 0.5), Vec3(0.5, 0, 0)), hover_speeds(), kDt)
                        .f_world_turbulence.x());
    }
    return out;
  };
  EXPECT_EQ(sequence(21), sequence(21));
  EXPECT_NE(sequence(21), sequence(22));
}

}  // namespace
}  // namespace tunnelfly::sim
