#include "vehicle/estimation/entrance_config.h"

#include <opencv2/aruco/dictionary.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "common/text/number_format.h"
#include "common/types/aruco_dictionaries.h"

namespace tunnelfly::estimation {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

std::string num(double v) { return text::significant3(v); }

// The shared table (common/types/aruco_dictionaries.h) holds OpenCV's enum values as plain ints.
static_assert(find_aruco_dictionary("DICT_4X4_50")->opencv_id == cv::aruco::DICT_4X4_50);
static_assert(find_aruco_dictionary("DICT_ARUCO_ORIGINAL")->opencv_id ==
              cv::aruco::DICT_ARUCO_ORIGINAL);
static_assert(find_aruco_dictionary("DICT_APRILTAG_36h11")->opencv_id ==
              cv::aruco::DICT_APRILTAG_36h11);

void declare_detector(ParamSet& p, MarkerDetectorConfig& c) {
  const std::string k = "estimation.entrance.";
  p.add_int(&c.dictionary, {k + "dictionary", 0, cv::aruco::DICT_APRILTAG_36h11, "1",
                            "cv::aruco predefined dictionary; 0 = DICT_4X4_50, the paper's "
                            "four-marker entrance needs few codes and 4x4 cells read from afar."});
  p.add_int(&c.corner_refinement,
            {k + "corner_refinement", 0, 3, "1",
             "0 none, 1 subpixel (CORNER_REFINE_SUBPIX), 2 contour, 3 AprilTag; subpixel gives "
             "< 0.3 px corners on sharp frames, which is < 1 mm at 2 m."});
  p.add_int(&c.corner_refinement_win_px,
            {k + "corner_refinement_win", 1, 20, "px",
             "Half window of the subpixel refinement. A 0.10 m marker at 2.5 m has ~3 px code "
             "cells; OpenCV's 5 reaches across them (0.73 px mean corner error on the synthetic "
             "entrance at 2.5 m), 2 keeps 0.22-0.24 px from 1.5 to 3 m."});
  p.add_int(&c.adaptive_thresh_win_min_px, {k + "adaptive_thresh_win_min", 3, 99, "px",
                                            "Smallest adaptive threshold window "
                                            "(OpenCV default)."});
  p.add_int(&c.adaptive_thresh_win_max_px,
            {k + "adaptive_thresh_win_max", 3, 199, "px",
             "Largest adaptive threshold window (OpenCV default); covers markers up to ~100 px."});
  p.add_int(&c.adaptive_thresh_win_step_px,
            {k + "adaptive_thresh_win_step", 1, 100, "px",
             "Step between threshold windows (OpenCV default); each step is one more pass."});
  p.add(&c.min_marker_perimeter_rate,
        {k + "min_marker_perimeter_rate", 0.001, 1.0, "1",
         "Smallest marker perimeter as a fraction of the larger image side (OpenCV default): "
         "19 px on 640 px, a 0.10 m marker at ~2.8 m with a 70 deg lens."});
  p.add(&c.polygonal_approx_accuracy_rate,
        {k + "polygonal_approx_accuracy_rate", 0.001, 0.3, "1",
         "Polygon approximation tolerance as a fraction of the contour length (OpenCV default)."});
  p.add_int(&c.min_distance_to_border_px,
            {k + "min_distance_to_border", 0, 50, "px",
             "Candidates closer to the image edge are dropped (OpenCV default)."});
  p.add_int(&c.perspective_remove_pixel_per_cell,
            {k + "perspective_remove_pixel_per_cell", 1, 32, "px",
             "Samples per code cell in the rectified marker (OpenCV default)."});
  p.add(&c.perspective_remove_ignored_margin_per_cell,
        {k + "perspective_remove_ignored_margin_per_cell", 0.0, 0.45, "1",
         "Fraction of each code cell's border not sampled; 0.3 (OpenCV 0.13) reads only cell "
         "centres, which took 0.10 m markers at 3.5 m from 20 to 29 of 32 decodes on the "
         "synthetic entrance (cells ~2.5 px, edges blurred)."});
}

void declare_lift(ParamSet& p, MarkerLiftConfig& c) {
  const std::string k = "estimation.entrance.lift.";
  p.add_int(&c.depth_stride_px,
            {k + "depth_stride", 1, 8, "px",
             "Use every n-th depth pixel; 1 keeps all of the ~80 L515 pixels on a 0.10 m marker "
             "at 2.5 m (320x240, 70 deg)."});
  p.add(&c.min_depth_m, {k + "min_depth", 0.0, 5.0, "m",
                         "Depth below this is invalid; 0.25 m is the L515 minimum range (paper)."});
  p.add(&c.max_depth_m, {k + "max_depth", 0.5, 40.0, "m",
                         "Depth above this is invalid; ~9 m is the L515 usable range indoors."});
  p.add(&c.quad_margin_px,
        {k + "quad_margin", -5.0, 20.0, "px",
         "Grow the detected quad by this before gathering depth: the white quiet zone around "
         "each marker lies on the same plane, so a little margin adds points safely."});
  p.add_int(&c.min_depth_points,
            {k + "min_depth_points", 3, 10000, "1",
             "Fewer depth points inside the quad: not lifted; 12 points average 2.5 mm L515 noise "
             "to < 1 mm and still allow a 0.10 m marker at ~6 m."});
  p.add(&c.plane_inlier_m,
        {k + "plane_inlier", 0.001, 0.5, "m",
         "Floor of the local plane residual gate (3 robust sigmas above it); 4x the L515 "
         "noise at 1 m, far below the depth jump into the tunnel opening."});
  p.add(&c.max_local_plane_rms_m,
        {k + "max_local_plane_rms", 0.001, 0.5, "m",
         "Local plane fits worse than this are not lifted (a marker straddling an edge)."});
  p.add(&c.min_ray_plane_cos,
        {k + "min_ray_plane_cos", 0.0, 1.0, "1",
         "Pixel rays closer than acos(0.1) = 84 deg to grazing the local plane are rejected: "
         "the intersection is then ill-defined."});
  p.add(&c.border_margin_px,
        {k + "border_margin", 0.0, 50.0, "px",
         "A corner closer than this to the image edge is treated as cut off: not lifted."});
}

void check_less(const std::string& a_key, double a, const std::string& b_key, double b) {
  if (!(a < b)) fail(a_key + " = " + num(a) + " must be < " + b_key + " = " + num(b));
}

}  // namespace

