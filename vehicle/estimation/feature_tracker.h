#pragma once
// Front end of a VINS-Mono-style visual-inertial odometry (the paper flies VINS-Mono): sparse
// corners tracked frame to frame with pyramidal KLT, outliers rejected with a forward-backward KLT
// check (VINS-Fusion's flow_back, optional) and a fundamental-matrix RANSAC, and the image topped
// up with new Shi-Tomasi corners kept a minimum distance apart. The number of features carried from
// one frame to the next is the quantity the paper's speed selection watches (Sec. IV-B, "minimum
// number of features tracked by the VIO system").
//
// Deterministic: the only randomness is the RANSAC of cv::findFundamentalMat (FM_RANSAC), whose
// OpenCV 4 implementation draws from a local cv::RNG seeded with a fixed state on every call; no
// global RNG is read or written, so the same frames give the same result.
#include <cstdint>
#include <memory>
#include <vector>

#include "common/math/types.h"
#include "common/params/param_set.h"
#include "common/types/estimator.h"
#include "common/types/sensor.h"

namespace tunnelfly::estimation {

struct FeatureTrackerConfig {
  int max_features = 150;             // VINS-Mono max_cnt
  double min_distance_ref_px = 30.0;  // VINS-Mono min_dist at 752 px width; scaled by width/752
  int klt_window_ref_px = 21;         // VINS-Mono's KLT side at 752 px; scaled like min_distance
  int pyramid_levels = 3;             // KLT max pyramid level (0 = no pyramid)
  double corner_quality = 0.01;       // goodFeaturesToTrack quality level, fraction of best corner
  double ransac_threshold_px = 1.0;   // VINS-Mono F_THRESHOLD, in the 460 px virtual camera
  double ransac_confidence = 0.99;
  int flow_back = 1;              // 1: forward-backward KLT consistency check (VINS-Fusion)
  double flow_back_max_px = 0.5;  // largest round-trip error kept [px, full resolution]
  int equalize = 1;   // 1: CLAHE before tracking (VINS-Mono equalize), for dim tunnel images
  int downscale = 1;  // process the image at 1/downscale resolution (cost)
};

// Declares every field under "estimation.features.*" with default, range, unit and reasoning.
void declare_params(ParamSet& params, FeatureTrackerConfig& config);
// Checks every value against its range; throws std::invalid_argument naming the key.
void validate(const FeatureTrackerConfig& config);

// The KLT window side on an image processed at this width: the reference side scaled by
// width / 752 to the nearest odd size, at least 5 (9 px at 320 for VINS-Mono's 21).
int klt_window_px(int reference_px, int processed_width);

struct FeatureTrackResult {
  double t_s = 0.0;
  int tracked = 0;       // features carried from the previous frame that survived KLT + RANSAC
  int detected_new = 0;  // corners added this frame
  int total = 0;         // tracked + detected_new
  double mean_track_length = 0.0;  // frames each current feature has been seen, averaged
  double mean_flow_px = 0.0;       // mean image motion of the tracked features [px, full image]
};

// One feature of the current frame, in full-resolution pixel coordinates.
struct TrackedFeature {
  int64_t id = 0;
  double u_px = 0.0, v_px = 0.0;
  int track_length = 1;  // frames observed, including this one
};

class FeatureTracker {
 public:
  // Throws std::invalid_argument for an invalid config (see validate()).
  explicit FeatureTracker(const FeatureTrackerConfig& config);
  ~FeatureTracker();
  FeatureTracker(FeatureTracker&&) noexcept;
  FeatureTracker& operator=(FeatureTracker&&) noexcept;

  // Tracks the previous frame's features into this frame and tops them up. The first frame (and
  // the first after reset()) only detects. Throws std::invalid_argument for an empty frame, a
  // pixel buffer that does not match width*height, a size different from the previous frame or a
  // time stamp that is not after the previous one.
  // `predictions` (by feature id, full-resolution pixels) seed KLT's search for those features;
  // the others start where they were.
  FeatureTrackResult track(const GreyFrame& frame,
                           const std::vector<FeaturePrediction>& predictions = {});

  // Forgets all features (e.g. after the estimator re-initialises).
  void reset();
  const std::vector<TrackedFeature>& features() const;
  const FeatureTrackerConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tunnelfly::estimation
