#include "vehicle/estimation/marker_lifter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/math/plane_fit.h"
#include "common/text/number_format.h"

namespace tunnelfly::estimation {
namespace {

constexpr double kRobustSigmaPerMad = 1.4826;  // MAD -> sigma for Gaussian residuals
constexpr int kPlaneRefits = 2;                // residual-gated refits of the local plane

double cross2(const Pixel& a, const Pixel& b) { return a.x() * b.y() - a.y() * b.x(); }

void check_intrinsics(const CameraIntrinsics& k, const char* name) {
  if (!(k.fx > 0.0) || !(k.fy > 0.0) || k.width <= 0 || k.height <= 0) {
    throw std::invalid_argument(std::string(name) +
                                " intrinsics need fx, fy > 0 and a positive "
                                "size (fx = " +
                                std::to_string(k.fx) + ", fy = " + std::to_string(k.fy) + ", " +
                                std::to_string(k.width) + "x" + std::to_string(k.height) + ")");
  }
}

// The quad with every corner moved margin_px away from the centre (inward if negative).
std::array<Pixel, 4> grown_quad(const std::array<Pixel, 4>& quad, double margin_px) {
  const Pixel c = quad_center(quad);
  std::array<Pixel, 4> out = quad;
  for (auto& p : out) {
    const Pixel d = p - c;
    const double len = d.norm();
    if (len > 1e-9) p = c + d * std::max(0.0, 1.0 + margin_px / len);
  }
  return out;
}

class ConvexQuad {
 public:
  explicit ConvexQuad(const std::array<Pixel, 4>& q) : q_(q) {
    const double area2 = cross2(q[2] - q[0], q[3] - q[1]);
    sign_ = area2 >= 0.0 ? 1.0 : -1.0;
    lo_ = hi_ = q[0];
    for (const auto& p : q) {
      lo_ = lo_.cwiseMin(p);
      hi_ = hi_.cwiseMax(p);
    }
  }
  bool contains(const Pixel& p) const {
    if ((p.array() < lo_.array()).any() || (p.array() > hi_.array()).any()) return false;
    for (int i = 0; i < 4; ++i) {
      if (sign_ * cross2(q_[(i + 1) % 4] - q_[i], p - q_[i]) < 0.0) return false;
    }
    return true;
  }

