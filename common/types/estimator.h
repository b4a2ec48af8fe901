#pragma once
// The estimation seam: whatever produces the onboard pose (a VIO, or in simulation the true state
// degraded by a documented error model) hands the rest of the stack a PoseEstimate.
#include <string>

#include "common/types/state.h"

namespace tunnelfly {

struct PoseEstimate {
  RigidBodyState state;          // estimated p_world_body, v_world, q_world_body, w_body
  bool healthy = true;           // false: the estimate must not be trusted (mission aborts/holds)
  int tracked_features = -1;     // VIO front-end features in the last frame; -1 if not measured
  std::string health = "ok";     // short reason when unhealthy
};

class PoseEstimator {
 public:
  virtual ~PoseEstimator() = default;
  // Samples in time order, as the airframe delivers them (vehicle/onboard/airframe.h).
  virtual void add_imu(const ImuSample& sample) = 0;
  // The estimate at t_s, the airframe clock's now (a VIO propagates its latest state with the IMU
  // to it). Called at the control rate.
  virtual PoseEstimate estimate(double t_s) = 0;
};

}  // namespace tunnelfly
