#pragma once
// A failed mission flight of a sweep keeps what is needed to look at it and to fly it again:
// DIR/failures/<flight_id>/ with flight.csv and map.bt (logged by the mission), world.yaml (the
// exact text flown), summary.json and replay.sh (re-flies it with tunnelfly-vehicle). Every mission
// flight logs into DIR/flights/<flight_id>/ while it flies; a success's folder is deleted at once
// (flights are deterministic, but re-flying the failures afterwards would cost their flight time
// again, and the logs of one flight in flight are small).
#include <string>
#include <vector>

#include "vehicle/app/sweep/sweep_runner.h"
#include "vehicle/app/sweep/sweep_worlds.h"

namespace tunnelfly::app {

struct ReplaySettings {
  std::string vehicle_binary;           // tunnelfly-vehicle, absolute
  std::vector<std::string> param_args;  // the sweep's --params FILE / --param k=v, as given
};

// "failures/<flight_id>": relative to the sweep's --out folder.
std::string failure_folder(const SweepFlight& f);
// The log folder of a mission flight: SweepPlan::log_root for out_dir.
std::string flights_log_root(const std::string& out_dir);

// After the flight: deletes the log folder of a success; moves a failure's to
// out_dir/failure_folder(f) and writes world.yaml, summary.json and replay.sh there.
void keep_or_drop_artefacts(const SweepFlight& f, const SweepWorld& world,
                            const std::string& out_dir, const ReplaySettings& replay);

// replay.sh: cd to its folder, then tunnelfly-vehicle --world world.yaml --speed V --seed S
// --auto-confirm --no-dds --log-dir . plus the sweep's parameter arguments (shell-quoted).
std::string replay_script(const SweepFlight& f, const ReplaySettings& replay);

}  // namespace tunnelfly::app
