#pragma once
// The reference flight: the true state drives the SE(3) controller along the reference mini-jerk
// (see reference_trajectory.h). Returns the figures the summary line reports.
#include <cstdint>
#include <string>

#include "vehicle/app/flight_metrics.h"
#include "vehicle/app/vehicle_config.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::app {

struct FlightOptions {
  double speed_mps = 1.0;
  uint64_t seed = 1;
  std::string log_dir;    // empty: no CSV
  bool realtime = false;  // pace simulated time to the wall clock (operator demo only)
};

struct FlightResult {
  std::string outcome;  // success | contact | crash | timeout
  int wall_contacts = 0;
  double min_clearance_m = 0.0;
  double duration_s = 0.0;
  RmseSummary rmse;
  double max_lateral_error_m = 0.0;
  double realtime_factor = 0.0;
  double wall_time_s = 0.0;
};

FlightResult fly_reference(const sim::World& world, const VehicleConfig& config,
                           const FlightOptions& options);

}  // namespace tunnelfly::app
