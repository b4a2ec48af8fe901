#include "vehicle/app/sweep/estimation_report.h"

#include <cmath>
#include <map>
#include <string>

#include "common/text/number_format.h"
#include "vehicle/app/sweep/robustness_report.h"

namespace tunnelfly::app {
namespace {

struct SpeedFigures {
  int flights = 0, successes = 0, contacts = 0;
  std::vector<double> min_features, rmse_cm, drift_pct;
};

std::string cell(const char* format, double v) {
  return std::isfinite(v) ? text::format_number(format, v) : "-";
}

std::string spread(const std::vector<double>& v, const char* format) {
  return cell(format, percentile(v, 0.0)) + " / " + cell(format, percentile(v, 50.0)) + " / " +
         cell(format, percentile(v, 100.0));
}

// Keyed by the speed in mm/s so 0.1 and 0.1000000001 share a row.
std::map<long, SpeedFigures> by_speed(const std::vector<SweepFlight>& flights) {
  std::map<long, SpeedFigures> rows;
  for (const SweepFlight& f : flights) {
    SpeedFigures& s = rows[std::lround(f.speed_mps * 1000.0)];
    const MissionResult& m = f.mission;
    ++s.flights;
    s.successes += is_success(f) ? 1 : 0;
    s.contacts += f.result.wall_contacts;
    if (m.min_tracked_features >= 0) s.min_features.push_back(m.min_tracked_features);
    if (std::isfinite(m.estimate_rmse_m)) s.rmse_cm.push_back(100.0 * m.estimate_rmse_m);
    if (std::isfinite(m.estimate_end_error_m) && m.estimate_path_m > 0.0) {
      s.drift_pct.push_back(100.0 * m.estimate_end_error_m / m.estimate_path_m);
    }
  }
  return rows;
}

}  // namespace

void write_estimation_by_speed(std::ostream& out, const std::vector<SweepFlight>& flights) {
  const std::map<long, SpeedFigures> rows = by_speed(flights);
  bool measured = false;
  for (const auto& [mm_s, s] : rows) measured = measured || !s.min_features.empty();
  if (!measured) return;
  out << "\n## Estimation per speed (min / p50 / max over the flights)\n\n"
      << "| speed m/s | flights | success | contacts | min tracked features | estimate RMSE [cm] "
         "| drift [% of path] |\n|---|---|---|---|---|---|---|\n";
  for (const auto& [mm_s, s] : rows) {
    out << "| " << cell("%.2f", mm_s / 1000.0) << " | " << s.flights << " | " << s.successes
        << " | " << s.contacts << " | " << spread(s.min_features, "%.0f") << " | "
        << spread(s.rmse_cm, "%.1f") << " | " << spread(s.drift_pct, "%.2f") << " |\n";
  }
}

}  // namespace tunnelfly::app
