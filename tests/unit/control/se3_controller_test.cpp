// Behaviour of the SE(3) controller in isolation: the command it gives for chosen errors and
// references, checked against the closed-form flatness relations.
#include "vehicle/control/se3_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "common/params/param_set.h"

namespace tunnelfly::control {
namespace {

Se3ControllerConfig default_config() {
  ParamSet params;
  Se3ControllerConfig config;
  declare_params(params, config);
  return config;
}

Vec3 body_z(const AttitudeThrustCommand& cmd) { return cmd.q_world_body_des * Vec3::UnitZ(); }
Vec3 body_x(const AttitudeThrustCommand& cmd) { return cmd.q_world_body_des * Vec3::UnitX(); }

// Pitch of the commanded thrust towards +x world [rad] (positive = leaning forward along +x).
double lean_x(const AttitudeThrustCommand& cmd) {
  return std::atan2(body_z(cmd).x(), body_z(cmd).z());
}

TEST(Se3Controller, HoverAtReferenceIsLevelWithWeightThrust) {
  const Se3ControllerConfig config = default_config();
  Se3Controller controller(config);
  RigidBodyState estimate;
  estimate.p_world_body = Vec3(1.0, 2.0, 1.5);
  ReferenceState ref;
  ref.p_world = estimate.p_world_body;

  const AttitudeThrustCommand cmd = controller.compute(estimate, ref, 0.01);

  EXPECT_NEAR(cmd.collective_thrust_N, config.mass_kg * kGravity, 1e-9);
  EXPECT_NEAR(body_z(cmd).z(), 1.0, 1e-12);
  EXPECT_NEAR(cmd.q_world_body_des.angularDistance(Quat::Identity()), 0.0, 1e-9);
  EXPECT_NEAR(cmd.w_body_ff.norm(), 0.0, 1e-12);
  EXPECT_FALSE(controller.diagnostics().tilt_limited);
  EXPECT_FALSE(controller.diagnostics().thrust_limited);
}

TEST(Se3Controller, PositionErrorTiltsTowardsTheReference) {
  Se3Controller controller(default_config());
  RigidBodyState estimate;
  ReferenceState ref;
  ref.p_world = Vec3(0.2, -0.1, 0.0);  // reference ahead (+x) and to the right (-y)

  const Vec3 z_b = body_z(controller.compute(estimate, ref, 0.0));

  EXPECT_GT(z_b.x(), 0.0);
  EXPECT_LT(z_b.y(), 0.0);
  // Direction of the lean matches the error direction, magnitude atan(kp*e/g).
  EXPECT_NEAR(std::atan2(-z_b.y(), z_b.x()), std::atan2(0.1, 0.2), 1e-9);
  const double expected_tilt = std::atan(5.0 * std::hypot(0.2, 0.1) / kGravity);
  EXPECT_NEAR(std::acos(z_b.z()), expected_tilt, 1e-9);
}

TEST(Se3Controller, VerticalErrorChangesThrustOnly) {
  const Se3ControllerConfig config = default_config();
  Se3Controller controller(config);
  RigidBodyState estimate;
  ReferenceState ref;
  ref.p_world = Vec3(0.0, 0.0, 0.1);
  const AttitudeThrustCommand cmd = controller.compute(estimate, ref, 0.0);
  EXPECT_NEAR(cmd.collective_thrust_N, config.mass_kg * (kGravity + config.kp_z * 0.1), 1e-9);
  EXPECT_NEAR(body_z(cmd).z(), 1.0, 1e-12);
}

TEST(Se3Controller, AccelerationReferenceTiltsByAtanOfAOverG) {
  Se3ControllerConfig config = default_config();
  config.drag_x = config.drag_y = config.drag_z = 0.0;
  Se3Controller controller(config);
  for (double a : {0.5, 2.0, 4.0}) {
    RigidBodyState estimate;
    ReferenceState ref;
    ref.a_world = Vec3(0.0, a, 0.0);  // accelerate left: lean left (about -x body)
    const AttitudeThrustCommand cmd = controller.compute(estimate, ref, 0.0);
    EXPECT_NEAR(std::acos(body_z(cmd).z()), std::atan(a / kGravity), 1e-9) << "a=" << a;
    EXPECT_GT(body_z(cmd).y(), 0.0);
  }
}

TEST(Se3Controller, DragFeedForwardTiltsByTheDragAtReferenceVelocity) {
  const Se3ControllerConfig config = default_config();
  Se3Controller controller(config);
  for (double v : {0.5, 1.0, 2.0}) {
    RigidBodyState estimate;
    estimate.v_world = Vec3(v, 0.0, 0.0);
    ReferenceState ref;
    ref.v_world = estimate.v_world;  // no error: tilt comes only from the drag feed-forward
    const AttitudeThrustCommand cmd = controller.compute(estimate, ref, 0.0);
    const double pitch = lean_x(cmd);
    // With d_x = d_y the thrust axis is parallel to g e3 + d v (Faessler 2018): tan = d v / g.
    const double expected = std::atan(config.drag_x * v / kGravity);
    EXPECT_NEAR(pitch, expected, 1e-9) << "v=" << v;
    EXPECT_GT(pitch, 0.0);
    // The drag feed-forward, not feedback, is what tilts: feedback acceleration is zero.
    EXPECT_NEAR(controller.diagnostics().a_cmd_world.norm(), 0.0, 1e-12);
    // Around 0.041 rad per m/s, the paper's open-air slope.
    EXPECT_NEAR(pitch / v, 0.041, 0.002);
  }
}

TEST(Se3Controller, TiltLimitRespectedAndAltitudeKept) {
  Se3ControllerConfig config = default_config();
  config.max_tilt_rad = 0.3;
  Se3Controller controller(config);
  RigidBodyState estimate;
  ReferenceState ref;
  ref.p_world = Vec3(-5.0, 3.0, 0.0);  // huge horizontal error
  const AttitudeThrustCommand cmd = controller.compute(estimate, ref, 0.0);
  EXPECT_NEAR(std::acos(body_z(cmd).z()), 0.3, 1e-9);
  EXPECT_TRUE(controller.diagnostics().tilt_limited);
  // Lean still points towards the error.
  EXPECT_NEAR(std::atan2(body_z(cmd).y(), body_z(cmd).x()), std::atan2(3.0, -5.0), 1e-9);
  // Heading preserved: body x stays in the yaw-0 vertical plane.
  EXPECT_NEAR(body_x(cmd).y(), 0.0, 1e-9);
}

TEST(Se3Controller, TiltLimitedThrustStillCarriesTheWeight) {
  // When the lean is limited the thrust must hold altitude (T cos(tilt) = m g), not follow the
  // horizontal demand that can no longer be met.
  Se3ControllerConfig config = default_config();
  config.max_tilt_rad = 0.4;
  Se3Controller controller(config);
  RigidBodyState estimate;
  ReferenceState ref;
  ref.p_world = Vec3(0.0, 4.0, 0.0);
  AttitudeThrustCommand cmd = controller.compute(estimate, ref, 0.0);
  estimate.q_world_body = cmd.q_world_body_des;  // as if the attitude had been reached
  cmd = controller.compute(estimate, ref, 0.0);
  ASSERT_TRUE(controller.diagnostics().tilt_limited);
  EXPECT_NEAR(cmd.collective_thrust_N * std::cos(0.4), config.mass_kg * kGravity, 1e-9);
}

TEST(Se3Controller, ThrustLimitsRespected) {
  const Se3ControllerConfig config = default_config();
  Se3Controller controller(config);
  RigidBodyState estimate;
  ReferenceState up, down;
  up.p_world = Vec3(0.0, 0.0, 10.0);
  down.p_world = Vec3(0.0, 0.0, -10.0);
  EXPECT_DOUBLE_EQ(controller.compute(estimate, up, 0.0).collective_thrust_N, config.thrust_max_N);
  EXPECT_TRUE(controller.diagnostics().thrust_limited);
  EXPECT_DOUBLE_EQ(controller.compute(estimate, down, 0.0).collective_thrust_N,
                   config.thrust_min_N);
  EXPECT_TRUE(controller.diagnostics().thrust_limited);
}

TEST(Se3Controller, YawReferenceSetsHeadingAndYawRateFeedsForward) {
  Se3Controller controller(default_config());
  RigidBodyState estimate;
  ReferenceState ref;
  ref.yaw_rad = 1.0;
  ref.yaw_rate_rad_s = 0.5;
  const AttitudeThrustCommand cmd = controller.compute(estimate, ref, 0.0);
  const Vec3 x_b = body_x(cmd);
  EXPECT_NEAR(std::atan2(x_b.y(), x_b.x()), 1.0, 1e-9);
  EXPECT_NEAR(cmd.w_body_ff.z(), 0.5, 1e-12);
}

TEST(Se3Controller, JerkFeedsForwardBodyRate) {
  Se3ControllerConfig config = default_config();
  config.drag_x = config.drag_y = 0.0;
  Se3Controller controller(config);
  RigidBodyState estimate;
  ReferenceState ref;
  ref.j_world = Vec3(2.0, 0.0, 0.0);  // forward jerk at hover: pitch (about +y body) at j/g
  const AttitudeThrustCommand cmd = controller.compute(estimate, ref, 0.0);
  EXPECT_NEAR(cmd.w_body_ff.y(), 2.0 / kGravity, 1e-9);
  EXPECT_NEAR(cmd.w_body_ff.x(), 0.0, 1e-12);
}

TEST(Se3Controller, IntegralRemovesConstantOffsetAndIsBounded) {
  Se3ControllerConfig config = default_config();
  config.ki_z = 2.0;
  config.integral_limit_z = 0.5;
  Se3Controller controller(config);
  RigidBodyState estimate;
  ReferenceState ref;
  ref.p_world = Vec3(0.0, 0.0, 0.05);
  for (int i = 0; i < 100; ++i) controller.compute(estimate, ref, 0.01);
  // 1 s of 0.05 m error at ki 2: 0.1 m/s^2 accumulated.
  EXPECT_NEAR(controller.diagnostics().integral_world.z(), 0.1, 1e-9);
  for (int i = 0; i < 10000; ++i) controller.compute(estimate, ref, 0.01);
  EXPECT_NEAR(controller.diagnostics().integral_world.z(), 0.5, 1e-12);
  controller.reset_integral();
  controller.compute(estimate, ref, 0.0);
  EXPECT_NEAR(controller.diagnostics().integral_world.z(), 0.0, 1e-12);
}

TEST(Se3Controller, IntegralFrozenWhileSaturated) {
  Se3ControllerConfig config = default_config();
  config.ki_z = 2.0;
  Se3Controller controller(config);
  RigidBodyState estimate;
  ReferenceState ref;
  ref.p_world = Vec3(0.0, 0.0, 0.05);
  ref.a_world = Vec3(0.0, 0.0, 50.0);  // saturates thrust
  for (int i = 0; i < 100; ++i) controller.compute(estimate, ref, 0.01);
  EXPECT_TRUE(controller.diagnostics().thrust_limited);
  // Only the first tick (before saturation was known) integrates.
  EXPECT_NEAR(controller.diagnostics().integral_world.z(), 2.0 * 0.05 * 0.01, 1e-12);
}

TEST(Se3Controller, IntegralPausesOutsideItsErrorWindow) {
  Se3ControllerConfig config = default_config();
  config.ki_xy = 1.0;
  config.integral_window_m = 0.1;
  Se3Controller controller(config);
  RigidBodyState estimate;
  ReferenceState ref;
  ref.p_world = Vec3(0.5, 0.05, 0.0);  // x outside the window, y inside
  for (int i = 0; i < 10; ++i) controller.compute(estimate, ref, 0.01);
  EXPECT_DOUBLE_EQ(controller.diagnostics().integral_world.x(), 0.0);
  EXPECT_NEAR(controller.diagnostics().integral_world.y(), 1.0 * 0.05 * 0.1, 1e-12);
}

TEST(Se3Controller, BadConfigThrowsNamingTheField) {
  Se3ControllerConfig config = default_config();
  config.thrust_max_N = 5.0;  // below the hover thrust of 1.23 kg
  try {
    Se3Controller controller(config);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("thrust_max_N"), std::string::npos) << e.what();
  }
}

TEST(Se3Controller, ParamsOverrideThroughParamSet) {
  ParamSet params;
  Se3ControllerConfig config;
  declare_params(params, config);
  params.set("control.se3.kp_xy", 7.5);
  EXPECT_DOUBLE_EQ(config.kp_xy, 7.5);
  EXPECT_THROW(params.set("control.se3.max_tilt", 3.0), std::invalid_argument);
}

}  // namespace
}  // namespace tunnelfly::control
