#pragma once
// Configuration of the ArUco entrance localiser (paper Sec. III-A). Every field is declared once in
// declare_params() under "estimation.entrance.*" with default, range, unit and reasoning.
#include <array>
#include <string>

#include "common/params/param_set.h"

namespace tunnelfly::estimation {

// OpenCV ArUco detector settings (a subset of cv::aruco::DetectorParameters).
struct MarkerDetectorConfig {
  int dictionary = 0;                  // cv::aruco::PREDEFINED_DICTIONARY_NAME (0 = DICT_4X4_50)
  int corner_refinement = 1;           // 0 none, 1 subpixel, 2 contour, 3 AprilTag
  int corner_refinement_win_px = 2;    // half window of the subpixel refinement [px]
  int adaptive_thresh_win_min_px = 3;  // adaptive threshold window sizes [px]
  int adaptive_thresh_win_max_px = 23;
  int adaptive_thresh_win_step_px = 10;
  double min_marker_perimeter_rate = 0.03;  // of the larger image side
  double polygonal_approx_accuracy_rate = 0.03;
  int min_distance_to_border_px = 3;
  int perspective_remove_pixel_per_cell = 4;  // samples per code cell when reading the bits
  double perspective_remove_ignored_margin_per_cell = 0.3;  // cell border not sampled, fraction
};

// Lifting one detected quad to 3-D with the depth image registered into the grey camera.
struct MarkerLiftConfig {
  int depth_stride_px = 1;    // use every n-th depth pixel in u and v
  double min_depth_m = 0.25;  // depth outside [min, max] is invalid
  double max_depth_m = 9.0;
  double quad_margin_px = 1.0;   // grow the detected quad by this before gathering depth
  int min_depth_points = 12;     // fewer registered points inside the quad: not lifted
  double plane_inlier_m = 0.01;  // floor of the residual gate of the local plane fit
  double max_local_plane_rms_m = 0.02;
  double min_ray_plane_cos = 0.1;  // |cos| of the angle between a pixel ray and the plane normal
  double border_margin_px = 2.0;   // a corner closer than this to the image edge: not lifted
};

struct EntranceLocalizerConfig {
  MarkerDetectorConfig detector;
  MarkerLiftConfig lift;
  // Four marker ids in the world's order (top-left, top-right, bottom-right, bottom-left); the
  // mission copies the world's ids here. The order only names markers in reports.
  std::array<int, 4> expected_ids = {0, 1, 2, 3};
  int min_detections_per_marker = 5;     // lifted detections needed per marker
  int max_frames = 150;                  // sliding window of frames kept
  double outlier_k_mad = 3.0;            // drop detections beyond k robust sigmas of the median
  double outlier_floor_m = 0.005;        // gate never tighter than this [m]
  double max_plane_rms_m = 0.02;         // RMS of the four-centre plane fit [m]
  double max_spread_m = 0.03;            // worst robust marker spread [m]
  double max_standard_error_m = 0.03;    // standard error at which confidence reaches 0 [m]
  double min_plane_conditioning = 0.05;  // in-plane singular value ratio of the marker layout
  int normal_from_corners = 0;  // 0: plane of the four centres (paper); 1: centres + corners
};

void declare_params(ParamSet& params, EntranceLocalizerConfig& config);
// Relations a single range cannot express (min < max, distinct ids); throws std::invalid_argument
// naming the keys and values.
void validate(const EntranceLocalizerConfig& config);

// "DICT_4X4_50" -> its cv::aruco::PREDEFINED_DICTIONARY_NAME value; throws std::invalid_argument
// naming the unknown name. Lets the mission pass the world's dictionary name.
int dictionary_from_name(const std::string& name);
// Number of ids in a predefined dictionary (ids must be below it).
int dictionary_size(int dictionary);

}  // namespace tunnelfly::estimation
