#include "vehicle/onboard/cost_stats.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tunnelfly::onboard {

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

}  // namespace tunnelfly::onboard
