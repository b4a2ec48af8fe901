#pragma once
// ArUco marker detection on a grey frame (OpenCV contrib, kept inside the .cpp).
#include <array>
#include <memory>
#include <vector>

#include "common/math/types.h"
#include "common/types/sensor.h"
#include "vehicle/estimation/entrance_config.h"

namespace tunnelfly::estimation {

using Pixel = Eigen::Vector2d;  // [px], (u right, v down), integer values at pixel centres

// One detected marker: its id and four corners in ArUco order (top-left, top-right, bottom-right,
// bottom-left of the printed marker).
struct MarkerDetection2d {
  int id = -1;
  std::array<Pixel, 4> corners_px;
};

class MarkerDetector {
 public:
  // Throws std::invalid_argument for an invalid dictionary.
  explicit MarkerDetector(const MarkerDetectorConfig& config);
  ~MarkerDetector();
  MarkerDetector(const MarkerDetector&) = delete;
  MarkerDetector& operator=(const MarkerDetector&) = delete;

  // Empty pixels -> no detections. Throws std::invalid_argument if pixels is neither empty nor
  // width*height.
  std::vector<MarkerDetection2d> detect(const GreyFrame& grey) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tunnelfly::estimation
