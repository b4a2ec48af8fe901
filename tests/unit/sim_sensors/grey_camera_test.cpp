// The simulated grey camera: LED and ambient lighting, ArUco markers, motion blur, determinism.
#include <gtest/gtest.h>

#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>

#include <cmath>

#include "tests/unit/sim_sensors/sensor_test_util.h"

namespace tunnelfly::sim {
namespace {

using test::body_at;
using test::straight_world;

RgbdCameraConfig fixed_exposure(double exposure_s, int subframes = 1) {
  RgbdCameraConfig c;
  c.grey.auto_exposure = 0;
  c.grey.exposure_initial_s = exposure_s;
  c.grey.blur_subframes = subframes;
  return c;
}

// Per-pixel hits of the frame's own rays, to classify pixels by what they see.
std::vector<RayHit> hits_of(const RgbdCamera& camera, const GreyFrame& f, const CameraPose& truth) {
  const CameraIntrinsics& k = f.intrinsics;
  std::vector<RayHit> hits(size_t(k.width) * k.height);
  camera.scene().cast_pinhole_rows(truth.p_world_cam, truth.R_world_cam, k, 0, k.height, 1e4,
                                   hits.data());
  return hits;
}

struct Mean {
  double sum = 0;
  int n = 0;
  void add(double v) { sum += v, ++n; }
  double value() const { return n ? sum / n : NAN; }
};

TEST(GreyCamera, LedLitWallsAreBrighterNearThanFar) {
  const World& world = straight_world();
  RgbdCamera camera(world, fixed_exposure(0.02), 1);
  const RigidBodyState body = body_at(world.axis_point(2.5));
  const GreyFrame f = camera.render_grey({body}, 0.0);
  const std::vector<RayHit> hits = hits_of(camera, f, camera_pose(body, f.extrinsics));
  Mean near, far;
  for (size_t i = 0; i < hits.size(); ++i) {
    if (!hits[i].hit() || camera.scene().triangles()[hits[i].triangle].surface != 1) continue;
    const int col = int(i % f.intrinsics.width), row = int(i / f.intrinsics.width);
    const double range = hits[i].t * Vec3((col - f.intrinsics.cx) / f.intrinsics.fx,
                                          (row - f.intrinsics.cy) / f.intrinsics.fy, 1)
                                         .norm();
    if (range < 0.6) near.add(f.pixels[i]);
    if (range > 1.5 && range < 2.5) far.add(f.pixels[i]);
  }
  ASSERT_GT(near.n, 1000);
  ASSERT_GT(far.n, 1000);
  EXPECT_GT(near.value(), 4.0 * far.value());
  EXPECT_GT(near.value(), 40.0);

  // Without the LED the tunnel interior (no ambient 2.5 m in) is black apart from read noise.
  RgbdCameraConfig dark = fixed_exposure(0.02);
  dark.grey.led_intensity_cd = 0.0;
  RgbdCamera unlit(world, dark, 1);
  const GreyFrame g = unlit.render_grey({body_at(world.axis_point(2.5))}, 0.0);
  Mean near_unlit;
  for (size_t i = 0; i < hits.size(); ++i) {
    const int col = int(i % f.intrinsics.width), row = int(i / f.intrinsics.width);
    if (hits[i].hit() && hits[i].t * std::hypot((col - f.intrinsics.cx) / f.intrinsics.fx,
                                                (row - f.intrinsics.cy) / f.intrinsics.fy, 1.0) <
                             0.6) {
      near_unlit.add(g.pixels[i]);
    }
  }
  EXPECT_LT(near_unlit.value(), 1.0);
}

TEST(GreyCamera, EntranceShowsAnAbruptLightingChange) {
  const World& world = straight_world();
  RgbdCameraConfig config = fixed_exposure(0.008);
  config.grey.led_intensity_cd = 0.0;  // ambient only: the contrast is the world's, not the LED's
  RgbdCamera camera(world, config, 2);
  const RigidBodyState body = body_at(world.spec().start_position);
  const GreyFrame f = camera.render_grey({body}, 0.0);
  const CameraPose truth = camera_pose(body, f.extrinsics);
  const std::vector<RayHit> hits = hits_of(camera, f, truth);
  Mean face, mouth, deep;
  for (size_t i = 0; i < hits.size(); ++i) {
    if (!hits[i].hit()) continue;
    const int surface = camera.scene().triangles()[hits[i].triangle].surface;
    const int col = int(i % f.intrinsics.width), row = int(i / f.intrinsics.width);
    const Vec3 p =
        truth.p_world_cam +
        double(hits[i].t) * test::pixel_ray_world(f.intrinsics, Quat(truth.R_world_cam), col, row);
    if (surface == 3) face.add(f.pixels[i]);
    if (surface == 1 && p.x() < 0.1) mouth.add(f.pixels[i]);
    if (surface == 1 && p.x() > 1.0 && p.x() < 5.0) deep.add(f.pixels[i]);
  }
  ASSERT_GT(face.n, 10000);
  ASSERT_GT(mouth.n, 100);
  ASSERT_GT(deep.n, 1000);
  EXPECT_GT(face.value(), 50.0);
  EXPECT_GT(mouth.value(), 10.0 * std::max(deep.value(), 0.5));
  EXPECT_LT(deep.value(), 2.0);
}

TEST(GreyCamera, ArucoMarkersAreDetectedAtTheirTrueCorners) {
  const World& world = straight_world();
  ASSERT_TRUE(world.spec().markers.has_value());
  RgbdCamera camera(world, RgbdCameraConfig{}, 4);  // defaults: auto exposure, 3 blur sub-frames
  const RigidBodyState start = body_at(world.spec().start_position, world.spec().start_yaw_rad);
  GreyFrame f;
  for (int i = 0; i < 4; ++i) f = camera.render_grey({start}, i / 30.0);  // let AE settle
  const CameraIntrinsics& k = f.intrinsics;
  cv::Mat image(k.height, k.width, CV_8UC1, f.pixels.data());
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  // Default detector parameters (no sub-pixel refinement: on ~19 px markers cornerSubPix's window
  // reaches the inner bits and pulls corners by ~1 px; the contour corners are within 0.7 px).
  cv::aruco::detectMarkers(image, cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50),
                           corners, ids);
  const std::vector<int>& expected_ids = world.spec().markers->ids;
  ASSERT_EQ(ids.size(), expected_ids.size());
  const auto truth = world.marker_corners();
  const CameraPose pose = camera_pose(start, f.extrinsics);
  const Mat3 R_cam_world = pose.R_world_cam.transpose();
  for (size_t m = 0; m < expected_ids.size(); ++m) {
    const auto found = std::find(ids.begin(), ids.end(), expected_ids[m]);
    ASSERT_NE(found, ids.end()) << "marker id " << expected_ids[m] << " not detected";
    const auto& detected = corners[size_t(found - ids.begin())];
    for (int c = 0; c < 4; ++c) {
      const Vec3 p_cam = R_cam_world * (truth[m][c] - pose.p_world_cam);
      const double u = k.fx * p_cam.x() / p_cam.z() + k.cx;
      const double v = k.fy * p_cam.y() / p_cam.z() + k.cy;
      EXPECT_NEAR(detected[c].x, u, 1.0) << "id " << expected_ids[m] << " corner " << c;
      EXPECT_NEAR(detected[c].y, v, 1.0) << "id " << expected_ids[m] << " corner " << c;
    }
  }
}

// Sum of squared differences between horizontal (dx) and vertical (dy) neighbours.
void gradient_energy(const GreyFrame& f, double* dx, double* dy) {
  *dx = *dy = 0;
  const int w = f.intrinsics.width, h = f.intrinsics.height;
  for (int r = 0; r + 1 < h; ++r) {
    for (int c = 0; c + 1 < w; ++c) {
      const double p = f.pixels[size_t(r) * w + c];
      *dx += std::pow(f.pixels[size_t(r) * w + c + 1] - p, 2);
      *dy += std::pow(f.pixels[size_t(r + 1) * w + c] - p, 2);
    }
  }
}

TEST(GreyCamera, MotionBlurFollowsTheCameraMotion) {
  const World& world = straight_world();
  const RgbdCameraConfig config = fixed_exposure(0.02, 8);
  RgbdCamera still_camera(world, config, 5), moving_camera(world, config, 5);
  RigidBodyState still = body_at(Vec3(-1.5, 0, 0.5));
  RigidBodyState yawing = still;
  yawing.w_body = Vec3(0, 0, 4.0);  // 4 rad/s yaw: ~37 px of horizontal smear over 20 ms
  const GreyFrame sharp = still_camera.render_grey({still}, 0.0);
  const GreyFrame blurred = moving_camera.render_grey({yawing}, 0.0);
  double sharp_dx, sharp_dy, blur_dx, blur_dy;
  gradient_energy(sharp, &sharp_dx, &sharp_dy);
  gradient_energy(blurred, &blur_dx, &blur_dy);
  EXPECT_LT(blur_dx, 0.6 * sharp_dx);
  // Yaw smears along image rows: horizontal gradients lose more than vertical ones.
  EXPECT_LT(blur_dx / sharp_dx, 0.8 * (blur_dy / sharp_dy));

  // Poses given as a list over the exposure give the same blur as the extrapolated state.
  RgbdCamera list_camera(world, config, 5);
  RigidBodyState before = yawing, after = yawing;
  before.t_s = -0.01;
  after.t_s = 0.01;
  before.q_world_body = Quat(Eigen::AngleAxisd(-0.04, Vec3::UnitZ()));
  after.q_world_body = Quat(Eigen::AngleAxisd(0.04, Vec3::UnitZ()));
  const GreyFrame listed = list_camera.render_grey({before, after}, 0.0);
  int differing = 0;
  for (size_t i = 0; i < listed.pixels.size(); ++i) {
    differing += std::abs(int(listed.pixels[i]) - int(blurred.pixels[i])) > 2;
  }
  EXPECT_LT(differing, int(listed.pixels.size() / 100));
}

TEST(GreyCamera, AutoExposureLengthensInTheDarkAndShortensInTheLight) {
  const World& world = straight_world();
  RgbdCamera inside(world, RgbdCameraConfig{}, 6), outside(world, RgbdCameraConfig{}, 6);
  const double initial = inside.next_exposure_s();
  GreyFrame in_frame, out_frame;
  for (int i = 0; i < 6; ++i) {
    in_frame = inside.render_grey({body_at(world.axis_point(3.0))}, i / 30.0);
    out_frame = outside.render_grey({body_at(Vec3(-4.0, 0, 1.5), 0.0)}, i / 30.0);
  }
  EXPECT_GT(inside.next_exposure_s(), 1.5 * initial);
  EXPECT_LE(inside.next_exposure_s(), RgbdCameraConfig{}.grey.exposure_max_s);
  EXPECT_DOUBLE_EQ(in_frame.exposure_s, inside.next_exposure_s());  // settled at the maximum
  EXPECT_LT(outside.next_exposure_s(), initial);
  double mean = 0;
  for (uint8_t p : out_frame.pixels) mean += p;
  EXPECT_NEAR(mean / out_frame.pixels.size(), RgbdCameraConfig{}.grey.ae_target_dn, 15.0);
}

TEST(GreyCamera, SameSeedSameImagesAnyThreadCount) {
  const World& world = straight_world();
  RgbdCameraConfig one, two;
  one.threads = 1;
  two.threads = 3;  // the default is 2: compare 1 with 3 blocks
  RgbdCamera a(world, one, 21), b(world, two, 21), c(world, one, 22);
  RigidBodyState s = body_at(Vec3(-0.8, 0.05, 0.5));
  s.v_world = Vec3(1.5, 0, 0);
  for (int i = 0; i < 3; ++i) {
    const GreyFrame fa = a.render_grey({s}, i / 30.0), fb = b.render_grey({s}, i / 30.0);
    const GreyFrame fc = c.render_grey({s}, i / 30.0);
    EXPECT_EQ(fa.pixels, fb.pixels);
    EXPECT_EQ(fa.exposure_s, fb.exposure_s);
    EXPECT_NE(fa.pixels, fc.pixels);
  }
}

// The middle blur sub-frame shades the depth pass's rays when depth was rendered at the same
// instant: the image must be the one the camera casts for itself.
// The default cameras, and an odd size split over 3 row threads (the depth pass and the grey
// chunks then group rays into Embree's streams differently).
TEST(GreyCamera, ReusingTheDepthRaysChangesNoPixel) {
  const World& world = straight_world();
  RgbdCameraConfig odd;
  odd.threads = 3;
  for (PinholeConfig* image : {&odd.depth.image, &odd.grey.image}) {
    image->width = 161;
    image->height = 121;
  }
  for (const RgbdCameraConfig& config : {RgbdCameraConfig{}, odd}) {
    RgbdCamera with_depth(world, config, 5), alone(world, config, 5);
    RigidBodyState s = body_at(world.axis_point(1.0));
    s.v_world = Vec3(1.0, 0.1, 0);
    s.w_body = Vec3(0, 0, 0.4);
    for (int i = 0; i < 3; ++i) {
      s.t_s = i / 30.0;
      with_depth.render_depth(s, s.t_s);
      const GreyFrame a = with_depth.render_grey({s}, s.t_s);
      const GreyFrame b = alone.render_grey({s}, s.t_s);
      EXPECT_EQ(a.pixels, b.pixels) << config.grey.image.width << " " << i;
      EXPECT_EQ(a.exposure_s, b.exposure_s) << i;
    }
  }
}

}  // namespace
}  // namespace tunnelfly::sim
