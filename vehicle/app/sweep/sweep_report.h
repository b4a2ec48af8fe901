#pragma once
// What a sweep reports: one CSV row per flight, and per speed the fail rate (wall contact or
// crash) and the median RMSE per axis in the tunnel, in the open and their difference, the figures
// of the paper's Table I and Fig. 9.
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "vehicle/app/sweep/sweep_runner.h"

namespace tunnelfly::app {

struct AxisFigures {
  double longitudinal = 0.0, lateral = 0.0, vertical = 0.0;  // [m]
};

struct SpeedSummary {
  double speed_mps = 0.0;
  int flights = 0;   // tunnel flights
  int failures = 0;  // contact or crash
  int timeouts = 0;  // neither failed nor arrived (reported apart)
  AxisFigures tunnel_median_rmse;
  std::optional<AxisFigures> open_median_rmse;  // absent without open-air flights at this speed
  double tunnel_median_max_lateral_m = 0.0;
  double tunnel_min_clearance_m = 0.0;  // smallest over the speed's tunnel flights
  double fail_rate() const { return flights > 0 ? static_cast<double>(failures) / flights : 0.0; }
};

// Wall contact, crash, a mission aborted / stuck, or a flight that threw ("error": the system
// failed, so it counts against the speed like a contact).
bool is_failure(const FlightResult& r);

// One summary per speed of the tunnel world, in ascending speed.
std::vector<SpeedSummary> summarise(const std::vector<SweepFlight>& flights,
                                    const std::string& tunnel_world, const std::string& open_world);
// The same over every flight (mission mode: all worlds together, no open-air comparison).
std::vector<SpeedSummary> summarise_all(const std::vector<SweepFlight>& flights);

double median(std::vector<double> values);  // 0 for an empty list

extern const char* const kFlightsCsvHeader;  // flights.csv's header, without the line break
void write_flights_csv(std::ostream& out, const std::vector<SweepFlight>& flights);
// Markdown table (also readable in a terminal): speed, flights, fail %, median RMSE per axis in the
// tunnel, the open, and tunnel minus open.
void write_summary_table(std::ostream& out, const std::vector<SpeedSummary>& rows);
void write_summary_csv(std::ostream& out, const std::vector<SpeedSummary>& rows);

}  // namespace tunnelfly::app
