// The simulated L515 depth camera against the `straight` world's exact geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "tests/unit/sim_sensors/sensor_test_util.h"

namespace tunnelfly::sim {
namespace {

using test::body_at;
using test::pixel_ray_world;
using test::straight_world;

struct Stats {
  int n = 0;
  double mean = 0.0, stddev = 0.0;
};

// Depth errors over pixels whose ray meets the entrance face's front plane (x = 0) on the plate,
// away from the opening and the plate edges, where the true z-depth is known analytically.
Stats face_plane_errors(const DepthFrame& f, const CameraPose& truth, double expected_z,
                        double* max_abs_over_sigma, double sigma) {
  Stats s;
  double sum = 0, sum2 = 0;
  *max_abs_over_sigma = 0;
  const CameraIntrinsics& k = f.intrinsics;
  for (int row = 0; row < k.height; ++row) {
    for (int col = 0; col < k.width; ++col) {
      const Vec3 d = pixel_ray_world(k, Quat(truth.R_world_cam), col, row);
      if (d.x() <= 0) continue;
      const Vec3 p = truth.p_world_cam + (-truth.p_world_cam.x() / d.x()) * d;
      const bool on_plate = std::abs(p.y()) < 0.9 && p.z() > 0.05 && p.z() < 1.2;
      const bool in_opening = std::abs(p.y()) < 0.33 && std::abs(p.z() - 0.5) < 0.33;
      if (!on_plate || in_opening) continue;
      const float z = f.depth_m[size_t(row) * k.width + col];
      EXPECT_GT(z, 0.0f) << "face pixel " << col << "," << row << " invalid";
      const double err = z - expected_z;
      sum += err;
      sum2 += err * err;
      *max_abs_over_sigma = std::max(*max_abs_over_sigma, std::abs(err) / sigma);
      ++s.n;
    }
  }
  s.mean = sum / s.n;
  s.stddev = std::sqrt(sum2 / s.n - s.mean * s.mean);
  return s;
}

TEST(DepthCamera, EntranceFaceDepthMatchesThePlaneWithinTheStatedNoise) {
  const World& world = straight_world();
  RgbdCameraConfig config;
  RgbdCamera camera(world, config, 7);
  const RigidBodyState start = body_at(world.spec().start_position);  // 2.5 m before the face
  const DepthFrame f = camera.render_depth(start, 1.25);
  const CameraPose truth = camera_pose(start, f.extrinsics);
  EXPECT_DOUBLE_EQ(f.t_s, 1.25);
  EXPECT_EQ(f.intrinsics.width, 320);
  ASSERT_EQ(f.depth_m.size(), 320u * 240u);
  EXPECT_TRUE(truth.p_world_cam.isApprox(start.p_world_body + Vec3(0.10, 0, 0)));
  const double z = -truth.p_world_cam.x();  // 2.4 m, fronto-parallel: z-depth is constant
  ASSERT_NEAR(z, 2.4, 1e-12);
  // Off-axis pixels see the plane at range z*|d| > z; sigma varies by < 5 % over the plate.
  const double sigma =
      config.depth.noise_sigma_1m_m * std::pow(z, config.depth.noise_range_exponent);
  double worst = 0;
  const Stats s = face_plane_errors(f, truth, z, &worst, sigma);
  ASSERT_GT(s.n, 5000);
  EXPECT_LT(std::abs(s.mean), 4.0 * sigma / std::sqrt(s.n) + 1e-4);  // unbiased (float rounding)
  EXPECT_NEAR(s.stddev, sigma, 0.12 * sigma);
  EXPECT_LT(worst, 5.5);
}

TEST(DepthCamera, NoiseGrowsWithRangeAsSpecified) {
  const World& world = straight_world();
  RgbdCameraConfig config;
  RgbdCamera camera(world, config, 11);
  double worst = 0;
  const auto sd_at = [&](double body_x) {
    const RigidBodyState body = body_at(Vec3(body_x, 0, 0.5));
    const DepthFrame f = camera.render_depth(body, 0.0);
    const CameraPose truth = camera_pose(body, f.extrinsics);
    const double z = -truth.p_world_cam.x();
    return face_plane_errors(f, truth, z, &worst, 1.0).stddev;
  };
  const double near_sd = sd_at(-1.1), far_sd = sd_at(-6.1);  // face at 1.0 m and 6.0 m
  EXPECT_NEAR(near_sd, 0.0025, 0.0004);
  EXPECT_NEAR(far_sd / near_sd, std::pow(6.0, 0.8), 0.15 * std::pow(6.0, 0.8));
}

TEST(DepthCamera, ReturnsCloserThanMinimumRangeAreInvalid) {
  const World& world = straight_world();
  RgbdCamera camera(world, RgbdCameraConfig{}, 3);
  // Camera 0.20 m in front of the plate, beside the opening.
  const RigidBodyState body = body_at(Vec3(-0.30, 0.65, 0.5));
  const DepthFrame f = camera.render_depth(body, 0.0);
  const CameraPose truth = camera_pose(body, f.extrinsics);
  const CameraIntrinsics& k = f.intrinsics;
  int invalid_near = 0, checked = 0;
  for (int row = 0; row < k.height; ++row) {
    for (int col = 0; col < k.width; ++col) {
      const Vec3 d = pixel_ray_world(k, Quat(truth.R_world_cam), col, row);
      const double range_to_plane = 0.20 / d.x() * d.norm();
      const float z = f.depth_m[size_t(row) * k.width + col];
      if (z > 0.0f) {
        EXPECT_GE(z * d.norm(), 0.25 - 0.01) << "valid pixel closer than the minimum range";
      }
      if (range_to_plane < 0.24) {
        ++checked;
        invalid_near += (z == 0.0f);
      }
    }
  }
  ASSERT_GT(checked, 1000);
  EXPECT_EQ(invalid_near, checked);
  // 0.30 m away the same view is valid.
  const DepthFrame g = camera.render_depth(body_at(Vec3(-0.40, 0.65, 0.5)), 0.0);
  EXPECT_NEAR(g.depth_m[size_t(120) * k.width + 160], 0.30, 0.01);
}

TEST(DepthCamera, TunnelWallsAppearAtTheirTrueDistances) {
  const World& world = straight_world();
  RgbdCameraConfig config;
  config.depth.noise_sigma_1m_m = 0.0;  // compare geometry exactly
  RgbdCamera camera(world, config, 5);
  const RigidBodyState body = body_at(world.axis_point(1.0));
  const DepthFrame f = camera.render_depth(body, 0.0);
  const CameraPose truth = camera_pose(body, f.extrinsics);
  const CameraIntrinsics& k = f.intrinsics;
  // Looking along the axis the centre sees out of the exit, 4.9 m ahead, into the open: no return.
  EXPECT_EQ(f.depth_m[size_t(120) * k.width + 160], 0.0f);
  int compared = 0;
  for (int row = 0; row < k.height; row += 7) {
    for (int col = 0; col < k.width; col += 7) {
      const Vec3 d = pixel_ray_world(k, Quat(truth.R_world_cam), col, row);
      const double traced = test::sphere_trace(world, truth.p_world_cam, d.normalized(), 9.0);
      if (traced < 0.0 || traced > 4.5) continue;  // only the tunnel's own walls
      const float z = f.depth_m[size_t(row) * k.width + col];
      ASSERT_GT(z, 0.0f) << col << "," << row;
      EXPECT_NEAR(z * d.norm(), traced, 1e-3) << col << "," << row;
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000);
  // The left wall is 0.3 m from the axis: a pixel looking ~30 deg left on the axis row (optical
  // x = (col - cx) / fx < 0) meets it at z-depth 0.3 fx / (cx - col).
  const int col30 = int(std::lround(k.cx - k.fx * std::tan(M_PI / 6)));
  ASSERT_GE(col30, 0);
  const float z30 = f.depth_m[size_t(120) * k.width + col30];
  EXPECT_NEAR(z30, 0.3 * k.fx / (k.cx - col30), 1e-3);
}

TEST(DepthCamera, InconsistentConfigIsRejectedAtConstruction) {
  RgbdCameraConfig config;
  config.grey.exposure_min_s = 0.05;
  config.grey.exposure_max_s = 0.01;
  EXPECT_THROW(RgbdCamera(straight_world(), config, 1), std::invalid_argument);
}

TEST(DepthCamera, SameSeedSameFramesAnyThreadCount) {
  const World& world = straight_world();
  RgbdCameraConfig one, two;
  one.threads = 1;
  two.threads = 3;  // the default is 2: compare 1 with 3 blocks
  RgbdCamera a(world, one, 99), b(world, two, 99), c(world, one, 100);
  const RigidBodyState s = body_at(world.axis_point(0.5));
  for (int i = 0; i < 2; ++i) {
    const DepthFrame fa = a.render_depth(s, i), fb = b.render_depth(s, i),
                     fc = c.render_depth(s, i);
    EXPECT_EQ(fa.depth_m, fb.depth_m);
    EXPECT_NE(fa.depth_m, fc.depth_m);
  }
}

}  // namespace
}  // namespace tunnelfly::sim
