#pragma once
// The one JSON line a flight ends with (stdout, and <log-dir>/summary.json).
#include <string>

#include "vehicle/app/mission_flight.h"
#include "vehicle/app/reference_flight.h"

namespace tunnelfly::app {

std::string summary_json(const std::string& world, const FlightOptions& options,
                         const FlightResult& result);
// The reference summary plus the mission's figures (entrance error, replans, timings, state).
std::string mission_summary_json(const std::string& world, const MissionOptions& options,
                                 const MissionResult& result);

}  // namespace tunnelfly::app
