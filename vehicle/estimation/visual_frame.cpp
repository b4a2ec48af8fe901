#include "vehicle/estimation/visual_frame.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tunnelfly::estimation {
namespace {

constexpr double kEdgeFraction = 0.03;  // neighbour depth differing by more: a depth edge

void check_registered(const GreyFrame& grey, const DepthFrame& depth) {
  const double dp = (grey.extrinsics.p_body_cam - depth.extrinsics.p_body_cam).norm();
  const double dR =
      Eigen::AngleAxisd(grey.extrinsics.R_body_cam.transpose() * depth.extrinsics.R_body_cam)
          .angle();
  if (dp > 1e-3 || dR > 1e-3) {
    throw std::invalid_argument(
        "make_visual_frame: depth and grey cameras are not registered (mounts differ by " +
        std::to_string(dp) + " m, " + std::to_string(dR) +
        " rad; limits 1 mm, 1 mrad): the estimator needs depth registered to the grey image");
  }
  const CameraIntrinsics& k = depth.intrinsics;
  if (k.width <= 0 || k.height <= 0 ||
      depth.depth_m.size() != static_cast<size_t>(k.width) * static_cast<size_t>(k.height)) {
    throw std::invalid_argument(
        "make_visual_frame: depth buffer of " + std::to_string(depth.depth_m.size()) +
        " values for a " + std::to_string(k.width) + "x" + std::to_string(k.height) + " image");
  }
}

bool valid(float d) { return std::isfinite(d) && d > 0.0f; }

// Depth at normalised coordinates, 0 when there is none or it sits on an edge.
double depth_at(const DepthFrame& depth, double x_norm, double y_norm) {
  const CameraIntrinsics& k = depth.intrinsics;
  const int u = static_cast<int>(std::lround(k.fx * x_norm + k.cx));
  const int v = static_cast<int>(std::lround(k.fy * y_norm + k.cy));
  if (u < 1 || v < 1 || u >= k.width - 1 || v >= k.height - 1) return 0.0;
  const float d = depth.depth_m[static_cast<size_t>(v) * k.width + u];
  if (!valid(d)) return 0.0;
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      const float n = depth.depth_m[static_cast<size_t>(v + dv) * k.width + (u + du)];
      if (!valid(n) || std::abs(n - d) > kEdgeFraction * d) return 0.0;
    }
  }
  return d;
}

}  // namespace

VisualFrame make_visual_frame(const std::vector<TrackedFeature>& features, int tracked,
                              const GreyFrame& grey, const DepthFrame& depth) {
  check_registered(grey, depth);
  const CameraIntrinsics& k = grey.intrinsics;
  VisualFrame out;
  out.t_s = grey.t_s;
  out.extrinsics = grey.extrinsics;
  out.focal_px = k.fx;
  out.tracked = tracked;
  out.features.reserve(features.size());
  for (const TrackedFeature& f : features) {
    FeatureObservation o;
    o.id = f.id;
    o.x_norm = (f.u_px - k.cx) / k.fx;
    o.y_norm = (f.v_px - k.cy) / k.fy;
    o.depth_m = depth_at(depth, o.x_norm, o.y_norm);
    o.track_length = f.track_length;
    out.features.push_back(o);
  }
  return out;
}

}  // namespace tunnelfly::estimation
