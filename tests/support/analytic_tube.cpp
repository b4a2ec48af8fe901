#include "tests/support/analytic_tube.h"

#include <cmath>
#include <limits>

namespace tunnelfly::testing {

AxisPiece AxisPiece::segment(const Vec3& a, const Vec3& b) {
  AxisPiece piece;
  piece.start = a;
  piece.end = b;
  return piece;
}

AxisPiece AxisPiece::arc(const Vec3& center, const Vec3& start_radial, const Vec3& plane_normal,
                         double radius, double sweep_rad) {
  AxisPiece piece;
  piece.is_arc = true;
  piece.center = center;
  piece.start_radial = start_radial.normalized();
  piece.plane_normal = plane_normal.normalized();
  piece.radius = radius;
  piece.sweep_rad = sweep_rad;
  piece.start_binormal = piece.plane_normal.cross(piece.start_radial);
  piece.start = piece.point(0.0);
  piece.end = piece.point(1.0);
  return piece;
}

Vec3 AxisPiece::point(double s) const {
  if (!is_arc) return start + s * (end - start);
  const double theta = s * sweep_rad;
  return center + radius * (std::cos(theta) * start_radial + std::sin(theta) * start_binormal);
}

Vec3 AxisPiece::tangent(double s) const {
  if (!is_arc) return (end - start).normalized();
  const double theta = s * sweep_rad;
  return -std::sin(theta) * start_radial + std::cos(theta) * start_binormal;
}

double AxisPiece::closest(const Vec3& p) const {
  if (!is_arc) {
    const Vec3 d = end - start;
    return std::clamp((p - start).dot(d) / d.squaredNorm(), 0.0, 1.0);
  }
  const Vec3 q = p - center;
  const double theta = std::atan2(q.dot(start_binormal), q.dot(start_radial));
  if (theta >= 0.0 && theta <= sweep_rad) return theta / sweep_rad;
  return (p - point(0.0)).norm() <= (p - point(1.0)).norm() ? 0.0 : 1.0;
}

AnalyticTube::AnalyticTube(std::vector<AxisPiece> axis, Section section, double half_width_m,
                           double max_distance_m)
    : axis_(std::move(axis)),
      section_(section),
      half_width_(half_width_m),
      max_distance_(max_distance_m) {}

AnalyticTube AnalyticTube::straight_square(double x0, double x1, double half_width) {
  return AnalyticTube({AxisPiece::segment(Vec3(x0, 0, 0), Vec3(x1, 0, 0))}, Section::kSquare,
                      half_width);
}

AnalyticTube AnalyticTube::straight_pipe(double x0, double x1, double radius) {
  return AnalyticTube({AxisPiece::segment(Vec3(x0, 0, 0), Vec3(x1, 0, 0))}, Section::kCircle,
                      radius);
}

namespace {

std::vector<AxisPiece> bend_axis(double x0, double x_bend, const Vec3& center,
                                 const Vec3& start_radial, const Vec3& normal, double radius,
                                 double sweep, double exit_length) {
  std::vector<AxisPiece> axis;
  axis.push_back(AxisPiece::segment(Vec3(x0, 0, 0), Vec3(x_bend, 0, 0)));
  axis.push_back(AxisPiece::arc(center, start_radial, normal, radius, sweep));
  const Vec3 a = axis.back().end;
  axis.push_back(AxisPiece::segment(a, a + exit_length * axis.back().tangent(1.0)));
  return axis;
}

}  // namespace

AnalyticTube AnalyticTube::lateral_bend(Section section, double half_width, double x0,
                                        double x_bend, double bend_radius, double sweep_rad,
                                        double exit_length) {
  return AnalyticTube(bend_axis(x0, x_bend, Vec3(x_bend, bend_radius, 0), -Vec3::UnitY(),
                                Vec3::UnitZ(), bend_radius, sweep_rad, exit_length),
                      section, half_width);
}

AnalyticTube AnalyticTube::vertical_bend(Section section, double half_width, double x0,
                                         double x_bend, double bend_radius, double sweep_rad,
                                         double exit_length) {
  return AnalyticTube(bend_axis(x0, x_bend, Vec3(x_bend, 0, bend_radius), -Vec3::UnitZ(),
                                -Vec3::UnitY(), bend_radius, sweep_rad, exit_length),
                      section, half_width);
}

void AnalyticTube::set_frontier(const Vec3& point, const Vec3& normal) {
  frontier_ = std::make_pair(point, normal.normalized());
}

bool AnalyticTube::is_known(const Vec3& p) const {
  return !frontier_ || (p - frontier_->first).dot(frontier_->second) <= 0.0;
}

AxisPoint AnalyticTube::closest_axis_point(const Vec3& p) const {
  AxisPoint best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < axis_.size(); ++i) {
    const double s = axis_[i].closest(p);
    const Vec3 q = axis_[i].point(s);
    const double d = (p - q).norm();
    if (d < best_distance) {
      best_distance = d;
      best = {q, axis_[i].tangent(s), static_cast<int>(i), s};
    }
  }
  return best;
}

