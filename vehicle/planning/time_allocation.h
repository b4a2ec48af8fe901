#pragma once
// Time allocation of the centre line when the speed changes along a plan. The B-spline of the
// paper has one waypoint per uniform knot, so evenly spaced waypoints mean constant speed; a
// plan that starts from a hover (after a recovery stop) or must slow for a short horizon instead
// places waypoint k where a speed ramp from the start speed to the plan speed is at t = k * dt,
// and the speed cost pulls each control-point interval to the ramp's speed there.
#include <vector>

#include "common/math/types.h"

namespace tunnelfly::planning {

// Speed v0 -> v1 at a constant rate `accel_mps2` (> 0), then constant at v1.
struct SpeedRamp {
  double v0_mps = 0.0;
  double v1_mps = 1.0;
  double accel_mps2 = 1.0;
  double speed_at(double t_s) const;
  double distance_at(double t_s) const;  // integral of speed_at from 0 to t_s
};

// Points along `polyline` at the ramp's distance at t = k * dt, k = 0, 1, ..., ending with the
// polyline's last point (the last step shortened to reach it). Needs >= 2 points, dt > 0 and a
// ramp that keeps moving (v1 > 0).
std::vector<Vec3> resample_by_time(const std::vector<Vec3>& polyline, const SpeedRamp& ramp,
                                   double dt_s);

}  // namespace tunnelfly::planning
