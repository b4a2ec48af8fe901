#pragma once
// Tunnel entrance localisation from four ArUco markers (paper Sec. III-A). Each frame: detect the
// markers in the grey image, lift each one to 3-D with the depth image registered into the grey
// camera, move it to world with the ESTIMATED (VIO) body pose. estimate(): per marker a robust mean
// over the frames (median, MAD, outliers dropped), centre = mean of the four marker centres,
// direction = SVD normal of their least-squares plane, oriented away from the observing cameras.
// Anything short of four good markers gives valid = false and a status that says why.
#include <array>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "common/math/types.h"
#include "common/types/entrance.h"
#include "common/types/sensor.h"
#include "vehicle/estimation/entrance_config.h"
#include "vehicle/estimation/marker_detector.h"
#include "vehicle/estimation/marker_lifter.h"

namespace tunnelfly::estimation {

// One marker in one frame, for the ground station's marker view and for estimate().
struct FrameMarker {
  int id = -1;
  bool expected = false;                // id is one of config.expected_ids
  std::array<Pixel, 4> corners_px;      // grey image, ArUco corner order
  bool lifted = false;                  // 3-D position available
  std::string reason;                   // why not lifted; empty if lifted
  Vec3 p_world_center = Vec3::Zero();   // [m], with the estimated body pose
  std::array<Vec3, 4> p_world_corners;  // [m]
  int depth_points = 0;
  double plane_rms_m = 0.0;  // local depth plane residual [m]
};

struct FrameDetections {
  double t_s = 0.0;                 // grey frame time [s]
  Vec3 p_world_cam = Vec3::Zero();  // grey camera position from the estimated pose [m]
  std::vector<FrameMarker> markers;
};

// The statistics of estimate() over any window of frames (frames without markers count as seen).
EntranceEstimate estimate_entrance(const std::deque<FrameDetections>& frames,
                                   const EntranceLocalizerConfig& config);

class EntranceLocalizer {
 public:
  // Throws std::invalid_argument for an invalid config (see validate()).
  explicit EntranceLocalizer(const EntranceLocalizerConfig& config);
  ~EntranceLocalizer();
  EntranceLocalizer(const EntranceLocalizer&) = delete;
  EntranceLocalizer& operator=(const EntranceLocalizer&) = delete;

  // One grey + depth pair and the estimated body pose at the grey frame's time. Frames beyond
  // config.max_frames push out the oldest. Empty or all-invalid depth lifts nothing. Throws
  // std::invalid_argument for buffers that do not match their intrinsics.
  void add_frames(const GreyFrame& grey, const DepthFrame& depth, const Vec3& p_world_body,
                  const Quat& q_world_body);
  EntranceEstimate estimate() const;

  const FrameDetections& last_frame() const { return last_frame_; }
  int frames() const { return static_cast<int>(window_.size()); }
  void reset();
  const EntranceLocalizerConfig& config() const { return config_; }

 private:
  FrameMarker lift_to_world(const MarkerDetection2d& detection, const RegisteredDepth& depth,
                            const GreyFrame& grey, const Vec3& p_world_body,
                            const Mat3& R_world_body) const;
  EntranceLocalizerConfig config_;
  MarkerDetector detector_;
  std::deque<FrameDetections> window_;
  FrameDetections last_frame_;
};

}  // namespace tunnelfly::estimation
