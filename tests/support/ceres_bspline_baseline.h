#pragma once
// The Ceres B-spline optimiser the planner used before the banded Levenberg-Marquardt: the
// benchmarks' baseline and a cross-check of the planner's solver (ceres_bspline_baseline.cpp).
#include <vector>

#include "vehicle/planning/bspline_optimizer.h"

namespace tunnelfly::testing {

planning::OptimizerResult ceres_optimize(const planning::OptimizerConfig& config,
                                         const planning::BSplineProblem& problem,
                                         const std::vector<Vec3>& initial);

}  // namespace tunnelfly::testing
