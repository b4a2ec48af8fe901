#include "vehicle/sim/world/tunnel_axis.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tunnelfly::sim::detail {
namespace {

constexpr int kSegmentsPerChunk = 16;  // 16 cm of axis per bounding sphere
constexpr double kDenseStep = 0.002;   // [m] spline sampling for arc length and curvature

// Natural cubic spline r(tau) through points at chord-length knots tau_i (second derivative zero at
// both ends). Second derivatives M_i from the usual tridiagonal system (Thomas algorithm).
class ChordSpline {
 public:
  explicit ChordSpline(const std::vector<Vec3>& points) : p_(points) {
    const int n = static_cast<int>(p_.size());
    tau_.assign(n, 0.0);
    for (int i = 1; i < n; ++i) tau_[i] = tau_[i - 1] + (p_[i] - p_[i - 1]).norm();
    m_.assign(n, Vec3::Zero());
    if (n < 3) return;
    std::vector<double> diag(n, 1.0), upper(n, 0.0);
    std::vector<Vec3> rhs(n, Vec3::Zero());
    for (int i = 1; i < n - 1; ++i) {
      const double h0 = tau_[i] - tau_[i - 1], h1 = tau_[i + 1] - tau_[i];
      const double lower = h0 / 6.0;
      diag[i] = (h0 + h1) / 3.0 - lower * upper[i - 1];
      upper[i] = (h1 / 6.0) / diag[i];
      const Vec3 b = (p_[i + 1] - p_[i]) / h1 - (p_[i] - p_[i - 1]) / h0;
      rhs[i] = (b - lower * rhs[i - 1]) / diag[i];
    }
    // upper[] and rhs[] are normalised by the diagonal; back-substitute (M_0 = M_{n-1} = 0).
    for (int i = n - 2; i >= 1; --i) m_[i] = rhs[i] - upper[i] * m_[i + 1];
  }

  int segments() const { return static_cast<int>(p_.size()) - 1; }
  double knot(int i) const { return tau_[i]; }

  void eval(int i, double tau, Vec3* r, Vec3* d1, Vec3* d2) const {
    const double h = tau_[i + 1] - tau_[i];
    const double a = (tau_[i + 1] - tau) / h, b = 1.0 - a;
    *r = a * p_[i] + b * p_[i + 1] +
         ((a * a * a - a) * m_[i] + (b * b * b - b) * m_[i + 1]) * h * h / 6.0;
    *d1 = (p_[i + 1] - p_[i]) / h - (3.0 * a * a - 1.0) / 6.0 * h * m_[i] +
          (3.0 * b * b - 1.0) / 6.0 * h * m_[i + 1];
    *d2 = a * m_[i] + b * m_[i + 1];
  }

 private:
  std::vector<Vec3> p_;
  std::vector<double> tau_;
  std::vector<Vec3> m_;
};

struct DenseSample {
  int segment;
  double tau, s;
};

}  // namespace

void level_frame(const Vec3& tangent, Vec3* left, Vec3* up) {
  *left = Vec3::UnitZ().cross(tangent).normalized();
  *up = tangent.cross(*left);
}

TunnelAxis::TunnelAxis(const std::vector<Vec3>& points) {
  const ChordSpline spline(points);
  // Dense pass: arc length table and the curvature minimum.
  std::vector<DenseSample> dense;
  double s = 0.0;
  Vec3 prev_r = points.front();
  min_radius_ = std::numeric_limits<double>::infinity();
  for (int i = 0; i < spline.segments(); ++i) {
    const double h = spline.knot(i + 1) - spline.knot(i);
    const int steps = std::max(8, static_cast<int>(std::ceil(h / kDenseStep)));
    for (int k = (i == 0 ? 0 : 1); k <= steps; ++k) {
      const double tau = spline.knot(i) + h * k / steps;
      Vec3 r, d1, d2;
      spline.eval(i, tau, &r, &d1, &d2);
      s += (r - prev_r).norm();
      prev_r = r;
      dense.push_back({i, tau, s});
      const double curvature = d1.cross(d2).norm() / std::pow(d1.norm(), 3);
      if (curvature > 1e-12 && 1.0 / curvature < min_radius_) {
        min_radius_ = 1.0 / curvature;
        min_radius_s_ = s;
      }
    }
  }
  length_ = s;
  // Uniform resampling in arc length.
  const int n = std::max(1, static_cast<int>(std::ceil(length_ / kSampleStep)));
  step_ = length_ / n;
  points_.resize(n + 1);
  tangents_.resize(n + 1);
  size_t k = 0;
  for (int j = 0; j <= n; ++j) {
    const double sj = std::min(j * step_, length_);
    while (k + 2 < dense.size() && dense[k + 1].s < sj) ++k;
    const DenseSample& lo = dense[k];
    const DenseSample& hi = dense[k + 1];
    const double w = hi.s > lo.s ? std::clamp((sj - lo.s) / (hi.s - lo.s), 0.0, 1.0) : 0.0;
    // Both dense samples lie in one spline segment unless hi starts the next one (then tau of lo
    // equals the previous knot end), so interpolate tau inside hi's segment.
    const int seg = hi.segment;
    const double tau_lo = (lo.segment == seg) ? lo.tau : spline.knot(seg);
    Vec3 r, d1, d2;
    spline.eval(seg, tau_lo + w * (hi.tau - tau_lo), &r, &d1, &d2);
    points_[j] = r;
    tangents_[j] = d1.normalized();
  }
  points_.front() = points.front();
  points_.back() = points.back();
  build_chunks();
}

