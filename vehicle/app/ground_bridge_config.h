#pragma once
// Rates of the telemetry the vehicle sends its ground station (see ground_bridge.h).
#include "common/params/param_set.h"

namespace tunnelfly::app {

struct GroundBridgeConfig {
  double state_rate_hz = 20.0;      // vehicle state to the ground
  double map_rate_hz = 2.0;         // compressed map updates
  double entrance_rate_hz = 2.0;    // markers + entrance estimate while localising
  double executed_sample_s = 0.05;  // spacing of executed-trajectory points sent [s]
  double service_rate_hz = 100.0;   // how often the link is serviced between physics steps
  double linger_s = 1.5;            // keep the link up this long after the flight ends [s]
};
void declare_params(ParamSet& params, GroundBridgeConfig& config);

}  // namespace tunnelfly::app