double AnalyticTube::clearance(const Vec3& offset, const Vec3& tangent, Vec3* grad) const {
  if (section_ == Section::kCircle) {
    const double rho = offset.norm();
    *grad = rho > 1e-12 ? Vec3(-offset / rho) : Vec3::Zero();
    return half_width_ - rho;
  }
  const Vec3 up = std::abs(tangent.z()) < 0.99 ? Vec3::UnitZ() : Vec3::UnitX();
  const Vec3 e_w = (up - up.dot(tangent) * tangent).normalized();
  const Vec3 e_u = e_w.cross(tangent);
  const double u = offset.dot(e_u), w = offset.dot(e_w);
  const double cu = half_width_ - std::abs(u), cw = half_width_ - std::abs(w);
  const Vec3 gu = (u >= 0.0 ? -1.0 : 1.0) * e_u;  // away from the nearer side wall
  const Vec3 gw = (w >= 0.0 ? -1.0 : 1.0) * e_w;
  if (std::abs(cu - cw) < 1e-12) {
    *grad = 0.5 * (gu + gw);
  } else {
    *grad = cu < cw ? gu : gw;
  }
  return std::min(cu, cw);
}

void AnalyticTube::evaluate(const Vec3& p, double* distance, Vec3* gradient) const {
  const AxisPoint ap = closest_axis_point(p);
  const Vec3 rel = p - ap.point;
  // Beyond an open end, the nearest wall point is on the rim of the end's cross-section.
  double beyond = 0.0;
  Vec3 outward = Vec3::Zero();
  if (ap.piece == 0 && ap.s <= 0.0) outward = -ap.tangent;
  if (ap.piece == static_cast<int>(axis_.size()) - 1 && ap.s >= 1.0) outward = ap.tangent;
  beyond = std::max(0.0, rel.dot(outward));
  const Vec3 offset = rel - rel.dot(ap.tangent) * ap.tangent;
  Vec3 grad_c;
  const double c = clearance(offset, ap.tangent, &grad_c);
  const bool before_entrance = ap.piece == 0 && ap.s <= 0.0 && beyond > 1e-12;
  if (entrance_plate_ && before_entrance && c <= 0.0) {
    *distance = beyond;  // in front of the plate, outside the opening: the plate is nearest
    *gradient = outward;
  } else if (beyond > 1e-12) {
    *distance = std::hypot(beyond, c);
    *gradient = (beyond * outward + c * grad_c) / *distance;
  } else {
    *distance = std::max(0.0, c);  // inside a wall: zero, gradient still away from it
    *gradient = grad_c;
  }
  if (*distance >= max_distance_) {
    *distance = max_distance_;
    *gradient = Vec3::Zero();
  }
}

double AnalyticTube::distance(const Vec3& p) const {
  double d;
  Vec3 g;
  evaluate(p, &d, &g);
  return d;
}

Vec3 AnalyticTube::gradient(const Vec3& p) const {
  double d;
  Vec3 g;
  evaluate(p, &d, &g);
  return g;
}

void QuantisedField::cell(const Vec3& p, double d[2][2][2], Vec3* t) const {
  const Vec3 v = p / voxel_ - Vec3::Constant(0.5);  // node (voxel centre) i sits at v = i
  const Vec3 base(std::floor(v.x()), std::floor(v.y()), std::floor(v.z()));
  *t = v - base;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) {
        const Vec3 node = (base + Vec3(i, j, k) + Vec3::Constant(0.5)) * voxel_;
        d[i][j][k] = std::max(0.0, exact_.distance(node) - inset_);
      }
}

double QuantisedField::distance(const Vec3& p) const {
  double d[2][2][2];
  Vec3 t;
  cell(p, d, &t);
  const double wx[2] = {1.0 - t.x(), t.x()}, wy[2] = {1.0 - t.y(), t.y()},
               wz[2] = {1.0 - t.z(), t.z()};
  double sum = 0.0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) sum += wx[i] * wy[j] * wz[k] * d[i][j][k];
  return sum;
}

Vec3 QuantisedField::gradient(const Vec3& p) const {
  double d[2][2][2];
  Vec3 t;
  cell(p, d, &t);
  const double wx[2] = {1.0 - t.x(), t.x()}, wy[2] = {1.0 - t.y(), t.y()},
               wz[2] = {1.0 - t.z(), t.z()};
  Vec3 g = Vec3::Zero();
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < 2; ++k) {
      g.x() += wy[j] * wz[k] * (d[1][j][k] - d[0][j][k]);
      g.y() += wx[j] * wz[k] * (d[j][1][k] - d[j][0][k]);
      g.z() += wx[j] * wy[k] * (d[j][k][1] - d[j][k][0]);
    }
  return g / voxel_;
}

}  // namespace tunnelfly::testing
