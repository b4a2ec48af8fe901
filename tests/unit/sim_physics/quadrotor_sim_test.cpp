#include "vehicle/sim/physics/quadrotor_sim.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <stdexcept>

#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {
namespace {

constexpr double kDt = 0.001;

MotorCommand uniform(double w) { return MotorCommand{{w, w, w, w}}; }

RigidBodyState at(const Vec3& p, const Vec3& v = Vec3::Zero(), const Quat& q = Quat::Identity()) {
  RigidBodyState s;
  s.p_world_body = p;
  s.v_world = v;
  s.q_world_body = q;
  return s;
}

void run(QuadrotorSim* sim, const MotorCommand& cmd, double duration_s) {
  const int steps = static_cast<int>(std::lround(duration_s / kDt));
  for (int i = 0; i < steps; ++i) sim->step(kDt, cmd);
}

TEST(QuadrotorSim, FreeFallAcceleratesAtG) {
  QuadrotorParams p;
  p.motor_speed_min_rad_s = 0.0;
  QuadrotorSim sim(p, AeroParams{}, nullptr, 1);
  sim.reset(at(Vec3(0, 0, 10)), {0.0, 0.0, 0.0, 0.0});
  run(&sim, uniform(0.0), 1.0);
  EXPECT_NEAR(sim.state().t_s, 1.0, 1e-9);
  EXPECT_NEAR(sim.state().v_world.z(), -kGravity, 1e-9);
  EXPECT_NEAR(sim.state().p_world_body.z(), 10.0 - 0.5 * kGravity, 1e-9);
  EXPECT_NEAR(sim.specific_force_body().norm(), 0.0, 1e-12);  // weightless accelerometer
}

TEST(QuadrotorSim, HoverSpeedHoldsAltitudeWithoutAWorld) {
  const QuadrotorParams p;
  QuadrotorSim sim(p, AeroParams{}, nullptr, 1);
  sim.reset(at(Vec3(0, 0, 5)));
  EXPECT_DOUBLE_EQ(sim.rotor_speeds()[0], hover_rotor_speed(p));
  run(&sim, uniform(hover_rotor_speed(p)), 1.0);
  EXPECT_LT(std::abs(sim.state().p_world_body.z() - 5.0), 1e-9);
  EXPECT_LT(sim.state().w_body.norm(), 1e-12);
  EXPECT_NEAR(sim.specific_force_body().z(), kGravity, 1e-9);
}

TEST(QuadrotorSim, HoverSpeedHoldsAltitudeFiveMetresUpInTheOpenWorld) {
  WorldSpec still = resolve_world("open");
  still.wind = WindSpec{};  // its gusts would move the vehicle: this is about the thrust model
  const World open(still);
  const QuadrotorParams p;
  QuadrotorSim sim(p, AeroParams{}, &open, 1);
  sim.reset(at(Vec3(0, 0, 5)));
  run(&sim, uniform(hover_rotor_speed(p)), 1.0);
  EXPECT_LT(std::abs(sim.state().p_world_body.z() - 5.0), 1e-6);
  EXPECT_TRUE(sim.contacts().empty());
}

// Finds by simulation the pitch and collective thrust at which level flight at speed v keeps its
// velocity (Newton on the 0.5 s velocity change), with an open-loop attitude hold (equal rotors).
struct Trim {
  double pitch_rad;
  double thrust_N;
};

Eigen::Vector2d velocity_drift(const QuadrotorParams& p, double v, double pitch, double thrust) {
  QuadrotorSim sim(p, AeroParams{}, nullptr, 1);
  const double w = std::sqrt(thrust / (kNumRotors * p.thrust_coefficient));
  sim.reset(at(Vec3(0, 0, 10), Vec3(v, 0, 0), Quat(Eigen::AngleAxisd(pitch, Vec3::UnitY()))),
            {w, w, w, w});
  run(&sim, uniform(w), 0.5);
  return {sim.state().v_world.x() - v, sim.state().v_world.z()};
}

Trim find_trim(const QuadrotorParams& p, double v) {
  Eigen::Vector2d x(0.0, p.mass_kg * kGravity);
  for (int iter = 0; iter < 6; ++iter) {
    const Eigen::Vector2d r = velocity_drift(p, v, x[0], x[1]);
    Eigen::Matrix2d jac;
    const Eigen::Vector2d h(1e-4, 1e-3);
    for (int j = 0; j < 2; ++j) {
      Eigen::Vector2d xp = x;
      xp[j] += h[j];
      jac.col(j) = (velocity_drift(p, v, xp[0], xp[1]) - r) / h[j];
    }
    x -= jac.inverse() * r;
  }
  return {x[0], x[1]};
}

TEST(QuadrotorSim, EquilibriumPitchGrowsAt0041RadPerMetrePerSecond) {
  const QuadrotorParams p;
  const std::array<double, 4> speeds = {0.5, 1.0, 1.5, 2.0};
  double sv = 0, sp = 0, svv = 0, svp = 0;
  for (double v : speeds) {
    const Trim trim = find_trim(p, v);
    // The trim really holds the velocity, and a slightly different pitch would not.
    EXPECT_LT(velocity_drift(p, v, trim.pitch_rad, trim.thrust_N).norm(), 1e-6);
    EXPECT_GT(velocity_drift(p, v, trim.pitch_rad + 0.01, trim.thrust_N).norm(), 1e-2);
    sv += v;
    sp += trim.pitch_rad;
    svv += v * v;
    svp += v * trim.pitch_rad;
  }
  const double n = speeds.size();
  const double slope = (n * svp - sv * sp) / (n * svv - sv * sv);
  EXPECT_NEAR(slope, 0.041, 0.0041);
}

TEST(QuadrotorSim, MotorsFollowFirstOrderLagWithTheirTimeConstants) {
  const QuadrotorParams p;
  QuadrotorSim sim(p, AeroParams{}, nullptr, 1);
  const double w0 = hover_rotor_speed(p);
  const double step_size = 400.0;
  sim.reset(at(Vec3(0, 0, 10)));
  run(&sim, uniform(w0 + step_size), p.motor_tau_up_s);
  EXPECT_NEAR((sim.rotor_speeds()[0] - w0) / step_size, 1.0 - std::exp(-1.0), 1e-3);

  sim.reset(at(Vec3(0, 0, 10)));
  run(&sim, uniform(w0 - step_size), p.motor_tau_down_s);
  EXPECT_NEAR((w0 - sim.rotor_speeds()[0]) / step_size, 1.0 - std::exp(-1.0), 1e-3);
}

TEST(QuadrotorSim, CommandsAreClampedToTheMotorRange) {
  const QuadrotorParams p;
  QuadrotorSim sim(p, AeroParams{}, nullptr, 1);
  sim.reset(at(Vec3(0, 0, 10)));
  run(&sim, uniform(1e5), 0.5);
  EXPECT_LE(sim.rotor_speeds()[0], p.motor_speed_max_rad_s);
  EXPECT_GT(sim.rotor_speeds()[0], 0.99 * p.motor_speed_max_rad_s);
  run(&sim, uniform(std::nan("")), 0.5);
  EXPECT_LT(sim.rotor_speeds()[0], 1.01 * p.motor_speed_min_rad_s);
}

TEST(QuadrotorSim, DifferentialRotorSpeedsTurnTheBodyTheDocumentedWay) {
  const QuadrotorParams p;
  const double w = hover_rotor_speed(p);
  QuadrotorSim sim(p, AeroParams{}, nullptr, 1);
  sim.reset(at(Vec3(0, 0, 10)));
  run(&sim, MotorCommand{{w + 50, w - 50, w - 50, w + 50}}, 0.1);  // left rotors faster
  EXPECT_GT(sim.state().w_body.x(), 0.1);
  sim.reset(at(Vec3(0, 0, 10)));
  run(&sim, MotorCommand{{w - 50, w + 50, w - 50, w + 50}}, 0.1);  // CCW rotors faster
  // Yaw authority is the weak axis: k_m/k_f ~ 0.01 m, so 100 ms of +-50 rad/s gives ~0.03 rad/s.
  EXPECT_LT(sim.state().w_body.z(), -0.02);
  EXPECT_NEAR(sim.state().w_body.x(), 0.0, 1e-9);
}

TEST(QuadrotorSim, StepRejectsABadTimeStep) {
  QuadrotorSim sim(QuadrotorParams{}, AeroParams{}, nullptr, 1);
  EXPECT_THROW(sim.step(0.0, uniform(2000)), std::invalid_argument);
  EXPECT_THROW(sim.step(0.05, uniform(2000)), std::invalid_argument);
  EXPECT_THROW(sim.step(std::nan(""), uniform(2000)), std::invalid_argument);
}

TEST(QuadrotorSim, SameSeedSameFlightDifferentSeedDifferentFlight) {
  const World straight(resolve_world("straight"));
  const QuadrotorParams p;
  auto fly = [&](uint64_t seed) {
    QuadrotorSim sim(p, AeroParams{}, &straight, seed);
    sim.reset(at(Vec3(1.0, 0.0, 0.5), Vec3(0.2, 0, 0)));
    run(&sim, uniform(hover_rotor_speed(p)), 0.3);
    return sim.state().p_world_body;
  };
  const Vec3 a = fly(7), b = fly(7), c = fly(8);
  EXPECT_EQ(a, b);
  EXPECT_GT((a - c).norm(), 1e-6);
}

TEST(QuadrotorSim, ResetRestoresTheSameRandomSequence) {
  const World straight(resolve_world("straight"));
  QuadrotorSim sim(QuadrotorParams{}, AeroParams{}, &straight, 3);
  auto fly = [&] {
    sim.reset(at(Vec3(1.0, 0.0, 0.5), Vec3(0.2, 0, 0)));
    run(&sim, uniform(hover_rotor_speed(sim.params())), 0.2);
    return sim.state().p_world_body;
  };
  const Vec3 first = fly();
  EXPECT_EQ(first, fly());
}

}  // namespace
}  // namespace tunnelfly::sim
