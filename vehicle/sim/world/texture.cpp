// Seeded procedural wall albedo: multi-octave value noise (blotches from metres down to a few cm)
// plus sharp speckles, so a camera sees corners to track at any distance. A pure function of the
// seed and the point: no state, no global RNG.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "vehicle/sim/world/world_geometry.h"

namespace tunnelfly::sim::detail {
namespace {

uint64_t mix(uint64_t x) {  // splitmix64 finaliser
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

uint64_t lattice_hash(uint64_t seed, int64_t ix, int64_t iy, int64_t iz, uint64_t layer) {
  uint64_t h = mix(seed ^ (layer << 32));
  h = mix(h ^ static_cast<uint64_t>(ix));
  h = mix(h ^ static_cast<uint64_t>(iy));
  return mix(h ^ static_cast<uint64_t>(iz));
}

double unit(uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }  // [0, 1)

double smooth(double t) { return t * t * (3.0 - 2.0 * t); }

// Trilinear value noise in [0, 1) with smoothstep weights.
double value_noise(uint64_t seed, uint64_t layer, const Vec3& x) {
  const Vec3 f = x.array().floor();
  const int64_t ix = static_cast<int64_t>(f.x()), iy = static_cast<int64_t>(f.y()),
                iz = static_cast<int64_t>(f.z());
  const double wx = smooth(x.x() - f.x()), wy = smooth(x.y() - f.y()), wz = smooth(x.z() - f.z());
  double corner[2][2][2];
  for (int dx = 0; dx < 2; ++dx)
    for (int dy = 0; dy < 2; ++dy)
      for (int dz = 0; dz < 2; ++dz)
        corner[dx][dy][dz] = unit(lattice_hash(seed, ix + dx, iy + dy, iz + dz, layer));
  auto lerp = [](double a, double b, double w) { return a + w * (b - a); };
  const double x00 = lerp(corner[0][0][0], corner[1][0][0], wx);
  const double x10 = lerp(corner[0][1][0], corner[1][1][0], wx);
  const double x01 = lerp(corner[0][0][1], corner[1][0][1], wx);
  const double x11 = lerp(corner[0][1][1], corner[1][1][1], wx);
  return lerp(lerp(x00, x10, wy), lerp(x01, x11, wy), wz);
}

struct Octave {
  double frequency;  // [1/m]
  double weight;
};
// Blotches of ~0.3 m down to ~2.5 cm: large ones give contrast at range, small ones texture up
// close.
constexpr std::array<Octave, 4> kOctaves = {{{3.1, 0.40}, {7.3, 0.30}, {17.9, 0.20}, {41.3, 0.10}}};
constexpr double kSpeckleCell = 0.025;      // [m] one speckle candidate per cell
constexpr double kSpeckleChance = 0.25;     // fraction of cells holding a speckle (~4% of a wall)
constexpr double kSpeckleMaxRadius = 0.45;  // of the cell size

// A dark or bright dot in p's cell, if the cell holds one: returns its albedo or a negative value.
double speckle(uint64_t seed, const Vec3& p_texture) {
  const Vec3 x = p_texture / kSpeckleCell;
  const Vec3 f = x.array().floor();
  const uint64_t h = lattice_hash(seed, static_cast<int64_t>(f.x()), static_cast<int64_t>(f.y()),
                                  static_cast<int64_t>(f.z()), 99);
  if (unit(h) >= kSpeckleChance) return -1.0;
  const uint64_t h2 = mix(h);
  const double radius = kSpeckleMaxRadius * (0.5 + 0.5 * unit(h2));
  const Vec3 center =
      Vec3::Constant(0.5) +
      (0.5 - radius) *
          Vec3(unit(mix(h2 + 1)) - 0.5, unit(mix(h2 + 2)) - 0.5, unit(mix(h2 + 3)) - 0.5) * 2.0;
  if ((x - f - center).norm() > radius) return -1.0;
  return (h2 & 1) ? 0.92 : 0.06;
}

// The lattices are turned by a fixed rotation and shifted by a seeded offset so that no
// axis-aligned wall (y = 0.3 m, say) coincides with a lattice plane, where speckles would never
// show.
Vec3 texture_coordinates(uint32_t seed, const Vec3& p_world) {
  static const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  const uint64_t h = mix(seed);
  const Vec3 offset(unit(mix(h + 1)), unit(mix(h + 2)), unit(mix(h + 3)));
  return R * p_world + 10.0 * offset;
}

}  // namespace

double albedo_at(uint32_t seed, const Vec3& p_world) {
  const Vec3 p = texture_coordinates(seed, p_world);
  const double dot = speckle(seed, p);
  if (dot >= 0.0) return dot;
  double sum = 0.0;
  for (size_t i = 0; i < kOctaves.size(); ++i) {
    sum += kOctaves[i].weight * value_noise(seed, i, p * kOctaves[i].frequency);
  }
  // Summed noise clusters around 0.5: stretch it so the walls span most of the grey range.
  return std::clamp(0.5 + 2.2 * (sum - 0.5), 0.04, 0.96);
}

}  // namespace tunnelfly::sim::detail
