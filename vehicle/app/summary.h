#pragma once
// The one JSON line a flight ends with (stdout, and <log-dir>/summary.json).
#include <string>

#include "vehicle/app/reference_flight.h"

namespace tunnelfly::app {

std::string summary_json(const std::string& world, const FlightOptions& options,
                         const FlightResult& result);

}  // namespace tunnelfly::app
