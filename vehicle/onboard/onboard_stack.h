#pragma once
// The onboard stack and its scheduler: estimation, mapping, entrance localisation, feature
// tracking, planning, control and the mission, run at their rates on the airframe's ticks. It knows
// the vehicle only through the seams of airframe.h and the estimator seam (common/types/
// estimator.h), plus one fault-injection hook a real airframe leaves empty
// (MissionSetup::mapping_stalled), so the simulated airframe and a real one run the same scheduler:
//   for (;;) { stack.tick(); airframe.advance(); }
// Operator commands come in through handle_command() and events go out through take_events() (the
// operator link's adapter, vehicle/app/ground_bridge.h, or a test). Other threads (the mapping
// worker, vehicle/mapping/mapping_pipeline.h) change nothing on the airframe's clock.
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/types/entrance.h"
#include "common/types/estimator.h"
#include "common/types/mission.h"
#include "vehicle/control/trajectory_server.h"
#include "vehicle/estimation/entrance_localizer.h"
#include "vehicle/mapping/mapping_pipeline.h"
#include "vehicle/mission/mission.h"
#include "vehicle/onboard/airframe.h"
#include "vehicle/onboard/cost_stats.h"
#include "vehicle/onboard/onboard_config.h"
#include "vehicle/planning/tunnel_planner.h"

namespace tunnelfly::onboard {

// What the onboard modules cost and saw, for the flight's summary.
struct OnboardStats {
  // Main-thread wall time per module [s], except mapping_cpu and mapping_worker_wall (the mapping
  // worker's thread CPU and wall time per insert) and mapping_wait (main thread blocked on it).
  std::map<std::string, double> module_wall_s;
  CostStats mapping_ms;  // mapping worker CPU per inserted frame [ms]
  // The same per stage (lift, filter, octomap, edf): where a frame's cost goes in a real flight.
  std::map<std::string, CostStats> mapping_stage_ms;
  int min_tracked_features = -1;  // over IN_TUNNEL and EXIT; -1 if never measured there
  int depth_frames_rejected = 0;  // not mapped: too rough to be a surface (depth_quality.h)
};

class OnboardStack {
 public:
  // The airframe, camera and estimator must outlive the stack.
  OnboardStack(const OnboardConfig& config, const MissionSetup& setup, Airframe& airframe,
               RgbdCameraDriver& camera, PoseEstimator& estimator);

  // Runs what is due at the airframe's current tick: IMU samples into the estimator, then at their
  // rates control + mission and the camera frame (mapping, localisation, tracking).
  void tick();
  // Whether the last tick() ran the controller (the reference below is that tick's).
  bool controlled_last_tick() const { return controlled_; }

  CommandAck handle_command(const OperatorCommand& command);
  std::vector<mission::MissionEvent> take_events();

  double now_s() const { return airframe_.now_s(); }
  const mission::Mission& mission() const { return mission_; }
  bool trajectory_finished() const { return server_.finished(now_s()); }
  const PoseEstimate& estimate() const { return estimate_; }
  const ReferenceState& reference() const { return reference_; }
  const EntranceEstimate& entrance() const { return entrance_; }
  const estimation::EntranceLocalizer& localizer() const { return localizer_; }
  mapping::MappingPipeline& mapping() { return mapping_; }
  const mapping::MappingPipeline& mapping() const { return mapping_; }
  const OnboardStats& stats() const { return stats_; }

 private:
  void control_tick();
  void mission_tick();
  void camera_tick();
  void map_frame(DepthFrame& depth, bool keep_copy);
  int64_t tracking_period_ns();
  void track_features(const GreyFrame& grey, const DepthFrame& depth);
  void collect_mapping_costs();
  double edf_clearance() const;
  void account(const char* module, std::chrono::steady_clock::time_point since);

  Airframe& airframe_;
  RgbdCameraDriver& camera_;
  PoseEstimator& estimator_;
  OnboardConfig config_;
  MissionSetup setup_;
  mapping::MappingPipeline mapping_;
  estimation::EntranceLocalizer localizer_;
  estimation::FeatureTracker tracker_;
  control::Se3Controller controller_;
  control::TrajectoryServer server_;
  planning::TunnelPlanner planner_;
  mission::Mission mission_;

  int64_t tick_ = 0;
  int64_t tick_ns_ = 0;
  int64_t ticks_per_control_ = 1;
  int64_t next_frame_ns_ = 0;
  int64_t frame_period_ns_ = 0;
  int64_t next_feature_ns_ = 0;
  int64_t feature_period_ns_ = 0;      // 0: no feature tracking
  bool tracking_every_frame_ = false;  // fast: every camera frame (run.track_every_frame_above)
  int tracked_features_ = -1;
  int map_frames_seen_ = 0;       // mapping frames handed over so far
  double map_updated_t_s_ = 0.0;  // when the planner's map last changed
  bool controlled_ = false;
  PoseEstimate estimate_;
  EntranceEstimate entrance_;
  ReferenceState reference_;
  std::vector<mission::MissionEvent> pending_events_;
  OnboardStats stats_;
};

}  // namespace tunnelfly::onboard
