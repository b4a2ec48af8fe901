#include "vehicle/app/sweep/robustness_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "common/text/number_format.h"
#include "vehicle/app/sweep/estimation_report.h"
#include "vehicle/app/sweep/flight_artefacts.h"
#include "vehicle/sim/worldgen/reason_tally.h"

namespace tunnelfly::app {
namespace {

constexpr double kClearanceBinM = 0.02;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// NaN (a figure the flight never had) prints as `missing`: "" in CSV, "-" in markdown.
std::string fmt(const char* format, double v, const char* missing = "") {
  return std::isfinite(v) ? text::format_number(format, v) : missing;
}

// The mission reports "no estimate" as -1 for the entrance errors.
double or_nan(double v) { return v < 0.0 ? kNaN : v; }

std::vector<double> collect(const std::vector<SweepFlight>& flights,
                            double (*figure)(const SweepFlight&)) {
  std::vector<double> v;
  for (const SweepFlight& f : flights) {
    if (std::isfinite(figure(f))) v.push_back(figure(f));
  }
  return v;
}

double min_clearance(const SweepFlight& f) { return f.result.min_clearance_m; }
double min_tunnel_speed(const SweepFlight& f) { return f.mission.min_tunnel_speed_mps; }

void write_csv_row(std::ostream& out, const SweepFlight& f) {
  const MissionResult& m = f.mission;
  const FlightResult& r = f.result;
  out << csv_quote(f.world) << ',' << f.section << ',' << fmt("%.2f", f.size_m) << ','
      << fmt("%.3f", f.speed_mps) << ',' << f.seed << ',' << r.outcome << ','
      << csv_quote(m.state_reached) << ',' << r.wall_contacts << ','
      << fmt("%.4f", r.min_clearance_m) << ',' << fmt("%.3f", r.duration_s) << ','
      << fmt("%.3f", m.tunnel_time_s) << ',' << fmt("%.3f", m.min_tunnel_speed_mps) << ','
      << m.governor_slowdowns << ',' << m.recoveries << ',' << m.replans << ','
      << fmt("%.2f", m.replan_ms_p50) << ',' << fmt("%.2f", m.replan_ms_p99) << ','
      << fmt("%.4f", or_nan(m.entrance_error_m)) << ','
      << fmt("%.3f", or_nan(m.entrance_normal_error_deg)) << ',' << fmt("%.4f", r.rmse.lateral)
      << ',' << fmt("%.2f", r.realtime_factor) << ','
      << (m.min_tracked_features < 0 ? std::string() : std::to_string(m.min_tracked_features))
      << ',' << fmt("%.4f", or_nan(m.estimate_rmse_m)) << ','
      << fmt("%.4f", or_nan(m.estimate_end_error_m)) << ',' << fmt("%.3f", m.estimate_path_m) << ','
      << csv_quote(failure_reason(f)) << '\n';
}

// "min / p5 / p50" of a figure over the flights that have it.
void write_distribution(std::ostream& out, const std::vector<double>& v, const char* format) {
  out << "| flights | min | p5 | p50 |\n|---|---|---|---|\n"
      << "| " << v.size() << " | " << fmt(format, percentile(v, 0.0), "-") << " | "
      << fmt(format, percentile(v, 5.0), "-") << " | " << fmt(format, percentile(v, 50.0), "-")
      << " |\n";
}

void write_clearance(std::ostream& out, const std::vector<SweepFlight>& flights) {
  const std::vector<double> v = collect(flights, min_clearance);
  out << "\n## Minimum clearance over each flight [m]\n\n";
  write_distribution(out, v, "%.3f");
  if (v.empty()) return;
  out << "\n| bin [m] | flights | |\n|---|---|---|\n";
  for (const HistogramBin& b : histogram(v, kClearanceBinM)) {
    out << "| " << fmt("%.2f", b.lower) << ".." << fmt("%.2f", b.lower + kClearanceBinM) << " | "
        << b.count << " | " << std::string(b.count, '#') << " |\n";
  }
}

void write_outcomes(std::ostream& out, const std::vector<SweepFlight>& flights) {
  std::map<std::string, int> counts;
  for (const SweepFlight& f : flights) ++counts[f.result.outcome];
  out << "\n## Outcomes\n\n| outcome | flights |\n|---|---|\n";
  for (const auto& [outcome, n] : counts) out << "| " << outcome << " | " << n << " |\n";
}

void write_reasons(std::ostream& out, const std::vector<SweepFlight>& flights) {
  sim::ReasonTally tally;
  for (const SweepFlight& f : flights) {
    if (is_success(f)) continue;
    tally.add(reason_line(f));
  }
  out << "\n## Failure reasons (numbers as #; one example each)\n\n";
  if (tally.total() == 0) out << "none\n";
  sim::write_reason_table(out, tally);
}

void write_failures(std::ostream& out, const std::vector<SweepFlight>& flights, bool artefacts) {
  out << "\n## Failed flights\n\n";
  bool any = false;
  for (const SweepFlight& f : flights) {
    if (is_success(f)) continue;
    if (!any)
      out << "| world | speed m/s | seed | outcome | reason | artefacts "
             "|\n|---|---|---|---|---|---|\n";
    any = true;
    out << "| " << f.world << " | " << fmt("%.2f", f.speed_mps) << " | " << f.seed << " | "
        << f.result.outcome << " | " << sim::markdown_cell(failure_reason(f)) << " | "
        << (artefacts ? failure_folder(f) : "-") << " |\n";
  }
  if (!any) out << "none\n";
}

}  // namespace

std::string csv_quote(const std::string& field) {
  if (field.find_first_of(",\"\n\r") == std::string::npos) return field;
  std::string out = "\"";
  for (char c : field) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

double percentile(std::vector<double> values, double p) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(p, 0.0, 100.0) / 100.0 * (values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - lo) * (values[hi] - values[lo]);
}

std::vector<HistogramBin> histogram(const std::vector<double>& values, double width) {
  // A small epsilon keeps 0.06 / 0.02 (2.9999...) in the bin starting at 0.06.
  auto bin_of = [&](double v) { return static_cast<long>(std::floor(v / width + 1e-9)); };
  std::map<long, int> counts;
  for (double v : values) {
    if (!std::isnan(v)) ++counts[bin_of(v)];
  }
  std::vector<HistogramBin> bins;
  if (counts.empty()) return bins;
  for (long b = counts.begin()->first; b <= counts.rbegin()->first; ++b) {
    bins.push_back({b * width, counts.count(b) ? counts[b] : 0});
  }
  return bins;
}

bool is_success(const SweepFlight& f) { return f.result.outcome == "success"; }

std::string failure_reason(const SweepFlight& f) {
  if (!f.error.empty()) return f.error;
  return !f.mission.failure_reason.empty() ? f.mission.failure_reason : f.mission.abort_reason;
}

std::string reason_line(const SweepFlight& f) {
  const std::string reason = failure_reason(f);
  return f.result.outcome + ": " + (reason.empty() ? "(no reason given)" : reason);
}

const char* const kRobustnessCsvHeader =
    "world,section,size_m,speed_mps,seed,outcome,state_reached,wall_contacts,"
    "min_clearance_m,duration_s,tunnel_time_s,min_tunnel_speed_mps,governor_slowdowns,"
    "recoveries,replans,replan_ms_p50,replan_ms_p99,entrance_error_m,"
    "entrance_normal_error_deg,rmse_lateral_m,realtime_factor,min_tracked_features,"
    "estimate_rmse_m,estimate_end_error_m,estimate_path_m,failure_reason";

void write_robustness_csv(std::ostream& out, const std::vector<SweepFlight>& flights) {
  out << kRobustnessCsvHeader << '\n';
  for (const SweepFlight& f : flights) write_csv_row(out, f);
}

void write_robustness_md(std::ostream& out, const std::vector<SweepFlight>& flights,
                         const std::string& command, bool artefacts) {
  int successes = 0, with_contact = 0, contacts = 0;
  for (const SweepFlight& f : flights) {
    successes += is_success(f) ? 1 : 0;
    with_contact += f.result.wall_contacts > 0 ? 1 : 0;
    contacts += f.result.wall_contacts;
  }
  const double rate = flights.empty() ? kNaN : 100.0 * successes / flights.size();
  out << "# Robustness sweep\n\n"
      << "Command: `" << command << "`\n\n"
      << "- flights: " << flights.size() << "\n"
      << "- success (reached HOVER after the exit, no wall contact): " << successes << " ("
      << fmt("%.1f", rate, "-") << " %)\n"
      << "- flights with wall contact: " << with_contact << ", contacts in all: " << contacts
      << "\n";
  write_outcomes(out, flights);
  write_clearance(out, flights);
  out << "\n## Lowest in-tunnel speed [m/s] (flights that entered the tunnel)\n\n";
  write_distribution(out, collect(flights, min_tunnel_speed), "%.2f");
  write_estimation_by_speed(out, flights);
  write_reasons(out, flights);
  write_failures(out, flights, artefacts);
}

}  // namespace tunnelfly::app