void TunnelAxis::build_chunks() {
  const int segments = static_cast<int>(points_.size()) - 1;
  seg_delta_.resize(segments);
  seg_inv_len2_.resize(segments);
  for (int i = 0; i < segments; ++i) {
    seg_delta_[i] = points_[i + 1] - points_[i];
    const double len2 = seg_delta_[i].squaredNorm();
    seg_inv_len2_[i] = len2 > 0.0 ? 1.0 / len2 : 0.0;
  }
  for (int first = 0; first < segments; first += kSegmentsPerChunk) {
    const int end = std::min(segments, first + kSegmentsPerChunk);
    Vec3 center = 0.5 * (points_[first] + points_[end]);
    double radius = 0.0;
    for (int i = first; i <= end; ++i) radius = std::max(radius, (points_[i] - center).norm());
    chunks_.push_back({center, radius, first, end});
  }
}

void TunnelAxis::scan_chunk(const Chunk& chunk, const Vec3& p, double* best_d2, int* best_seg,
                            double* best_frac) const {
  for (int i = chunk.first_segment; i < chunk.end_segment; ++i) {
    const Vec3 rel = p - points_[i];
    const double frac = std::clamp(rel.dot(seg_delta_[i]) * seg_inv_len2_[i], 0.0, 1.0);
    const double d2 = (rel - frac * seg_delta_[i]).squaredNorm();
    if (d2 < *best_d2) {
      *best_d2 = d2;
      *best_seg = i;
      *best_frac = frac;
    }
  }
}

AxisClosest TunnelAxis::closest(const Vec3& p) const {
  // Start with the chunk whose centre is nearest, then visit every chunk whose sphere could still
  // hold a closer point. The minimum is global, so the answer depends on p alone.
  size_t first = 0;
  double first_d2 = std::numeric_limits<double>::infinity();
  for (size_t c = 0; c < chunks_.size(); ++c) {
    const double d2 = (p - chunks_[c].center).squaredNorm();
    if (d2 < first_d2) {
      first_d2 = d2;
      first = c;
    }
  }
  double best_d2 = std::numeric_limits<double>::infinity(), best_frac = 0.0;
  int best_seg = 0;
  scan_chunk(chunks_[first], p, &best_d2, &best_seg, &best_frac);
  for (size_t c = 0; c < chunks_.size(); ++c) {
    if (c == first) continue;
    const double reach = std::sqrt(best_d2) + chunks_[c].radius;
    if ((p - chunks_[c].center).squaredNorm() < reach * reach) {
      scan_chunk(chunks_[c], p, &best_d2, &best_seg, &best_frac);
    }
  }
  AxisClosest out;
  out.s = std::min((best_seg + best_frac) * step_, length_);
  out.p_axis = points_[best_seg] + best_frac * seg_delta_[best_seg];
  out.tangent =
      ((1.0 - best_frac) * tangents_[best_seg] + best_frac * tangents_[best_seg + 1]).normalized();
  return out;
}

void TunnelAxis::locate(double s, int* seg, double* frac) const {
  const int segments = static_cast<int>(points_.size()) - 1;
  const double x = std::clamp(s, 0.0, length_) / step_;
  *seg = std::clamp(static_cast<int>(std::floor(x)), 0, segments - 1);
  *frac = std::clamp(x - *seg, 0.0, 1.0);
}

Vec3 TunnelAxis::point(double s) const {
  int seg;
  double frac;
  locate(s, &seg, &frac);
  return points_[seg] + frac * seg_delta_[seg];
}

Vec3 TunnelAxis::tangent(double s) const {
  int seg;
  double frac;
  locate(s, &seg, &frac);
  return ((1.0 - frac) * tangents_[seg] + frac * tangents_[seg + 1]).normalized();
}

void TunnelAxis::frame(double s, Vec3* t, Vec3* l, Vec3* u) const {
  *t = tangent(s);
  level_frame(*t, l, u);
}

}  // namespace tunnelfly::sim::detail
