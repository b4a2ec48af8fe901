#pragma once
// Internal to sim_world: the tunnel axis as a C2 curve, resampled by arc length for fast queries.
#include <vector>

#include "common/math/types.h"

namespace tunnelfly::sim::detail {

// Level frame: l = normalize(z_world x t), u = t x l. Needs a tangent that is not vertical.
void level_frame(const Vec3& tangent, Vec3* left, Vec3* up);

struct AxisClosest {
  double s = 0.0;  // arc length of the closest axis point [m], in [0, length]
  Vec3 p_axis = Vec3::Zero();
  Vec3 tangent = Vec3::UnitX();
};

// Natural cubic spline through the centre-line points, parameterised by chord length (C2), then
// resampled every ~1 cm of arc length. Between samples the axis is the chord (sag < 0.1 mm for
// radii above 0.1 m) and the tangent is interpolated linearly and renormalised.
class TunnelAxis {
 public:
  static constexpr double kSampleStep = 0.01;  // [m] target arc-length step of the resampled axis

  // Points must be validated first: >= 2, no duplicate consecutive points.
  explicit TunnelAxis(const std::vector<Vec3>& points);

  double length() const { return length_; }
  double sample_step() const { return step_; }
  const std::vector<Vec3>& samples() const { return points_; }

  Vec3 point(double s) const;    // s clamped to [0, length]
  Vec3 tangent(double s) const;  // unit
  void frame(double s, Vec3* tangent, Vec3* left, Vec3* up) const;

  // Exact closest point on the resampled axis: bounding spheres of chunks of samples prune the
  // search, every chunk that could hold a closer point is scanned. No state, no warm start.
  AxisClosest closest(const Vec3& p) const;

  // Smallest radius of curvature of the spline [m] (+inf for a straight axis) and where it is.
  double min_radius() const { return min_radius_; }
  double min_radius_s() const { return min_radius_s_; }

 private:
  struct Chunk {
    Vec3 center;
    double radius;
    int first_segment, end_segment;
  };
  void build_chunks();
  void scan_chunk(const Chunk& chunk, const Vec3& p, double* best_d2, int* best_seg,
                  double* best_frac) const;
  void locate(double s, int* seg, double* frac) const;

  double length_ = 0.0;
  double step_ = kSampleStep;
  std::vector<Vec3> points_, tangents_;
  std::vector<Vec3> seg_delta_;       // points_[i+1] - points_[i]
  std::vector<double> seg_inv_len2_;  // 1 / |seg_delta_|^2
  std::vector<Chunk> chunks_;
  double min_radius_ = 0.0, min_radius_s_ = 0.0;
};

}  // namespace tunnelfly::sim::detail
