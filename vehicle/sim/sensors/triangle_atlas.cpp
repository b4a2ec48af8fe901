#include "vehicle/sim/sensors/triangle_atlas.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tunnelfly::sim {
namespace {

constexpr int kMaxTexelsPerEdge = 4096;

uint16_t texels_along(double edge_m, double texel_m) {
  return uint16_t(std::clamp(int(std::ceil(edge_m / texel_m)), 1, kMaxTexelsPerEdge));
}

// Vertex opposite the longest edge: the grid spans the two shorter edges from it.
uint8_t origin_vertex(const Triangle& t) {
  const double ab = (t.b - t.a).squaredNorm(), bc = (t.c - t.b).squaredNorm(),
               ca = (t.a - t.c).squaredNorm();
  if (bc >= ab && bc >= ca) return 0;  // a faces bc
  if (ca >= ab && ca >= bc) return 1;  // b faces ca
  return 2;                            // c faces ab
}

// Vertices in grid order: origin, end of the grid's first axis, end of its second axis.
std::array<const Vec3*, 3> grid_vertices(const Triangle& t, uint8_t origin) {
  if (origin == 0) return {&t.a, &t.b, &t.c};
  if (origin == 1) return {&t.b, &t.c, &t.a};
  return {&t.c, &t.a, &t.b};
}

}  // namespace

TriangleAtlas::TriangleAtlas(const std::vector<Triangle>& mesh, double texel_m,
                             const std::function<bool(const Triangle&)>& selected,
                             const std::function<double(const Vec3&)>& value)
    : tiles_(mesh.size()) {
  if (!(texel_m > 0.0)) {
    throw std::invalid_argument("TriangleAtlas: texel size " + std::to_string(texel_m) +
                                " m must be > 0");
  }
  size_t total = 0;
  for (size_t i = 0; i < mesh.size(); ++i) {
    const Triangle& t = mesh[i];
    if (!selected(t)) continue;
    Tile& tile = tiles_[i];
    tile.offset = uint32_t(total);
    tile.origin = origin_vertex(t);
    const auto v = grid_vertices(t, tile.origin);
    tile.nu = texels_along((*v[1] - *v[0]).norm(), texel_m);
    tile.nv = texels_along((*v[2] - *v[0]).norm(), texel_m);
    total += size_t(tile.nu) * tile.nv;
  }
  texels_.assign(total, 0.0f);
  for (size_t i = 0; i < mesh.size(); ++i) {
    const Triangle& t = mesh[i];
    const Tile& tile = tiles_[i];
    if (tile.nu == 0) continue;
    const auto vert = grid_vertices(t, tile.origin);
    // Only texels a bilinear lookup inside the triangle can touch (centre within one texel of the
    // u + v <= 1 half) are evaluated; the far corner of the parallelogram is never read.
    const double slack = 1.0 / tile.nu + 1.0 / tile.nv;
    for (int j = 0; j < tile.nv; ++j) {
      for (int k = 0; k < tile.nu; ++k) {
        const double u = (k + 0.5) / tile.nu, v = (j + 0.5) / tile.nv;
        if (u + v > 1.0 + slack) continue;
        const Vec3 p = (1.0 - u - v) * *vert[0] + u * *vert[1] + v * *vert[2];
        texels_[tile.offset + size_t(j) * tile.nu + k] = float(value(p));
      }
    }
  }
}

double TriangleAtlas::sample(int triangle, float u_b, float v_c) const {
  const Tile& tile = tiles_[size_t(triangle)];
  // Barycentric weights of (a, b, c), rotated so the first is the grid's origin vertex.
  const double w[3] = {1.0 - u_b - v_c, u_b, v_c};
  const double u = w[(tile.origin + 1) % 3], v = w[(tile.origin + 2) % 3];
  const double x = std::clamp(u * tile.nu - 0.5, 0.0, tile.nu - 1.0);
  const double y = std::clamp(v * tile.nv - 0.5, 0.0, tile.nv - 1.0);
  const int x0 = std::min(int(x), std::max(0, tile.nu - 2));
  const int y0 = std::min(int(y), std::max(0, tile.nv - 2));
  const int x1 = std::min(x0 + 1, tile.nu - 1), y1 = std::min(y0 + 1, tile.nv - 1);
  const double fx = std::clamp(x - x0, 0.0, 1.0), fy = std::clamp(y - y0, 0.0, 1.0);
  const float* row0 = &texels_[tile.offset + size_t(y0) * tile.nu];
  const float* row1 = &texels_[tile.offset + size_t(y1) * tile.nu];
  const double top = row0[x0] * (1 - fx) + row0[x1] * fx;
  const double bottom = row1[x0] * (1 - fx) + row1[x1] * fx;
  return top * (1 - fy) + bottom * fy;
}

}  // namespace tunnelfly::sim
