#include "vehicle/sim/physics/quadrotor_params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace tunnelfly::sim {
namespace {

TEST(QuadrotorParams, HoverNeedsFortyToFiftyPercentOfMaxThrust) {
  const QuadrotorParams p;
  const double weight = p.mass_kg * kGravity;
  const double thrust_to_weight = kNumRotors * max_rotor_thrust(p) / weight;
  EXPECT_GE(thrust_to_weight, 2.2);
  EXPECT_LE(thrust_to_weight, 2.5);
  const double w_hover = hover_rotor_speed(p);
  EXPECT_NEAR(kNumRotors * p.thrust_coefficient * w_hover * w_hover, weight, 1e-9);
  const double hover_fraction = weight / (kNumRotors * max_rotor_thrust(p));
  EXPECT_GT(hover_fraction, 0.40);
  EXPECT_LT(hover_fraction, 0.50);
}

TEST(QuadrotorParams, RotorsSitOnTheDiagonalsWithFortyCentimetreTipToTip) {
  const QuadrotorParams p;
  const Vec3 front_left = rotor_position_body(p, 0);
  const Vec3 rear_right = rotor_position_body(p, 2);
  EXPECT_GT(front_left.x(), 0.0);
  EXPECT_GT(front_left.y(), 0.0);
  EXPECT_LT(rotor_position_body(p, 1).y(), 0.0);  // front-right
  EXPECT_LT(rotor_position_body(p, 3).x(), 0.0);  // rear-left
  EXPECT_NEAR(front_left.head<2>().norm(), 0.1365, 1e-12);
  const double tip_to_tip = (front_left - rear_right).head<2>().norm() + 2.0 * p.rotor_radius_m;
  EXPECT_NEAR(tip_to_tip, 0.40, 1e-9);
}

TEST(QuadrotorParams, AllocationMatrixHasTheExpectedSigns) {
  const QuadrotorParams p;
  const Eigen::Matrix4d a = allocation_matrix(p);
  const Eigen::Vector4d equal = Eigen::Vector4d::Constant(1.0e6);
  const Eigen::Vector4d wrench = a * equal;
  EXPECT_NEAR(wrench[1], 0.0, 1e-12);
  EXPECT_NEAR(wrench[2], 0.0, 1e-12);
  EXPECT_NEAR(wrench[3], 0.0, 1e-12);
  // Left rotors (0, 3) up: positive roll torque (left side rises). Front rotors (0, 1) up: nose
  // up, i.e. negative torque about body y (left). CCW rotors (1, 3) up: body yaws clockwise.
  EXPECT_GT((a * Eigen::Vector4d(1, 0, 0, 1))[1], 0.0);
  EXPECT_LT((a * Eigen::Vector4d(1, 1, 0, 0))[2], 0.0);
  EXPECT_LT((a * Eigen::Vector4d(0, 1, 0, 1))[3], 0.0);
  EXPECT_GT(std::abs(a.determinant()), 0.0);
}

TEST(QuadrotorParams, DeclareParamsSetsDefaultsAndRejectsOutOfRange) {
  ParamSet set;
  QuadrotorParams p;  // its member initialisers are the defaults
  declare_params(set, p);
  EXPECT_DOUBLE_EQ(p.mass_kg, 1.23);
  EXPECT_DOUBLE_EQ(p.drag_x_per_s, 0.402);
  for (const ParamSpec& spec : set.specs()) {
    EXPECT_FALSE(spec.unit.empty()) << spec.key;
    EXPECT_GT(spec.description.size(), 20u) << spec.key;
  }
  EXPECT_THROW(set.set("physics.mass", 50.0), std::invalid_argument);
  set.set("physics.motor_tau_up", 0.02);
  EXPECT_DOUBLE_EQ(p.motor_tau_up_s, 0.02);
}

TEST(QuadrotorParams, ValidateNamesTheOffendingKeys) {
  QuadrotorParams p;
  p.motor_speed_max_rad_s = 1000.0;  // below hover speed
  try {
    validate(p);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("motor_speed_max"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tunnelfly::sim
