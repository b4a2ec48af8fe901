#pragma once
// The executed trajectory (paper Sec. III-B-2, last paragraph): the optimised B-spline meets the
// initial state only softly, so a minimum-jerk trajectory is fitted through points sampled from it
// at a constant time interval, with the initial state (p, v, a of the executing trajectory at
// now + commit time) as a hard constraint and the B-spline's end state as the end.
#include <string>
#include <vector>

#include "common/math/bspline.h"
#include "common/math/min_jerk.h"
#include "common/params/param_set.h"

namespace tunnelfly::planning {

struct FinalTrajectoryConfig {
  double sample_interval_s = 0.25;  // time between mini-jerk waypoints on the B-spline
};

void declare_params(ParamSet& params, FinalTrajectoryConfig& config,
                    const std::string& prefix = "planning.final_trajectory");
void validate(const FinalTrajectoryConfig& config,
              const std::string& prefix = "planning.final_trajectory");

// The waypoints and durations the mini-jerk problem is built from (exposed for tests).
MinJerkProblem final_trajectory_problem(const UniformBSpline& optimized,
                                        const KinematicState& start,
                                        const FinalTrajectoryConfig& config);

// Starts exactly at `start`; throws std::invalid_argument for a bad config or state.
PiecewiseQuintic build_final_trajectory(const UniformBSpline& optimized,
                                        const KinematicState& start,
                                        const FinalTrajectoryConfig& config);

}  // namespace tunnelfly::planning
