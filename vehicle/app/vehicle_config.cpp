#include "vehicle/app/vehicle_config.h"

namespace tunnelfly::app {

void declare_params(ParamSet& p, RunConfig& c) {
  p.add(&c.physics_rate_hz,
        {"run.physics_rate_hz", 500.0, 5000.0, "Hz",
         "RK4 integration rate; >= 500 Hz resolves the ~30 ms motor lag and the "
         "rate loop (public simulators use 240 Hz-1 kHz)"});
  p.add(&c.log_rate_hz, {"run.log_rate_hz", 1.0, 1000.0, "Hz",
                         "rows per second of the per-step CSV written with --log-dir"});
  p.add(&c.settle_time_s, {"run.settle_time_s", 0.0, 30.0, "s",
                           "hover time after the trajectory ends before the flight is judged"});
  p.add(&c.timeout_margin_s, {"run.timeout_margin_s", 1.0, 600.0, "s",
                              "time beyond the planned duration before the flight is a timeout"});
  p.add(&c.mission_time_limit_s, {"run.mission_time_limit_s", 10.0, 3600.0, "s",
                                  "autonomous mission: simulated time before it is a timeout "
                                  "(the slowest catalogue mission at 0.2 m/s takes ~70 s)"});
  p.add(&c.stuck_window_s, {"run.stuck_window_s", 1.0, 120.0, "s",
                            "autonomous mission: moving less than 5 cm for this long while flying "
                            "an approach or the tunnel is 'stuck'"});
}

void declare_params(ParamSet& p, ReferencePlanConfig& c) {
  p.add(&c.approach_length_m, {"reference.approach_length_m", 0.2, 5.0, "m",
                               "straight run-up on the entrance axis so the vehicle enters at "
                               "speed and aligned"});
  p.add(&c.exit_length_m,
        {"reference.exit_length_m", 0.2, 5.0, "m", "run-out at cruise speed past the exit"});
  p.add(&c.stop_length_m, {"reference.stop_length_m", 0.2, 5.0, "m",
                           "distance to decelerate to a hover after the run-out"});
  p.add(&c.waypoint_spacing_m, {"reference.waypoint_spacing_m", 0.05, 2.0, "m",
                                "centre-line waypoint spacing of the reference mini-jerk"});
  p.add(&c.max_accel_mps2, {"reference.max_accel_mps2", 0.2, 5.0, "m/s^2",
                            "acceleration used to time the speed-up and slow-down segments"});
}

void declare_all_params(ParamSet& params, VehicleConfig& c) {
  sim::declare_params(params, c.quad);
  sim::declare_params(params, c.aero);
  sim::declare_params(params, c.imu);
  sim::declare_params(params, c.flight_controller);
  sim::declare_params(params, c.camera);
  declare_params(params, c.run);
  declare_params(params, c.reference);
  onboard::declare_params(params, c.onboard);
  declare_params(params, c.estimator);
  transport::declare_params(params, c.link);
  declare_params(params, c.bridge);
  sim::declare_params(params, c.faults);
}

}  // namespace tunnelfly::app
