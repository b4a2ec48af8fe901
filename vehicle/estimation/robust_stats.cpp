#include "vehicle/estimation/robust_stats.h"

#include <algorithm>
#include <cmath>

namespace tunnelfly::estimation {
namespace {

constexpr double kRobustSigmaPerMad = 1.4826;  // MAD -> sigma for Gaussian noise
constexpr double kMaxAutocorrelation = 0.99;   // keeps n_eff finite for a frozen series

// Pooled lag-1 autocorrelation of the three axes about the series mean; 0 for a constant series.
double lag1_autocorrelation(const std::vector<Vec3>& series) {
  Vec3 mean = Vec3::Zero();
  for (const Vec3& x : series) mean += x;
  mean /= static_cast<double>(series.size());
  double lagged = 0.0;
  double variance = 0.0;
  for (size_t i = 0; i < series.size(); ++i) {
    const Vec3 d = series[i] - mean;
    variance += d.squaredNorm();
    if (i + 1 < series.size()) lagged += d.dot(series[i + 1] - mean);
  }
  return variance > 0.0 ? lagged / variance : 0.0;
}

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

double effective_sample_count(const std::vector<Vec3>& series) {
  const double n = static_cast<double>(series.size());
  if (n <= 5.0) return std::min(1.0, n);  // too short to measure a correlation: one look
  const double rho_hat = lag1_autocorrelation(series);
  const double rho = std::clamp((n * rho_hat + 1.0) / (n - 4.0), 0.0, kMaxAutocorrelation);
  return std::clamp(n * (1.0 - rho) / (1.0 + rho), 1.0, n);
}

}  // namespace tunnelfly::estimation
