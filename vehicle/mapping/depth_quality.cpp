#include "vehicle/mapping/depth_quality.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace tunnelfly::mapping {
namespace {

constexpr int kRowStride = 4;        // every 4th row: ~19k triples of a 320x240 frame, ~0.3 ms
constexpr size_t kMinTriples = 100;  // fewer: too little to judge

bool valid(float z) { return z > 0.0f && std::isfinite(z); }

}  // namespace

void declare_params(ParamSet& p, DepthQualityConfig& c) {
  p.add(&c.max_roughness,
        {"mapping.depth_quality.max_roughness", 0.0, 10.0, "1",
         "a depth frame whose median relative second difference along rows exceeds this is not "
         "mapped (a working L515 gives ~0.004; 0.2 is ~50x its noise, where the depth no longer "
         "describes a surface); 0 maps every frame"});
}

double depth_roughness(const DepthFrame& f) {
  const int w = f.intrinsics.width, h = f.intrinsics.height;
  std::vector<float> r;
  r.reserve(size_t(w) * (h / kRowStride + 1));
  for (int row = 0; row < h; row += kRowStride) {
    const float* z = f.depth_m.data() + size_t(row) * w;
    for (int c = 1; c + 1 < w; ++c) {
      if (valid(z[c - 1]) && valid(z[c]) && valid(z[c + 1])) {
        r.push_back(std::abs(z[c - 1] - 2.0f * z[c] + z[c + 1]) / z[c]);
      }
    }
  }
  if (r.size() < kMinTriples) return std::numeric_limits<double>::quiet_NaN();
  auto mid = r.begin() + long(r.size() / 2);
  std::nth_element(r.begin(), mid, r.end());
  return *mid;
}

bool depth_frame_usable(const DepthFrame& f, const DepthQualityConfig& c) {
  if (c.max_roughness <= 0.0) return true;
  const double roughness = depth_roughness(f);
  return !(roughness > c.max_roughness);  // NaN (nothing to judge) is used
}

}  // namespace tunnelfly::mapping
