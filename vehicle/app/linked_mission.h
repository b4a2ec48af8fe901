#pragma once
// The simulated mission with the operator link: the simulation harness (mission_flight.h) stepping
// the onboard stack, the GroundBridge servicing the DDS link between physics steps.
#include <string>

#include "vehicle/app/mission_flight.h"

namespace tunnelfly::app {

// The mission with the DDS link: publishes, takes operator commands, lingers a moment after the
// flight so the last samples reach the ground.
MissionResult fly_mission_linked(const sim::World& world, const VehicleConfig& config,
                                 const MissionOptions& options, const std::string& vehicle_id);

}  // namespace tunnelfly::app
