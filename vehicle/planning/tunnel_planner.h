#pragma once
// The intra-tunnel planner (paper Sec. III-B): centre line (Algorithm 1) -> B-spline optimisation
// (eqs. (1)-(6)) -> minimum-jerk trajectory with the initial state as a hard constraint. One call
// per replanning cycle (10 Hz peri-replanning, driven by the mission).
#include <optional>
#include <string>

#include "common/math/min_jerk.h"
#include "common/math/trajectory.h"
#include "common/params/param_set.h"
#include "vehicle/mapping/distance_field.h"
#include "vehicle/planning/bspline_optimizer.h"
#include "vehicle/planning/center_line.h"
#include "vehicle/planning/final_trajectory.h"

namespace tunnelfly::planning {

struct PlannerConfig {
  CenterLineConfig center_line;
  OptimizerConfig optimizer;
  FinalTrajectoryConfig final_trajectory;
  double replan_rate_hz = 10.0;  // for the mission's scheduler
  double commit_time_s = 0.1;    // the plan starts at the executing trajectory's now + this
  double min_plan_length_m = 0.25;
};

// Declares every planner parameter under "planning.".
void declare_params(ParamSet& params, PlannerConfig& config);
void validate(const PlannerConfig& config);

enum class PlanStatus {
  kOk,
  kCenterLineFailed,  // the centre line stopped degenerate before min_plan_length (see detail)
  kOptimizerFailed,   // Ceres returned no usable solution
  kTrajectoryFailed,  // the minimum-jerk problem could not be solved
  kTooShort,          // exit, frontier or range came before min_plan_length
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
  PlanStatus status = PlanStatus::kCenterLineFailed;
  std::string detail;                          // human-readable reason for anything but kOk
  CenterLine center_line;                      // always filled (its stop says why it ended)
  std::optional<UniformBSpline> optimized;     // set from the optimiser stage on
  std::optional<PiecewiseQuintic> trajectory;  // set when status == kOk; t = 0 is `start`
  OptimizerReport optimizer;
  StageTimings timings;
  bool ok() const { return status == PlanStatus::kOk; }
};

class TunnelPlanner {
 public:
  explicit TunnelPlanner(const PlannerConfig& config);  // validates (std::invalid_argument)

  // start: the executing trajectory's state at now + commit_time (see start_for_replan()).
  // v_des [m/s] > 0, tunnel_dimension D [m] > 0; bad values throw std::invalid_argument.
  PlanResult plan(const FlatState& start, double v_des, double tunnel_dimension_m,
                  const mapping::DistanceField& field);

  // The state a replan at time t_now [s] (on `executing`'s own clock) must start from.
  FlatState start_for_replan(const Trajectory& executing, double t_now_s) const {
    return executing.sample(t_now_s + config_.commit_time_s);
  }

  const PlannerConfig& config() const { return config_; }

 private:
  PlannerConfig config_;
  CenterLineExtractor extractor_;
  BSplineOptimizer optimizer_;
};

}  // namespace tunnelfly::planning
