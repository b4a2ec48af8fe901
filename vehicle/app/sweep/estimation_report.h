#pragma once
// The estimator's side of a mission sweep, per desired speed (the paper's perception experiment,
// its Fig. 5): the minimum tracked features of each flight (min / p50 / max: the spread the paper
// sees at slow speed), and the estimate against the truth: RMSE and drift (end error / path).
#include <ostream>
#include <vector>

#include "vehicle/app/sweep/sweep_runner.h"

namespace tunnelfly::app {

// A markdown section "Estimation per speed"; nothing when no flight measured features.
void write_estimation_by_speed(std::ostream& out, const std::vector<SweepFlight>& flights);

}  // namespace tunnelfly::app
