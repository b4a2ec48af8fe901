#pragma once
// Tunables of the tunnel mission (paper Sec. III-A workflow: pre-tunnel entrance localisation and
// approach, intra-tunnel 10 Hz peri-replanning, post-tunnel deceleration). The tunnel dimension D
// is not a parameter here: the app passes it in (MissionInputs) from the world it flies.
#include "common/params/param_set.h"

namespace tunnelfly::mission {

struct MissionConfig {
  // Pre-tunnel.
  double takeoff_settle_s = 2.0;         // hover this long before looking for the entrance
  double localisation_timeout_s = 20.0;  // no confident entrance by then -> ABORT (hold)
  double min_entrance_confidence = 0.7;  // EntranceEstimate::confidence needed to proceed
  // v_des until the operator sets one. Not a parameter: the vehicle's --speed (default 1.0 m/s,
  // where the paper's curved tunnels show their lowest errors, Sec. IV) is the one place to set it.
  double speed_default_mps = 1.0;
  double speed_min_mps = 0.1;            // accepted SetSpeed range (the paper's tested range)
  double speed_max_mps = 2.5;
  double approach_standoff_m = 1.0;      // the approach passes this far out on the entrance axis
  double approach_max_accel_mps2 = 1.0;  // duration allocation of the approach mini-jerk
  double approach_run_in_s = 0.5;        // constant-velocity run past the entrance plane
  double entrance_tolerance_m = 0.02;    // IN_TUNNEL once this close to (or past) the plane
  // Intra-tunnel.
  double replan_period_s = 0.1;       // 10 Hz peri-replanning
  double min_clearance_m = 0.2;       // EDF at the vehicle below this -> warning, then safe stop
  double clearance_recovery_s = 1.0;  // inside: time allowed to recover before the safe stop
  double replan_overrun_budget_s = 0.05;  // a replan taking longer (wall clock) is warned
  double map_stale_s = 0.4;               // inside: no map update for this long is warned
  double keep_horizon_margin_m = 0.5;     // a new plan this much shorter than the executing one
                                          // is not taken while the executing one stays clear
  double exit_margin_m = 0.3;             // EXIT once this close (along track) to the exit point
  // Recovery: stopped inside on a horizon too short to fly, mapping and replanning.
  double recovery_timeout_s = 20.0;  // in RECOVER this long without a plan -> STUCK
  double recovery_look_angle_rad = 0.35;  // yaw offsets tried to see past what blocks the view
  double recovery_look_period_s = 2.0;    // hover this long at each look direction
  double recovery_retreat_m = 0.35;       // back off along the path flown to see the blind zone
  double recovery_min_progress_m = 0.5;   // a stop nearer the last recovery keeps its timer
  // Post-tunnel and stops.
  double exit_runout_m = 1.0;      // straight run along the exit direction before braking
  double deceleration_mps2 = 1.5;  // braking of the exit, the safe stop and holds
};

// Declares every field under "mission.*" (defaults are the member initialisers above).
void declare_params(ParamSet& params, MissionConfig& config);
// Throws std::invalid_argument naming the key, the value and the limit of a bad field, or the
// pair of fields that contradict each other (e.g. speed_default outside [speed_min, speed_max]).
void validate(const MissionConfig& config);

}  // namespace tunnelfly::mission
