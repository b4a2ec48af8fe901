#pragma once
// Runs the speed-selection flights (paper Sec. III-C.2): the reference line at every speed x seed
// in the tunnel world, and the same speeds in the open world as the broad-area comparison.
// Deterministic: every flight is a pure function of (world, config, speed, seed), results are
// stored in plan order whatever the number of worker threads.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "vehicle/app/mission_flight.h"
#include "vehicle/app/reference_flight.h"
#include "vehicle/app/sweep/sweep_worlds.h"
#include "vehicle/app/vehicle_config.h"

namespace tunnelfly::app {

struct SweepPlan {
  std::string tunnel_world = "straight";
  std::string open_world = "open";  // empty: no open-air comparison
  std::vector<double> speeds_mps;
  int seeds = 10;       // seeds seed_offset+1..seed_offset+seeds in the tunnel
  int open_seeds = 10;  // seeds seed_offset+1..seed_offset+open_seeds in the open world (0: none)
  int seed_offset = 0;  // >= 0: lets a later sweep fly fresh seeds
  int jobs = 1;         // worker threads
  // false: the reference line (true state, true centre line); true: the whole autonomous mission
  // (onboard perception, mapping and planning, --auto-confirm), tunnel worlds only.
  bool mission = false;
  // Mission mode: the tunnels flown, world-major (then speed, then seed); empty: tunnel_world.
  std::vector<SweepWorld> mission_worlds;
  // Mission mode: every flight logs flight.csv and map.bt into log_root/<flight_id>/ (the sweep's
  // caller keeps a failed flight's folder and deletes a successful one); empty: no logs.
  std::string log_root;
  // Fly only shard `shard` of `shards`: the flights whose plan index i has i % shards ==
  // shard - 1 (interleaved, so every shard gets slow and fast speeds alike). 1 of 1: all.
  int shard = 1;
  int shards = 1;
};

struct SweepFlight {
  std::string world;
  double speed_mps = 0.0;
  uint64_t seed = 0;
  FlightResult result;  // for a mission: mission.flight
  // Mission mode only:
  MissionResult mission;
  std::string section;  // square | circle
  double size_m = 0.0;
  std::string log_dir;  // where the flight logged (empty without SweepPlan::log_root)
  // What the flight threw (outcome "error"): a crashed flight is a row of the results, not a lost
  // sweep.
  std::string error;
  std::size_t plan_index = 0;  // position in the whole plan (shards fly a subset of it)
};

// "<world>_v<speed, 2 decimals>_s<seed>": names the flight's log and artefact folders.
std::string flight_id(const SweepFlight& f);
// The options a mission flight of the sweep flies with (--auto-confirm, the flight's log_dir).
MissionOptions mission_options(const SweepFlight& f);

// Called after each finished flight (serialised), with the count done so far and the total.
using SweepProgress = std::function<void(const SweepFlight&, int done, int total)>;

// The whole plan's flights in plan order (plan_index set), before any shard selection.
std::vector<SweepFlight> plan_flights(const SweepPlan& plan);

// Throws std::invalid_argument for an empty speed list, seeds < 1, open_seeds < 0, seed_offset < 0,
// jobs < 1 or a shard outside 1..shards. A flight that throws becomes a row with outcome "error"
// and its message in SweepFlight::error; an exception from progress stops the sweep and is
// rethrown. Returns the shard's flights in plan order.
std::vector<SweepFlight> run_sweep(const SweepPlan& plan, const VehicleConfig& config,
                                   const SweepProgress& progress = {});

}  // namespace tunnelfly::app
