// Mixer: exact inversion inside the rotor range, and the saturation priorities outside it
// (roll/pitch torque first, then collective, yaw last).
#include "vehicle/sim/flight_controller/mixer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vehicle/sim/flight_controller/sim_flight_controller.h"

namespace tunnelfly::sim {
namespace {

QuadrotorParams airframe() {
  ParamSet params;
  QuadrotorParams p;
  declare_params(params, p);
  return p;
}

Mixer make_mixer() { return Mixer(mixer_geometry(airframe())); }

void expect_wrench(const Mixer& mixer, const MixerResult& r, double thrust, const Vec3& torque,
                   double tol) {
  double thrust_out = 0.0;
  Vec3 torque_out;
  mixer.wrench_from_speeds(r.w_rad_s, &thrust_out, &torque_out);
  EXPECT_NEAR(thrust_out, thrust, tol);
  EXPECT_NEAR((torque_out - torque).norm(), 0.0, tol) << torque_out.transpose();
}

TEST(Mixer, ForwardMapMatchesPhysicsAllocationMatrix) {
  const QuadrotorParams p = airframe();
  const Mixer mixer(mixer_geometry(p));
  const std::array<double, 4> w = {1500.0, 1900.0, 1700.0, 2100.0};
  Eigen::Vector4d w2;
  for (int i = 0; i < 4; ++i) w2[i] = w[i] * w[i];
  const Eigen::Vector4d expected = allocation_matrix(p) * w2;
  double thrust = 0.0;
  Vec3 torque;
  mixer.wrench_from_speeds(w, &thrust, &torque);
  EXPECT_NEAR(thrust, expected[0], 1e-9);
  EXPECT_NEAR((torque - expected.tail<3>()).norm(), 0.0, 1e-12);
}

TEST(Mixer, RecoversRequestedWrenchWhenNotSaturated) {
  const Mixer mixer = make_mixer();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> thrust_dist(8.0, 18.0), torque_dist(-0.15, 0.15),
      yaw_dist(-0.02, 0.02);
  for (int k = 0; k < 200; ++k) {
    const double thrust = thrust_dist(rng);
    const Vec3 torque(torque_dist(rng), torque_dist(rng), yaw_dist(rng));
    const MixerResult r = mixer.mix(thrust, torque);
    ASSERT_FALSE(r.saturated) << "T=" << thrust << " tau=" << torque.transpose();
    expect_wrench(mixer, r, thrust, torque, 1e-9);
    EXPECT_NEAR(r.collective_thrust_N, thrust, 1e-9);
  }
}

TEST(Mixer, HighCollectiveGivesWayToRollPitchTorque) {
  const Mixer mixer = make_mixer();
  const double full = 4.0 * mixer.rotor_thrust_max_N();
  const Vec3 torque(0.3, -0.2, 0.0);
  const MixerResult r = mixer.mix(full, torque);
  EXPECT_TRUE(r.saturated);
  EXPECT_FALSE(r.roll_pitch_scaled);
  EXPECT_NEAR((r.torque_body_Nm - torque).norm(), 0.0, 1e-9);  // attitude torque kept exactly
  EXPECT_LT(r.collective_thrust_N, full);                      // collective gave way
  for (double w : r.w_rad_s) EXPECT_LE(w, mixer.geometry().w_max_rad_s + 1e-9);
}

TEST(Mixer, YawGivesWayBeforeRollPitchAndCollective) {
  const Mixer mixer = make_mixer();
  const double hover = 12.06;
  const Vec3 torque(0.2, 0.1, 5.0);  // absurd yaw demand
  const MixerResult r = mixer.mix(hover, torque);
  EXPECT_TRUE(r.saturated);
  EXPECT_NEAR(r.torque_body_Nm.x(), 0.2, 1e-9);
  EXPECT_NEAR(r.torque_body_Nm.y(), 0.1, 1e-9);
  EXPECT_NEAR(r.collective_thrust_N, hover, 1e-9);
  EXPECT_GT(r.torque_body_Nm.z(), 0.0);  // as much yaw as fits, in the requested sense
  EXPECT_LT(r.torque_body_Nm.z(), 5.0);
  const MixerResult r_less = mixer.mix(hover, Vec3(0.2, 0.1, 0.5 * r.torque_body_Nm.z()));
  EXPECT_FALSE(r_less.saturated);
}

TEST(Mixer, ImpossibleRollPitchScaledKeepingItsDirection) {
  const Mixer mixer = make_mixer();
  const Vec3 torque(3.0, 4.0, 0.0);  // beyond what the rotor range can produce
  const MixerResult r = mixer.mix(12.0, torque);
  EXPECT_TRUE(r.roll_pitch_scaled);
  const Vec3 rp(r.torque_body_Nm.x(), r.torque_body_Nm.y(), 0.0);
  EXPECT_NEAR(rp.normalized().dot(torque.normalized()), 1.0, 1e-9);
  EXPECT_LT(rp.norm(), torque.norm());
  EXPECT_GT(rp.norm(), 0.5);  // nearly the whole range used
  for (double w : r.w_rad_s) {
    EXPECT_GE(w, mixer.geometry().w_min_rad_s - 1e-9);
    EXPECT_LE(w, mixer.geometry().w_max_rad_s + 1e-9);
  }
}

TEST(Mixer, BadGeometryThrowsNamingTheField) {
  MixerGeometry g = mixer_geometry(airframe());
  g.k_f = 0.0;
  try {
    Mixer mixer(g);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("k_f"), std::string::npos);
  }
}

SimFlightControllerConfig fc_config() {
  ParamSet params;
  SimFlightControllerConfig config;
  declare_params(params, config);
  return config;
}

TEST(SimFlightController, IdlesUntilCommanded) {
  const QuadrotorParams p = airframe();
  SimFlightController fc(fc_config(), p);
  const MotorCommand m = fc.update(RigidBodyState{}, 0.001);
  for (double w : m.w_rad_s) EXPECT_DOUBLE_EQ(w, p.motor_speed_min_rad_s);
}

TEST(SimFlightController, LevelCommandAtRestGivesEqualHoverSpeeds) {
  const QuadrotorParams p = airframe();
  SimFlightController fc(fc_config(), p);
  AttitudeThrustCommand cmd;
  cmd.collective_thrust_N = p.mass_kg * kGravity;
  fc.send(cmd);
  const MotorCommand m = fc.update(RigidBodyState{}, 0.001);
  for (double w : m.w_rad_s) EXPECT_NEAR(w, hover_rotor_speed(p), 1e-6);
}

TEST(SimFlightController, AttitudeErrorTorquesTowardsTheDesiredAttitude) {
  const QuadrotorParams p = airframe();
  SimFlightController fc(fc_config(), p);
  AttitudeThrustCommand cmd;
  cmd.collective_thrust_N = 12.0;
  cmd.q_world_body_des = Quat(Eigen::AngleAxisd(0.2, Vec3::UnitY()));  // pitch forward
  fc.send(cmd);
  fc.update(RigidBodyState{}, 0.002);
  EXPECT_GT(fc.w_body_des().y(), 0.0);
  EXPECT_NEAR(fc.w_body_des().x(), 0.0, 1e-12);
  EXPECT_GT(fc.last_mix().torque_body_Nm.y(), 0.0);
  EXPECT_NEAR(fc.last_mix().collective_thrust_N, 12.0, 1e-9);
}

TEST(SimFlightController, LargeYawErrorDoesNotSwingTheThrustAxis) {
  // Desired: tilt 0.3 rad about world x plus a 170 degree yaw. The roll/pitch rates must turn body
  // z straight towards the desired z (axis z x z_des), whatever the yaw error.
  const QuadrotorParams p = airframe();
  SimFlightController fc(fc_config(), p);
  AttitudeThrustCommand cmd;
  cmd.collective_thrust_N = 12.0;
  cmd.q_world_body_des =
      Quat(Eigen::AngleAxisd(0.3, Vec3::UnitX())) * Quat(Eigen::AngleAxisd(2.967, Vec3::UnitZ()));
  fc.send(cmd);
  fc.update(RigidBodyState{}, 0.002);
  const Vec3 z_des = cmd.q_world_body_des * Vec3::UnitZ();
  const Vec3 axis = Vec3::UnitZ().cross(z_des);  // body = world here
  const Vec3 w = fc.w_body_des();
  const double cos_angle = (w.x() * axis.x() + w.y() * axis.y()) /
                           (std::hypot(w.x(), w.y()) * std::hypot(axis.x(), axis.y()));
  EXPECT_NEAR(cos_angle, 1.0, 1e-6);
  EXPECT_NEAR(std::hypot(w.x(), w.y()), fc_config().att_gain_rp * 2.0 * std::sin(0.15), 1e-6);
  EXPECT_GT(w.z(), 0.0);  // yaw turns the short way (+170 deg)
}

TEST(SimFlightController, RunsAtItsOwnRateAndHoldsBetweenTicks) {
  const QuadrotorParams p = airframe();
  SimFlightControllerConfig config = fc_config();
  config.rate_hz = 250.0;  // 4 ms period, called every 1 ms
  SimFlightController fc(config, p);
  AttitudeThrustCommand cmd;
  cmd.collective_thrust_N = 12.0;
  fc.send(cmd);
  const MotorCommand first = fc.update(RigidBodyState{}, 0.001);
  cmd.collective_thrust_N = 16.0;
  fc.send(cmd);
  int changes = 0;
  MotorCommand previous = first;
  for (int i = 0; i < 12; ++i) {
    const MotorCommand m = fc.update(RigidBodyState{}, 0.001);
    if (m.w_rad_s != previous.w_rad_s) ++changes;
    previous = m;
  }
  EXPECT_EQ(changes, 1);  // thrust changed once at the next tick; same command thereafter
  EXPECT_GT(previous.w_rad_s[0], first.w_rad_s[0]);
}

}  // namespace
}  // namespace tunnelfly::sim
