#include "vehicle/estimation/marker_detector.h"

#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

namespace tunnelfly::estimation {

struct MarkerDetector::Impl {
  cv::Ptr<cv::aruco::Dictionary> dictionary;
  cv::Ptr<cv::aruco::DetectorParameters> parameters;
};

MarkerDetector::MarkerDetector(const MarkerDetectorConfig& config)
    : impl_(std::make_unique<Impl>()) {
  dictionary_size(config.dictionary);  // throws naming the key for an unknown dictionary
  impl_->dictionary = cv::aruco::getPredefinedDictionary(config.dictionary);
  auto& p = impl_->parameters;
  p = cv::aruco::DetectorParameters::create();
  p->cornerRefinementMethod = config.corner_refinement;
  p->cornerRefinementWinSize = config.corner_refinement_win_px;
  p->adaptiveThreshWinSizeMin = config.adaptive_thresh_win_min_px;
  p->adaptiveThreshWinSizeMax = config.adaptive_thresh_win_max_px;
  p->adaptiveThreshWinSizeStep = config.adaptive_thresh_win_step_px;
  p->minMarkerPerimeterRate = config.min_marker_perimeter_rate;
  p->polygonalApproxAccuracyRate = config.polygonal_approx_accuracy_rate;
  p->minDistanceToBorder = config.min_distance_to_border_px;
  p->perspectiveRemovePixelPerCell = config.perspective_remove_pixel_per_cell;
  p->perspectiveRemoveIgnoredMarginPerCell = config.perspective_remove_ignored_margin_per_cell;
}

MarkerDetector::~MarkerDetector() = default;

std::vector<MarkerDetection2d> MarkerDetector::detect(const GreyFrame& grey) const {
  const CameraIntrinsics& k = grey.intrinsics;
  if (grey.pixels.empty()) return {};
  const size_t expected = static_cast<size_t>(k.width) * static_cast<size_t>(k.height);
  if (k.width <= 0 || k.height <= 0 || grey.pixels.size() != expected) {
    throw std::invalid_argument("GreyFrame.pixels has " + std::to_string(grey.pixels.size()) +
                                " values, expected width*height = " + std::to_string(k.width) +
                                "*" + std::to_string(k.height));
  }
  // detectMarkers only reads the image: wrap the buffer without copying.
  const cv::Mat image(k.height, k.width, CV_8UC1, const_cast<uint8_t*>(grey.pixels.data()));
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(image, impl_->dictionary, corners, ids, impl_->parameters);
  std::vector<MarkerDetection2d> out(ids.size());
  for (size_t i = 0; i < ids.size(); ++i) {
    out[i].id = ids[i];
    for (int c = 0; c < 4; ++c) out[i].corners_px[c] = Pixel(corners[i][c].x, corners[i][c].y);
  }
  return out;
}

}  // namespace tunnelfly::estimation
