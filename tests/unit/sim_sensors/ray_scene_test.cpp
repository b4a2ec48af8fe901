// RayScene against a hand-made triangle scene (no World needed).
#include "vehicle/sim/sensors/ray_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "vehicle/sim/sensors/camera_config.h"

namespace tunnelfly::sim {
namespace {

// A 10 m x 10 m wall in the plane x = x0, split in two triangles, tagged `surface`.
std::vector<Triangle> wall_at_x(double x0, int surface) {
  const Vec3 a(x0, -5, -5), b(x0, 5, -5), c(x0, 5, 5), d(x0, -5, 5);
  return {{a, b, c, surface}, {a, c, d, surface}};
}

TEST(RayScene, SingleRayHitsWallAtAnalyticDistance) {
  RayScene scene(wall_at_x(2.0, 3));
  const RayHit h = scene.cast(Vec3(0, 0.3, 0.1), Vec3(1, 0, 0), 10.0);
  ASSERT_TRUE(h.hit());
  EXPECT_NEAR(h.t, 2.0, 1e-5);
  // The geometric normal faces the ray origin.
  EXPECT_NEAR(h.normal.x(), -1.0f, 1e-6);
  EXPECT_EQ(scene.triangles()[h.triangle].surface, 3);
}

TEST(RayScene, UnnormalisedDirectionScalesT) {
  RayScene scene(wall_at_x(2.0, 0));
  const RayHit h = scene.cast(Vec3::Zero(), Vec3(2, 0, 0), 10.0);
  ASSERT_TRUE(h.hit());
  EXPECT_NEAR(h.t, 1.0, 1e-5);
}

TEST(RayScene, MissesBeyondTMaxAndBehindOrigin) {
  RayScene scene(wall_at_x(2.0, 0));
  EXPECT_FALSE(scene.cast(Vec3::Zero(), Vec3(1, 0, 0), 1.5).hit());
  EXPECT_FALSE(scene.cast(Vec3::Zero(), Vec3(-1, 0, 0), 10.0).hit());
}

TEST(RayScene, BarycentricsReconstructTheHitPoint) {
  RayScene scene(wall_at_x(2.0, 0));
  const Vec3 origin(0, 0.7, -0.4), dir(1, 0.2, 0.1);
  const RayHit h = scene.cast(origin, dir, 10.0);
  ASSERT_TRUE(h.hit());
  const Triangle& t = scene.triangles()[h.triangle];
  const Vec3 p = (1 - h.u - h.v) * t.a + h.u * t.b + h.v * t.c;
  EXPECT_LT((p - (origin + double(h.t) * dir)).norm(), 1e-5);
}

TEST(RayScene, PinholeRowsGiveZDepthOfAFrontoParallelWall) {
  RayScene scene(wall_at_x(3.0, 0));
  PinholeConfig image;
  image.width = 32;
  image.height = 24;
  const CameraIntrinsics k = make_intrinsics(image);
  const CameraExtrinsics e = make_extrinsics(CameraMountConfig{0, 0, 0, 0});  // optical z = x
  std::vector<RayHit> hits(size_t(k.width) * k.height);
  scene.cast_pinhole_rows(Vec3::Zero(), e.R_body_cam, k, 0, k.height, 10.0, hits.data());
  for (const RayHit& h : hits) {
    ASSERT_TRUE(h.hit());
    EXPECT_NEAR(h.t, 3.0, 1e-4);  // z-depth, the same for every pixel of a parallel wall
  }
  // Two row blocks give the same hits as one pass.
  std::vector<RayHit> top(size_t(k.width) * 10), rest(size_t(k.width) * (k.height - 10));
  scene.cast_pinhole_rows(Vec3::Zero(), e.R_body_cam, k, 0, 10, 10.0, top.data());
  scene.cast_pinhole_rows(Vec3::Zero(), e.R_body_cam, k, 10, k.height, 10.0, rest.data());
  EXPECT_EQ(top[5].triangle, hits[5].triangle);
  EXPECT_EQ(rest[3].t, hits[size_t(k.width) * 10 + 3].t);
}

TEST(RayScene, PinholePixelDirectionsFollowTheIntrinsics) {
  // A wall at body x = 2 seen by a level camera: pixel (u, v) hits lateral -(u-cx)/fx*2 (right is
  // -y) and height -(v-cy)/fy*2 (down is -z).
  RayScene scene(wall_at_x(2.0, 0));
  PinholeConfig image;
  const CameraIntrinsics k = make_intrinsics(image);
  const Mat3 R = make_extrinsics(CameraMountConfig{0, 0, 0, 0}).R_body_cam;
  std::vector<RayHit> hits(size_t(k.width));
  const int row = 30;
  scene.cast_pinhole_rows(Vec3::Zero(), R, k, row, row + 1, 10.0, hits.data());
  const int col = 250;
  const Vec3 d = R * Vec3((col - k.cx) / k.fx, (row - k.cy) / k.fy, 1.0);
  const Vec3 p = double(hits[col].t) * d;
  EXPECT_NEAR(p.x(), 2.0, 1e-4);
  EXPECT_NEAR(p.y(), -(col - k.cx) / k.fx * 2.0, 1e-4);
  EXPECT_NEAR(p.z(), -(row - k.cy) / k.fy * 2.0, 1e-4);
}

TEST(RayScene, EmptyMeshIsRejected) {
  EXPECT_THROW(RayScene(std::vector<Triangle>{}), std::invalid_argument);
}

// The float-level robustness check caps Embree's instruction set; the hit stays where it is (to
// float rounding), and a name Embree does not know is refused with the variable named.
TEST(RayScene, InstructionSetCapKeepsTheHitAndRefusesUnknownNames) {
  ::setenv("TUNNELFLY_EMBREE_ISA", "sse4.2", 1);
  const RayHit capped = RayScene(wall_at_x(2.0, 3)).cast(Vec3(0, 0.3, 0.1), Vec3(1, 0, 0), 10.0);
  ::setenv("TUNNELFLY_EMBREE_ISA", "avx3", 1);
  try {
    RayScene bad(wall_at_x(2.0, 3));
    ADD_FAILURE() << "an unknown instruction set was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("TUNNELFLY_EMBREE_ISA='avx3'"), std::string::npos);
  }
  ::unsetenv("TUNNELFLY_EMBREE_ISA");
  ASSERT_TRUE(capped.hit());
  EXPECT_NEAR(capped.t, 2.0, 1e-5);
}

}  // namespace
}  // namespace tunnelfly::sim
