#pragma once
// The intra-tunnel planner (paper Sec. III-B): centre line (Algorithm 1) -> B-spline optimisation
// (eqs. (1)-(6)) -> minimum-jerk trajectory with the initial state as a hard constraint. One call
// per replanning cycle (10 Hz peri-replanning, driven by the mission).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/math/min_jerk.h"
#include "common/math/trajectory.h"
#include "common/params/param_set.h"
#include "vehicle/mapping/distance_field.h"
#include "vehicle/planning/bspline_optimizer.h"
#include "vehicle/planning/center_line.h"
#include "vehicle/planning/final_trajectory.h"
#include "vehicle/planning/speed_governor.h"

namespace tunnelfly::planning {

struct PlannerConfig {
  CenterLineConfig center_line;
  OptimizerConfig optimizer;
  FinalTrajectoryConfig final_trajectory;
  SpeedGovernorConfig governor;
  double commit_time_s = 0.1;  // the plan starts at the executing trajectory's now + this
};

// Declares every planner parameter under "planning.".
void declare_params(ParamSet& params, PlannerConfig& config);
void validate(const PlannerConfig& config);

enum class PlanStatus {
  kOk,
  kHorizonTooShort,   // the known centre line is too short to fly on: the governed speed is below
                      // its minimum, or the plan's start speed cannot be braked within it
  kOptimizerFailed,   // the optimiser returned no usable solution
  kTrajectoryFailed,  // the minimum-jerk problem could not be solved
  kExitAhead,         // the centre line reached the exit within a spline's few waypoints: the
                      // executing plan already runs there (not a failure)
};
const char* to_string(PlanStatus status);

// Wall-clock durations of the stages [s], measured for reports; nothing in the plan depends on
// them.
struct StageTimings {
  double center_line_s = 0.0;
  double optimization_s = 0.0;
  double min_jerk_s = 0.0;
  double total_s = 0.0;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kHorizonTooShort;
  std::string detail;                          // human-readable reason for anything but kOk
  CenterLine center_line;                      // always filled (its stop says why it ended)
  std::optional<UniformBSpline> optimized;     // set from the optimiser stage on
  std::optional<PiecewiseQuintic> trajectory;  // set when status == kOk; t = 0 is `start`
  OptimizerReport optimizer;
  StageTimings timings;
  // The known horizon the governor used [m] (+inf when the line reached the exit: free space
  // beyond) and the speed the plan was made for [m/s], <= v_des.
  double horizon_m = 0.0;
  double v_plan_mps = 0.0;
  bool ok() const { return status == PlanStatus::kOk; }
};

// Solves the B-spline problem from an initial guess; the planner's own is BSplineOptimizer.
using SplineSolver =
    std::function<OptimizerResult(const BSplineProblem&, const std::vector<Vec3>& initial)>;

class TunnelPlanner {
 public:
  explicit TunnelPlanner(const PlannerConfig& config);  // validates (std::invalid_argument)
  // With another solver in place of BSplineOptimizer: replan_bench times the one it replaced.
  TunnelPlanner(const PlannerConfig& config, SplineSolver solver);

  // start: the executing trajectory's state at now + commit_time (see start_for_replan()).
  // v_des [m/s] > 0, tunnel_dimension D [m] > 0; bad values throw std::invalid_argument.
  // dir_hint (unit or zero): the travel direction when start is (nearly) at rest, e.g. a replan
  // from a hover after a stop. The speed flown is the governor's for the line found (<= v_des).
  PlanResult plan(const FlatState& start, double v_des, double tunnel_dimension_m,
                  const mapping::DistanceField& field, const Vec3& dir_hint = Vec3::Zero());

  // The commit rule, written once: a replan made at t_now [s] (on the executing trajectory's own
  // clock) starts where that trajectory will be commit_time later, so the vehicle flies on
  // unchanged while the plan is made; the executing trajectory is kept until then and the plan
  // spliced on there (mission_tunnel.cpp).
  double commit_time_s() const { return config_.commit_time_s; }
  double replan_start_time(double t_now_s) const { return t_now_s + config_.commit_time_s; }
  FlatState start_for_replan(const Trajectory& executing, double t_now_s) const {
    return executing.sample(replan_start_time(t_now_s));
  }

  const PlannerConfig& config() const { return config_; }

  // R_p for v_des: the configured range, or the governor's stopping length if that is longer.
  double plan_range(double v_des) const;

 private:
  std::string govern(const CenterLine& line, const FlatState& start, double v_des,
                     PlanResult* result) const;

  PlannerConfig config_;
  CenterLineExtractor extractor_;
  BSplineOptimizer optimizer_;
  SplineSolver solver_;  // empty: optimizer_
};

}  // namespace tunnelfly::planning
