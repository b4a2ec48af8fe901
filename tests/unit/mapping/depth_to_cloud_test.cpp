#include "vehicle/mapping/depth_to_cloud.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tests/unit/mapping/synthetic_depth.h"
#include "vehicle/mapping/cloud_filter.h"

namespace tunnelfly::mapping {
namespace {

using testing::depth_intrinsics_320x240;
using testing::forward_camera;
using testing::PlanePatch;
using testing::render_depth;
using testing::yaw_pitch;

DepthToCloudConfig stride(int s) {
  DepthToCloudConfig c;
  c.pixel_stride = s;
  return c;
}

TEST(DepthToCloud, PlaneLiftsToPointsOnThatPlane) {
  // GIVEN a tilted plane in front of a yawed, pitched camera, rendered analytically
  const Vec3 normal = Vec3(1.0, 0.3, -0.2).normalized();
  const Vec3 p_world_body(0.5, -0.2, 1.0);
  const Quat q_world_body = yaw_pitch(0.3, 0.1);
  const double offset = normal.dot(p_world_body) + 2.0;  // ~2 m ahead
  const DepthFrame frame = render_depth({PlanePatch{normal, offset}}, depth_intrinsics_320x240(),
                                        forward_camera(), p_world_body, q_world_body);
  // WHEN lifted with every pixel
  const WorldCloud cloud = depth_to_world_cloud(frame, p_world_body, q_world_body, stride(1));
  // THEN every pixel gives a point, each on the plane (float depth: ~1e-6 relative)
  EXPECT_EQ(cloud.points_world.size(), 320u * 240u);
  double worst = 0.0;
  for (const Vec3& p : cloud.points_world)
    worst = std::max(worst, std::abs(normal.dot(p) - offset));
  EXPECT_LT(worst, 1e-5);
  EXPECT_TRUE(cloud.p_world_sensor.isApprox(p_world_body + q_world_body * Vec3(0.1, 0.0, 0.02)));
}

TEST(DepthToCloud, CentrePixelLiesOnTheOpticalAxis) {
  const Vec3 p_world_body(1.0, 2.0, 0.5);
  const Quat q_world_body = yaw_pitch(M_PI / 2);  // body x along world y
  DepthFrame one;
  one.intrinsics = depth_intrinsics_320x240();
  one.extrinsics = forward_camera(Vec3::Zero());
  one.depth_m.assign(320 * 240, 0.0f);
  // Principal point on a pixel centre, so that pixel's ray is the optical axis.
  one.intrinsics.cx = 160;
  one.intrinsics.cy = 120;
  one.depth_m[120 * 320 + 160] = 3.0f;
  const WorldCloud cloud = depth_to_world_cloud(one, p_world_body, q_world_body, stride(1));
  ASSERT_EQ(cloud.points_world.size(), 1u);
  EXPECT_TRUE(cloud.points_world[0].isApprox(Vec3(1.0, 5.0, 0.5), 1e-9));
}

TEST(DepthToCloud, InvalidPixelsAreSkipped) {
  DepthFrame frame;
  frame.intrinsics = depth_intrinsics_320x240();
  frame.extrinsics = forward_camera();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float values[] = {nan, 0.0f, -1.0f, 0.1f, 12.0f, inf};
  frame.depth_m.resize(320 * 240);
  for (std::size_t i = 0; i < frame.depth_m.size(); ++i) frame.depth_m[i] = values[i % 6];
  EXPECT_TRUE(
      depth_to_world_cloud(frame, Vec3::Zero(), Quat::Identity(), stride(1)).points_world.empty());
  frame.depth_m[7] = 1.0f;  // one valid pixel among them
  EXPECT_EQ(
      depth_to_world_cloud(frame, Vec3::Zero(), Quat::Identity(), stride(1)).points_world.size(),
      1u);
}

TEST(DepthToCloud, EmptyFrameGivesNoPoints) {
  DepthFrame frame;  // 0 x 0
  EXPECT_TRUE(
      depth_to_world_cloud(frame, Vec3::Zero(), Quat::Identity(), stride(2)).points_world.empty());
}

TEST(DepthToCloud, StrideSamplesEveryNthPixel) {
  const DepthFrame frame =
      render_depth({PlanePatch{Vec3::UnitX(), 2.0}}, depth_intrinsics_320x240(), forward_camera(),
                   Vec3::Zero(), Quat::Identity());
  EXPECT_EQ(
      depth_to_world_cloud(frame, Vec3::Zero(), Quat::Identity(), stride(2)).points_world.size(),
      160u * 120u);
  EXPECT_EQ(
      depth_to_world_cloud(frame, Vec3::Zero(), Quat::Identity(), stride(3)).points_world.size(),
      107u * 80u);
}

TEST(DepthToCloud, MismatchedBufferThrowsNamingSizes) {
  DepthFrame frame;
  frame.intrinsics = depth_intrinsics_320x240();
  frame.depth_m.resize(100);
  try {
    depth_to_world_cloud(frame, Vec3::Zero(), Quat::Identity(), stride(1));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("100"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("320*240"), std::string::npos) << e.what();
  }
}

TEST(CloudFilter, VoxelGridKeepsAboutOnePointPerVoxel) {
  CloudFilterConfig config;
  config.outlier_filter = static_cast<int>(OutlierFilter::kNone);
  std::vector<Vec3> points;
  // 0.5 m x 0.5 m patch sampled every 5 mm on the plane x = 2.02 (inside one voxel layer)
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) points.emplace_back(2.02, 0.005 * i, 0.005 * j);
  const std::vector<Vec3> out = CloudFilter(config).filter(points);
  // ~10 x 10 voxels (PCL bins relative to the cloud's min corner: up to 11 x 11)
  EXPECT_GE(out.size(), 100u);
  EXPECT_LE(out.size(), 121u);
}

TEST(CloudFilter, OutlierFiltersDropAnIsolatedPoint) {
  std::vector<Vec3> points;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) points.emplace_back(2.0, 0.01 * i, 0.01 * j);
  points.emplace_back(4.0, 1.0, 1.0);  // flying pixel 2 m behind the wall
  for (int kind : {1, 2, 3}) {
    CloudFilterConfig config;
    config.outlier_filter = kind;
    const std::vector<Vec3> out = CloudFilter(config).filter(points);
    EXPECT_FALSE(out.empty());
    for (const Vec3& p : out) EXPECT_LT(p.x(), 2.1) << "filter " << kind << " kept the outlier";
  }
}

