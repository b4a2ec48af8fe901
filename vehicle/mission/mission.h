#pragma once
// The tunnel-flight mission (paper Sec. III-A), a deterministic state machine on simulated time:
//   INIT -> TAKEOFF_HOVER -> LOCALISE_ENTRANCE -> AWAIT_OPERATOR -> APPROACH -> IN_TUNNEL -> EXIT
//   -> HOVER; IN_TUNNEL <-> RECOVER -> STUCK; ABORT from anywhere.
// Pre-tunnel it holds, waits for a confident entrance estimate and the operator's confirmation,
// then flies a mini-jerk to the entrance centre that ends with v_des along the entrance normal.
// Intra-tunnel it replans every replan period from the executing trajectory at now + commit time
// on the current (growing) map, at the speed the planner's governor allows for the known centre
// line (a short horizon in a bend slows the vehicle). A failed replan keeps the last valid
// trajectory; when that one's remaining path shrinks to the braking distance, the vehicle brakes
// along it to a stop in known free space (RECOVER), hovers facing the travel direction (then a
// little left and right of it, to see past what hides the tunnel), keeps mapping and replanning,
// and flies on (IN_TUNNEL) as soon as a plan succeeds. STUCK after recovery_timeout without one
// (hovering; the operator may resume the recovery or abort). ABORT inside is for safety only
// (clearance lost, pose estimate unhealthy) or the operator's. Post-tunnel a mini-jerk runs out
// along the exit direction and brakes to a hover.
//
// Operator policy (one inbox, handle()):
// - ConfirmEntrance only in AWAIT_OPERATOR (and not while held).
// - SetSpeed within [speed_min, speed_max]; before the tunnel it re-plans the approach, inside it
//   is applied at the next replan; rejected after the exit and after an abort.
// - Hold before the tunnel brakes to a stop and hovers (Resume continues where it was). Inside the
//   tunnel (IN_TUNNEL, EXIT) hold is REJECTED as unsafe: hovering in the tunnel's recirculating
//   downwash is what the paper shows to be unstable (Sec. III-C); Abort is the controlled stop.
// - Abort outside brakes to a stop and holds; inside it decelerates along the last centre line.
//   ABORT is final.
// - A command id seen before (per issuer) is not executed again; it gets the first ack's result
//   with the reason "duplicate; first ack: ...".
// An unhealthy PoseEstimate holds the vehicle before the tunnel (resume once healthy) and triggers
// the safe stop inside it.
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/math/trajectory.h"
#include "common/types/entrance.h"
#include "common/types/estimator.h"
#include "common/types/mission.h"
#include "vehicle/control/trajectory_server.h"
#include "vehicle/mapping/distance_field.h"
#include "vehicle/mission/mission_config.h"
#include "vehicle/planning/tunnel_planner.h"

namespace tunnelfly::mission {

struct MissionInputs {
  double t_s = 0.0;           // simulated time [s], non-decreasing
  PoseEstimate estimate;      // onboard pose (VIO or its stand-in)
  EntranceEstimate entrance;  // latest localiser output (read in LOCALISE_ENTRANCE)
  const mapping::DistanceField* field = nullptr;  // current map's EDF (needed inside the tunnel)
  double tunnel_dimension_m = 0.6;                // D [m], from the world
  double clearance_m = std::numeric_limits<double>::quiet_NaN();  // EDF at the vehicle; NaN unknown
  // Simulated time since `field` last changed [s] (0 = just updated): the map watchdog's input.
  double map_age_s = 0.0;
};

struct MissionEvent {
  enum class Kind { kStateChange, kInfo, kWarning };
  double t_s = 0.0;
  Kind kind = Kind::kInfo;
  MissionState from = MissionState::kInit;  // state changes: from -> to; otherwise both = current
  MissionState to = MissionState::kInit;
  std::string text;
};
const char* to_string(MissionEvent::Kind kind);

// Before the vehicle enters (INIT .. APPROACH), and inside (IN_TUNNEL, RECOVER, STUCK, EXIT): the
// two sides of the operator policy (hold is refused inside) and of the link-loss policy.
bool pre_tunnel(MissionState s);
bool inside_tunnel(MissionState s);

struct MissionStats {
  int replans = 0;  // intra-tunnel replans attempted
  int replans_ok = 0;
  int shorter_plans_skipped = 0;  // ok plans not taken: the executing one reaches further, clear
  int replan_failures = 0;        // total failed attempts (exit ahead not counted)
  int max_consecutive_failures = 0;
  int governor_slowdowns = 0;     // plans taken below v_des (each run of them counted once)
  double min_plan_speed_mps = std::numeric_limits<double>::quiet_NaN();  // lowest taken plan's
  int recovery_stops = 0;         // stops on an exhausted horizon (IN_TUNNEL -> RECOVER)
  int recoveries = 0;             // RECOVER -> IN_TUNNEL: a plan succeeded after the stop
  int map_stale_warnings = 0;     // inside: the map stopped updating for map_stale (watchdog)
  std::string stuck_reason;       // set on STUCK
  int replan_overruns = 0;         // replans over the wall-clock budget
  double replan_time_p50_s = 0.0;  // wall-clock planner time per replan
  double replan_time_p99_s = 0.0;
  double replan_time_max_s = 0.0;
  int commands_accepted = 0;
  int commands_rejected = 0;
  int commands_duplicate = 0;
  double t_tunnel_entered_s = std::numeric_limits<double>::quiet_NaN();
  double t_exit_s = std::numeric_limits<double>::quiet_NaN();
  std::string exit_reason;   // what detected the exit
  std::string abort_reason;  // empty unless aborted
};

class Mission {
 public:
  // Validates the config (std::invalid_argument). The planner and the server must outlive it; the
  // mission is the only one commanding the server while it runs.
  Mission(const MissionConfig& config, planning::TunnelPlanner& planner,
          control::TrajectoryServer& server);

