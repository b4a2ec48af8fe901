#include "vehicle/app/reference_trajectory.h"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace tunnelfly::app {

ReferencePlan build_reference_plan(const sim::World& world, double speed_mps,
                                   const ReferencePlanConfig& config) {
  if (!(speed_mps > 0.0)) throw std::invalid_argument("reference speed must be > 0 m/s");
  const double length = world.length();
  Vec3 t0, l0, u0, t1, l1, u1;
  world.axis_frame(0.0, &t0, &l0, &u0);
  world.axis_frame(length, &t1, &l1, &u1);

  std::vector<Vec3> waypoints;
  waypoints.push_back(world.spec().start_position);
  waypoints.push_back(world.axis_point(0.0) - config.approach_length_m * t0);
  const std::size_t enter_index = waypoints.size();
  const int n = std::max(1, static_cast<int>(std::ceil(length / config.waypoint_spacing_m)));
  for (int i = 0; i <= n; ++i) waypoints.push_back(world.axis_point(length * i / n));
  const std::size_t exit_index = waypoints.size() - 1;
  waypoints.push_back(world.axis_point(length) + config.exit_length_m * t1);
  waypoints.push_back(world.axis_point(length) +
                      (config.exit_length_m + config.stop_length_m) * t1);

  MinJerkProblem problem;
  problem.waypoints = waypoints;
  problem.durations = allocate_durations(waypoints, speed_mps, 0.0, 0.0, config.max_accel_mps2);
  problem.start.p = waypoints.front();
  problem.end.p = waypoints.back();

  ReferencePlan plan;
  plan.trajectory = std::make_shared<PiecewiseQuintic>(solve_min_jerk(problem));
  for (std::size_t i = 0; i < problem.durations.size(); ++i) {
    if (i < enter_index) plan.t_enter_s += problem.durations[i];
    if (i < exit_index) plan.t_exit_s += problem.durations[i];
  }
  return plan;
}

}  // namespace tunnelfly::app
