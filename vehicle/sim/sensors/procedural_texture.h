#pragma once
// A seeded, tileable grey texture (three octaves of value noise, 0.32 m / 0.08 m / 0.02 m blotches)
// precomputed once into a 1024 x 1024 tile at 1 cm per texel (10.24 m period) and sampled
// bilinearly: evaluating the noise per pixel cost a third of a grey frame.
#include <cstdint>
#include <vector>

namespace tunnelfly::sim {

class ProceduralTexture {
 public:
  explicit ProceduralTexture(uint64_t seed);
  // Value in [0, 1] at plane coordinates (x, y) [m].
  double sample(double x_m, double y_m) const;

  static constexpr int kTexels = 1024;
  static constexpr double kTexelM = 0.01;

 private:
  std::vector<float> texels_;
};

}  // namespace tunnelfly::sim