// The cell-index radius filter must make exactly PCL RadiusOutlierRemoval's decisions: clusters,
// sparse scatter and points near the radius, over several radii and neighbour counts.
TEST(CloudFilter, GridRadiusFilterEqualsPclRadiusOutlierRemoval) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> points;
  for (int i = 0; i < 3000; ++i) {
    const double spread = i % 3 == 0 ? 2.0 : 0.4;  // a third sparse, the rest a dense cluster
    points.emplace_back(3.0 + spread * u(rng), spread * u(rng), spread * u(rng));
  }
  for (double radius : {0.06, 0.12, 0.2}) {
    for (int min_neighbors : {1, 2, 5}) {
      CloudFilterConfig config;
      config.voxel_leaf_m = 0.03;
      config.radius_m = radius;
      config.radius_min_neighbors = min_neighbors;
      config.outlier_filter = static_cast<int>(OutlierFilter::kRadius);
      const std::vector<Vec3> pcl_out = CloudFilter(config).filter(points);
      config.outlier_filter = static_cast<int>(OutlierFilter::kRadiusGrid);
      const std::vector<Vec3> grid_out = CloudFilter(config).filter(points);
      ASSERT_EQ(grid_out.size(), pcl_out.size()) << "radius " << radius << " k " << min_neighbors;
      for (std::size_t i = 0; i < pcl_out.size(); ++i) EXPECT_EQ(grid_out[i], pcl_out[i]);
      // The case is not trivial: some points are dropped, some kept.
      const std::size_t voxelised = CloudFilter([&] {
                                      CloudFilterConfig c = config;
                                      c.outlier_filter = 0;
                                      return c;
                                    }())
                                        .filter(points)
                                        .size();
      EXPECT_LT(pcl_out.size(), voxelised) << "radius " << radius << " k " << min_neighbors;
      EXPECT_GT(pcl_out.size(), 0u) << "radius " << radius << " k " << min_neighbors;
    }
  }
}

TEST(CloudFilter, RejectsBadConfig) {
  CloudFilterConfig config;
  config.voxel_leaf_m = 0.0;
  EXPECT_THROW(CloudFilter{config}, std::invalid_argument);
  config = {};
  config.outlier_filter = 5;
  EXPECT_THROW(CloudFilter{config}, std::invalid_argument);
}

}  // namespace
}  // namespace tunnelfly::mapping
