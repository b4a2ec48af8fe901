#include "vehicle/mission/mission_config.h"

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/params/param_table.h"

namespace tunnelfly::mission {
namespace {

using C = MissionConfig;
using Field = ParamField<MissionConfig>;

// One row per field (common/params/param_table.h): written once, used to declare the ParamSet and
// to validate a struct built in code. The default is the member initialiser.
const std::vector<Field>& table() {
  static const std::vector<Field> fields = {
      {&C::takeoff_settle_s, nullptr, "takeoff_settle_time", 0.0, 30.0, "s",
       "Hover this long after take-off before localising the entrance, so the controller's "
       "transient has died out and the marker frames are steady (~3 controller time constants)."},
      {&C::localisation_timeout_s, nullptr, "localisation_timeout", 1.0, 300.0, "s",
       "No confident entrance estimate by then: ABORT and hold. 20 s gives the localiser hundreds "
       "of 30 Hz frames for its multiple detections and outlier rejection (Sec. III-A)."},
      {&C::min_entrance_confidence, nullptr, "min_entrance_confidence", 0.0, 1.0, "1",
       "EntranceEstimate confidence needed to offer the entrance to the operator; below it the "
       "mission keeps localising until the timeout."},
      {&C::speed_min_mps, nullptr, "speed.min", 0.05, 2.5, "m/s",
       "Lowest SetSpeed accepted: 0.1 m/s, the slowest speed the paper tested (Sec. III-C-2)."},
      {&C::speed_max_mps, nullptr, "speed.max", 0.1, 3.0, "m/s",
       "Highest SetSpeed accepted: 2.5 m/s, the fastest speed the paper tested (60% wall contact "
       "there; the practical range is 1.0-1.5 m/s)."},
      {&C::approach_standoff_m, nullptr, "approach.standoff", 0.0, 5.0, "m",
       "The approach passes a point this far out on the entrance axis, so the last metre is "
       "flown straight along the normal into the aerodynamic change at the entrance."},
      {&C::approach_max_accel_mps2, nullptr, "approach.max_accel", 0.1, 5.0, "m/s^2",
       "Acceleration used to allocate the approach mini-jerk's durations: gentle (~6 deg tilt) "
       "so the vehicle arrives settled at v_des."},
      {&C::approach_run_in_s, nullptr, "approach.run_in", 0.2, 3.0, "s",
       "The approach continues at v_des along the normal for at least this long past the "
       "entrance plane, so the first intra-tunnel replans start from a moving state (5 replan "
       "periods); longer when the governor's stopping length at v_des needs it."},
      {&C::entrance_tolerance_m, nullptr, "approach.entrance_tolerance", 0.0, 0.5, "m",
       "Intra-tunnel replanning starts once the vehicle is this close to the entrance plane "
       "(or past it)."},
      {&C::replan_period_s, nullptr, "replan_period", 0.02, 1.0, "s",
       "Peri-replanning period inside the tunnel: 10 Hz in the paper (Sec. III-A)."},
      {&C::min_clearance_m, nullptr, "min_clearance", 0.0, 1.0, "m",
       "EDF at the vehicle centre below this is a warning and, if it lasts, the safe stop: "
       "0.20 m is the propeller radius of the 0.40 m vehicle, i.e. the props are about to touch "
       "the wall."},
      {&C::clearance_recovery_s, nullptr, "clearance_recovery", 0.0, 10.0, "s",
       "Inside the tunnel, how long the clearance may stay below the bound while the replanning "
       "re-centres the vehicle before the safe stop (the issue's 'continue on the last valid "
       "trajectory while replanning'); 1 s is 10 replans. Outside, low clearance holds at once."},
      {&C::replan_overrun_budget_s, nullptr, "replan_overrun_budget", 0.001, 1.0, "s",
       "A replan taking longer than this (wall clock) is counted and warned: half the 0.1 s "
       "period, the time the commit horizon leaves for planning onboard."},
      {&C::map_stale_s, nullptr, "map_stale", 0.1, 10.0, "s",
       "Inside the tunnel, a map that has not updated for this long (camera blackout, stalled "
       "mapping worker) is warned to the operator, and again when it updates: normal flight "
       "hands a frame over at least every ~0.3 s (0.2 s keyframe gate + 2 camera ticks). No map "
       "means the known horizon stops growing, so the speed governor slows the vehicle and the "
       "mission brakes to RECOVER on the last known path if it lasts."},
      {&C::keep_horizon_margin_m, nullptr, "keep_horizon_margin", 0.0, 10.0, "m",
       "A successful replan whose centre line reaches this much less far than the executing "
       "trajectory's path (a line cut short by a poorly mapped stretch, e.g. just past a bend) "
       "is not taken while the executing one, sampled every 0.05 s from the commit time on, "
       "keeps the min_clearance bound in known space on the current map: taking it would slow "
       "the vehicle for nothing. 0.5 m is 5 replans of progress at 1 m/s. Plans ending at the "
       "exit are always taken."},
      {&C::exit_margin_m, nullptr, "exit.margin", 0.0, 2.0, "m",
       "The exit counts as reached when the vehicle is this close along track to the point "
       "where the centre line stopped with 'exit reached' (half of a 0.6 m tunnel)."},
      {&C::recovery_timeout_s, nullptr, "recovery.timeout", 1.0, 600.0, "s",
       "After a stop on a horizon too short to fly (RECOVER), the mission keeps mapping and "
       "replanning this long before it declares STUCK and hovers for the operator: 20 s is 200 "
       "replans and several looks around, far longer than a map needs to fill in a bend."},
      {&C::recovery_min_progress_m, nullptr, "recovery.min_progress", 0.05, 10.0, "m",
       "A stop this close to where the current recovery began continues its STUCK timer instead "
       "of starting a new one: plans that creep forward and stop again, around a retreat, are no "
       "progress (measured: a 150 s live-lock at 15 Hz mapping). 0.5 m is more than the retreat "
       "plus a voxel, less than any real progress through a bend."},
      {&C::recovery_look_angle_rad, nullptr, "recovery.look_angle", 0.0, 1.0, "rad",
       "While recovering the hover yaw faces the last travel direction, then this much left and "
       "right of it in turn, so the camera sees past an occluding bend wall: 0.35 rad (20 deg) "
       "turns the 0.40 m vehicle's rotor disc ~2 cm sideways, safe in a 0.6 m tunnel."},
      {&C::recovery_look_period_s, nullptr, "recovery.look_period", 0.2, 30.0, "s",
       "Hover this long at each look direction (settle ~1 s, then map ~20 frames)."},
      {&C::recovery_retreat_m, nullptr, "recovery.retreat", 0.0, 2.0, "m",
       "If facing the travel direction did not help, the vehicle backs off this far along the "
       "path it flew (known free) at walking pace, yaw held: the depth camera measures nothing "
       "nearer than 0.25 m (L515), so a frontier right in front of a stopped vehicle stays "
       "unknown until it steps back. 0.35 m = that range + two voxels; 0 turns it off."},
      {&C::exit_runout_m, nullptr, "exit.runout", 0.0, 5.0, "m",
       "After the exit the post-planning mini-jerk keeps flying straight this far along the exit "
       "direction before braking, to clear the exit's recirculating downwash."},
      {&C::deceleration_mps2, nullptr, "deceleration", 0.2, 8.0, "m/s^2",
       "Braking of the post-exit stop, the safe stop and pre-tunnel holds: 1.5 m/s^2 (~9 deg "
       "tilt) stops 2.5 m/s in ~2.1 m, 1 m/s in 0.33 m."},
  };
  return fields;
}

}  // namespace

void declare_params(ParamSet& params, MissionConfig& config) {
  declare_fields(params, config, "mission", table());
}

void validate(const MissionConfig& config) {
  validate_fields(config, "mission", table());
  if (!(config.speed_min_mps < config.speed_max_mps)) {
    std::ostringstream os;
    os << "mission.speed.min = " << config.speed_min_mps
       << " must be < mission.speed.max = " << config.speed_max_mps;
    throw std::invalid_argument(os.str());
  }
  if (config.speed_default_mps < config.speed_min_mps ||
      config.speed_default_mps > config.speed_max_mps) {
    std::ostringstream os;
    os << "initial speed (the vehicle's --speed) " << config.speed_default_mps
       << " m/s outside [mission.speed.min, "
       << "mission.speed.max] = [" << config.speed_min_mps << ", " << config.speed_max_mps
       << "] m/s";
    throw std::invalid_argument(os.str());
  }
}

}  // namespace tunnelfly::mission
