// GIVEN the simulated vehicle hovering at the start of the straight tunnel world (rotor drag,
// ground and wall effects, the IMU's noise and drifting biases) WHEN the static initialiser
// averages 1 s of its IMU samples THEN roll and pitch, the gyro bias and the accelerometer bias
// along gravity match the simulator's truth: hovering is still enough to initialise a VIO.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "vehicle/app/simulated_vehicle.h"
#include "vehicle/app/vehicle_config.h"
#include "vehicle/control/se3_controller.h"
#include "vehicle/control/trajectory_server.h"
#include "vehicle/estimation/static_initializer.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::app {
namespace {

double yaw_of(const Quat& q) {
  const Mat3 R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

void hover_and_initialise(uint64_t seed) {
  SCOPED_TRACE("seed " + std::to_string(seed));
  const sim::World world(sim::resolve_world("straight"));
  VehicleConfig config;
  ParamSet params;
  declare_all_params(params, config);
  SimulatedVehicle vehicle(world, config, seed);
  control::Se3Controller controller(config.onboard.se3);
  control::TrajectoryServer server(config.onboard.trajectory);
  server.hold(world.spec().start_position, world.spec().start_yaw_rad);
  const int64_t ticks_per_control =
      onboard::ticks_per_period(vehicle.tick_s(), config.onboard.control_rate_hz, "control");
  estimation::StaticInitializer init;
  for (int64_t k = 0; vehicle.now_s() < 3.0; ++k) {
    if (k % ticks_per_control == 0) {
      const RigidBodyState& x = vehicle.true_state();
      vehicle.flight_controller().send(
          controller.compute(x, server.reference(x.t_s), ticks_per_control * vehicle.tick_s()));
    }
    vehicle.advance();
    // The first second settles the hover from the spawn; the window then holds the last 1 s.
    for (const ImuSample& s : vehicle.take_imu()) {
      if (s.t_s > 1.0) init.add(s);
    }
  }
  const estimation::StaticInitResult r = init.result(world.spec().start_yaw_rad);
  ASSERT_TRUE(r.ready) << r.why_not;
  const Quat truth = vehicle.true_state().q_world_body;
  const sim::ImuModel& imu = vehicle.imu_model();
  // Tilt: the horizontal accelerometer bias reads as |b_h| / g (~2 mrad at its 0.02 m/s^2 std),
  // plus the hover's own sway over the window.
  const Vec3 up_body = truth.conjugate() * Vec3::UnitZ();
  const Vec3 b_h = imu.accel_bias() - imu.accel_bias().dot(up_body) * up_body;
  const Vec3 up_est = r.q_world_body.conjugate() * Vec3::UnitZ();
  EXPECT_LT(std::acos(std::clamp(up_est.dot(up_body), -1.0, 1.0)), b_h.norm() / 9.81 + 0.002);
  EXPECT_NEAR(yaw_of(r.q_world_body), world.spec().start_yaw_rad, 1e-6);
  EXPECT_LT((r.gyro_bias - imu.gyro_bias()).norm(), 1e-3) << "hover rates average out";
  EXPECT_NEAR(r.accel_bias.dot(up_body), imu.accel_bias().dot(up_body), 0.01);
}

TEST(StaticInitHover, AHoveringVehicleInitialisesGravityAndBiases) {
  for (uint64_t seed = 1; seed <= 5; ++seed) hover_and_initialise(seed);
}

}  // namespace
}  // namespace tunnelfly::app