void declare_params(ParamSet& params, EntranceLocalizerConfig& config) {
  declare_detector(params, config.detector);
  declare_lift(params, config.lift);
  const std::string k = "estimation.entrance.";
  for (int i = 0; i < 4; ++i) {
    params.add_int(
        &config.expected_ids[i],
        {k + "expected_id_" + std::to_string(i), 0, 1023, "1",
         "ArUco id of marker " + std::to_string(i) +
             " (top-left, top-right, bottom-right, bottom-left); in simulation the world "
             "file's markers are the installed ones (a different value is refused)."});
  }
  params.add_int(&config.min_detections_per_marker,
                 {k + "min_detections", 1, 1000, "1",
                  "Lifted detections needed per marker; 5 frames (1/6 s at 30 Hz) give the "
                  "median and MAD enough samples to reject one bad frame."});
  params.add_int(&config.max_frames,
                 {k + "max_frames", 1, 10000, "1",
                  "Sliding window of frames kept: 5 s at 30 Hz of pre-tunnel hover, about ten "
                  "correlation times of a VIO's position error, so the mean has several "
                  "independent looks (a 2 s window held two: pose noise x2 never got confident)."});
  params.add(&config.outlier_k_mad,
             {k + "outlier_k_mad", 1.0, 20.0, "1",
              "Detections farther than k robust sigmas (1.4826 MAD) from the median are dropped."});
  params.add(&config.outlier_floor_m,
             {k + "outlier_floor", 0.0, 0.5, "m",
              "The gate is never tighter than this, so sub-mm agreement of good frames does not "
              "reject good frames; 5 mm is twice the L515 noise at 1 m."});
  params.add(&config.max_plane_rms_m,
             {k + "max_plane_rms", 0.0001, 1.0, "m",
              "Marker-plane RMS above this: invalid (markers not on one face, or a bad lift)."});
  params.add(&config.max_spread_m,
             {k + "max_spread", 0.0001, 1.0, "m",
              "A marker whose robust spread exceeds this is invalid: the VIO pose drifted while "
              "hovering, 5% of the 0.6 m opening."});
  params.add(&config.max_standard_error_m,
             {k + "max_standard_error", 0.001, 1.0, "m",
              "Confidence falls linearly to 0 as the worst marker's standard error (spread over "
              "the square root of its effective independent samples) reaches this; with the "
              "mission's 0.7 gate an entrance is offered at a 3-D standard error <= 9 mm, a "
              "2-sigma error under the 2 cm the approach needs."});
  params.add(&config.min_plane_conditioning,
             {k + "min_plane_conditioning", 0.0, 1.0, "1",
              "Ratio of the in-plane singular values of the marker layout; the square layout gives "
              "1, four markers on a line give ~0: no normal."});
  params.add_int(&config.normal_from_corners,
                 {k + "normal_from_corners", 0, 1, "1",
                  "0: normal of the four centres' plane (paper Sec. III-A); 1: fit the 16 corners "
                  "too (more points, same plane)."});
}

void validate(const EntranceLocalizerConfig& config) {
  const std::string k = "estimation.entrance.";
  check_less(k + "lift.min_depth", config.lift.min_depth_m, k + "lift.max_depth",
             config.lift.max_depth_m);
  if (config.detector.adaptive_thresh_win_min_px > config.detector.adaptive_thresh_win_max_px) {
    fail(k + "adaptive_thresh_win_min = " +
         std::to_string(config.detector.adaptive_thresh_win_min_px) + " must be <= " + k +
         "adaptive_thresh_win_max = " + std::to_string(config.detector.adaptive_thresh_win_max_px));
  }
  if (config.min_detections_per_marker > config.max_frames) {
    fail(k + "min_detections = " + std::to_string(config.min_detections_per_marker) +
         " must be <= " + k + "max_frames = " + std::to_string(config.max_frames));
  }
  const int limit = dictionary_size(config.detector.dictionary);
  std::set<int> seen;
  for (int i = 0; i < 4; ++i) {
    const int id = config.expected_ids[i];
    const std::string key = k + "expected_id_" + std::to_string(i);
    if (id < 0 || id >= limit) {
      fail(key + " = " + std::to_string(id) + " is outside the dictionary (0.." +
           std::to_string(limit - 1) + ")");
    }
    if (!seen.insert(id).second) fail(key + " = " + std::to_string(id) + " is listed twice");
  }
}

int dictionary_from_name(const std::string& name) {
  if (const ArucoDictionary* d = find_aruco_dictionary(name)) return d->opencv_id;
  fail("unknown ArUco dictionary '" + name + "' (expected e.g. DICT_4X4_50)");
}

int dictionary_size(int dictionary) {
  if (dictionary < 0 || dictionary > cv::aruco::DICT_APRILTAG_36h11) {
    fail("estimation.entrance.dictionary = " + std::to_string(dictionary) + " is outside 0.." +
         std::to_string(cv::aruco::DICT_APRILTAG_36h11));
  }
  return cv::aruco::getPredefinedDictionary(dictionary)->bytesList.rows;
}

}  // namespace tunnelfly::estimation
