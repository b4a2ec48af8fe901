#pragma once
// The autonomous mission in simulation: the onboard stack (vehicle/onboard/onboard_stack.h) flying
// the simulated airframe, camera and the debugging pose estimator, and the judge of the flight, who
// alone reads the truth beside the seams (contacts, clearance, tracking error, progress). One
// physics step per step() call, so the app can interleave transport work (DDS) between steps.
#include <chrono>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "common/types/entrance.h"
#include "common/types/mission.h"
#include "vehicle/app/flight_log.h"
#include "vehicle/app/flight_metrics.h"
#include "vehicle/app/reference_flight.h"
#include "vehicle/app/simulated_camera.h"
#include "vehicle/app/simulated_vehicle.h"
#include "vehicle/app/truth_pose_estimator.h"
#include "vehicle/app/vehicle_config.h"
#include "vehicle/estimation/visual_inertial_odometry.h"
#include "vehicle/onboard/onboard_stack.h"
#include "vehicle/sim/faults/fault_schedule.h"

namespace tunnelfly::app {

// In simulation the world file records the entrance markers the operator installed, and the
// mission's localiser is configured from it. An estimation.entrance.dictionary or expected_id_*
// the user set (file or --param) that contradicts the world is bad input: std::invalid_argument
// naming both, before any flight, instead of being silently replaced.
void check_marker_overrides(const ParamSet& params, const sim::WorldSpec& world);

using onboard::planner_on_map;

// The onboard modules' part of the vehicle's configuration, with the installed markers the world
// records (the localiser looks for those).
onboard::OnboardConfig onboard_config(const VehicleConfig& config, const sim::World& world);

struct MissionOptions {
  FlightOptions flight;
  bool auto_confirm = false;
};

struct MissionResult {
  FlightResult flight;             // outcome gains stuck | aborted
  std::string state_reached;       // mission state at the end
  double entrance_error_m = -1.0;  // -1: no entrance estimate was accepted
  double entrance_normal_error_deg = -1.0;
  int replans = 0;
  double replan_ms_p50 = 0.0, replan_ms_p99 = 0.0, replan_ms_max = 0.0;
  onboard::CostStats mapping_ms;
  std::map<std::string, onboard::CostStats> mapping_stage_ms;  // lift, filter, octomap, edf
  double tunnel_time_s = 0.0;                                  // IN_TUNNEL entry to EXIT
  int min_tracked_features = -1;
  // The onboard estimate against the truth at the control rate, from the first healthy estimate:
  // position RMSE, the error at the end, and the true path flown meanwhile (drift = end / path).
  double estimate_rmse_m = std::numeric_limits<double>::quiet_NaN();
  double estimate_end_error_m = std::numeric_limits<double>::quiet_NaN();
  double estimate_path_m = 0.0;
  // Where the time went [s]: main-thread wall time per module, except mapping_cpu and
  // mapping_worker_wall (the mapping worker's thread CPU and wall time per insert) and
  // mapping_wait (main thread blocked on it at hand-over).
  std::map<std::string, double> module_wall_s;
  // Why the flight did not succeed, one line with the numbers (empty on success): the safe-stop
  // reason for aborted, what kept the vehicle from progressing for stuck, the contact for contact.
  std::string failure_reason;
  std::string abort_reason;  // the mission's own safe-stop reason (empty unless it stopped)
  // Lowest speed flown inside the tunnel [m/s] (true speed between entering and the exit), NaN if
  // the tunnel was never entered: the speed governor slows the vehicle when its horizon shrinks.
  double min_tunnel_speed_mps = std::numeric_limits<double>::quiet_NaN();
  int governor_slowdowns = 0;     // times the speed governor cut the speed below v_des
  int recoveries = 0;             // times the mission stopped on a failed horizon and resumed
  int recovery_stops = 0;         // times the mission braked on an exhausted horizon (-> RECOVER)
  int depth_frames_rejected = 0;  // not mapped: too rough to be a surface (depth_quality.h)
  int map_stale_warnings = 0;     // times the mission warned that its map stopped updating
  sim::FaultCounts faults;        // what the injected sim.fault.* did (all 0 without faults)
};

class MissionFlight {
 public:
  MissionFlight(const sim::World& world, const VehicleConfig& config,
                const MissionOptions& options);

  // Advances one physics step. False once the flight is over (then call result()).
  bool step();
  MissionResult result() const;
  // With --log-dir: the onboard map as an OctoMap .bt (octovis, or any OctoMap tool) in
  // options.flight.log_dir/map.bt (flight.csv is written during the flight). No-op without one.
  void write_map_file();

  // Operator inbox (from DDS or tests); acks come back with the result.
  CommandAck handle_command(const OperatorCommand& command);

  double now_s() const { return vehicle_.now_s(); }
  const mission::Mission& mission() const { return stack_.mission(); }
  const PoseEstimate& estimate() const { return stack_.estimate(); }
  const RigidBodyState& truth() const { return vehicle_.true_state(); }
  mapping::MappingPipeline& mapping() { return stack_.mapping(); }
  const estimation::EntranceLocalizer& localizer() const { return stack_.localizer(); }
  const EntranceEstimate& entrance() const { return stack_.entrance(); }
  const ReferenceState& reference() const { return stack_.reference(); }
  std::vector<mission::MissionEvent> take_events() { return stack_.take_events(); }
  onboard::OnboardStack& stack() { return stack_; }
  // The VIO when it is the mission's estimator (estimator.truth_stand_in = 0), else null.
  const estimation::VisualInertialOdometry* vio() const { return vio_.get(); }

 private:
  void judge_step();
  bool finished();
  std::string failure_reason(const MissionResult& r) const;  // one line, for a failed flight

  const sim::World& world_;
  VehicleConfig config_;
  MissionOptions options_;
  SimulatedVehicle vehicle_;
  sim::FaultInjector faults_;  // camera, depth and mapping-worker faults (sim.fault.*)
  SimulatedCamera camera_;
  TruthPoseEstimator truth_estimator_;
  std::unique_ptr<estimation::VisualInertialOdometry> vio_;  // unless estimator.truth_stand_in
  onboard::OnboardStack stack_;

  int64_t step_ = 0;
  int64_t steps_per_log_ = 1;
  std::optional<FlightCsvLog> csv_;  // --log-dir: the per-step CSV, as for reference flights
  // --log-dir: estimate.tum and truth.tum at every control tick (the same timestamps).
  std::optional<TumTrajectoryLog> estimate_tum_, truth_tum_;
  TrackingErrorAccumulator errors_;
  void judge_estimate();
  double estimate_sq_sum_ = 0.0;  // squared position errors of the estimate
  int64_t estimate_samples_ = 0;
  Vec3 estimate_last_error_ = Vec3::Zero();
  std::optional<Vec3> estimate_last_truth_;
  MissionResult result_;
  double t_done_candidate_ = -1.0;
  Vec3 progress_anchor_ = Vec3::Zero();
  double progress_anchor_t_ = 0.0;
  std::string first_contact_state_;  // the mission state when the first contact was found
  bool over_ = false;
  std::chrono::steady_clock::time_point wall_start_;
};

// Runs a whole mission standalone (no ground link): until the flight is over.
MissionResult fly_mission(const sim::World& world, const VehicleConfig& config,
                          const MissionOptions& options);

}  // namespace tunnelfly::app
