// GIVEN tracked features on a 640x480 grey image and a registered 320x240 depth image of the same
// field of view (off-centre principal points, fx != fy, a depth that differs at every pixel so the
// pixel read can be told) WHEN make_visual_frame turns them into a VisualFrame THEN the normalised
// coordinates follow the grey intrinsics, the depth is the one at the corresponding depth pixel,
// a pixel on a depth edge or without a return gives no depth, and unregistered cameras or a depth
// buffer of the wrong size are refused.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "vehicle/estimation/visual_frame.h"

namespace tunnelfly::estimation {
namespace {

CameraExtrinsics forward_camera() {
  CameraExtrinsics e;
  e.p_body_cam = Vec3(0.1, 0.0, 0.0);
  e.R_body_cam << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return e;
}

GreyFrame grey_frame() {
  GreyFrame g;
  g.t_s = 12.345;
  g.intrinsics = {640, 480, 380.0, 390.0, 310.0, 250.0};
  g.extrinsics = forward_camera();
  g.pixels.assign(640 * 480, 128);
  return g;
}

// Half the grey image's resolution, the same field of view and optical centre.
double smooth_depth(int u, int v) { return 1.0 + 0.001 * u + 0.0013 * v; }

DepthFrame depth_frame() {
  DepthFrame d;
  d.t_s = 12.345;
  d.intrinsics = {320, 240, 190.0, 195.0, 155.0, 125.0};
  d.extrinsics = forward_camera();
  d.depth_m.resize(320 * 240);
  for (int v = 0; v < 240; ++v) {
    for (int u = 0; u < 320; ++u) d.depth_m[v * 320 + u] = static_cast<float>(smooth_depth(u, v));
  }
  return d;
}

float& at(DepthFrame& d, int u, int v) { return d.depth_m[v * d.intrinsics.width + u]; }

// A grey pixel that maps to depth pixel (u_d, v_d) plus (0.3, -0.3) of a pixel (clear of rounding).
TrackedFeature feature_at_depth_pixel(int64_t id, int u_d, int v_d) {
  TrackedFeature f;
  f.id = id;
  f.u_px = 310.0 + 2.0 * (u_d - 155 + 0.3);
  f.v_px = 250.0 + 2.0 * (v_d - 125 - 0.3);
  f.track_length = 3;
  return f;
}

TEST(MakeVisualFrame, NormalisedCoordinatesComeFromTheGreyIntrinsics) {
  std::vector<TrackedFeature> features(2);
  features[0] = {4, 500.0, 100.0, 7};
  features[1] = {9, 20.5, 470.25, 1};
  const VisualFrame f = make_visual_frame(features, 1, grey_frame(), depth_frame());
  EXPECT_EQ(f.t_s, 12.345);
  EXPECT_EQ(f.focal_px, 380.0);
  EXPECT_EQ(f.tracked, 1);
  EXPECT_TRUE(f.extrinsics.R_body_cam.isApprox(forward_camera().R_body_cam));
  EXPECT_TRUE(f.extrinsics.p_body_cam.isApprox(forward_camera().p_body_cam));
  ASSERT_EQ(f.features.size(), 2u);
  EXPECT_EQ(f.features[0].id, 4);
  EXPECT_EQ(f.features[0].track_length, 7);
  EXPECT_NEAR(f.features[0].x_norm, (500.0 - 310.0) / 380.0, 1e-12);
  EXPECT_NEAR(f.features[0].y_norm, (100.0 - 250.0) / 390.0, 1e-12);
  EXPECT_EQ(f.features[1].id, 9);
  EXPECT_EQ(f.features[1].track_length, 1);
  EXPECT_NEAR(f.features[1].x_norm, (20.5 - 310.0) / 380.0, 1e-12);
  EXPECT_NEAR(f.features[1].y_norm, (470.25 - 250.0) / 390.0, 1e-12);
}

TEST(MakeVisualFrame, DepthIsSampledAtTheCorrespondingPixelOfTheDepthImage) {
  const std::vector<std::array<int, 2>> pixels = {{155, 125}, {40, 30}, {300, 220}, {200, 60}};
  std::vector<TrackedFeature> features;
  for (size_t k = 0; k < pixels.size(); ++k) {
    features.push_back(feature_at_depth_pixel(static_cast<int64_t>(k), pixels[k][0], pixels[k][1]));
  }
  const VisualFrame f = make_visual_frame(features, 0, grey_frame(), depth_frame());
  ASSERT_EQ(f.features.size(), pixels.size());
  for (size_t k = 0; k < pixels.size(); ++k) {
    const int u = pixels[k][0], v = pixels[k][1];
    // Neighbouring pixels differ by 3e-4 m or more: the right one is told apart.
    EXPECT_NEAR(f.features[k].depth_m, smooth_depth(u, v), 1e-6) << "pixel " << u << ", " << v;
  }
}

TEST(MakeVisualFrame, APixelOnADepthEdgeOrWithoutAReturnHasNoDepth) {
  DepthFrame d = depth_frame();
  // A step to a wall twice as far from column 250 on; a hole at (100, 100); NaN at (60, 180).
  for (int v = 0; v < 240; ++v) {
    for (int u = 250; u < 320; ++u) at(d, u, v) *= 2.0f;
  }
  at(d, 100, 100) = 0.0f;
  at(d, 60, 180) = std::numeric_limits<float>::quiet_NaN();
  // Around (150, 50) one neighbour 2 % farther (not an edge); around (150, 150) one 4 % farther.
  at(d, 151, 51) = at(d, 150, 50) * 1.02f;
  at(d, 149, 151) = at(d, 150, 150) * 1.04f;
  const std::vector<TrackedFeature> features = {
      feature_at_depth_pixel(0, 248, 120),  // two columns clear of the step
      feature_at_depth_pixel(1, 249, 120),  // beside it
      feature_at_depth_pixel(2, 250, 120),  // on its far side, beside it
      feature_at_depth_pixel(3, 252, 120),  // clear, on the far wall
      feature_at_depth_pixel(4, 100, 100),  // no return
      feature_at_depth_pixel(5, 60, 180),   // NaN
      feature_at_depth_pixel(6, 150, 50),   // 2 % neighbour
      feature_at_depth_pixel(7, 150, 150),  // 4 % neighbour
  };
  const VisualFrame f = make_visual_frame(features, 0, grey_frame(), d);
  ASSERT_EQ(f.features.size(), features.size());
  EXPECT_NEAR(f.features[0].depth_m, smooth_depth(248, 120), 1e-6);
  EXPECT_EQ(f.features[1].depth_m, 0.0);
  EXPECT_EQ(f.features[2].depth_m, 0.0);
  EXPECT_NEAR(f.features[3].depth_m, 2.0 * smooth_depth(252, 120), 2e-6);
  EXPECT_EQ(f.features[4].depth_m, 0.0);
  EXPECT_EQ(f.features[5].depth_m, 0.0);
  EXPECT_NEAR(f.features[6].depth_m, smooth_depth(150, 50), 1e-6);
  EXPECT_EQ(f.features[7].depth_m, 0.0);
  // The normalised coordinates stay whatever the depth.
  for (size_t k = 0; k < features.size(); ++k) {
    EXPECT_NEAR(f.features[k].x_norm, (features[k].u_px - 310.0) / 380.0, 1e-12);
  }
}

TEST(MakeVisualFrame, UnregisteredCamerasOrAWrongDepthBufferAreRefused) {
  const std::vector<TrackedFeature> features = {feature_at_depth_pixel(0, 155, 125)};
  const GreyFrame grey = grey_frame();
  EXPECT_NO_THROW(make_visual_frame(features, 0, grey, depth_frame()));

  DepthFrame shifted = depth_frame();
  shifted.extrinsics.p_body_cam += Vec3(0.0, 0.015, 0.0);  // the L515's depth-to-colour baseline
  EXPECT_THROW(make_visual_frame(features, 0, grey, shifted), std::invalid_argument);

  DepthFrame turned = depth_frame();
  turned.extrinsics.R_body_cam =
      Eigen::AngleAxisd(0.01, Vec3::UnitZ()).toRotationMatrix() * turned.extrinsics.R_body_cam;
  EXPECT_THROW(make_visual_frame(features, 0, grey, turned), std::invalid_argument);

  DepthFrame nearly = depth_frame();  // well within the documented 1 mm / 1 mrad
  nearly.extrinsics.p_body_cam += Vec3(3e-4, 0.0, 0.0);
  EXPECT_NO_THROW(make_visual_frame(features, 0, grey, nearly));

  DepthFrame short_buffer = depth_frame();
  short_buffer.depth_m.pop_back();
  EXPECT_THROW(make_visual_frame(features, 0, grey, short_buffer), std::invalid_argument);

  DepthFrame wrong_size = depth_frame();
  wrong_size.intrinsics.width = 640;  // the buffer is still 320x240
  wrong_size.intrinsics.height = 480;
  EXPECT_THROW(make_visual_frame(features, 0, grey, wrong_size), std::invalid_argument);
}

}  // namespace
}  // namespace tunnelfly::estimation
