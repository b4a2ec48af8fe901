#pragma once
// Streaming percentiles of per-call costs [ms] (exact: keeps the samples, flights are short).
#include <vector>

namespace tunnelfly::onboard {

class CostStats {
 public:
  void add(double ms) { samples_.push_back(ms); }
  double percentile(double q) const;  // q in [0,1]; 0 when empty
  double max() const;
  int count() const { return static_cast<int>(samples_.size()); }
  double total() const;

 private:
  std::vector<double> samples_;
};

}  // namespace tunnelfly::onboard
