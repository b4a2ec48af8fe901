#pragma once
// The tunnel entrance as the onboard estimator sees it (paper Sec. III-A: four ArUco markers, their
// 3-D positions from colour + depth + VIO pose, centre = mean, direction = SVD plane normal).
#include <string>
#include <vector>

#include "common/math/types.h"

namespace tunnelfly {

struct MarkerObservation {
  int id = -1;
  Vec3 p_world = Vec3::Zero();  // robust (outlier-rejected) marker centre [m]
  int detections = 0;           // frames in which it was seen and lifted to 3-D
  double spread_m = 0.0;        // robust spread (e.g. 1.4826 * MAD) of its 3-D positions [m]
  double standard_error_m = 0.0;  // of p_world: spread / sqrt(effective independent samples) [m]
};

struct EntranceEstimate {
  bool valid = false;                 // false: see status for why ("3 of 4 markers: id 2 missing")
  std::string status;
  Vec3 center_world = Vec3::Zero();   // mean of the four marker centres [m]
  Vec3 normal_world = Vec3::UnitX();  // unit, pointing into the tunnel
  std::vector<MarkerObservation> markers;
  int detections = 0;                 // frames used
  double spread_m = 0.0;              // worst marker spread [m]
  double standard_error_m = 0.0;      // worst marker standard error [m]
  double plane_rms_m = 0.0;           // residual of the marker plane fit [m]
  double confidence = 0.0;            // [0,1]
};

}  // namespace tunnelfly
