#include "vehicle/app/sweep/sweep_records.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "vehicle/app/sweep/robustness_report.h"
#include "vehicle/app/sweep/sweep_report.h"

namespace tunnelfly::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Reads the fields of one record by column name, with errors that say where.
class Row {
 public:
  Row(const CsvRecord& header, const CsvRecord& record, const std::string& source)
      : header_(header), record_(record), source_(source) {}

  const std::string& text(const char* column) const { return record_.fields[index(column)]; }

  // "" is NaN (a figure the flight never had).
  double number(const char* column) const {
    const std::string& s = text(column);
    if (s.empty()) return kNaN;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) refuse(column, s);
    return v;
  }

  long long whole(const char* column, long long lo, long long hi) const {
    const double v = number(column);
    if (!(v >= static_cast<double>(lo) && v <= static_cast<double>(hi)) || v != std::floor(v)) {
      refuse(column, text(column));
    }
    return static_cast<long long>(v);
  }

 private:
  std::size_t index(const char* column) const {
    for (std::size_t i = 0; i < header_.fields.size(); ++i) {
      if (header_.fields[i] == column) return i;
    }
    throw std::logic_error(std::string("sweep CSV: no column ") + column);
  }
  [[noreturn]] void refuse(const char* column, const std::string& value) const {
    throw std::invalid_argument(source_ + " line " + std::to_string(record_.line) + ": " + column +
                                " '" + value + "' is not a valid value");
  }

  const CsvRecord& header_;
  const CsvRecord& record_;
  const std::string& source_;
};

std::vector<CsvRecord> read_table(const std::string& text, const char* header,
                                  const std::string& source) {
  std::vector<CsvRecord> records = read_csv(text, source);
  if (records.front().text != header) {
    throw std::invalid_argument(source +
                                " line 1: not the header of this tunnelfly-sweep (expected '" +
                                std::string(header) + "')");
  }
  return records;
}

SweepFlight flight_of(const Row& row) {
  SweepFlight f;
  FlightResult& r = f.result;
  f.world = row.text("world");
  f.speed_mps = row.number("speed_mps");
  if (!(f.speed_mps >= 0.0)) throw std::invalid_argument("speed_mps must be a number >= 0");
  f.seed = static_cast<uint64_t>(row.whole("seed", 0, 1LL << 53));
  r.outcome = row.text("outcome");
  r.wall_contacts = static_cast<int>(row.whole("contacts", 0, 1 << 30));
  r.rmse.longitudinal = row.number("rmse_longitudinal_m");
  r.rmse.lateral = row.number("rmse_lateral_m");
  r.rmse.vertical = row.number("rmse_vertical_m");
  r.max_lateral_error_m = row.number("max_lateral_error_m");
  r.min_clearance_m = row.number("min_clearance_m");
  r.duration_s = row.number("duration_s");
  r.rmse.samples = static_cast<int>(row.whole("samples", 0, 1 << 30));
  f.error = row.text("error");
  return f;
}

// -1 is how the mission says "never measured" for these; the CSV leaves them empty.
double or_minus_one(double v) { return std::isnan(v) ? -1.0 : v; }

void add_mission(const Row& row, SweepFlight& f, const std::string& source, int line) {
  if (row.text("world") != f.world || row.text("outcome") != f.result.outcome ||
      static_cast<uint64_t>(row.whole("seed", 0, 1LL << 53)) != f.seed ||
      std::abs(row.number("speed_mps") - f.speed_mps) > 5e-4) {
    throw std::invalid_argument(source + " line " + std::to_string(line) +
                                ": robustness.csv and flights.csv rows describe different flights");
  }
  MissionResult& m = f.mission;
  f.section = row.text("section");
  f.size_m = row.number("size_m");
  m.state_reached = row.text("state_reached");
  m.tunnel_time_s = row.number("tunnel_time_s");
  m.min_tunnel_speed_mps = row.number("min_tunnel_speed_mps");
  m.governor_slowdowns = static_cast<int>(row.whole("governor_slowdowns", 0, 1 << 30));
  m.recoveries = static_cast<int>(row.whole("recoveries", 0, 1 << 30));
  m.replans = static_cast<int>(row.whole("replans", 0, 1 << 30));
  m.replan_ms_p50 = row.number("replan_ms_p50");
  m.replan_ms_p99 = row.number("replan_ms_p99");
  m.entrance_error_m = or_minus_one(row.number("entrance_error_m"));
  m.entrance_normal_error_deg = or_minus_one(row.number("entrance_normal_error_deg"));
  f.result.realtime_factor = row.number("realtime_factor");
  const std::string& features = row.text("min_tracked_features");
  m.min_tracked_features =
      features.empty() ? -1 : static_cast<int>(row.whole("min_tracked_features", 0, 1 << 30));
  m.estimate_rmse_m = row.number("estimate_rmse_m");
  m.estimate_end_error_m = row.number("estimate_end_error_m");
  m.estimate_path_m = row.number("estimate_path_m");
  if (f.error.empty()) m.failure_reason = row.text("failure_reason");
  m.flight = f.result;
}

}  // namespace

SweepCsv to_csv(const std::vector<SweepFlight>& flights, bool mission) {
  SweepCsv csv;
  std::ostringstream a;
  write_flights_csv(a, flights);
  csv.flights = a.str();
  if (mission) {
    std::ostringstream b;
    write_robustness_csv(b, flights);
    csv.robustness = b.str();
  }
  return csv;
}

std::vector<SweepFlight> from_csv(const SweepCsv& csv, const std::string& source) {
  const std::string flights_source = source + "/flights.csv";
  const std::vector<CsvRecord> rows = read_table(csv.flights, kFlightsCsvHeader, flights_source);
  std::vector<SweepFlight> flights;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    try {
      flights.push_back(flight_of(Row(rows[0], rows[i], flights_source)));
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      if (what.rfind(flights_source, 0) == 0) throw;
      throw std::invalid_argument(flights_source + " line " + std::to_string(rows[i].line) + ": " +
                                  what);
    }
  }
  if (csv.robustness.empty()) return flights;
  const std::string mission_source = source + "/robustness.csv";
  const std::vector<CsvRecord> more =
      read_table(csv.robustness, kRobustnessCsvHeader, mission_source);
  if (more.size() != rows.size()) {
    throw std::invalid_argument(mission_source + ": " + std::to_string(more.size() - 1) +
                                " flights, flights.csv has " + std::to_string(rows.size() - 1));
  }
  for (std::size_t i = 1; i < more.size(); ++i) {
    add_mission(Row(more[0], more[i], mission_source), flights[i - 1], mission_source,
                more[i].line);
  }
  return flights;
}

}  // namespace tunnelfly::app
