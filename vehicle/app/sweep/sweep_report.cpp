#include "vehicle/app/sweep/sweep_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

#include "common/text/number_format.h"
#include "vehicle/app/sweep/robustness_report.h"

namespace tunnelfly::app {
namespace {

long long speed_key(double v) { return std::llround(v * 1e6); }  // groups equal speeds

// A figure the flight never had (an "error" row) is NaN: written empty, left out of every median.
std::string figure(const char* format, double v) {
  return std::isfinite(v) ? text::format_number(format, v) : std::string();
}

void add_finite(std::vector<double>& values, double v) {
  if (std::isfinite(v)) values.push_back(v);
}

struct AxisSamples {
  std::vector<double> lon, lat, ver;
  void add(const RmseSummary& r) {
    add_finite(lon, r.longitudinal);
    add_finite(lat, r.lateral);
    add_finite(ver, r.vertical);
  }
  AxisFigures medians() const { return {median(lon), median(lat), median(ver)}; }
};

// Before any flight with a clearance: larger than any tunnel's.
constexpr double kNoClearance = 1e9;

struct SpeedAccumulator {
  SpeedSummary row;
  AxisSamples tunnel, open;
  std::vector<double> max_lateral;
};

// Per speed over the flights `tunnel` selects, with the open-air medians of those `open` selects.
std::vector<SpeedSummary> summarise_speeds(const std::vector<SweepFlight>& flights,
                                           const std::function<bool(const SweepFlight&)>& tunnel,
                                           const std::function<bool(const SweepFlight&)>& open) {
  std::map<long long, SpeedAccumulator> by_speed;
  for (const SweepFlight& f : flights) {
    if (!tunnel(f)) continue;
    SpeedAccumulator& acc = by_speed[speed_key(f.speed_mps)];
    if (acc.row.flights == 0) acc.row.tunnel_min_clearance_m = kNoClearance;
    acc.row.speed_mps = f.speed_mps;
    ++acc.row.flights;
    if (is_failure(f.result)) ++acc.row.failures;
    if (f.result.outcome == "timeout") ++acc.row.timeouts;
    acc.tunnel.add(f.result.rmse);
    add_finite(acc.max_lateral, f.result.max_lateral_error_m);
    if (std::isfinite(f.result.min_clearance_m)) {
      acc.row.tunnel_min_clearance_m =
          std::min(acc.row.tunnel_min_clearance_m, f.result.min_clearance_m);
    }
  }
  for (const SweepFlight& f : flights) {
    if (!open(f)) continue;
    auto it = by_speed.find(speed_key(f.speed_mps));
    if (it != by_speed.end()) it->second.open.add(f.result.rmse);
  }
  std::vector<SpeedSummary> rows;
  for (auto& [key, acc] : by_speed) {
    acc.row.tunnel_median_rmse = acc.tunnel.medians();
    if (!acc.open.lon.empty()) acc.row.open_median_rmse = acc.open.medians();
    acc.row.tunnel_median_max_lateral_m = median(acc.max_lateral);
    if (acc.row.tunnel_min_clearance_m == kNoClearance) acc.row.tunnel_min_clearance_m = NAN;
    rows.push_back(acc.row);
  }
  return rows;
}

}  // namespace

// A mission that ended aborted or stuck did not traverse: a failure like a wall contact.
bool is_failure(const FlightResult& r) {
  return r.outcome == "contact" || r.outcome == "crash" || r.outcome == "aborted" ||
         r.outcome == "stuck" || r.outcome == "error";
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::vector<SpeedSummary> summarise(const std::vector<SweepFlight>& flights,
                                    const std::string& tunnel_world,
                                    const std::string& open_world) {
  return summarise_speeds(
      flights, [&](const SweepFlight& f) { return f.world == tunnel_world; },
      [&](const SweepFlight& f) { return !open_world.empty() && f.world == open_world; });
}

std::vector<SpeedSummary> summarise_all(const std::vector<SweepFlight>& flights) {
  return summarise_speeds(
      flights, [](const SweepFlight&) { return true; }, [](const SweepFlight&) { return false; });
}

const char* const kFlightsCsvHeader =
    "world,speed_mps,seed,outcome,contacts,rmse_longitudinal_m,rmse_lateral_m,"
    "rmse_vertical_m,max_lateral_error_m,min_clearance_m,duration_s,samples,error";

void write_flights_csv(std::ostream& out, const std::vector<SweepFlight>& flights) {
  out << kFlightsCsvHeader << '\n';
  for (const SweepFlight& f : flights) {
    const FlightResult& r = f.result;
    out << csv_quote(f.world) << ',' << text::format_number("%.3f", f.speed_mps) << ',' << f.seed
        << ',' << r.outcome << ',' << r.wall_contacts << ',' << figure("%.6f", r.rmse.longitudinal)
        << ',' << figure("%.6f", r.rmse.lateral) << ',' << figure("%.6f", r.rmse.vertical) << ','
        << figure("%.6f", r.max_lateral_error_m) << ',' << figure("%.6f", r.min_clearance_m) << ','
        << figure("%.3f", r.duration_s) << ',' << r.rmse.samples << ',' << csv_quote(f.error)
        << '\n';
  }
}

void write_summary_table(std::ostream& out, const std::vector<SpeedSummary>& rows) {
  out << "RMSE medians in cm (lon/lat/ver); diff = tunnel - open\n"
      << "| speed m/s | flights | fail % | tunnel lon | lat | ver | open lon | lat | ver "
         "| diff lon | lat | ver | max lat cm | min clear cm |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  // A speed whose every flight errored has no figures: "-".
  auto cm = [](double m) {
    return std::isfinite(m) ? text::format_number("%.1f", 100.0 * m) : std::string("-");
  };
  for (const SpeedSummary& r : rows) {
    const AxisFigures& t = r.tunnel_median_rmse;
    out << "| " << text::format_number("%.1f", r.speed_mps) << " | " << r.flights << " | "
        << text::format_number("%.0f", 100.0 * r.fail_rate())
        << (r.timeouts ? " (+" + std::to_string(r.timeouts) + " timeout)" : "") << " | "
        << cm(t.longitudinal) << " | " << cm(t.lateral) << " | " << cm(t.vertical);
    if (r.open_median_rmse) {
      const AxisFigures& o = *r.open_median_rmse;
      out << " | " << cm(o.longitudinal) << " | " << cm(o.lateral) << " | " << cm(o.vertical)
          << " | " << cm(t.longitudinal - o.longitudinal) << " | " << cm(t.lateral - o.lateral)
          << " | " << cm(t.vertical - o.vertical);
    } else {
      out << " | - | - | - | - | - | -";
    }
    out << " | " << cm(r.tunnel_median_max_lateral_m) << " | " << cm(r.tunnel_min_clearance_m)
        << " |\n";
  }
}

void write_summary_csv(std::ostream& out, const std::vector<SpeedSummary>& rows) {
  out << "speed_mps,flights,failures,timeouts,fail_rate,tunnel_lon_m,tunnel_lat_m,tunnel_ver_m,"
         "open_lon_m,open_lat_m,open_ver_m,median_max_lateral_m,min_clearance_m\n";
  for (const SpeedSummary& r : rows) {
    const AxisFigures& t = r.tunnel_median_rmse;
    out << text::format_number("%.3f", r.speed_mps) << ',' << r.flights << ',' << r.failures << ','
        << r.timeouts << ',' << text::format_number("%.3f", r.fail_rate()) << ','
        << text::format_number("%.6f", t.longitudinal) << ','
        << text::format_number("%.6f", t.lateral) << ',' << text::format_number("%.6f", t.vertical)
        << ',';
    if (r.open_median_rmse) {
      const AxisFigures& o = *r.open_median_rmse;
      out << text::format_number("%.6f", o.longitudinal) << ','
          << text::format_number("%.6f", o.lateral) << ','
          << text::format_number("%.6f", o.vertical);
    } else {
      out << ",,";
    }
    out << ',' << figure("%.6f", r.tunnel_median_max_lateral_m) << ','
        << figure("%.6f", r.tunnel_min_clearance_m) << '\n';
  }
}

}  // namespace tunnelfly::app
