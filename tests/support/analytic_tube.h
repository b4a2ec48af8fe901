#pragma once
// Test-side analytic distance fields of tunnels, shared by the planning and mission tests, their
// fuzz target and benches: a tube swept along a chain of straight segments
// and circular arcs (tangent-continuous), with a circular or square cross-section and open ends.
// Inside, distance = cross-section clearance to the nearest wall (exact for a smooth axis whose
// bend radius exceeds the half width); beyond an open end, distance to the rim. The gradient is
// analytic (the unit vector away from the nearest wall point; the mean of the active walls on a
// square's diagonal). An optional half-space frontier marks space beyond it as unknown; an optional
// entrance plate closes the plane of the first end outside the opening (a tunnel in a wall).
// QuantisedField turns any of them into what a voxel map's EDF looks like.
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "common/math/types.h"
#include "vehicle/mapping/distance_field.h"

namespace tunnelfly::testing {

struct AxisPiece {
  // Straight: from `start` to `end`. Arc: centre, radius, unit vector from centre to the start
  // point, unit normal of the arc's plane (the arc turns counter-clockwise about it) and sweep.
  bool is_arc = false;
  Vec3 start = Vec3::Zero(), end = Vec3::Zero();
  Vec3 center = Vec3::Zero(), start_radial = Vec3::UnitX(), plane_normal = Vec3::UnitZ();
  double radius = 1.0, sweep_rad = 0.0;
  Vec3 start_binormal = Vec3::UnitY();  // plane_normal x start_radial (cached)

  static AxisPiece segment(const Vec3& a, const Vec3& b);
  static AxisPiece arc(const Vec3& center, const Vec3& start_radial, const Vec3& plane_normal,
                       double radius, double sweep_rad);
  Vec3 point(double s) const;    // s in [0, 1] along the piece
  Vec3 tangent(double s) const;  // unit, direction of travel
  // Closest parameter in [0, 1] to p.
  double closest(const Vec3& p) const;
};

struct AxisPoint {
  Vec3 point = Vec3::Zero();
  Vec3 tangent = Vec3::UnitX();
  int piece = 0;
  double s = 0.0;
};

class AnalyticTube : public mapping::DistanceField {
 public:
  enum class Section { kCircle, kSquare };
  AnalyticTube(std::vector<AxisPiece> axis, Section section, double half_width_m,
               double max_distance_m = 1.5);

  // Straight square tube along +x from x = x0 to x1, centred on (y, z) = (0, 0).
  static AnalyticTube straight_square(double x0, double x1, double half_width);
  // Straight circular pipe along +x.
  static AnalyticTube straight_pipe(double x0, double x1, double radius);
  // Straight run along +x to x = x_bend, an arc of bend_radius turning left (about +z) by
  // sweep, then a straight run of exit_length.
  static AnalyticTube lateral_bend(Section section, double half_width, double x0, double x_bend,
                                   double bend_radius, double sweep_rad, double exit_length);
  // Same with the arc turning up (about -y): an altitude change.
  static AnalyticTube vertical_bend(Section section, double half_width, double x0, double x_bend,
                                    double bend_radius, double sweep_rad, double exit_length);

  // Space with (p - point) . normal > 0 is unknown.
  void set_frontier(const Vec3& point, const Vec3& normal);
  void clear_frontier() { frontier_.reset(); }
  // A wall plate in the plane of the first end, everywhere outside the opening (the entrance face
  // the tunnel is cut into).
  void set_entrance_plate() { entrance_plate_ = true; }

  double distance(const Vec3& p_world) const override;
  Vec3 gradient(const Vec3& p_world) const override;
  bool is_known(const Vec3& p_world) const override;
  double max_distance() const override { return max_distance_; }

  AxisPoint closest_axis_point(const Vec3& p) const;
  double distance_to_axis(const Vec3& p) const { return (p - closest_axis_point(p).point).norm(); }
  // Distance to the axis prolonged straight beyond its open ends (the centre line past an exit).
  double lateral_offset(const Vec3& p) const {
    const AxisPoint ap = closest_axis_point(p);
    const Vec3 rel = p - ap.point;
    return (rel - rel.dot(ap.tangent) * ap.tangent).norm();
  }
  const std::vector<AxisPiece>& axis() const { return axis_; }
  double half_width() const { return half_width_; }

 private:
  void evaluate(const Vec3& p, double* distance, Vec3* gradient) const;
  // Clearance c of the offset o (perpendicular to tangent t) and its gradient.
  double clearance(const Vec3& offset, const Vec3& tangent, Vec3* grad) const;

  std::vector<AxisPiece> axis_;
  Section section_;
  double half_width_;
  double max_distance_;
  std::optional<std::pair<Vec3, Vec3>> frontier_;
  bool entrance_plate_ = false;
};

// A distance field as the onboard voxel map presents it: `exact` sampled at the voxel centres
// (i + 1/2) * voxel and interpolated trilinearly, with the analytic gradient of the interpolant
// (as mapping::LocalEdf does). wall_inset shifts every wall towards the free space (node value
// max(0, d - inset)): the map's occupied voxel centres lie up to a voxel inside the true surface,
// so in a 0.6 m square tunnel whose walls are on voxel boundaries the real EDF reads 0.25 m at the
// centre. Square tunnels whose axis lies on voxel boundaries then have a flat top a voxel wide.
class QuantisedField : public mapping::DistanceField {
 public:
  QuantisedField(const mapping::DistanceField& exact, double voxel_m, double wall_inset_m = 0.0)
      : exact_(exact), voxel_(voxel_m), inset_(wall_inset_m) {}
  double distance(const Vec3& p_world) const override;
  Vec3 gradient(const Vec3& p_world) const override;
  bool is_known(const Vec3& p_world) const override { return exact_.is_known(p_world); }
  double max_distance() const override { return exact_.max_distance(); }

 private:
  // Node values around p and p's fractional position in that cell.
  void cell(const Vec3& p, double d[2][2][2], Vec3* t) const;

  const mapping::DistanceField& exact_;
  double voxel_;
  double inset_;
};

// A field with no walls in reach and no gradient: constant distance everywhere.
class ConstantField : public mapping::DistanceField {
 public:
  explicit ConstantField(double d) : d_(d) {}
  double distance(const Vec3&) const override { return d_; }
  Vec3 gradient(const Vec3&) const override { return Vec3::Zero(); }
  bool is_known(const Vec3&) const override { return true; }
  double max_distance() const override { return d_; }

 private:
  double d_;
};

// A slot between two infinite parallel walls y = +-half_gap: no direction along the slot is
// preferred, so the plane fit of Algorithm 1 is ambiguous.
class SlotField : public mapping::DistanceField {
 public:
  explicit SlotField(double half_gap) : h_(half_gap) {}
  double distance(const Vec3& p) const override { return std::max(0.0, h_ - std::abs(p.y())); }
  Vec3 gradient(const Vec3& p) const override {
    return p.y() >= 0.0 ? Vec3(0, -1, 0) : Vec3(0, 1, 0);
  }
  bool is_known(const Vec3&) const override { return true; }
  double max_distance() const override { return 2.0; }

 private:
  double h_;
};

}  // namespace tunnelfly::testing
