#pragma once
// What a flight writes with --log-dir: the per-step CSV (time, true and commanded state, clearance,
// tunnel-frame errors) and trajectories in the TUM format (evo_ape / evo_traj read them).
#include <fstream>
#include <string>

#include "common/types/state.h"
#include "vehicle/app/flight_metrics.h"

namespace tunnelfly::app {

class FlightCsvLog {
 public:
  // Opens path for writing; throws std::runtime_error naming the path if it cannot.
  explicit FlightCsvLog(const std::string& path);
  void write(const RigidBodyState& truth, const ReferenceState& reference, double clearance_m,
             const TunnelFrame& frame, double s_m);

 private:
  std::ofstream out_;
};

// One pose per line: "t_s p_x p_y p_z q_x q_y q_z q_w" (world frame, the body's pose), the TUM
// RGB-D benchmark's trajectory format.
class TumTrajectoryLog {
 public:
  // Opens path for writing; throws std::runtime_error naming the path if it cannot.
  explicit TumTrajectoryLog(const std::string& path);
  void write(const RigidBodyState& pose);

 private:
  std::ofstream out_;
};

}  // namespace tunnelfly::app
