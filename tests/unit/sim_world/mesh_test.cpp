// The render mesh lies on the surfaces it claims, faces free space and has a closed inner wall.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>

#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {
namespace {

Vec3 centroid(const Triangle& t) { return (t.a + t.b + t.c) / 3.0; }
Vec3 unit_normal(const Triangle& t) { return (t.b - t.a).cross(t.c - t.a).normalized(); }

class MeshOf : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshOf, TrianglesLieOnTheSolidsAndFaceFreeSpace) {
  const World w(resolve_world(GetParam()));
  const std::vector<Triangle> mesh = w.mesh();
  ASSERT_FALSE(mesh.empty());
  int bad_surface = 0, bad_facing = 0;
  for (const Triangle& t : mesh) {
    const Vec3 c = centroid(t);
    if (std::abs(w.signed_distance(c)) > 1e-3) ++bad_surface;
    // 3 mm along the normal is free space, 3 mm against it is solid.
    const Vec3 n = unit_normal(t);
    if (!(w.signed_distance(c + 3e-3 * n) > 1.5e-3 && w.signed_distance(c - 3e-3 * n) < -1.5e-3)) {
      ++bad_facing;
    }
  }
  EXPECT_EQ(bad_surface, 0) << GetParam() << ": centroids off the surface";
  EXPECT_EQ(bad_facing, 0) << GetParam() << ": triangles wound towards the solid";
}

TEST_P(MeshOf, SurfaceTagsMatchTheGeometry) {
  const World w(resolve_world(GetParam()));
  const double a = 0.5 * w.spec().size_m, outer = a + w.spec().wall_thickness_m;
  const bool round = w.spec().cross_section == CrossSection::kCircle;
  auto radius = [&](const SectionQuery& q) {
    return round ? std::hypot(q.lateral, q.vertical)
                 : std::max(std::abs(q.lateral), std::abs(q.vertical));
  };
  std::map<int, int> count;
  for (const Triangle& t : w.mesh()) {
    ++count[t.surface];
    const Vec3 c = centroid(t);
    const SectionQuery q = w.section(c);
    const double along_face = (c - w.entrance_center()).dot(w.entrance_normal());
    switch (t.surface) {
      case 0:
        EXPECT_NEAR(c.z(), 0.0, 1e-12);
        break;
      case 1:
        EXPECT_NEAR(radius(q), a, 1e-3);
        break;
      case 2:  // outer wall, or the exit rim between the two sections
        EXPECT_TRUE(std::abs(radius(q) - outer) < 1e-3 ||
                    (std::abs(q.s - w.length()) < 1e-6 && radius(q) > a - 1e-3));
        break;
      case 3:
        EXPECT_GT(along_face, -1e-3);
        EXPECT_LT(along_face, 0.05 + 1e-3);
        break;
      default:
        ADD_FAILURE() << "unknown surface tag " << t.surface;
    }
  }
  EXPECT_EQ(count[0], 2);
  if (w.spec().cross_section == CrossSection::kNone) {
    EXPECT_EQ(count.size(), 1u);
    return;
  }
  EXPECT_GT(count[1], 1000);
  EXPECT_GT(count[2], 1000);
  EXPECT_GT(count[3], 8);
}

TEST_P(MeshOf, InnerWallIsAClosedTubeOpenOnlyAtBothEnds) {
  const World w(resolve_world(GetParam()));
  if (w.spec().cross_section == CrossSection::kNone) return;
  using Key = std::tuple<double, double, double>;
  auto key = [](const Vec3& v) { return Key{v.x(), v.y(), v.z()}; };
  std::map<std::pair<Key, Key>, int> edges;
  for (const Triangle& t : w.mesh()) {
    if (t.surface != 1) continue;
    const std::array<Vec3, 3> v = {t.a, t.b, t.c};
    for (int i = 0; i < 3; ++i) {
      Key p = key(v[i]), q = key(v[(i + 1) % 3]);
      if (q < p) std::swap(p, q);
      ++edges[{p, q}];
    }
  }
  int open_edges = 0;
  for (const auto& [edge, uses] : edges) {
    ASSERT_LE(uses, 2);
    if (uses == 1) {
      ++open_edges;
      const Vec3 p(std::get<0>(edge.first), std::get<1>(edge.first), std::get<2>(edge.first));
      const double s = w.section(p).s;
      EXPECT_TRUE(s < 1e-6 || s > w.length() - 1e-6) << "hole in the inner wall at s = " << s;
    }
  }
  const int ring = w.spec().cross_section == CrossSection::kCircle ? 64 : 16;
  EXPECT_EQ(open_edges, 2 * ring);
}

TEST_P(MeshOf, GroundCoversTheWorld) {
  const World w(resolve_world(GetParam()));
  double lo_x = 1e9, hi_x = -1e9, lo_y = 1e9, hi_y = -1e9;
  for (const Triangle& t : w.mesh()) {
    if (t.surface != 0) continue;
    for (const Vec3& v : {t.a, t.b, t.c}) {
      lo_x = std::min(lo_x, v.x()), hi_x = std::max(hi_x, v.x());
      lo_y = std::min(lo_y, v.y()), hi_y = std::max(hi_y, v.y());
    }
  }
  EXPECT_NEAR(hi_x - lo_x, 40.0, 1e-9);
  for (const Vec3& p : {w.spec().start_position, w.entrance_center(), w.axis_point(w.length())}) {
    EXPECT_GT(p.x(), lo_x + 5.0);
    EXPECT_LT(p.x(), hi_x - 5.0);
    EXPECT_GT(p.y(), lo_y + 5.0);
    EXPECT_LT(p.y(), hi_y - 5.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue, MeshOf,
                         ::testing::Values("straight", "curved_1", "curved_2", "curved_3", "vent_1",
                                           "vent_2", "open"));

}  // namespace
}  // namespace tunnelfly::sim