  // --auto-confirm: the mission confirms the entrance itself on reaching AWAIT_OPERATOR (through
  // the same inbox, issuer "auto-confirm").
  void set_auto_confirm(bool enabled) { auto_confirm_ = enabled; }
  CommandAck handle(const OperatorCommand& command, double t_s);
  // Call at >= 1 / replan_period (the app: every control tick is fine). Throws
  // std::invalid_argument for a non-positive tunnel dimension.
  void update(const MissionInputs& in);

  MissionState state() const { return state_; }
  bool held() const { return held_; }
  double speed_setpoint() const { return v_des_mps_; }
  bool wants_entrance_localisation() const { return state_ == MissionState::kLocaliseEntrance; }
  // The entrance the mission flies to (set on reaching AWAIT_OPERATOR).
  const std::optional<EntranceEstimate>& entrance() const { return entrance_; }
  std::vector<MissionEvent> take_events();
  // The last successful plan (centre line, optimised spline, trajectory), for telemetry.
  const planning::PlanResult* last_plan() const { return last_plan_ ? &*last_plan_ : nullptr; }
  // Simulated time [s] at which last_plan()'s trajectory has t = 0 (replan time + commit time).
  double last_plan_start_s() const { return last_plan_start_s_; }
  // The last attempted plan, successful or not (its status and detail say why it failed).
  const planning::PlanResult* last_attempt() const {
    return last_attempt_ ? &*last_attempt_ : nullptr;
  }
  MissionStats stats() const;
  const MissionConfig& config() const { return config_; }

 private:
  // update() steps, one per state.
  void step_init(const MissionInputs& in);
  void step_takeoff(const MissionInputs& in);
  void step_localise(const MissionInputs& in);
  void step_approach(const MissionInputs& in);
  void step_in_tunnel(const MissionInputs& in);
  void step_recover(const MissionInputs& in);
  void step_stopping(const MissionInputs& in);  // EXIT and ABORT: wait for the stop to end
  void check_estimate(const MissionInputs& in);
  bool check_clearance(const MissionInputs& in);

  // Intra-tunnel.
  // Replans when due (both IN_TUNNEL and RECOVER); true when a new plan was taken.
  bool replan_if_due(const MissionInputs& in);
  bool replan(const MissionInputs& in);
  void take_plan(planning::PlanResult result, double t_s);
  // Path length of the executing trajectory from t_s to its end [m], sampled every 0.05 s.
  double remaining_path_m(double t_s) const;
  // Stops (RECOVER) or exits when the executing path left is down to the braking distance.
  void check_horizon(double t_s);
  void begin_recovery(double t_s, const std::string& why);
  void retry_recovery(double t_s);  // STUCK -> RECOVER on the operator's resume
  void look_around(double t_s);
  void note_travel_direction(const planning::CenterLine& line);
  void extend_trail(double t_s);
  bool start_retreat(double t_s);
  // True when `planned` (from the commit time on) ends keep_horizon_margin sooner than the
  // executing trajectory and the executing one stays clear on the current map.
  bool executing_reaches_further(const planning::PlanResult& planned, const MissionInputs& in,
                                 double t_s) const;
  void record_plan_time(const planning::PlanResult& result);
  void note_exit(const planning::CenterLine& line, double tunnel_dimension_m);
  bool exit_reached(const MissionInputs& in, std::string* why) const;
  void begin_exit(double t_s, const std::string& why);
  void safe_stop(double t_s, const std::string& why);

