#pragma once
// Every parameter of the vehicle executable in one table: each module declares its own fields
// (declare_params next to its config struct); this gathers them so --help-params, --params FILE and
// --param key=value see one consistent set.
#include "common/params/param_set.h"
#include "vehicle/app/ground_bridge_config.h"
#include "vehicle/app/reference_trajectory.h"
#include "vehicle/app/truth_pose_estimator.h"
#include "vehicle/onboard/onboard_config.h"
#include "vehicle/sim/faults/fault_schedule.h"
#include "vehicle/sim/flight_controller/sim_flight_controller.h"
#include "vehicle/sim/physics/aero.h"
#include "vehicle/sim/physics/imu.h"
#include "vehicle/sim/physics/quadrotor_params.h"
#include "vehicle/sim/sensors/camera_config.h"
#include "vehicle/transport/vehicle_link.h"

namespace tunnelfly::app {

// The simulation's physics and log rates and the flight's time limits (the onboard rates are in
// onboard::OnboardConfig).
struct RunConfig {
  double physics_rate_hz = 1000.0;  // rigid-body integration (RK4): the airframe's base tick
  double log_rate_hz = 50.0;        // per-step CSV rows
  double settle_time_s = 2.0;       // hover after the trajectory ends before the flight is judged
  double timeout_margin_s = 15.0;  // extra time beyond the plan before a flight counts as timed out
  double mission_time_limit_s = 150.0;  // autonomous mission: simulated time before a timeout
  double stuck_window_s = 8.0;          // autonomous mission: no progress for this long = stuck
};
void declare_params(ParamSet& params, RunConfig& config);
void declare_params(ParamSet& params, ReferencePlanConfig& config);

struct VehicleConfig {
  sim::QuadrotorParams quad;
  sim::AeroParams aero;
  sim::ImuParams imu;
  sim::SimFlightControllerConfig flight_controller;
  sim::RgbdCameraConfig camera;
  RunConfig run;
  ReferencePlanConfig reference;
  // The onboard stack (estimation, mapping, planning, control, mission and its scheduler's rates).
  onboard::OnboardConfig onboard;
  TruthEstimatorConfig estimator;  // the debugging pose estimator of the simulation
  // The adapter to the ground station.
  transport::VehicleLinkConfig link;
  GroundBridgeConfig bridge;
  // Simulated hardware faults (sim.fault.*), all off by default.
  sim::FaultConfig faults;
};

// Declares every parameter of `config` into `params` (which keeps pointers into `config`: keep both
// alive together).
void declare_all_params(ParamSet& params, VehicleConfig& config);

}  // namespace tunnelfly::app
