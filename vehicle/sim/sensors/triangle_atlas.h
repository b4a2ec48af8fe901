#pragma once
// A per-triangle texture atlas: each selected triangle gets a texel grid over two of its edges
// (the two shortest, meeting opposite the longest: a thin wall triangle then needs ~5x fewer
// texels than a grid along b - a and c - a) holding a precomputed value, sampled bilinearly.
// It caches an expensive albedo function of the world point (World::wall_albedo costs ~150 ns,
// ~140 ms over three 640x480 sub-frames; a lookup costs a few ns).
#include <cstdint>
#include <functional>
#include <vector>

#include "common/math/types.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {

class TriangleAtlas {
 public:
  // Fills texels of about texel_m for triangles where `selected(triangle)`; others stay empty.
  TriangleAtlas(const std::vector<Triangle>& mesh, double texel_m,
                const std::function<bool(const Triangle&)>& selected,
                const std::function<double(const Vec3&)>& value);

  bool has(int triangle) const { return tiles_[size_t(triangle)].nu > 0; }
  // Bilinear value at Embree barycentrics (u_b weight of b, v_c weight of c) of a triangle that
  // has() a tile.
  double sample(int triangle, float u_b, float v_c) const;
  size_t texel_count() const { return texels_.size(); }

 private:
  struct Tile {
    uint32_t offset = 0;
    uint16_t nu = 0, nv = 0;
    uint8_t origin = 0;  // vertex (0 a, 1 b, 2 c) the grid axes start from
  };
  std::vector<Tile> tiles_;
  std::vector<float> texels_;
};

}  // namespace tunnelfly::sim