  // Commands.
  CommandAck execute(const OperatorCommand& command, double t_s);
  CommandAck confirm(const OperatorCommand& command, double t_s);
  CommandAck set_speed(const OperatorCommand& command, double t_s);
  CommandAck hold(const OperatorCommand& command, double t_s);
  CommandAck resume(const OperatorCommand& command, double t_s);
  CommandAck abort(const OperatorCommand& command, double t_s);
  void remember_ack(const OperatorCommand& command, const CommandAck& ack);

  // Trajectory handling.
  void execute_trajectory(std::shared_ptr<const Trajectory> trajectory, double t_start_s);
  void hold_at(const Vec3& p_world);
  void brake_and_hold(double t_s);  // outside the tunnel: brake along the velocity, then hover
  void start_approach(double t_s);
  bool pre_tunnel() const;
  bool inside_tunnel() const;

  void check_map_age(const MissionInputs& in);  // mission_watchdog.cpp
  void transition(MissionState to, double t_s, const std::string& text);
  void event(MissionEvent::Kind kind, double t_s, const std::string& text);

  MissionConfig config_;
  planning::TunnelPlanner& planner_;
  control::TrajectoryServer& server_;
  bool auto_confirm_ = false;
  uint64_t auto_command_id_ = 0;

  MissionState state_ = MissionState::kInit;
  double t_state_entered_s_ = 0.0;
  double t_now_s_ = 0.0;
  double v_des_mps_;
  bool held_ = false;
  bool estimate_healthy_ = true;
  std::string estimate_health_;
  Vec3 p_vehicle_world_ = Vec3::Zero();  // latest estimate
  bool has_estimate_ = false;
  bool commanded_ = false;  // the mission has commanded the trajectory server at least once
  std::string last_entrance_status_ = "no entrance estimate received";
  std::optional<EntranceEstimate> entrance_;

  std::shared_ptr<const Trajectory> executing_;  // null while holding
  double executing_t0_s_ = 0.0;
  double next_replan_s_ = 0.0;
  int consecutive_failures_ = 0;
  std::optional<double> low_clearance_since_s_;  // inside: when the clearance first fell low
  std::optional<planning::PlanResult> last_plan_;
  double last_plan_start_s_ = 0.0;
  std::optional<planning::PlanResult> last_attempt_;
  std::optional<std::pair<Vec3, Vec3>> exit_point_dir_;  // where a centre line found the exit
  Vec3 first_exit_world_ = Vec3::Zero();  // where the first one did (exit_point_dir_ stays near)
  std::string last_failure_;  // the last failed replan's status and detail
  bool governed_ = false;     // the last plan taken was slower than v_des
  bool map_stale_ = false;    // the watchdog has warned and the map has not updated since
  double map_stale_since_s_ = 0.0;
  // Recovery: the direction of travel before the stop (the replan's hint and the hover yaw).
  Vec3 travel_dir_world_ = Vec3::UnitX();
  std::vector<Vec3> trail_;  // reference positions flown inside, every 5 cm, newest last (3 m)
  bool retreating_ = false;  // RECOVER is backing off along trail_
  bool retreated_ = false;   // once per recovery
  double recovery_since_s_ = 0.0;
  // Where the current recovery episode began; a stop within recovery.min_progress of it continues
  // the episode (and its STUCK timer). Empty until the first stop, and after an operator resume.
  std::optional<Vec3> recovery_origin_;
  double next_look_s_ = 0.0;
  int look_index_ = 0;

  MissionStats stats_;
  std::vector<double> replan_times_s_;
  std::vector<MissionEvent> events_;
  std::map<std::pair<std::string, uint64_t>, CommandAck> acks_;
  std::deque<std::pair<std::string, uint64_t>> ack_order_;
};

}  // namespace tunnelfly::mission
