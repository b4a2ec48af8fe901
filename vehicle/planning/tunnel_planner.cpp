#include "vehicle/planning/tunnel_planner.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "vehicle/planning/param_table.h"

namespace tunnelfly::planning {
namespace {

using C = PlannerConfig;

const std::vector<ParamField<C>>& table() {
  static const std::vector<ParamField<C>> fields = {
      {&C::replan_rate_hz, nullptr, "replan_rate", 1.0, 50.0, "Hz",
       "Peri-replanning rate inside the tunnel: 10 Hz in the paper."},
      {&C::commit_time_s, nullptr, "commit_time", 0.0, 1.0, "s",
       "A new plan starts this far ahead on the executing trajectory, so the part being flown "
       "while "
       "planning never changes; 0.1 s (one replan period) in the follow-up system."},
      {&C::min_plan_length_m, nullptr, "min_plan_length", 0.05, 2.0, "m",
       "Shorter centre lines are not planned on (too_short): 0.25 m is 0.25 s at 1 m/s, more than "
       "two replan periods of flight."},
  };
  return fields;
}

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

KinematicState kinematic(const FlatState& s) { return {s.p, s.v, s.a}; }

// The optimiser's problem: waypoints of the centre line, the start state, and an end state on the
// last waypoint moving at v_des along the centre line's end direction.
BSplineProblem optimizer_problem(const CenterLine& line, const FlatState& start, double v_des) {
  BSplineProblem problem;
  problem.degree = line.spline->degree();
  problem.knot_span_s = line.spline->knot_span();
  problem.waypoints = line.waypoints_world;
  problem.v_des_mps = v_des;
  problem.start = kinematic(start);
  problem.end.p = line.waypoints_world.back();
  problem.end.v = v_des * line.end_direction_world;
  problem.end.a = Vec3::Zero();
  return problem;
}

}  // namespace

void declare_params(ParamSet& params, PlannerConfig& config) {
  declare_params(params, config.center_line, "planning.center_line");
  declare_params(params, config.optimizer, "planning.optimizer");
  declare_params(params, config.final_trajectory, "planning.final_trajectory");
  declare_fields(params, config, "planning", table());
}

void validate(const PlannerConfig& config) {
  validate(config.center_line, "planning.center_line");
  validate(config.optimizer, "planning.optimizer");
  validate(config.final_trajectory, "planning.final_trajectory");
  validate_fields(config, "planning", table());
}

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kCenterLineFailed:
      return "center_line_failed";
    case PlanStatus::kOptimizerFailed:
      return "optimizer_failed";
    case PlanStatus::kTrajectoryFailed:
      return "trajectory_failed";
    case PlanStatus::kTooShort:
      return "too_short";
  }
  return "unknown";
}

TunnelPlanner::TunnelPlanner(const PlannerConfig& config)
    : config_(config), extractor_(config.center_line), optimizer_(config.optimizer) {
  validate(config_);
}

PlanResult TunnelPlanner::plan(const FlatState& start, double v_des, double tunnel_dimension_m,
                               const mapping::DistanceField& field) {
  const Clock::time_point t0 = Clock::now();
  PlanResult result;
  result.center_line = extractor_.extract({start.p, start.v, tunnel_dimension_m, v_des}, field);
  result.timings.center_line_s = seconds_since(t0);
  const CenterLine& line = result.center_line;
  const int min_waypoints = config_.center_line.spline_degree + 1;
  if (!line.spline || static_cast<int>(line.waypoints_world.size()) < min_waypoints ||
      line.length_m < config_.min_plan_length_m) {
    std::ostringstream os;
    os << "centre line " << to_string(line.stop) << " after " << line.length_m << " m ("
       << line.waypoints_world.size() << " waypoints, need " << config_.min_plan_length_m
       << " m and " << min_waypoints << "): " << line.detail;
    result.status = line.stop == CenterLineStop::kDegenerate ? PlanStatus::kCenterLineFailed
                                                             : PlanStatus::kTooShort;
    result.detail = os.str();
    result.timings.total_s = seconds_since(t0);
    return result;
  }

  const Clock::time_point t1 = Clock::now();
  OptimizerResult optimized =
      optimizer_.optimize(optimizer_problem(line, start, v_des), line.spline->control_points());
  result.optimizer = optimized.report;
  result.timings.optimization_s = seconds_since(t1);
  if (!optimized.spline) {
    result.status = PlanStatus::kOptimizerFailed;
    result.detail = "optimizer: " + optimized.report.message;
    result.timings.total_s = seconds_since(t0);
    return result;
  }
  result.optimized = std::move(optimized.spline);

  const Clock::time_point t2 = Clock::now();
  try {
    result.trajectory =
        build_final_trajectory(*result.optimized, kinematic(start), config_.final_trajectory);
    result.status = PlanStatus::kOk;
  } catch (const std::invalid_argument& e) {
    result.status = PlanStatus::kTrajectoryFailed;
    result.detail = std::string("min-jerk: ") + e.what();
  }
  result.timings.min_jerk_s = seconds_since(t2);
  result.timings.total_s = seconds_since(t0);
  return result;
}

}  // namespace tunnelfly::planning
