#pragma once
// The onboard stack's configuration: every onboard module's config struct and the scheduler's own
// rates, declared once (declare_params) under the keys the modules define; and what a mission is
// told before it flies (MissionSetup), which is not a parameter.
#include <cstdint>
#include <functional>
#include <string>

#include "common/math/types.h"
#include "common/params/param_set.h"
#include "vehicle/control/se3_controller.h"
#include "vehicle/control/trajectory_server.h"
#include "vehicle/estimation/entrance_config.h"
#include "vehicle/estimation/feature_tracker.h"
#include "vehicle/estimation/vio_config.h"
#include "vehicle/mapping/depth_quality.h"
#include "vehicle/mapping/mapping_config.h"
#include "vehicle/mission/mission_config.h"
#include "vehicle/planning/tunnel_planner.h"

namespace tunnelfly::onboard {

// Every onboard module's configuration, and the scheduler's own rates.
struct OnboardConfig {
  double control_rate_hz = 200.0;  // pose estimate, SE(3) controller, trajectory server, mission
  double feature_rate_hz = 15.0;   // feature tracking on grey frames: the VIO's rate (0 = off)
  // Faster than this, every camera frame is tracked (the wall at 0.3 m moves too far in 1/15 s).
  double track_every_frame_above_mps = 1.25;
  control::Se3ControllerConfig se3;
  control::TrajectoryServerConfig trajectory;
  mapping::MapperConfig mapping;
  mapping::DepthQualityConfig depth_quality;
  estimation::EntranceLocalizerConfig entrance;  // the installed markers included
  estimation::FeatureTrackerConfig features;
  estimation::VioConfig vio;        // the visual-inertial odometry (used when it is the estimator)
  planning::PlannerConfig planner;  // its voxel is the map's (see planner_on_map)
  mission::MissionConfig mission;
};

// What the mission knows before it flies: where it rests, the tunnel it is sent into, the speed.
struct MissionSetup {
  Vec3 p_world_start = Vec3::Zero();  // the vehicle holds here until it takes off [m]
  double yaw_start_rad = 0.0;
  double tunnel_dimension_m = 0.6;  // the tunnel's nominal size D [m]
  double speed_mps = 1.0;           // desired speed the mission starts with (operator may change)
  bool auto_confirm = false;        // confirm the entrance without an operator
  // Fault injection only (sim.fault.mapping_stall): while true the mapping worker takes no frame.
  std::function<bool(double t_s)> mapping_stalled;
};

// The planner's voxel is the map's (one parameter, mapping.map.resolution_m): build every planner
// that plans on a map from this.
planning::PlannerConfig planner_on_map(planning::PlannerConfig config,
                                       const mapping::MapperConfig& mapping);

void declare_params(ParamSet& params, OnboardConfig& config);

// How many airframe ticks of tick_s [s] one period of rate_hz is. It must be a whole number (to
// 1e-6): otherwise std::invalid_argument naming `what` (the rate's key), the rate and the tick
// rate.
int64_t ticks_per_period(double tick_s, double rate_hz, const std::string& what);

}  // namespace tunnelfly::onboard
