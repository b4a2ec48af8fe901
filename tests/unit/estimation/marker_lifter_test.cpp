// Lifting a marker quad to 3-D with depth registered from another camera.
#include "vehicle/estimation/marker_lifter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/unit/estimation/synthetic_entrance.h"

namespace tunnelfly::estimation {
namespace {

using testing::BodyPose;

struct Scene {
  testing::CameraRig rig = testing::default_rig();
  testing::EntranceFace face = testing::yawed_face(0.25);
  BodyPose pose = testing::pose_facing(face, 1.4, 0.1, -0.05, -0.1, 0.04);
  const testing::FaceMarker& marker() const { return face.markers[1]; }

  // The marker's corners projected exactly into the grey image (no detector in the loop).
  std::array<Pixel, 4> true_corners_px() const {
    const std::vector<Vec3> corners = testing::marker_corners_world(face, marker());
    std::array<Pixel, 4> px;
    for (int c = 0; c < 4; ++c)
      px[c] = testing::project(rig.grey_k, rig.grey_ext, pose, corners[c]);
    return px;
  }
  // World point -> grey camera frame.
  Vec3 in_grey(const Vec3& p_world) const {
    const Mat3 R_world_cam = pose.q_world_body.toRotationMatrix() * rig.grey_ext.R_body_cam;
    const Vec3 p_world_cam = pose.q_world_body * rig.grey_ext.p_body_cam + pose.p_world_body;
    return R_world_cam.transpose() * (p_world - p_world_cam);
  }
};

// GIVEN noise-free depth from a camera at another mount THEN corners and centre come out exact.
TEST(MarkerLifter, ExactOnAFlatFace) {
  const Scene s;
  const MarkerLiftConfig config;
  const DepthFrame depth = testing::render_depth(s.face, s.rig, s.pose, 0.0, 1);
  const RegisteredDepth registered = register_depth(depth, s.rig.grey_k, s.rig.grey_ext, config);
  const MarkerLift lift = lift_marker(s.true_corners_px(), registered, s.rig.grey_k, config);
  ASSERT_TRUE(lift.ok) << lift.reason;
  EXPECT_GT(lift.depth_points, 100);
  EXPECT_LT(lift.plane_rms_m, 1e-5);
  const std::vector<Vec3> corners = testing::marker_corners_world(s.face, s.marker());
  for (int c = 0; c < 4; ++c) {
    EXPECT_LT((lift.p_grey_corners[c] - s.in_grey(corners[c])).norm(), 1e-4) << "corner " << c;
  }
  EXPECT_LT(
      (lift.p_grey_center - s.in_grey(testing::marker_center_world(s.face, s.marker()))).norm(),
      1e-4);
}

// GIVEN a hole (NaN) over most of the marker THEN the plane from the rest still gives the corners.
TEST(MarkerLifter, BridgesHolesInTheDepth) {
  const Scene s;
  MarkerLiftConfig config;
  DepthFrame depth = testing::render_depth(s.face, s.rig, s.pose, 0.0, 1);
  const Eigen::Vector2d c = testing::project(s.rig.depth_k, s.rig.depth_ext, s.pose,
                                             testing::marker_center_world(s.face, s.marker()));
  for (int v = static_cast<int>(c.y()) - 12; v <= static_cast<int>(c.y()) + 12; ++v) {
    for (int u = static_cast<int>(c.x()) - 12; u <= static_cast<int>(c.x()) + 6; ++u) {
      depth.depth_m[static_cast<size_t>(v) * depth.intrinsics.width + u] =
          std::numeric_limits<float>::quiet_NaN();
    }
  }
  const RegisteredDepth registered = register_depth(depth, s.rig.grey_k, s.rig.grey_ext, config);
  const MarkerLift lift = lift_marker(s.true_corners_px(), registered, s.rig.grey_k, config);
  ASSERT_TRUE(lift.ok) << lift.reason;
  EXPECT_GE(lift.depth_points, config.min_depth_points);
  EXPECT_LT(lift.depth_points, 100);
  const std::vector<Vec3> corners = testing::marker_corners_world(s.face, s.marker());
  for (int k = 0; k < 4; ++k)
    EXPECT_LT((lift.p_grey_corners[k] - s.in_grey(corners[k])).norm(), 1e-4);
}

// GIVEN depth points seen through the opening inside a grown quad THEN they are gated out.
TEST(MarkerLifter, IgnoresDepthBehindTheFace) {
  const Scene s;
  MarkerLiftConfig config;
  config.quad_margin_px = 20.0;  // reaches past the quiet zone into the opening
  const DepthFrame depth = testing::render_depth(s.face, s.rig, s.pose, 0.0, 1);
  const RegisteredDepth registered = register_depth(depth, s.rig.grey_k, s.rig.grey_ext, config);
  const MarkerLift lift = lift_marker(s.true_corners_px(), registered, s.rig.grey_k, config);
  ASSERT_TRUE(lift.ok) << lift.reason;
  const std::vector<Vec3> corners = testing::marker_corners_world(s.face, s.marker());
  for (int k = 0; k < 4; ++k)
    EXPECT_LT((lift.p_grey_corners[k] - s.in_grey(corners[k])).norm(), 1e-4);
}

TEST(MarkerLifter, CornerAtTheImageBorderIsNotLifted) {
  const Scene s;
  const MarkerLiftConfig config;
  const DepthFrame depth = testing::render_depth(s.face, s.rig, s.pose, 0.0, 1);
  const RegisteredDepth registered = register_depth(depth, s.rig.grey_k, s.rig.grey_ext, config);
  std::array<Pixel, 4> corners = s.true_corners_px();
  corners[1].x() = s.rig.grey_k.width - 1.5;  // within border_margin of the right edge
  const MarkerLift lift = lift_marker(corners, registered, s.rig.grey_k, config);
  EXPECT_FALSE(lift.ok);
  EXPECT_EQ(lift.reason, "at image border");
}

TEST(MarkerLifter, NoDepthMeansNoPoint) {
  const Scene s;
  const MarkerLiftConfig config;
  DepthFrame depth = testing::render_depth(s.face, s.rig, s.pose, 0.0, 1);
  depth.depth_m.clear();
  const RegisteredDepth registered = register_depth(depth, s.rig.grey_k, s.rig.grey_ext, config);
  EXPECT_TRUE(registered.p_grey.empty());
  const MarkerLift lift = lift_marker(s.true_corners_px(), registered, s.rig.grey_k, config);
  EXPECT_FALSE(lift.ok);
  EXPECT_EQ(lift.reason, "0 depth points < 12");
}

// Out-of-range depth (below the L515 minimum) is dropped in registration.
TEST(MarkerLifter, RegistrationDropsOutOfRangeDepth) {
  const Scene s;
  MarkerLiftConfig config;
  DepthFrame depth = testing::render_depth(s.face, s.rig, s.pose, 0.0, 1);
  const size_t valid = register_depth(depth, s.rig.grey_k, s.rig.grey_ext, config).p_grey.size();
  depth.depth_m[0] = 0.1f;
  depth.depth_m[1] = 50.0f;
  depth.depth_m[2] = -1.0f;
  const size_t after = register_depth(depth, s.rig.grey_k, s.rig.grey_ext, config).p_grey.size();
  EXPECT_GT(valid, 1000u);
  EXPECT_LE(after, valid);
  EXPECT_GE(after + 3, valid);
  for (const Vec3& p : register_depth(depth, s.rig.grey_k, s.rig.grey_ext, config).p_grey) {
    EXPECT_TRUE(p.allFinite());
  }
}

// The image of a square's centre is where its diagonals cross, not the mean of the corners.
TEST(MarkerLifter, QuadCenterIsTheProjectiveCentre) {
  const Scene s;
  const std::array<Pixel, 4> corners = s.true_corners_px();
  const Pixel truth = testing::project(s.rig.grey_k, s.rig.grey_ext, s.pose,
                                       testing::marker_center_world(s.face, s.marker()));
  EXPECT_LT((quad_center(corners) - truth).norm(), 1e-9);
  const Pixel mean = 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
  EXPECT_GT((mean - truth).norm(), 1e-3);
}

}  // namespace
}  // namespace tunnelfly::estimation