 private:
  std::array<Pixel, 4> q_;
  Pixel lo_, hi_;
  double sign_ = 1.0;
};

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Plane through the points with far residuals (depth seen through the opening, flying pixels)
// dropped: gate = max(floor, 3 robust sigmas of the residuals).
PlaneFit robust_local_plane(std::vector<Vec3> points, double inlier_floor_m, size_t min_points) {
  PlaneFit fit = fit_plane(points);
  for (int round = 0; round < kPlaneRefits && fit.ok; ++round) {
    std::vector<double> residuals(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      residuals[i] = std::abs(fit.normal.dot(points[i] - fit.centroid));
    }
    const double gate = std::max(inlier_floor_m, 3.0 * kRobustSigmaPerMad * median_of(residuals));
    std::vector<Vec3> kept;
    kept.reserve(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      if (residuals[i] <= gate) kept.push_back(points[i]);
    }
    if (kept.size() == points.size()) break;
    if (kept.size() < min_points) {
      fit.ok = false;
      break;
    }
    points.swap(kept);
    fit = fit_plane(points);
  }
  return fit;
}

bool near_border(const Pixel& p, const CameraIntrinsics& k, double margin_px) {
  return p.x() < margin_px || p.y() < margin_px || p.x() > k.width - 1 - margin_px ||
         p.y() > k.height - 1 - margin_px;
}

// Intersection of the grey pixel's ray with the plane; false if grazing or behind the camera.
bool intersect_ray(const Pixel& uv, const CameraIntrinsics& k, const PlaneFit& plane,
                   double min_cos, Vec3* p_grey) {
  const Vec3 ray((uv.x() - k.cx) / k.fx, (uv.y() - k.cy) / k.fy, 1.0);
  const double denom = plane.normal.dot(ray);
  if (std::abs(denom) < min_cos * ray.norm()) return false;
  const double t = plane.normal.dot(plane.centroid) / denom;
  if (!(t > 0.0)) return false;
  *p_grey = t * ray;
  return true;
}

}  // namespace

Pixel quad_center(const std::array<Pixel, 4>& q) {
  // Solve q0 + a (q2 - q0) = q1 + b (q3 - q1).
  const Pixel d0 = q[2] - q[0], d1 = q[3] - q[1];
  const double den = cross2(d0, d1);
  if (std::abs(den) < 1e-9) return 0.25 * (q[0] + q[1] + q[2] + q[3]);
  const double a = cross2(q[1] - q[0], d1) / den;
  return q[0] + a * d0;
}

RegisteredDepth register_depth(const DepthFrame& depth, const CameraIntrinsics& grey_k,
                               const CameraExtrinsics& grey_extrinsics,
                               const MarkerLiftConfig& config) {
  RegisteredDepth out;
  if (depth.depth_m.empty()) return out;
  const CameraIntrinsics& dk = depth.intrinsics;
  check_intrinsics(dk, "DepthFrame");
  check_intrinsics(grey_k, "GreyFrame");
  const size_t expected = static_cast<size_t>(dk.width) * static_cast<size_t>(dk.height);
  if (depth.depth_m.size() != expected) {
    throw std::invalid_argument("DepthFrame.depth_m has " + std::to_string(depth.depth_m.size()) +
                                " values, expected width*height = " + std::to_string(dk.width) +
                                "*" + std::to_string(dk.height));
  }
  // p_grey = R_grey_depth p_depth + p_grey_depth, through the body frame.
  const Mat3 R_grey_body = grey_extrinsics.R_body_cam.transpose();
  const Mat3 R_grey_depth = R_grey_body * depth.extrinsics.R_body_cam;
  const Vec3 p_grey_depth =
      R_grey_body * (depth.extrinsics.p_body_cam - grey_extrinsics.p_body_cam);
  const int stride = std::max(1, config.depth_stride_px);
  out.p_grey.reserve(expected / (stride * stride));
  out.uv_grey.reserve(expected / (stride * stride));
  for (int v = 0; v < dk.height; v += stride) {
    for (int u = 0; u < dk.width; u += stride) {
      const double z = depth.depth_m[static_cast<size_t>(v) * dk.width + u];
      if (!std::isfinite(z) || z < config.min_depth_m || z > config.max_depth_m) continue;
      const Vec3 p_depth(z * (u - dk.cx) / dk.fx, z * (v - dk.cy) / dk.fy, z);
      const Vec3 p_grey = R_grey_depth * p_depth + p_grey_depth;
      if (!(p_grey.z() > 1e-6)) continue;  // behind the grey camera
      out.p_grey.push_back(p_grey);
      out.uv_grey.emplace_back(grey_k.fx * p_grey.x() / p_grey.z() + grey_k.cx,
                               grey_k.fy * p_grey.y() / p_grey.z() + grey_k.cy);
    }
  }
  return out;
}

MarkerLift lift_marker(const std::array<Pixel, 4>& corners_px, const RegisteredDepth& depth,
                       const CameraIntrinsics& grey_k, const MarkerLiftConfig& config) {
  MarkerLift lift;
  for (const auto& c : corners_px) {
    if (!c.allFinite() || near_border(c, grey_k, config.border_margin_px)) {
      lift.reason = "at image border";
      return lift;
    }
  }
  const ConvexQuad quad(grown_quad(corners_px, config.quad_margin_px));
  std::vector<Vec3> points;
  for (size_t i = 0; i < depth.uv_grey.size(); ++i) {
    if (quad.contains(depth.uv_grey[i])) points.push_back(depth.p_grey[i]);
  }
  lift.depth_points = static_cast<int>(points.size());
  const size_t min_points = static_cast<size_t>(std::max(3, config.min_depth_points));
  if (points.size() < min_points) {
    lift.reason = std::to_string(points.size()) + " depth points < " + std::to_string(min_points);
    return lift;
  }
  const PlaneFit plane = robust_local_plane(std::move(points), config.plane_inlier_m, min_points);
  lift.plane_rms_m = plane.rms_residual;
  if (!plane.ok) {
    lift.reason = "no local plane in the depth";
    return lift;
  }
  if (plane.rms_residual > config.max_local_plane_rms_m) {
    lift.reason = "local plane rms " + text::significant3(plane.rms_residual) + " m > " +
                  text::significant3(config.max_local_plane_rms_m) + " m";
    return lift;
  }
  bool ok = intersect_ray(quad_center(corners_px), grey_k, plane, config.min_ray_plane_cos,
                          &lift.p_grey_center);
  for (int c = 0; c < 4 && ok; ++c) {
    ok = intersect_ray(corners_px[c], grey_k, plane, config.min_ray_plane_cos,
                       &lift.p_grey_corners[c]);
  }
  if (!ok) {
    lift.reason = "pixel ray grazes the local plane";
    return lift;
  }
  lift.ok = true;
  return lift;
}

}  // namespace tunnelfly::estimation
