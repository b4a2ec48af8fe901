#include "vehicle/sim/sensors/procedural_texture.h"

#include <cmath>

#include "vehicle/sim/sensors/pixel_noise.h"

namespace tunnelfly::sim {
namespace {

// One octave of periodic value noise: `cells` x `cells` random lattice values, smoothstep-blended
// across the tile, added into texels with `weight`.
void add_octave(uint64_t key, int cells, double weight, std::vector<float>* texels) {
  constexpr int n = ProceduralTexture::kTexels;
  std::vector<double> lattice(size_t(cells) * cells);
  for (size_t i = 0; i < lattice.size(); ++i) lattice[i] = double(mix64(key ^ i) >> 11) * 0x1.0p-53;
  auto at = [&](int i, int j) { return lattice[size_t(j % cells) * cells + size_t(i % cells)]; };
  auto smooth = [](double t) { return t * t * (3 - 2 * t); };
  const int per_cell = n / cells;
  for (int ty = 0; ty < n; ++ty) {
    const int iy = ty / per_cell;
    const double sy = smooth(double(ty % per_cell) / per_cell);
    for (int tx = 0; tx < n; ++tx) {
      const int ix = tx / per_cell;
      const double sx = smooth(double(tx % per_cell) / per_cell);
      const double top = at(ix, iy) * (1 - sx) + at(ix + 1, iy) * sx;
      const double bottom = at(ix, iy + 1) * (1 - sx) + at(ix + 1, iy + 1) * sx;
      (*texels)[size_t(ty) * n + tx] += float(weight * (top * (1 - sy) + bottom * sy));
    }
  }
}

}  // namespace

ProceduralTexture::ProceduralTexture(uint64_t seed) : texels_(size_t(kTexels) * kTexels, 0.0f) {
  const uint64_t key = mix64(seed);
  add_octave(key, 32, 0.5, &texels_);
  add_octave(mix64(key + 1), 128, 0.3, &texels_);
  add_octave(mix64(key + 2), 512, 0.2, &texels_);
}

double ProceduralTexture::sample(double x_m, double y_m) const {
  const double gx = x_m / kTexelM, gy = y_m / kTexelM;
  const double fx0 = std::floor(gx), fy0 = std::floor(gy);
  const double fx = gx - fx0, fy = gy - fy0;
  const int ix = int(int64_t(fx0) & (kTexels - 1)), iy = int(int64_t(fy0) & (kTexels - 1));
  const int ix1 = (ix + 1) & (kTexels - 1), iy1 = (iy + 1) & (kTexels - 1);
  auto at = [&](int i, int j) { return double(texels_[size_t(j) * kTexels + i]); };
  const double top = at(ix, iy) * (1 - fx) + at(ix1, iy) * fx;
  const double bottom = at(ix, iy1) * (1 - fx) + at(ix1, iy1) * fx;
  return top * (1 - fy) + bottom * fy;
}

}  // namespace tunnelfly::sim
