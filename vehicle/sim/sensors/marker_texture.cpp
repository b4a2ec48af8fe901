#include "vehicle/sim/sensors/marker_texture.h"

#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "common/types/aruco_dictionaries.h"

namespace tunnelfly::sim {
namespace {

int dictionary_enum(const std::string& name) {
  if (const ArucoDictionary* d = find_aruco_dictionary(name)) return d->opencv_id;
  throw std::invalid_argument("markers.dictionary: unknown ArUco dictionary '" + name +
                              "' (expected e.g. DICT_4X4_50)");
}

}  // namespace

MarkerTexture::MarkerTexture(const std::string& dictionary, const std::vector<int>& ids,
                             const std::vector<std::array<Vec3, 4>>& corners_world,
                             const MarkerAppearance& appearance)
    : appearance_(appearance) {
  if (ids.size() != corners_world.size()) {
    throw std::invalid_argument("markers.ids: " + std::to_string(ids.size()) + " ids but " +
                                std::to_string(corners_world.size()) + " corner sets");
  }
  const cv::Ptr<cv::aruco::Dictionary> dict =
      cv::aruco::getPredefinedDictionary(dictionary_enum(dictionary));
  side_texels_ = (dict->markerSize + 2) * kTexelsPerBit;
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] < 0 || ids[i] >= dict->bytesList.rows) {
      throw std::invalid_argument("markers.ids: id " + std::to_string(ids[i]) + " outside " +
                                  dictionary + " (0.." + std::to_string(dict->bytesList.rows - 1) +
                                  ")");
    }
    cv::Mat img;
    cv::aruco::drawMarker(dict, ids[i], side_texels_, img, 1);
    Marker m;
    const auto& c = corners_world[i];
    m.origin = c[0];
    m.axis_u = c[1] - c[0];
    m.axis_v = c[3] - c[0];
    m.len_u2 = m.axis_u.squaredNorm();
    m.len_v2 = m.axis_v.squaredNorm();
    m.texels.resize(size_t(side_texels_) * side_texels_);
    for (int r = 0; r < side_texels_; ++r) {
      for (int col = 0; col < side_texels_; ++col) {
        m.texels[size_t(r) * side_texels_ + col] = img.at<uint8_t>(r, col) / 255.0f;
      }
    }
    markers_.push_back(std::move(m));
  }
}

// Bilinear texel lookup at marker coordinates (a, b) in [0, 1]^2 (a along u, b along v).
double MarkerTexture::sample(const Marker& m, double a, double b) const {
  const double x = std::clamp(a * side_texels_ - 0.5, 0.0, side_texels_ - 1.0);
  const double y = std::clamp(b * side_texels_ - 0.5, 0.0, side_texels_ - 1.0);
  const int x0 = std::min(int(x), side_texels_ - 2), y0 = std::min(int(y), side_texels_ - 2);
  const double fx = x - x0, fy = y - y0;
  auto at = [&](int r, int c) { return double(m.texels[size_t(r) * side_texels_ + c]); };
  const double top = at(y0, x0) * (1 - fx) + at(y0, x0 + 1) * fx;
  const double bottom = at(y0 + 1, x0) * (1 - fx) + at(y0 + 1, x0 + 1) * fx;
  const double white = top * (1 - fy) + bottom * fy;
  return appearance_.black_albedo + white * (appearance_.white_albedo - appearance_.black_albedo);
}

std::optional<double> MarkerTexture::albedo(const Vec3& p_world) const {
  const double q = appearance_.quiet_zone;
  for (const Marker& m : markers_) {
    const Vec3 d = p_world - m.origin;
    const double a = d.dot(m.axis_u) / m.len_u2;
    const double b = d.dot(m.axis_v) / m.len_v2;
    if (a < -q || a > 1 + q || b < -q || b > 1 + q) continue;
    if (a < 0 || a > 1 || b < 0 || b > 1) return appearance_.white_albedo;
    return sample(m, a, b);
  }
  return std::nullopt;
}

}  // namespace tunnelfly::sim
