#pragma once
// Runs the speed-selection flights (paper Sec. III-C.2): the reference line at every speed x seed
// in the tunnel world, and the same speeds in the open world as the broad-area comparison.
// Deterministic: every flight is a pure function of (world, config, speed, seed), results are
// stored in plan order whatever the number of worker threads.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "vehicle/app/reference_flight.h"
#include "vehicle/app/vehicle_config.h"

namespace tunnelfly::app {

struct SweepPlan {
  std::string tunnel_world = "straight";
  std::string open_world = "open";  // empty: no open-air comparison
  std::vector<double> speeds_mps;
  int seeds = 10;       // seeds 1..seeds in the tunnel
  int open_seeds = 10;  // seeds 1..open_seeds in the open world (0: none)
  int jobs = 1;         // worker threads
  // false: the reference line (true state, true centre line); true: the whole autonomous mission
  // (onboard perception, mapping and planning, --auto-confirm), tunnel worlds only.
  bool mission = false;
};

struct SweepFlight {
  std::string world;
  double speed_mps = 0.0;
  uint64_t seed = 0;
  FlightResult result;
};

// Called after each finished flight (serialised), with the count done so far and the total.
using SweepProgress = std::function<void(const SweepFlight&, int done, int total)>;

// Throws std::invalid_argument for an empty speed list, seeds < 1, open_seeds < 0 or jobs < 1.
std::vector<SweepFlight> run_sweep(const SweepPlan& plan, const VehicleConfig& config,
                                   const SweepProgress& progress = {});

}  // namespace tunnelfly::app
