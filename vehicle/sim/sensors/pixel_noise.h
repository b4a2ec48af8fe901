#pragma once
// Counter-based noise: each pixel's random numbers are a pure function of (seed, stream, frame,
// pixel), so images do not depend on how rows are split over threads or in which order they run.
#include <cmath>
#include <cstdint>

namespace tunnelfly::sim {

// SplitMix64 finaliser: a fast, well-mixed 64-bit bijection.
inline uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

class PixelNoise {
 public:
  PixelNoise(uint64_t seed, uint64_t stream, uint64_t frame)
      : key_(mix64(mix64(mix64(seed) ^ stream) ^ frame)) {}

  // Two independent standard normals for a pixel (Box-Muller on two 53-bit uniforms).
  void normals(uint64_t pixel, double* n0, double* n1) const {
    const uint64_t a = mix64(key_ ^ (2 * pixel));
    const uint64_t b = mix64(key_ ^ (2 * pixel + 1));
    const double u0 = (double(a >> 11) + 0.5) * 0x1.0p-53;  // (0, 1)
    const double u1 = double(b >> 11) * 0x1.0p-53;          // [0, 1)
    const double r = std::sqrt(-2.0 * std::log(u0));
    *n0 = r * std::cos(2.0 * M_PI * u1);
    *n1 = r * std::sin(2.0 * M_PI * u1);
  }

  // Cheap near-normal (Irwin-Hall sum of four 16-bit uniforms, scaled to unit variance; bounded at
  // +-3.46 sigma): a quarter of Box-Muller's cost, good enough for image shot/read noise.
  double approx_normal(uint64_t pixel) const {
    const uint64_t a = mix64(key_ ^ (pixel | 0x8000000000000000ull));
    const double sum = double(a & 0xFFFF) + double((a >> 16) & 0xFFFF) +
                       double((a >> 32) & 0xFFFF) + double(a >> 48);
    constexpr double kScale = 1.7320508075688772 / 65536.0;  // sqrt(12 / 4) per unit uniform
    return (sum - 2.0 * 65535.0) * kScale;
  }

  // The first of normals(): the same value without the sine the second needs. (Marsaglia's
  // polar method would skip the cosine, a sixth of the depth render, but draws new noise, so it
  // needs the robustness matrices of its own; docs/performance.md, "Tried and reverted".)
  double normal(uint64_t pixel) const {
    const uint64_t a = mix64(key_ ^ (2 * pixel));
    const uint64_t b = mix64(key_ ^ (2 * pixel + 1));
    const double u0 = (double(a >> 11) + 0.5) * 0x1.0p-53;
    const double u1 = double(b >> 11) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u0)) * std::cos(2.0 * M_PI * u1);
  }

 private:
  uint64_t key_;
};

}  // namespace tunnelfly::sim
