// Marker layout on the entrance face: positions, OpenCV corner order, on the face plane.
#include <gtest/gtest.h>

#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {
namespace {

TEST(Markers, StraightTunnelLayoutIsAroundTheOpening) {
  const World w(resolve_world("straight"));
  const std::vector<Vec3> centers = w.marker_centers();
  ASSERT_EQ(centers.size(), 4u);
  // c = 0.3 (half opening) + 0.03 (gap) + 0.05 (half side); face plane x = 0, markers 1 mm in
  // front.
  const double c = 0.38, z = 0.5;
  const std::array<Vec3, 4> expected = {Vec3(-0.001, c, z + c), Vec3(-0.001, -c, z + c),
                                        Vec3(-0.001, -c, z - c), Vec3(-0.001, c, z - c)};
  for (int i = 0; i < 4; ++i) EXPECT_LT((centers[i] - expected[i]).norm(), 1e-9) << i;
}

TEST(Markers, CornersFollowOpenCvOrderSeenFromTheStart) {
  for (const std::string name : {"straight", "curved_2", "vent_1"}) {
    const World w(resolve_world(name));
    Vec3 t, l, u;
    w.axis_frame(0.0, &t, &l, &u);
    const auto corners = w.marker_corners();
    ASSERT_EQ(corners.size(), 4u);
    for (const auto& m : corners) {
      // A viewer looking along +t sees image-right = -l, image-down = -u.
      auto right = [&](const Vec3& p) { return -(p - w.entrance_center()).dot(l); };
      auto down = [&](const Vec3& p) { return -(p - w.entrance_center()).dot(u); };
      EXPECT_LT(right(m[0]), right(m[1]));  // top-left, top-right
      EXPECT_NEAR(down(m[0]), down(m[1]), 1e-12);
      EXPECT_LT(down(m[1]), down(m[2]));  // top-right above bottom-right
      EXPECT_NEAR(right(m[1]), right(m[2]), 1e-12);
      EXPECT_GT(right(m[2]), right(m[3]));  // bottom-right, bottom-left
      for (int k = 0; k < 4; ++k) {
        EXPECT_NEAR((m[(k + 1) % 4] - m[k]).norm(), 0.10, 1e-12);
        EXPECT_NEAR(w.signed_distance(m[k]), 0.001, 1e-9) << name;  // 1 mm in front of the face
        // Outside the opening: beyond its bounding square plus the gap.
        const Vec3 rel = m[k] - w.entrance_center();
        EXPECT_GT(std::max(std::abs(rel.dot(l)), std::abs(rel.dot(u))), 0.5 * w.spec().size_m);
      }
    }
  }
}

}  // namespace
}  // namespace tunnelfly::sim
