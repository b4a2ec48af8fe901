#pragma once
// Eigen aliases used across tunnelfly. Frames live in variable names (p_world_body, R_world_body):
// world is ENU-style with x along the tunnel's start and z up; body is x forward, y left, z up.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tunnelfly {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

constexpr double kGravity = 9.80665;  // [m/s^2] standard gravity, acting along -z_world

}  // namespace tunnelfly
