#pragma once
// A simulated RealSense-L515-like RGB-D camera ray-cast against the World mesh: a LiDAR depth
// camera (z-depth, minimum range, range-dependent noise) and a grey camera lit by an onboard LED
// and ambient light, with auto exposure, shot + read noise and motion blur across the exposure.
// Deterministic for a seed and the same call sequence, whatever camera.threads is. One caller at a
// time: the frames share the camera's row threads and its last depth pass (whose rays the next
// grey frame of the same instant reuses).
#include <cstdint>
#include <memory>
#include <vector>

#include "common/types/sensor.h"
#include "common/types/state.h"
#include "vehicle/sim/sensors/camera_config.h"
#include "vehicle/sim/sensors/pose_sampling.h"
#include "vehicle/sim/sensors/ray_scene.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::sim {

// Where a camera mounted with e is when the body is at `body`: the ground truth of a frame. It
// travels beside the seam (for tests and metrics, from the body state the frame was rendered at;
// mid-exposure for a grey frame), never inside DepthFrame or GreyFrame.
struct CameraPose {
  Vec3 p_world_cam;
  Mat3 R_world_cam;
};
CameraPose camera_pose(const RigidBodyState& body, const CameraExtrinsics& e);

class RgbdCamera {
 public:
  // world must outlive the camera. Throws std::invalid_argument for an invalid config.
  RgbdCamera(const World& world, const RgbdCameraConfig& config, uint64_t seed);
  ~RgbdCamera();
  RgbdCamera(const RgbdCamera&) = delete;
  RgbdCamera& operator=(const RgbdCamera&) = delete;

  // Depth frame of the body pose at t_s (the L515 LiDAR scan is treated as instantaneous).
  DepthFrame render_depth(const RigidBodyState& truth_body, double t_s);

  // Grey frame whose exposure is centred on t_s. Blur sub-frames sample body poses across
  // [t_s - exposure/2, t_s + exposure/2]: from a function, or interpolated from time-stamped
  // states (one state is extrapolated with its v_world and w_body).
  GreyFrame render_grey(const PoseAtTime& body_pose_at, double t_s);
  GreyFrame render_grey(const std::vector<RigidBodyState>& body_poses_over_exposure, double t_s);
  // Exposure the next grey frame will use [s] (auto exposure updates it after each frame).
  double next_exposure_s() const;

  const RgbdCameraConfig& config() const;
  const CameraIntrinsics& depth_intrinsics() const;
  const CameraExtrinsics& depth_extrinsics() const;
  const CameraIntrinsics& grey_intrinsics() const;
  const CameraExtrinsics& grey_extrinsics() const;
  const RayScene& scene() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tunnelfly::sim
