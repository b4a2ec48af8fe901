#pragma once
// Synthetic entrance scenes for the estimation tests and benchmarks (no simulator): a flat face
// with a square opening and ArUco markers, rendered as a pinhole grey image (cv::aruco::drawMarker
// warped by the plane's homography, 2x supersampled) and an analytic z-depth image from a depth
// camera at its own mount and resolution.
#include <cstdint>
#include <utility>
#include <vector>

#include "common/math/types.h"
#include "common/types/sensor.h"

namespace tunnelfly::estimation::testing {

struct FaceMarker {
  int id = 0;
  double u_m = 0.0, v_m = 0.0;  // centre on the face: u right, v down as seen from in front [m]
};

struct EntranceFace {
  Vec3 p_world_center = Vec3(0.0, 0.0, 1.0);  // centre of the opening
  Vec3 normal_world = Vec3::UnitX();          // into the tunnel
  Vec3 right_world = -Vec3::UnitY();          // face u axis as seen from in front
  double opening_half_m = 0.30;
  double face_half_m = 0.75;
  double marker_side_m = 0.10;
  double interior_depth_m = 5.0;  // depth seen through the opening, behind the face
  std::vector<FaceMarker> markers = {
      {0, -0.4, -0.4}, {1, 0.4, -0.4}, {2, 0.4, 0.4}, {3, -0.4, 0.4}};

  Vec3 down_world() const { return normal_world.cross(right_world); }
  Vec3 point(double u_m, double v_m) const {
    return p_world_center + u_m * right_world + v_m * down_world();
  }
};

// The face turned about world z by yaw_rad (normal and right axis), centre kept.
EntranceFace yawed_face(double yaw_rad);

struct CameraRig {
  CameraIntrinsics grey_k, depth_k;
  CameraExtrinsics grey_ext, depth_ext;
};
// 640x480 grey and 320x240 depth, 70 x 55 deg, at different mounts, the depth camera turned 1 deg.
CameraRig default_rig();

struct BodyPose {
  Vec3 p_world_body = Vec3::Zero();
  Quat q_world_body = Quat::Identity();
};
// Body `distance_m` in front of the face centre, offset along the face's right/down axes, looking
// at the face with extra yaw and pitch (pitch positive nose down) [rad].
BodyPose pose_facing(const EntranceFace& face, double distance_m, double right_m, double down_m,
                     double yaw_rad, double pitch_rad);

GreyFrame render_grey(const EntranceFace& face, const CameraRig& rig, const BodyPose& body,
                      double noise_sigma_dn, uint64_t seed);
DepthFrame render_depth(const EntranceFace& face, const CameraRig& rig, const BodyPose& body,
                        double noise_sigma_m, uint64_t seed);

// True marker centres and corners (ArUco order) in world.
Vec3 marker_center_world(const EntranceFace& face, const FaceMarker& m);
std::vector<Vec3> marker_corners_world(const EntranceFace& face, const FaceMarker& m);

// Pinhole projection of a world point into a camera [px]; z <= 0 gives NaN.
Eigen::Vector2d project(const CameraIntrinsics& k, const CameraExtrinsics& ext,
                        const BodyPose& body, const Vec3& p_world);

double angle_deg(const Vec3& a, const Vec3& b);

}  // namespace tunnelfly::estimation::testing
