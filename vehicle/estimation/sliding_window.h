#pragma once
// The back end of the visual-inertial odometry: a sliding window of the last frames, each with
// its state (pose, velocity, biases), joined by preintegrated IMU factors and by the observations
// of landmarks (3-D points in the world, initialised from the registered depth where a feature is
// first seen, or, where the depth camera gave none, triangulated from two frames of the window as
// VINS-Mono does once the rays meet at a wide enough angle). Each new frame is predicted with the
// IMU, the window is solved (Levenberg-Marquardt on Ceres, landmarks eliminated by the Schur
// complement) and outlying observations are dropped. When the window is full, VINS-Mono's keyframe
// rule decides what leaves it:
//   - the second-newest frame, if it saw the scene much as the keyframe before it did (little
//     parallax, most features shared, soon after it): it is dropped, its IMU interval joined to
//     the newest frame's, so hovering or creeping keeps the old, well-anchored keyframes instead
//     of drifting with a window that forgets them every frame;
//   - else the oldest frame, marginalised into a prior on the next (VINS-Mono's scheme, except that
//     its visual observations are dropped rather than marginalised: the prior carries the IMU
//     chain only, and stays sparse).
#include <array>
#include <deque>
#include <map>
#include <memory>
#include <vector>

#include "common/types/estimator.h"
#include "vehicle/estimation/imu_preintegration.h"
#include "vehicle/estimation/vio_config.h"
#include "vehicle/estimation/vio_factors.h"

namespace tunnelfly::estimation {

// What the last solve saw.
struct WindowStats {
  int frames = 0;
  int landmarks = 0;               // in the solve (seen by two frames or more)
  int newest_constraints = 0;      // observations of such landmarks in the newest frame
  int outliers_dropped = 0;        // in the last solve
  int triangulated = 0;            // landmarks triangulated from the newest frame (no depth)
  double newest_imu_chi2 = 0.0;    // the newest IMU factor's whitened squared residual (debug log)
  double window_imu_chi2 = 0.0;    // the sum over the window's IMU factors (the VIO's gate)
  double max_frame_shift_m = 0.0;  // largest move of an already placed frame [m] (debug log)
  double reprojection_rms_px = 0.0;  // of the newest frame's observations, after the solve
  double depth_rms_m = 0.0;
  int iterations = 0;
  int64_t keyframes_marginalized = 0;  // since start(): oldest frames marginalised
  int64_t frames_dropped = 0;          // since start(): second-newest frames dropped (no parallax)
};

class SlidingWindow {
 public:
  explicit SlidingWindow(const VioConfig& config);
  ~SlidingWindow();

  // The first frame: its state and 1-sigma uncertainty (tangent order of vio_factors.h).
  void start(const VisualFrame& frame, const FrameParams& x, const Vec15& sigmas);
  // A later frame with the IMU since the newest frame (integrated with the newest frame's biases).
  void add(const VisualFrame& frame, const ImuPreintegration& imu_from_newest);

  bool empty() const { return frames_.empty(); }
  const FrameParams& newest() const { return frames_.back().x; }
  double newest_t_s() const { return frames_.back().t_s; }
  const WindowStats& stats() const { return stats_; }
  // Every landmark's id (the feature's) and position in the world.
  std::vector<std::pair<int64_t, Vec3>> landmark_positions() const;

 private:
  struct Frame {
    int64_t serial = 0;
    double t_s = 0.0;
    FrameParams x;
    std::unique_ptr<ImuPreintegration> imu_from_previous;  // null for the oldest
    CameraExtrinsics extrinsics;
    double focal_px = 1.0;
  };
  struct Observation {
    int64_t frame_serial = 0;
    FeatureObservation feature;
  };
  struct Landmark {
    std::array<double, 3> p_world{};
    std::vector<Observation> observations;
  };

  void push_frame(const VisualFrame& frame, const FrameParams& x,
                  std::unique_ptr<ImuPreintegration> imu);
  void associate(const VisualFrame& frame);
  void try_triangulate(int64_t id);
  void repropagate_if_biases_moved();
  void solve();
  void run_solver(std::vector<FrameParams>& x, const std::vector<Landmark*>& used,
                  std::vector<std::array<double, 3>>& p);
  void drop_outliers();
  void measure_consistency(const std::vector<FrameParams>& states_before);
  void marginalize_oldest();
  bool second_newest_is_keyframe() const;
  void drop_second_newest();
  void erase_observations_of(int64_t serial);
  size_t index_of(int64_t serial) const;
  void measure_newest();
  const Frame* frame_by_serial(int64_t serial) const;
  double sigma_norm(const Frame& f) const;
  double sigma_depth(double depth_m) const;

  VioConfig config_;
  std::deque<Frame> frames_;
  std::map<int64_t, Landmark> landmarks_;  // by feature id
  // Features seen without a depth and not yet triangulated: their observations, by feature id.
  std::map<int64_t, std::vector<Observation>> pending_;
  FramePrior prior_;  // on frames_.front()
  int64_t next_serial_ = 0;
  WindowStats stats_;
};

}  // namespace tunnelfly::estimation
