// EntranceLocalizer on synthetic entrance images: accuracy from several poses, outlier frames,
// bad depth, markers out of view, missing / unexpected ids and degenerate layouts.
#include "vehicle/estimation/entrance_localizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <random>
#include <stdexcept>

#include "tests/unit/estimation/synthetic_entrance.h"

namespace tunnelfly::estimation {
namespace {

using testing::angle_deg;
using testing::BodyPose;
using testing::CameraRig;
using testing::EntranceFace;

constexpr double kDepthNoiseM = 0.0025;  // L515-like 1-sigma at 1 m
constexpr double kGreyNoiseDn = 2.0;

// Adds `frames` renders of the same view; depth and grey noise differ per frame.
void add_views(EntranceLocalizer* localizer, const EntranceFace& face, const CameraRig& rig,
               const BodyPose& truth, int frames, uint64_t seed,
               const BodyPose* estimated = nullptr) {
  const BodyPose& pose = estimated ? *estimated : truth;
  for (int i = 0; i < frames; ++i) {
    const GreyFrame grey = testing::render_grey(face, rig, truth, kGreyNoiseDn, seed + 2 * i);
    const DepthFrame depth =
        testing::render_depth(face, rig, truth, kDepthNoiseM, seed + 2 * i + 1);
    localizer->add_frames(grey, depth, pose.p_world_body, pose.q_world_body);
  }
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

struct View {
  double distance_m, right_m, down_m, yaw_rad, pitch_rad;
};

// GIVEN a square face with four markers WHEN seen from one pose for several frames THEN the centre
// is within 2 mm and the normal within 0.1 deg, pointing into the tunnel.
TEST(EntranceLocalizer, CentreAndNormalFromSeveralPoses) {
  const CameraRig rig = testing::default_rig();
  const std::vector<View> views = {{1.5, 0.0, 0.0, 0.0, 0.0},
                                   {1.2, 0.15, -0.1, 0.08, 0.05},
                                   {2.0, -0.25, 0.1, -0.12, -0.04},
                                   {2.5, 0.1, 0.05, 0.05, 0.0},
                                   {3.0, 0.0, -0.05, 0.0, 0.03}};
  for (double face_yaw : {0.0, 0.4}) {
    const EntranceFace face = testing::yawed_face(face_yaw);
    for (const View& v : views) {
      EntranceLocalizer localizer(EntranceLocalizerConfig{});
      const BodyPose pose =
          testing::pose_facing(face, v.distance_m, v.right_m, v.down_m, v.yaw_rad, v.pitch_rad);
      add_views(&localizer, face, rig, pose, 6, 100);
      const EntranceEstimate e = localizer.estimate();
      SCOPED_TRACE("face yaw " + std::to_string(face_yaw) + " distance " +
                   std::to_string(v.distance_m) + ": " + e.status);
      ASSERT_TRUE(e.valid);
      const double center_error = (e.center_world - face.p_world_center).norm();
      const double normal_error = angle_deg(e.normal_world, face.normal_world);
      std::printf("face yaw %.2f d %.1f: centre error %.2f mm, normal error %.3f deg, conf %.2f\n",
                  face_yaw, v.distance_m, 1e3 * center_error, normal_error, e.confidence);
      EXPECT_LT(center_error, 0.002);
      EXPECT_LT(normal_error, 0.1);
      EXPECT_EQ(e.detections, 6);
      ASSERT_EQ(e.markers.size(), 4u);
      for (size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(e.markers[i].id, face.markers[i].id);
        EXPECT_EQ(e.markers[i].detections, 6);
        EXPECT_LT(
            (e.markers[i].p_world - testing::marker_center_world(face, face.markers[i])).norm(),
            0.005);
      }
      EXPECT_GT(e.confidence, 0.5);
    }
  }
}

// GIVEN frames from four different poses in one window THEN they agree and the normal still points
// away from all cameras.
TEST(EntranceLocalizer, FramesFromDifferentPosesCombine) {
  const CameraRig rig = testing::default_rig();
  const EntranceFace face = testing::yawed_face(-0.3);
  EntranceLocalizer localizer(EntranceLocalizerConfig{});
  add_views(&localizer, face, rig, testing::pose_facing(face, 1.4, 0.1, 0.0, 0.05, 0.0), 2, 1);
  add_views(&localizer, face, rig, testing::pose_facing(face, 1.8, -0.2, 0.1, -0.1, 0.03), 2, 11);
  add_views(&localizer, face, rig, testing::pose_facing(face, 2.2, 0.0, -0.1, 0.0, -0.03), 2, 21);
  const EntranceEstimate e = localizer.estimate();
  ASSERT_TRUE(e.valid) << e.status;
  EXPECT_LT((e.center_world - face.p_world_center).norm(), 0.002);
  EXPECT_LT(angle_deg(e.normal_world, face.normal_world), 0.1);
  EXPECT_TRUE(contains(e.status, "ok: 4 markers, 6 frames")) << e.status;
}

// GIVEN six good frames and one whose estimated pose is 0.15 m off THEN that frame is rejected
// per marker and the estimate keeps its accuracy.
TEST(EntranceLocalizer, OutlierFrameWithBadPoseIsRejected) {
  const CameraRig rig = testing::default_rig();
  const EntranceFace face;
  const BodyPose truth = testing::pose_facing(face, 1.6, 0.05, 0.0, 0.02, 0.0);
  BodyPose wrong = truth;
  wrong.p_world_body += Vec3(0.05, 0.12, -0.07);
  EntranceLocalizer localizer(EntranceLocalizerConfig{});
  add_views(&localizer, face, rig, truth, 3, 300);
  add_views(&localizer, face, rig, truth, 1, 400, &wrong);
  add_views(&localizer, face, rig, truth, 3, 500);
  const EntranceEstimate e = localizer.estimate();
  ASSERT_TRUE(e.valid) << e.status;
  EXPECT_EQ(e.detections, 7);
  for (const auto& m : e.markers) EXPECT_EQ(m.detections, 6) << "id " << m.id;
  EXPECT_LT((e.center_world - face.p_world_center).norm(), 0.002);
  EXPECT_LT(angle_deg(e.normal_world, face.normal_world), 0.1);
}

// GIVEN depth that is all NaN, all zero or empty THEN markers are detected but not lifted, nothing
// crashes, and the estimate says why it is invalid.
TEST(EntranceLocalizer, InvalidDepthLiftsNothing) {
  const CameraRig rig = testing::default_rig();
  const EntranceFace face;
  const BodyPose pose = testing::pose_facing(face, 1.5, 0.0, 0.0, 0.0, 0.0);
  const GreyFrame grey = testing::render_grey(face, rig, pose, kGreyNoiseDn, 7);
  DepthFrame nan_depth = testing::render_depth(face, rig, pose, 0.0, 8);
  std::fill(nan_depth.depth_m.begin(), nan_depth.depth_m.end(),
            std::numeric_limits<float>::quiet_NaN());
  DepthFrame zero_depth = nan_depth;
  std::fill(zero_depth.depth_m.begin(), zero_depth.depth_m.end(), 0.0f);
  DepthFrame empty_depth = nan_depth;
  empty_depth.depth_m.clear();
  EntranceLocalizer localizer(EntranceLocalizerConfig{});
  for (const DepthFrame* depth : {&nan_depth, &zero_depth, &empty_depth}) {
    localizer.add_frames(grey, *depth, pose.p_world_body, pose.q_world_body);
    ASSERT_EQ(localizer.last_frame().markers.size(), 4u);
    for (const auto& m : localizer.last_frame().markers) {
      EXPECT_FALSE(m.lifted);
      EXPECT_EQ(m.depth_points, 0);
      EXPECT_TRUE(contains(m.reason, "0 depth points")) << m.reason;
    }
  }
  const EntranceEstimate e = localizer.estimate();
  EXPECT_FALSE(e.valid);
  EXPECT_TRUE(e.markers.empty());
  EXPECT_TRUE(contains(e.status, "id 0: 0 of 5 detections (3 not lifted: 0 depth points < 12)"))
      << e.status;
}

// GIVEN garbage depth over one marker (a multipath patch) THEN that marker is not lifted.
TEST(EntranceLocalizer, GarbageDepthOverAMarkerIsRejected) {
  const CameraRig rig = testing::default_rig();
  const EntranceFace face;
  const BodyPose pose = testing::pose_facing(face, 1.5, 0.0, 0.0, 0.0, 0.0);
  const GreyFrame grey = testing::render_grey(face, rig, pose, kGreyNoiseDn, 7);
  DepthFrame depth = testing::render_depth(face, rig, pose, kDepthNoiseM, 8);
  const Eigen::Vector2d c = testing::project(rig.depth_k, rig.depth_ext, pose,
                                             testing::marker_center_world(face, face.markers[2]));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> garbage(0.5f, 5.0f);
  for (int v = static_cast<int>(c.y()) - 20; v <= static_cast<int>(c.y()) + 20; ++v) {
    for (int u = static_cast<int>(c.x()) - 20; u <= static_cast<int>(c.x()) + 20; ++u) {
      depth.depth_m[static_cast<size_t>(v) * depth.intrinsics.width + u] = garbage(rng);
    }
  }
  EntranceLocalizer localizer(EntranceLocalizerConfig{});
  localizer.add_frames(grey, depth, pose.p_world_body, pose.q_world_body);
  int lifted = 0;
  for (const auto& m : localizer.last_frame().markers) {
    if (m.id == face.markers[2].id) {
      EXPECT_FALSE(m.lifted);
      EXPECT_FALSE(m.reason.empty());
    } else {
      EXPECT_TRUE(m.lifted) << "id " << m.id << ": " << m.reason;
      lifted += m.lifted ? 1 : 0;
    }
  }
  EXPECT_EQ(lifted, 3);
}

// GIVEN a view in which the right-hand markers are cut by the image edge THEN they are neither
// lifted nor counted, and the status names them.
TEST(EntranceLocalizer, MarkersHalfOutOfViewAreNotLifted) {
  const CameraRig rig = testing::default_rig();
  const EntranceFace face;
  // The image's right edge at 1 m spans tan(35 deg) = 0.70 m: shift the view so it cuts u = 0.4.
  BodyPose pose = testing::pose_facing(face, 1.0, -0.30, 0.0, 0.0, 0.0);
  const Eigen::Vector2d tr = testing::project(rig.grey_k, rig.grey_ext, pose,
                                              testing::marker_center_world(face, face.markers[1]));
  pose.p_world_body += face.right_world * ((tr.x() - (rig.grey_k.width - 1)) / rig.grey_k.fx);
  EntranceLocalizer localizer(EntranceLocalizerConfig{});
  add_views(&localizer, face, rig, pose, 5, 40);
  for (const auto& m : localizer.last_frame().markers) {
    const bool cut = m.id == 1 || m.id == 2;
    EXPECT_EQ(m.lifted, !cut) << "id " << m.id << ": " << m.reason;
  }
  const EntranceEstimate e = localizer.estimate();
  EXPECT_FALSE(e.valid);
  EXPECT_EQ(e.markers.size(), 2u);
  EXPECT_TRUE(contains(e.status, "id 1")) << e.status;
  EXPECT_TRUE(contains(e.status, "id 2")) << e.status;
  EXPECT_FALSE(contains(e.status, "id 0")) << e.status;
}

// GIVEN only three of the four markers on the face THEN invalid, naming the missing id.
TEST(EntranceLocalizer, ThreeMarkersNameTheMissingId) {
  const CameraRig rig = testing::default_rig();
  EntranceFace face;
  face.markers.erase(face.markers.begin() + 2);
  EntranceLocalizer localizer(EntranceLocalizerConfig{});
  add_views(&localizer, face, rig, testing::pose_facing(face, 1.5, 0.0, 0.0, 0.0, 0.0), 5, 50);
  const EntranceEstimate e = localizer.estimate();
  EXPECT_FALSE(e.valid);
  EXPECT_EQ(e.status, "3 of 4 markers: id 2 missing");
  EXPECT_EQ(e.markers.size(), 3u);
  EXPECT_EQ(e.confidence, 0.0);
}

// GIVEN a marker id the world does not have THEN the status names it and the expected set.
TEST(EntranceLocalizer, UnexpectedIdIsNamed) {
  const CameraRig rig = testing::default_rig();
  EntranceFace face;
  face.markers[2].id = 7;
  EntranceLocalizer localizer(EntranceLocalizerConfig{});
  add_views(&localizer, face, rig, testing::pose_facing(face, 1.5, 0.0, 0.0, 0.0, 0.0), 5, 60);
  const EntranceEstimate e = localizer.estimate();
  EXPECT_FALSE(e.valid);
  EXPECT_TRUE(contains(e.status, "3 of 4 markers: id 2 missing")) << e.status;
  EXPECT_TRUE(contains(e.status, "id 7 not expected (expected 0,1,2,3")) << e.status;
}

// GIVEN all four expected markers and a fifth, unexpected one on the face (a stray decode in wall
// texture does the same) THEN the entrance is the four markers' and the fifth is only named.
TEST(EntranceLocalizer, AnUnexpectedIdBesideTheFourDoesNotBlockTheEstimate) {
  const CameraRig rig = testing::default_rig();
  EntranceFace face;
  face.markers.push_back({17, 0.0, -0.55});
  EntranceLocalizer localizer(EntranceLocalizerConfig{});
  add_views(&localizer, face, rig, testing::pose_facing(face, 1.5, 0.0, 0.0, 0.0, 0.0), 5, 61);
  const EntranceEstimate e = localizer.estimate();
  ASSERT_TRUE(e.valid) << e.status;
  EXPECT_TRUE(contains(e.status, "ignored id 17 not expected")) << e.status;
  EXPECT_LT((e.center_world - face.p_world_center).norm(), 0.002);
}

// GIVEN the mission's expected ids differ from the defaults THEN those ids are the ones required.
TEST(EntranceLocalizer, ExpectedIdsComeFromTheConfig) {
  const CameraRig rig = testing::default_rig();
  EntranceFace face;
  const int ids[4] = {10, 11, 12, 13};
  for (int i = 0; i < 4; ++i) face.markers[i].id = ids[i];
  EntranceLocalizerConfig config;
  config.expected_ids = {10, 11, 12, 13};
  EntranceLocalizer localizer(config);
  add_views(&localizer, face, rig, testing::pose_facing(face, 1.5, 0.0, 0.0, 0.0, 0.0), 5, 70);
  const EntranceEstimate e = localizer.estimate();
  ASSERT_TRUE(e.valid) << e.status;
  EXPECT_LT((e.center_world - face.p_world_center).norm(), 0.002);
}

// GIVEN four markers in a row THEN the plane has no normal: invalid, ill-conditioned.
TEST(EntranceLocalizer, CollinearMarkersAreIllConditioned) {
  const CameraRig rig = testing::default_rig();
  EntranceFace face;
  face.markers = {{0, -0.45, -0.42}, {1, -0.15, -0.42}, {2, 0.15, -0.42}, {3, 0.45, -0.42}};
  EntranceLocalizer localizer(EntranceLocalizerConfig{});
  add_views(&localizer, face, rig, testing::pose_facing(face, 1.5, 0.0, 0.0, 0.0, 0.0), 5, 80);
  const EntranceEstimate e = localizer.estimate();
  EXPECT_FALSE(e.valid);
  EXPECT_TRUE(contains(e.status, "plane ill-conditioned (")) << e.status;
  EXPECT_TRUE(contains(e.status, " < 0.05)")) << e.status;
  EXPECT_EQ(e.markers.size(), 4u);
}

// GIVEN fewer frames than min_detections THEN invalid with the count per marker.
TEST(EntranceLocalizer, TooFewDetectionsAreReported) {
  const CameraRig rig = testing::default_rig();
  const EntranceFace face;
  EntranceLocalizer localizer(EntranceLocalizerConfig{});
  add_views(&localizer, face, rig, testing::pose_facing(face, 1.5, 0.0, 0.0, 0.0, 0.0), 2, 90);
  const EntranceEstimate e = localizer.estimate();
  EXPECT_FALSE(e.valid);
  EXPECT_TRUE(contains(e.status, "id 0: 2 of 5 detections")) << e.status;
  EXPECT_TRUE(contains(e.status, "id 3: 2 of 5 detections")) << e.status;
}

// Frames in which the four markers are lifted exactly but shifted together by a pose error that
// follows x_k = rho x_(k-1) + sqrt(1 - rho^2) sigma w_k (rho = 0: white; near 1: a VIO's slowly
// varying error).
std::deque<FrameDetections> shifted_frames(int n, double rho, double sigma_m, uint64_t seed) {
  const EntranceFace face;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> w(0.0, 1.0);
  std::deque<FrameDetections> frames;
  Vec3 error = Vec3::Zero();
  for (int k = 0; k < n; ++k) {
    error = rho * error + std::sqrt(1.0 - rho * rho) * sigma_m * Vec3(w(rng), w(rng), w(rng));
    FrameDetections f;
    f.t_s = k / 30.0;
    f.p_world_cam = face.p_world_center - 1.5 * face.normal_world + error;
    for (const auto& fm : face.markers) {
      FrameMarker m;
      m.id = fm.id;
      m.expected = m.lifted = true;
      m.p_world_center = testing::marker_center_world(face, fm) + error;
      const auto corners = testing::marker_corners_world(face, fm);
      for (int c = 0; c < 4; ++c) m.p_world_corners[c] = corners[c] + error;
      f.markers.push_back(m);
    }
    frames.push_back(f);
  }
  return frames;
}

// GIVEN the same per-frame spread WHEN the pose error is white THEN 60 frames average it down and
// the estimate is confident; WHEN it is correlated over 0.5 s THEN 60 frames are a few independent
// looks: a standard error several times larger, and more frames make it smaller (the confidence
// is on the estimate, not on single frames).
TEST(EntranceLocalizer, ConfidenceFollowsTheStandardErrorOfTheEstimate) {
  const EntranceLocalizerConfig config;
  const double rho = std::exp(-1.0 / 15.0);  // 0.5 s correlation at 30 Hz
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const EntranceEstimate white = estimate_entrance(shifted_frames(60, 0.0, 0.01, seed), config);
    const EntranceEstimate short_window =
        estimate_entrance(shifted_frames(60, rho, 0.01, seed), config);
    const EntranceEstimate long_window =
        estimate_entrance(shifted_frames(600, rho, 0.01, seed), config);
    ASSERT_TRUE(white.valid && short_window.valid && long_window.valid) << white.status;
    EXPECT_GT(white.confidence, 0.85) << "seed " << seed;
    EXPECT_GT(short_window.standard_error_m, 2.0 * white.standard_error_m) << "seed " << seed;
    EXPECT_LT(long_window.standard_error_m, short_window.standard_error_m) << "seed " << seed;
    EXPECT_GT(long_window.confidence, short_window.confidence) << "seed " << seed;
  }
}

// GIVEN more frames than max_frames THEN only the newest are kept; reset() empties the window.
TEST(EntranceLocalizer, WindowKeepsTheNewestFrames) {
  const CameraRig rig = testing::default_rig();
  const EntranceFace face;
  EntranceLocalizerConfig config;
  config.max_frames = 5;
  EntranceLocalizer localizer(config);
  const BodyPose truth = testing::pose_facing(face, 1.5, 0.0, 0.0, 0.0, 0.0);
  BodyPose wrong = truth;
  wrong.p_world_body.y() += 0.3;
  add_views(&localizer, face, rig, truth, 3, 110, &wrong);  // pushed out by the next five
  add_views(&localizer, face, rig, truth, 5, 120);
  EXPECT_EQ(localizer.frames(), 5);
  const EntranceEstimate e = localizer.estimate();
  ASSERT_TRUE(e.valid) << e.status;
  EXPECT_LT((e.center_world - face.p_world_center).norm(), 0.002);
  localizer.reset();
  EXPECT_EQ(localizer.frames(), 0);
  EXPECT_FALSE(localizer.estimate().valid);
}

// The marker view for the ground station: ids, pixel corners near the true projections, 3-D
// centres near the truth.
TEST(EntranceLocalizer, LastFrameCarriesPixelsAndCentres) {
  const CameraRig rig = testing::default_rig();
  const EntranceFace face;
  const BodyPose pose = testing::pose_facing(face, 1.5, 0.05, 0.0, 0.03, 0.02);
  EntranceLocalizer localizer(EntranceLocalizerConfig{});
  add_views(&localizer, face, rig, pose, 1, 130);
  const FrameDetections& frame = localizer.last_frame();
  ASSERT_EQ(frame.markers.size(), 4u);
  for (const auto& m : frame.markers) {
    const auto truth = std::find_if(face.markers.begin(), face.markers.end(),
                                    [&](const auto& fm) { return fm.id == m.id; });
    ASSERT_NE(truth, face.markers.end());
    const std::vector<Vec3> corners = testing::marker_corners_world(face, *truth);
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector2d px = testing::project(rig.grey_k, rig.grey_ext, pose, corners[c]);
      EXPECT_LT((m.corners_px[c] - px).norm(), 0.5) << "id " << m.id << " corner " << c;
      EXPECT_LT((m.p_world_corners[c] - corners[c]).norm(), 0.005);
    }
    EXPECT_TRUE(m.lifted);
    EXPECT_LT((m.p_world_center - testing::marker_center_world(face, *truth)).norm(), 0.003);
  }
}

// Bad buffers are bad input: the error names the buffer and the expected size.
TEST(EntranceLocalizer, MismatchedBuffersThrow) {
  const CameraRig rig = testing::default_rig();
  const EntranceFace face;
  const BodyPose pose = testing::pose_facing(face, 1.5, 0.0, 0.0, 0.0, 0.0);
  GreyFrame grey = testing::render_grey(face, rig, pose, 0.0, 1);
  DepthFrame depth = testing::render_depth(face, rig, pose, 0.0, 2);
  EntranceLocalizer localizer(EntranceLocalizerConfig{});
  DepthFrame short_depth = depth;
  short_depth.depth_m.resize(100);
  try {
    localizer.add_frames(grey, short_depth, pose.p_world_body, pose.q_world_body);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "DepthFrame.depth_m has 100 values")) << e.what();
  }
  grey.pixels.resize(10);
  EXPECT_THROW(localizer.add_frames(grey, depth, pose.p_world_body, pose.q_world_body),
               std::invalid_argument);
}

}  // namespace
}  // namespace tunnelfly::estimation
