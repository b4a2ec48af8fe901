// Where things are: the entrance face, the section outlines and the ArUco markers.
#include <algorithm>
#include <cmath>

#include "vehicle/sim/world/world_geometry.h"

namespace tunnelfly::sim::detail {

WorldGeometry::WorldGeometry(const WorldSpec& spec)
    : cross_section(spec.cross_section),
      axis(spec.centerline),
      texture_seed(spec.texture_seed),
      plain_walls(spec.plain_walls) {
  if (!has_tube()) return;
  inner_half = 0.5 * spec.size_m;
  outer_half = inner_half + spec.wall_thickness_m;
  face.origin = axis.point(0.0);
  axis.frame(0.0, &face.t, &face.l, &face.u);
  face.half_width = std::max(kFaceMinHalfWidth, outer_half + kFaceMarginAroundTube);
  face.v_top = std::max(kFaceMinHalfHeight, outer_half + kFaceMarginAroundTube);
  // Down to the ground along -u0 (u0 has a positive z component for any non-vertical tangent).
  const double to_ground = face.u.z() > 0.0 ? face.origin.z() / face.u.z() : face.v_top;
  face.v_bottom = -std::min(to_ground, face.v_top);
}

std::vector<std::array<double, 2>> section_outline(CrossSection shape, double half) {
  std::vector<std::array<double, 2>> outline;
  if (shape == CrossSection::kCircle) {
    for (int k = 0; k < kCircleSides; ++k) {
      const double angle = 2.0 * M_PI * k / kCircleSides;
      outline.push_back({half * std::cos(angle), half * std::sin(angle)});
    }
  } else if (shape == CrossSection::kSquare) {
    // Corners at 45, 135, 225, 315 degrees; walk counter-clockwise from (half, -half).
    const std::array<std::array<double, 2>, 4> corners = {
        {{half, -half}, {half, half}, {-half, half}, {-half, -half}}};
    for (int side = 0; side < 4; ++side) {
      const auto& from = corners[side];
      const auto& to = corners[(side + 1) % 4];
      for (int k = 0; k < kSquareSideSplits; ++k) {
        const double w = static_cast<double>(k) / kSquareSideSplits;
        outline.push_back({from[0] + w * (to[0] - from[0]), from[1] + w * (to[1] - from[1])});
      }
    }
  }
  return outline;
}

// Marker layout on the entrance face, seen from in front (looking along +t0 into the tunnel, so the
// viewer's right is -l0). With a = size/2, gap kMarkerGap and side m, marker centres sit on the
// diagonals of the opening at lateral/vertical (+-c, +-c), c = a + gap + m/2: each marker's inner
// corner is `gap` outside the corner of the opening's bounding square. ids[0] top-left (+c, +c),
// ids[1] top-right (-c, +c), ids[2] bottom-right (-c, -c), ids[3] bottom-left (+c, -c). Corners per
// marker in OpenCV ArUco order: top-left, top-right, bottom-right, bottom-left as the viewer sees
// them, on the plane kMarkerLift in front of the face (along = -kMarkerLift).
std::vector<std::array<Vec3, 4>> marker_corners_of(const WorldGeometry& g,
                                                   const MarkerSpec& markers) {
  const double m = markers.side_m;
  const double c = g.inner_half + kMarkerGap + 0.5 * m;
  const std::array<std::array<double, 2>, 4> centers = {{{c, c}, {-c, c}, {-c, -c}, {c, -c}}};
  const std::array<std::array<double, 2>, 4> corner_offsets = {
      {{0.5 * m, 0.5 * m}, {-0.5 * m, 0.5 * m}, {-0.5 * m, -0.5 * m}, {0.5 * m, -0.5 * m}}};
  std::vector<std::array<Vec3, 4>> out;
  for (size_t i = 0; i < markers.ids.size() && i < centers.size(); ++i) {
    std::array<Vec3, 4> corners;
    for (int k = 0; k < 4; ++k) {
      corners[k] = g.face.world(-kMarkerLift, centers[i][0] + corner_offsets[k][0],
                                centers[i][1] + corner_offsets[k][1]);
    }
    out.push_back(corners);
  }
  return out;
}

}  // namespace tunnelfly::sim::detail
