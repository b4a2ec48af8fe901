#pragma once
// The estimation seam: whatever produces the onboard pose (a VIO, or in simulation the true state
// degraded by a documented error model) hands the rest of the stack a PoseEstimate.
#include <cstdint>
#include <string>
#include <vector>

#include "common/types/sensor.h"
#include "common/types/state.h"

namespace tunnelfly {

struct PoseEstimate {
  RigidBodyState state;       // estimated p_world_body, v_world, q_world_body, w_body
  bool healthy = true;        // false: the estimate must not be trusted (mission aborts/holds)
  int tracked_features = -1;  // VIO front-end features in the last frame; -1 if not measured
  // The VIO's evidence for its pose in the last frame, -1 when the estimator measures none:
  int landmark_observations = -1;     // observations of solved landmarks (health needs >= 12)
  double reprojection_rms_px = -1.0;  // their reprojection error after the solve [px]
  std::string health = "ok";  // "ok", else "degraded: why" (still healthy), "lost: why", ...
};

// One tracked feature of a camera frame as the estimator receives it: normalised image coordinates
// (x/z, y/z in the camera's optical frame) and the registered depth there, if the depth camera saw
// it.
struct FeatureObservation {
  int64_t id = 0;  // the same id while the front end tracks it
  double x_norm = 0.0, y_norm = 0.0;
  double depth_m = 0.0;  // z-depth [m]; 0 = none (edge, out of range, invalid pixel)
  int track_length = 1;  // frames observed, including this one
};

// Where the estimator expects a tracked feature in the next image [px], from its pose and the
// feature's landmark: the front end starts its search there (VINS-Fusion predicts likewise), so
// fast motion does not outrun the tracker's search range.
struct FeaturePrediction {
  int64_t id = 0;
  double u_px = 0.0, v_px = 0.0;
};

// The front end's output for one camera frame (vehicle/onboard feeds it to the estimator).
struct VisualFrame {
  double t_s = 0.0;             // mid-exposure time, on the IMU's clock [s]
  CameraExtrinsics extrinsics;  // the camera on the body (the driver's calibration)
  double focal_px = 0.0;        // focal length of the image the features came from [px]
  std::vector<FeatureObservation> features;
  int tracked = 0;  // features carried over from the previous frame
};

class PoseEstimator {
 public:
  virtual ~PoseEstimator() = default;
  // Samples in time order, as the airframe delivers them (vehicle/onboard/airframe.h).
  virtual void add_imu(const ImuSample& sample) = 0;
  // A camera frame's features, after the IMU samples up to its time. An estimator that does not
  // use vision ignores it.
  virtual void add_frame(const VisualFrame& frame) { (void)frame; }
  // Whether add_frame() is used: the stack then tracks features at run.feature_rate_hz for it.
  virtual bool uses_frames() const { return false; }
  // The features it expects in an image taken at t_s with this camera (none by default).
  virtual std::vector<FeaturePrediction> predict_features(double t_s, const CameraIntrinsics& k,
                                                          const CameraExtrinsics& e) const {
    (void)t_s, (void)k, (void)e;
    return {};
  }
  // The estimate at t_s, the airframe clock's now (a VIO propagates its latest state with the IMU
  // to it). Called at the control rate.
  virtual PoseEstimate estimate(double t_s) = 0;
};

}  // namespace tunnelfly
