#include "vehicle/app/flight_metrics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tunnelfly::app {

void TrackingErrorAccumulator::add(const Vec3& error_world, const TunnelFrame& frame) {
  if (!frame.inside) return;
  const double lon = error_world.dot(frame.tangent);
  const double lat = error_world.dot(frame.left);
  const double ver = error_world.dot(frame.up);
  sum_lon2_ += lon * lon;
  sum_lat2_ += lat * lat;
  sum_ver2_ += ver * ver;
  max_lateral_ = std::max(max_lateral_, std::abs(lat));
  ++n_;
}

RmseSummary TrackingErrorAccumulator::summary() const {
  if (n_ == 0) return {};
  return {std::sqrt(sum_lon2_ / n_), std::sqrt(sum_lat2_ / n_), std::sqrt(sum_ver2_ / n_), n_};
}

double CostStats::percentile(double q) const {
  if (samples_.empty()) return 0.0;
  std::vector<double> sorted = samples_;
  std::sort(sorted.begin(), sorted.end());
  const double idx = std::clamp(q, 0.0, 1.0) * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(idx));
  const auto hi = static_cast<std::size_t>(std::ceil(idx));
  return sorted[lo] + (sorted[hi] - sorted[lo]) * (idx - static_cast<double>(lo));
}

double CostStats::max() const {
  return samples_.empty() ? 0.0 : *std::max_element(samples_.begin(), samples_.end());
}

double CostStats::total() const { return std::accumulate(samples_.begin(), samples_.end(), 0.0); }

}  // namespace tunnelfly::app
