#pragma once
// The reference flight: a mini-jerk trajectory from the start hover, into the tunnel along
// its TRUE centre line at a given speed, out of the exit and down to a hover. Built from the
// simulated world's ground truth on purpose: it measures physics and control alone, without
// perception.
#include <memory>

#include "common/math/min_jerk.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::app {

struct ReferencePlanConfig {
  double approach_length_m = 1.0;   // straight run-up on the entrance axis before s = 0
  double exit_length_m = 1.0;       // straight run-out past the exit at cruise speed
  double stop_length_m = 1.0;       // distance to decelerate to a hover after the run-out
  double waypoint_spacing_m = 0.5;  // along the centre line
  double max_accel_mps2 = 1.5;      // for time allocation of the speed-up and slow-down
};

struct ReferencePlan {
  std::shared_ptr<const PiecewiseQuintic> trajectory;
  double t_enter_s = 0.0;  // time the reference reaches s = 0
  double t_exit_s = 0.0;   // time the reference reaches s = length
};

ReferencePlan build_reference_plan(const sim::World& world, double speed_mps,
                                   const ReferencePlanConfig& config);

}  // namespace tunnelfly::app
