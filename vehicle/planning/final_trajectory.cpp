#include "vehicle/planning/final_trajectory.h"

#include <cmath>
#include <stdexcept>

#include "common/params/param_table.h"

namespace tunnelfly::planning {
namespace {

using C = FinalTrajectoryConfig;

const std::vector<ParamField<C>>& table() {
  static const std::vector<ParamField<C>> fields = {
      {&C::sample_interval_s, nullptr, "sample_interval", 0.05, 2.0, "s",
       "Time between the mini-jerk waypoints taken from the optimised B-spline: 0.25 s is 0.25 m "
       "at "
       "1 m/s, five waypoints over a 1.9 m plan; closer ones copy the B-spline's noise."},
  };
  return fields;
}

}  // namespace

void declare_params(ParamSet& params, FinalTrajectoryConfig& config, const std::string& prefix) {
  declare_fields(params, config, prefix, table());
}

void validate(const FinalTrajectoryConfig& config, const std::string& prefix) {
  validate_fields(config, prefix, table());
}

MinJerkProblem final_trajectory_problem(const UniformBSpline& optimized,
                                        const KinematicState& start,
                                        const FinalTrajectoryConfig& config) {
  validate(config);
  if (!start.p.allFinite() || !start.v.allFinite() || !start.a.allFinite()) {
    throw std::invalid_argument("build_final_trajectory: start state is not finite");
  }
  const double total = optimized.duration();
  const double interval = config.sample_interval_s;
  MinJerkProblem problem;
  problem.start = start;
  problem.waypoints.push_back(start.p);
  double t = interval;
  // Interior samples; the last segment is kept at least half an interval long so it is not tiny.
  for (; t < total - 0.5 * interval; t += interval) {
    problem.waypoints.push_back(optimized.evaluate(t, 0));
    problem.durations.push_back(interval);
  }
  const double t_last = problem.durations.size() * interval;
  problem.durations.push_back(total - t_last);
  problem.end.p = optimized.evaluate(total, 0);
  problem.end.v = optimized.evaluate(total, 1);
  problem.end.a = optimized.evaluate(total, 2);
  problem.waypoints.push_back(problem.end.p);
  return problem;
}

PiecewiseQuintic build_final_trajectory(const UniformBSpline& optimized,
                                        const KinematicState& start,
                                        const FinalTrajectoryConfig& config) {
  return solve_min_jerk(final_trajectory_problem(optimized, start, config));
}

}  // namespace tunnelfly::planning
