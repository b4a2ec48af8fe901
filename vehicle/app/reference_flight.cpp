#include "vehicle/app/reference_flight.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include "vehicle/app/flight_log.h"
#include "vehicle/app/simulated_vehicle.h"
#include "vehicle/control/se3_controller.h"
#include "vehicle/control/trajectory_server.h"

namespace tunnelfly::app {
namespace {

// Hover at the start this long before the reference begins, so the flight starts from rest.
constexpr double kInitialHoverS = 0.5;

std::string judge(const SimulatedVehicle& vehicle, bool finished) {
  if (vehicle.crashed()) return "crash";
  if (!vehicle.physics().contacts().empty()) return "contact";
  return finished ? "success" : "timeout";
}

// The flight is over when the vehicle hovers at the end of the reference.
bool settled_at(const RigidBodyState& truth, const Vec3& p_end) {
  constexpr double kArriveRadiusM = 0.15, kHoverSpeedMps = 0.1;
  return (truth.p_world_body - p_end).norm() < kArriveRadiusM &&
         truth.v_world.norm() < kHoverSpeedMps;
}

}  // namespace

FlightResult fly_reference(const sim::World& world, const VehicleConfig& config,
                           const FlightOptions& options) {
  const ReferencePlan plan = build_reference_plan(world, options.speed_mps, config.reference);
  SimulatedVehicle vehicle(world, config, options.seed, options.realtime);
  control::Se3Controller controller(config.onboard.se3);
  control::TrajectoryServer server(config.onboard.trajectory);
  server.hold(world.spec().start_position, world.spec().start_yaw_rad);
  server.set_trajectory(plan.trajectory, kInitialHoverS);

  std::optional<FlightCsvLog> csv;
  if (!options.log_dir.empty()) csv.emplace(options.log_dir + "/flight.csv");

  const int64_t steps_per_control = onboard::ticks_per_period(
      vehicle.tick_s(), config.onboard.control_rate_hz, "run.control_rate_hz");
  const int steps_per_log = std::max(
      1, static_cast<int>(std::lround(config.run.physics_rate_hz / config.run.log_rate_hz)));
  const double control_dt = steps_per_control * vehicle.tick_s();
  const double t_done = kInitialHoverS + plan.trajectory->duration() + config.run.settle_time_s;
  const double t_limit = t_done + config.run.timeout_margin_s;
  const auto wall_start = std::chrono::steady_clock::now();

  TrackingErrorAccumulator errors;
  FlightResult result;
  result.min_clearance_m = vehicle.clearance_m();
  ReferenceState ref;
  bool finished = false;
  for (long step = 0;; ++step) {
    const RigidBodyState& truth = vehicle.true_state();
    if (step % steps_per_control == 0) {
      ref = server.reference(truth.t_s);
      vehicle.flight_controller().send(controller.compute(truth, ref, control_dt));
      double s = 0.0;
      const TunnelFrame frame = tunnel_frame_at(world, ref.p_world, &s);
      errors.add(truth.p_world_body - ref.p_world, frame);
      if (csv && step % steps_per_log == 0) csv->write(truth, ref, vehicle.clearance_m(), frame, s);
    }
    vehicle.advance();
    vehicle.take_imu();  // a reference flight flies the true state: its IMU samples go unread
    result.min_clearance_m = std::min(result.min_clearance_m, vehicle.clearance_m());
    const double t = vehicle.true_state().t_s;
    if (vehicle.crashed()) break;
    if (t >= t_done && settled_at(vehicle.true_state(), plan.trajectory->sample(1e9).p)) {
      finished = true;
      break;
    }
    if (t >= t_limit) break;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.outcome = judge(vehicle, finished);
  result.wall_contacts = static_cast<int>(vehicle.physics().contacts().size());
  result.duration_s = vehicle.true_state().t_s;
  result.rmse = errors.summary();
  result.max_lateral_error_m = errors.max_abs_lateral();
  result.wall_time_s = wall;
  result.realtime_factor = wall > 0.0 ? result.duration_s / wall : 0.0;
  return result;
}

}  // namespace tunnelfly::app
