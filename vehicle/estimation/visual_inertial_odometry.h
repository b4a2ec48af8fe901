#pragma once
// The onboard visual-inertial odometry (the paper flies VINS-Mono; this is the same structure with
// the RGB-D camera's depth): static initialisation while the vehicle holds still, a sliding-window
// back end over the tracked features (sliding_window.h), and between camera frames the newest
// window state propagated with every IMU sample, so estimate() answers at the control rate.
//
// Health, as the mission reads it (PoseEstimate::healthy / health):
//   initialising  - before the static initialisation succeeds (not healthy);
//   ok            - the last frame gave at least estimation.vio.min_features landmark constraints;
//   degraded      - fewer, or no frame for estimation.vio.frame_timeout: the IMU carries the
//                   estimate alone (still healthy, the reason in `health`);
//   lost          - degraded for longer than estimation.vio.lost_after, or the IMU silent for
//                   estimation.vio.imu_timeout (not healthy: the mission holds or stops), or a
//                   solve in which the camera contradicted the IMU (estimation.vio.
//                   consistency_chi2): the estimate then dead-reckons on the IMU until a fresh
//                   window stays consistent for estimation.vio.rejoin_after.
// The world frame is the start: position and yaw given at construction, roll and pitch from
// gravity.
#include <deque>
#include <memory>
#include <string>

#include "common/types/estimator.h"
#include "vehicle/estimation/imu_preintegration.h"
#include "vehicle/estimation/static_initializer.h"
#include "vehicle/estimation/vio_config.h"

namespace tunnelfly::estimation {

class SlidingWindow;
struct WindowStats;

class VisualInertialOdometry : public PoseEstimator {
 public:
  VisualInertialOdometry(const VioConfig& config, const Vec3& p_world_start, double yaw_start_rad);
  ~VisualInertialOdometry() override;

  void add_imu(const ImuSample& sample) override;
  void add_frame(const VisualFrame& frame) override;
  bool uses_frames() const override { return true; }
  PoseEstimate estimate(double t_s) override;
  // Each landmark projected with the propagated pose (nearer than 0.1 m or behind: none).
  std::vector<FeaturePrediction> predict_features(double t_s, const CameraIntrinsics& k,
                                                  const CameraExtrinsics& e) const override;

  bool initialised() const { return initialised_; }
  const WindowStats& window_stats() const;

 private:
  void try_initialise(const ImuSample& sample);
  struct BelievedState {
    NavState x;  // at a frame, as its solve left it
    Vec3 accel_bias, gyro_bias;
  };
  void repropagate_from_window();
  void propagate_from(const BelievedState& b);
  bool judge_consistency(double t_s, const WindowStats& w);
  bool count_starvation(double t_s, const WindowStats& w);
  void stop_believing_camera(double t_s, const std::string& reason);
  NavState dead_reckoned_at(double t_s) const;
  ImuPreintegration preintegrate(double t_from, double t_to, const Vec3& accel_bias,
                                 const Vec3& gyro_bias) const;
  ImuSample sample_at(double t_s) const;
  bool imu_silent_within(double t_from, double t_to) const;
  void prune_imu(double keep_from_s);
  void update_health(double t_s, PoseEstimate& out);

  VioConfig config_;
  Vec3 p_world_start_;
  double yaw_start_rad_;
  StaticInitializer init_;
  std::string init_why_not_ = "no IMU sample yet";
  bool initialised_ = false;
  std::unique_ptr<SlidingWindow> window_;
  std::deque<ImuSample> imu_;  // from shortly before the oldest believed state (or the rewind)
  // The newest state propagated to the last IMU sample, with the window's biases.
  NavState propagated_;
  Vec3 accel_bias_ = Vec3::Zero(), gyro_bias_ = Vec3::Zero();
  double last_frame_t_s_ = -1.0;
  int last_constraints_ = 0;
  double last_reprojection_rms_px_ = -1.0;
  double degraded_since_s_ = -1.0;  // < 0: not degraded
  // The leaky starvation count (count_starvation).
  double starved_since_s_ = -1.0;  // the count is above zero since (< 0: it is zero)
  double starved_debt_s_ = 0.0;    // starved frames' time less good frames' time [s]
  double last_judged_t_s_ = -1.0;
  bool last_starved_ = false;
  // The consistency of camera and IMU (judge_consistency).
  bool camera_believed_ = true;
  bool restart_window_ = false;       // the next frame starts a window on probation
  double distrusted_since_s_ = -1.0;  // when the camera was last stopped being believed
  double consistent_since_s_ = -1.0;  // a window on probation: consistent since (< 0: not)
  std::string distrust_reason_;
  // Since the last trip or blackout: those of the last distrust_rewind, and the one before.
  std::deque<BelievedState> believed_;
};

}  // namespace tunnelfly::estimation
