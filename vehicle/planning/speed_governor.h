#pragma once
// The speed governor: the speed commanded along a plan never exceeds what lets the vehicle stop
// inside the known-free part of its centre line. Stopping from speed v takes the distance flown
// during the reaction latency (replan period + commit time + mapping delay: the time before a
// stop can start) plus the braking distance v^2 / (2 a), plus a margin kept to the frontier:
//   L_stop(v) = v * latency + v^2 / (2 * braking) + margin.
// A short horizon in a bend therefore slows the vehicle instead of letting the trajectory run out,
// and the speed returns to v_des as the horizon grows (the Fast-Planner family does the same).
#include <string>

#include "common/params/param_set.h"

namespace tunnelfly::planning {

struct SpeedGovernorConfig {
  double latency_s = 0.3;      // reaction time before braking can start [s]
  double braking_mps2 = 2.0;   // deceleration the stop is planned with [m/s^2]
  double accel_mps2 = 1.0;     // speed increases along a plan (from a hover, back to v_des) [m/s^2]
  double stop_margin_m = 0.1;  // the stop ends this far before the end of the known line [m]
  double min_speed_mps = 0.1;  // below this a plan is not flown: the mission stops instead [m/s]
};

void declare_params(ParamSet& params, SpeedGovernorConfig& config,
                    const std::string& prefix = "planning.governor");
void validate(const SpeedGovernorConfig& config, const std::string& prefix = "planning.governor");

// L_stop(v) above [m]; v >= 0.
double stopping_length(double speed_mps, const SpeedGovernorConfig& config);

// The largest speed v <= v_des with L_stop(v) <= known_length_m (0 when even v = 0 does not fit,
// i.e. the known length is below the margin) [m/s].
double governed_speed(double known_length_m, double v_des_mps, const SpeedGovernorConfig& config);

}  // namespace tunnelfly::planning
