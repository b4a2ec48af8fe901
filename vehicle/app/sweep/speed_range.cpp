#include "vehicle/app/sweep/speed_range.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/text/number_format.h"

namespace tunnelfly::app {
namespace {

// Tunnel minus open where the open air was flown, else the tunnel's own median.
double difference(const SpeedSummary& r, double AxisFigures::*axis) {
  const double open = r.open_median_rmse ? (*r.open_median_rmse).*axis : 0.0;
  return r.tunnel_median_rmse.*axis - open;
}

// Over the speeds that can qualify (no failure): a speed whose flights all failed has no figures.
double lowest(const std::vector<SpeedSummary>& rows, double AxisFigures::*axis) {
  double best = std::numeric_limits<double>::infinity();
  for (const SpeedSummary& r : rows) {
    if (r.failures == 0 && r.flights > 0) best = std::min(best, difference(r, axis));
  }
  return best;
}

}  // namespace

SpeedRange select_speed_range(const std::vector<SpeedSummary>& rows,
                              const std::vector<double>& min_features_p10,
                              const SpeedRangeRule& rule) {
  SpeedRange range;
  const double best_lat = lowest(rows, &AxisFigures::lateral);
  const double best_ver = lowest(rows, &AxisFigures::vertical);
  std::size_t run_start = 0, best_start = 0, best_len = 0;
  for (std::size_t i = 0; i <= rows.size(); ++i) {
    bool ok = false;
    if (i < rows.size()) {
      const SpeedSummary& r = rows[i];
      const double features = i < min_features_p10.size() ? min_features_p10[i] : NAN;
      ok = r.failures == 0 && r.flights > 0 &&
           difference(r, &AxisFigures::lateral) <= best_lat + rule.tolerance_m &&
           difference(r, &AxisFigures::vertical) <= best_ver + rule.tolerance_m &&
           (std::isnan(features) || features >= rule.min_features);
      if (ok) range.practical_mps.push_back(r.speed_mps);
    }
    if (ok) continue;
    if (i - run_start > best_len) {
      best_len = i - run_start;
      best_start = run_start;
    }
    run_start = i + 1;
  }
  if (best_len == 0) return range;
  range.found = true;
  range.low_mps = rows[best_start].speed_mps;
  range.high_mps = rows[best_start + best_len - 1].speed_mps;
  return range;
}

std::string describe(const SpeedRangeRule& rule) {
  return "a speed is practical when none of its tunnel flights failed, its lateral and vertical "
         "tunnel-minus-open RMSE medians are within " +
         text::format_number("%.1f", 100.0 * rule.tolerance_m) +
         " cm of the lowest over all speeds, and (where features were counted) the 10th "
         "percentile of the minimum tracked features is at least " +
         text::format_number("%.0f", rule.min_features) +
         "; the recommended range is the longest run of consecutive practical speeds";
}

}  // namespace tunnelfly::app
