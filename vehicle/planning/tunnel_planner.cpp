#include "vehicle/planning/tunnel_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "common/params/param_table.h"
#include "vehicle/planning/time_allocation.h"

namespace tunnelfly::planning {
namespace {

using C = PlannerConfig;

const std::vector<ParamField<C>>& table() {
  static const std::vector<ParamField<C>> fields = {
      {&C::commit_time_s, nullptr, "commit_time", 0.0, 1.0, "s",
       "A new plan starts this far ahead on the executing trajectory, so the part being flown "
       "while planning never changes; 0.1 s (one replan period) in the follow-up system."},
  };
  return fields;
}

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

KinematicState kinematic(const FlatState& s) { return {s.p, s.v, s.a}; }

// Speeds within this of the start speed are flown on the evenly spaced centre line as it is.
constexpr double kConstantSpeedToleranceMps = 0.05;

// The optimiser's problem: the centre line's waypoints at one per knot of dt = S / v_plan, the
// start state, and an end state on the last waypoint moving along the centre line's end
// direction. When the plan's speed differs from the start speed (a start from a hover, a slowdown
// for a short horizon), the waypoints are re-spaced along a speed ramp at the governor's accel or
// braking rate and each interval's speed target follows the ramp (time_allocation.h).
BSplineProblem optimizer_problem(const CenterLine& line, const FlatState& start, double v_plan,
                                 const PlannerConfig& config) {
  BSplineProblem problem;
  problem.degree = config.center_line.spline_degree;
  problem.knot_span_s = config.center_line.step_length_m / v_plan;
  problem.v_des_mps = v_plan;
  problem.start = kinematic(start);
  problem.end.p = line.waypoints_world.back();
  problem.end.a = Vec3::Zero();
  const double v0 = start.v.norm();
  if (std::abs(v0 - v_plan) <= kConstantSpeedToleranceMps) {
    problem.waypoints = line.waypoints_world;
    problem.end.v = v_plan * line.end_direction_world;
    return problem;
  }
  const double rate = v_plan > v0 ? config.governor.accel_mps2 : config.governor.braking_mps2;
  const SpeedRamp ramp{v0, v_plan, rate};
  const double dt = problem.knot_span_s;
  problem.waypoints = resample_by_time(line.waypoints_world, ramp, dt);
  const double t_end = dt * static_cast<double>(problem.waypoints.size() - 1);
  problem.end.v = ramp.speed_at(t_end) * line.end_direction_world;
  // Control-point interval i of a uniform spline whose waypoint j sits at t = j dt lies around
  // t = (i + 1/2 - (degree - 1)/2) dt.
  const int intervals = static_cast<int>(problem.waypoints.size()) + problem.degree - 2;
  for (int i = 0; i < intervals; ++i) {
    const double t = (i + 0.5 - 0.5 * (problem.degree - 1)) * dt;
    problem.v_des_per_interval.push_back(ramp.speed_at(t));
  }
  return problem;
}

}  // namespace

void declare_params(ParamSet& params, PlannerConfig& config) {
  declare_params(params, config.center_line, "planning.center_line");
  declare_params(params, config.optimizer, "planning.optimizer");
  declare_params(params, config.final_trajectory, "planning.final_trajectory");
  declare_params(params, config.governor, "planning.governor");
  declare_fields(params, config, "planning", table());
}

void validate(const PlannerConfig& config) {
  validate(config.center_line, "planning.center_line");
  validate(config.optimizer, "planning.optimizer");
  validate(config.final_trajectory, "planning.final_trajectory");
  validate(config.governor, "planning.governor");
  validate_fields(config, "planning", table());
}

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kHorizonTooShort:
      return "horizon_too_short";
    case PlanStatus::kOptimizerFailed:
      return "optimizer_failed";
    case PlanStatus::kTrajectoryFailed:
      return "trajectory_failed";
    case PlanStatus::kExitAhead:
      return "exit_ahead";
  }
  return "unknown";
}

TunnelPlanner::TunnelPlanner(const PlannerConfig& config)
    : config_(config), extractor_(config.center_line), optimizer_(config.optimizer) {
  validate(config_);
}

TunnelPlanner::TunnelPlanner(const PlannerConfig& config, SplineSolver solver)
    : TunnelPlanner(config) {
  solver_ = std::move(solver);
}

double TunnelPlanner::plan_range(double v_des) const {
  // The line must reach at least as far as the vehicle needs to stop from v_des, so a clear
  // straight tunnel never slows it.
  return std::max(config_.center_line.plan_range_m,
                  stopping_length(v_des, config_.governor) + config_.center_line.step_length_m);
}

// The governor's part: the known horizon of the line, the speed it allows, and whether a plan
// starting at `start` can be flown on it. Empty when it can; otherwise why not.
std::string TunnelPlanner::govern(const CenterLine& line, const FlatState& start, double v_des,
                                  PlanResult* result) const {
  const SpeedGovernorConfig& g = config_.governor;
  const bool exit = line.stop == CenterLineStop::kExitReached;
  result->horizon_m = exit ? std::numeric_limits<double>::infinity() : line.length_m;
  result->v_plan_mps = governed_speed(result->horizon_m, v_des, g);
  std::ostringstream os;
  os << "centre line " << to_string(line.stop) << " after " << line.length_m << " m ("
     << line.waypoints_world.size() << " waypoints): " << line.detail;
  const int min_waypoints = config_.center_line.spline_degree + 1;
  if (!line.spline || static_cast<int>(line.waypoints_world.size()) < min_waypoints) {
    return os.str() + "; a plan needs " + std::to_string(min_waypoints) + " waypoints";
  }
  if (result->v_plan_mps < g.min_speed_mps) {
    os << "; governed speed " << result->v_plan_mps << " m/s < min_speed " << g.min_speed_mps;
    return os.str();
  }
  const double brake_m = start.v.squaredNorm() / (2.0 * g.braking_mps2) + g.stop_margin_m;
  if (!exit && brake_m > line.length_m) {
    os << "; braking from " << start.v.norm() << " m/s needs " << brake_m << " m";
    return os.str();
  }
  return "";
}

PlanResult TunnelPlanner::plan(const FlatState& start, double v_des, double tunnel_dimension_m,
                               const mapping::DistanceField& field, const Vec3& dir_hint) {
  const Clock::time_point t0 = Clock::now();
  PlanResult result;
  CenterLineInput input{start.p, start.v, tunnel_dimension_m, v_des, plan_range(v_des), dir_hint};
  result.center_line = extractor_.extract(input, field);
  result.timings.center_line_s = seconds_since(t0);
  CenterLine& line = result.center_line;
  const std::string refused = govern(line, start, v_des, &result);
  if (!refused.empty()) {
    const bool exit = line.stop == CenterLineStop::kExitReached;
    result.status = exit ? PlanStatus::kExitAhead : PlanStatus::kHorizonTooShort;
    result.detail = refused;
    result.timings.total_s = seconds_since(t0);
    return result;
  }
  const Clock::time_point t1 = Clock::now();
  const BSplineProblem problem = optimizer_problem(line, start, result.v_plan_mps, config_);
  const UniformBSpline guess =
      UniformBSpline::fit(problem.degree, problem.knot_span_s, problem.waypoints);
  OptimizerResult optimized = solver_ ? solver_(problem, guess.control_points())
                                      : optimizer_.optimize(problem, guess.control_points());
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
