#pragma once
// Per-step CSV of a flight (time, true and commanded state, clearance, tunnel-frame errors).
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

}  // namespace tunnelfly::app
