#include "vehicle/estimation/robust_stats.h"

#include <algorithm>
#include <cmath>

namespace tunnelfly::estimation {
namespace {

constexpr double kRobustSigmaPerMad = 1.4826;  // MAD -> sigma for Gaussian noise

}  // namespace

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const size_t n = values.size();
  std::sort(values.begin(), values.end());
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

RobustPoint robust_mean(const std::vector<Vec3>& samples, double k, double floor_m) {
  RobustPoint out;
  const size_t n = samples.size();
  out.is_inlier.assign(n, true);
  if (n == 0) return out;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> values(n), deviations(n);
    for (size_t i = 0; i < n; ++i) values[i] = samples[i][axis];
    out.median[axis] = median(values);
    for (size_t i = 0; i < n; ++i) deviations[i] = std::abs(values[i] - out.median[axis]);
    out.sigma[axis] = kRobustSigmaPerMad * median(deviations);
  }
  out.spread_m = out.sigma.norm();
  const Vec3 gate = (k * out.sigma).cwiseMax(Vec3::Constant(floor_m));
  Vec3 sum = Vec3::Zero();
  for (size_t i = 0; i < n; ++i) {
    const Vec3 deviation = (samples[i] - out.median).cwiseAbs();
    out.is_inlier[i] = (deviation.array() <= gate.array()).all();
    if (!out.is_inlier[i]) continue;
    sum += samples[i];
    ++out.inliers;
  }
  out.mean = out.inliers > 0 ? Vec3(sum / out.inliers) : out.median;
  return out;
}

}  // namespace tunnelfly::estimation
