#include "common/math/bspline.h"

#include <Eigen/Sparse>
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tunnelfly {
namespace {

// Degrees whose basis matrices are built once and reused; higher degrees are built per call.
constexpr int kMaxCachedDegree = 10;

// Weight of the second-difference smoothness term in fit(). The position rows alone leave
// degree - 1 control-point combinations free (N = M + p - 1 unknowns, M rows); this term picks the
// smoothest of the interpolants and keeps the normal equations positive definite. It is a row
// weight (1e-6 in the squared cost) on rows in metres, like the position rows, so the waypoint
// error it causes is ~1e-6 of the local second difference of the control points.
constexpr double kSmoothnessWeight = 1e-3;

double binomial(int n, int k) {
  if (k < 0 || k > n) return 0.0;
  double result = 1.0;
  for (int i = 1; i <= k; ++i) result = result * (n - k + i) / i;
  return result;
}

double factorial(int n) {
  double result = 1.0;
  for (int i = 2; i <= n; ++i) result *= i;
  return result;
}

// Uniform B-spline basis matrix of degree p (Qin 2000, "General matrix representations for
// B-splines", eq. 4 for uniform knots): segment value = [1 u .. u^p] * M * [Q_k .. Q_{k+p}]^T.
Eigen::MatrixXd build_basis_matrix(int p) {
  const int k = p + 1;  // order
  Eigen::MatrixXd m(k, k);
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      double sum = 0.0;
      for (int s = j; s < k; ++s) {
        const double sign = ((s - j) % 2 == 0) ? 1.0 : -1.0;
        sum += sign * binomial(k, s - j) * std::pow(k - s - 1, k - 1 - i);
      }
      m(i, j) = binomial(k - 1, i) * sum / factorial(k - 1);
    }
  }
  return m;
}

const Eigen::MatrixXd& cached_basis_matrix(int p) {
  static const std::array<Eigen::MatrixXd, kMaxCachedDegree + 1> cache = [] {
    std::array<Eigen::MatrixXd, kMaxCachedDegree + 1> table;
    for (int d = 0; d <= kMaxCachedDegree; ++d) table[d] = build_basis_matrix(d);
    return table;
  }();
  return cache[p];
}

// Weights into the basis matrix: row vector d^d/du^d [1 u .. u^p] times M, divided by dt^d.
void fill_weights(const Eigen::MatrixXd& m, double u, int derivative, double dt, double* out) {
  const int k = static_cast<int>(m.rows());
  for (int j = 0; j < k; ++j) out[j] = 0.0;
  if (derivative >= k) return;
  const double scale = 1.0 / std::pow(dt, derivative);
  double u_power = 1.0;  // u^(i - derivative)
  for (int i = derivative; i < k; ++i) {
    // Falling factorial i! / (i - d)! from differentiating u^i d times.
    double falling = 1.0;
    for (int f = 0; f < derivative; ++f) falling *= (i - f);
    const double coeff = falling * u_power * scale;
    for (int j = 0; j < k; ++j) out[j] += coeff * m(i, j);
    u_power *= u;
  }
}

std::string describe(const char* what, double value, const char* limit) {
  std::ostringstream os;
  os << "UniformBSpline: " << what << " = " << value << " " << limit;
  return os.str();
}

void check_degree(int degree) {
  if (degree < 3) throw std::invalid_argument(describe("degree", degree, "must be >= 3"));
}

void check_knot_span(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument(describe("knot_span_s", dt, "must be finite and > 0"));
  }
}

// The basis matrix for degree p, from the cache when possible (storage owned by the caller
// otherwise).
const Eigen::MatrixXd& basis_matrix(int p, Eigen::MatrixXd& scratch) {
  if (p <= kMaxCachedDegree) return cached_basis_matrix(p);
  scratch = build_basis_matrix(p);
  return scratch;
}

// Value of the d-th derivative on one segment; stack storage for the weights of cached degrees.
Vec3 evaluate_segment(const std::vector<Vec3>& ctrl, int p, double dt, int segment, double u,
                      int derivative) {
  std::array<double, kMaxCachedDegree + 1> stack_w{};
  std::vector<double> heap_w;
  double* w = stack_w.data();
  if (p > kMaxCachedDegree) {
    heap_w.resize(p + 1);
    w = heap_w.data();
  }
  Eigen::MatrixXd scratch;
  fill_weights(basis_matrix(p, scratch), u, derivative, dt, w);
  Vec3 value = Vec3::Zero();
  for (int i = 0; i <= p; ++i) value += w[i] * ctrl[segment + i];
  return value;
}

using Triplets = std::vector<Eigen::Triplet<double>>;

// One row of the fit: weight * sum_i w_i Q_{segment+i} = weight * target.
void add_row(int row, int segment, const std::vector<double>& w, double weight, Triplets& a) {
  for (size_t i = 0; i < w.size(); ++i) {
    a.emplace_back(row, segment + static_cast<int>(i), weight * w[i]);
  }
}

}  // namespace

UniformBSpline::UniformBSpline(int degree, double knot_span_s, std::vector<Vec3> control_points)
    : degree_(degree), dt_(knot_span_s), ctrl_(std::move(control_points)) {
  check_degree(degree);
  check_knot_span(knot_span_s);
  if (static_cast<int>(ctrl_.size()) < degree + 1) {
    std::ostringstream os;
    os << "UniformBSpline: control_points.size() = " << ctrl_.size()
       << " must be >= degree + 1 = " << degree + 1;
    throw std::invalid_argument(os.str());
  }
}

std::vector<double> UniformBSpline::basis_weights(int degree, double u, int derivative,
                                                  double knot_span_s) {
  check_degree(degree);
  check_knot_span(knot_span_s);
  if (derivative < 0)
    throw std::invalid_argument(describe("derivative", derivative, "must be >= 0"));
  Eigen::MatrixXd scratch;
  std::vector<double> w(degree + 1);
  fill_weights(basis_matrix(degree, scratch), u, derivative, knot_span_s, w.data());
  return w;
}

Vec3 UniformBSpline::evaluate(double t, int derivative) const {
  if (derivative < 0)
    throw std::invalid_argument(describe("derivative", derivative, "must be >= 0"));
  const double t_clamped = std::clamp(t, 0.0, duration());
  const int segment = std::min(static_cast<int>(std::floor(t_clamped / dt_)), num_segments() - 1);
  const double u = t_clamped / dt_ - segment;
  return evaluate_segment(ctrl_, degree_, dt_, segment, u, derivative);
}

FlatState UniformBSpline::sample(double t) const {
  FlatState s;
  const double t_clamped = std::clamp(t, 0.0, duration());
  const int segment = std::min(static_cast<int>(std::floor(t_clamped / dt_)), num_segments() - 1);
  const double u = t_clamped / dt_ - segment;
  s.p = evaluate_segment(ctrl_, degree_, dt_, segment, u, 0);
  if (t > duration()) return s;  // Hold the end position at rest after the end (Trajectory).
  s.v = evaluate_segment(ctrl_, degree_, dt_, segment, u, 1);
  s.a = evaluate_segment(ctrl_, degree_, dt_, segment, u, 2);
  s.j = evaluate_segment(ctrl_, degree_, dt_, segment, u, 3);
  return s;
}

namespace {

void check_fit_input(int degree, double knot_span_s, const std::vector<Vec3>& waypoints,
                     const UniformBSpline::FitBoundary& boundary) {
  check_degree(degree);
  check_knot_span(knot_span_s);
  const int m = static_cast<int>(waypoints.size());
  if (m < 2) {
    throw std::invalid_argument(describe("waypoints.size()", m, "must be >= 2"));
  }
  for (int i = 0; i < m; ++i) {
    if (!waypoints[i].allFinite()) {
      throw std::invalid_argument("UniformBSpline::fit: waypoints[" + std::to_string(i) +
                                  "] is not finite");
    }
  }
  if (!(boundary.boundary_weight > 0.0) || !std::isfinite(boundary.boundary_weight)) {
    throw std::invalid_argument(
        describe("boundary.boundary_weight", boundary.boundary_weight, "must be finite and > 0"));
  }
}

// The least-squares control points of the rows (a, b) over n control points.
std::vector<Vec3> solve_rows(const Triplets& a, const std::vector<Vec3>& b, int n) {
  const int rows = static_cast<int>(b.size());
  Eigen::SparseMatrix<double> design(rows, n);
  design.setFromTriplets(a.begin(), a.end());
  Eigen::MatrixX3d rhs(rows, 3);
  for (int r = 0; r < rows; ++r) rhs.row(r) = b[r].transpose();

  // Banded normal equations (bandwidth = degree): sparse LDLT is O(N) here.
  const Eigen::SparseMatrix<double> normal = design.transpose() * design;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(normal);
  if (solver.info() != Eigen::Success) {
    throw std::invalid_argument("UniformBSpline::fit: normal equations are singular");
  }
  const Eigen::MatrixX3d q = solver.solve(design.transpose() * rhs);
  std::vector<Vec3> ctrl(n);
  for (int i = 0; i < n; ++i) ctrl[i] = q.row(i).transpose();
  return ctrl;
}

}  // namespace

UniformBSpline UniformBSpline::fit(int degree, double knot_span_s,
                                   const std::vector<Vec3>& waypoints,
                                   const FitBoundary& boundary) {
  check_fit_input(degree, knot_span_s, waypoints, boundary);
  const int m = static_cast<int>(waypoints.size());
  const int n = m + degree - 1;  // control points: segment i starts at waypoint i, M - 1 segments
  const int last = m - 2;        // last segment; the final waypoint is its u = 1 end
  const double dt = knot_span_s;

  Triplets a;
  std::vector<Vec3> b;
  auto add = [&](int segment, double u, int derivative, double weight, const Vec3& target) {
    // Derivative rows are scaled by dt^d so every row is in metres and conditioning stays even.
    const double row_scale = weight * std::pow(dt, derivative);
    add_row(static_cast<int>(b.size()), segment, basis_weights(degree, u, derivative, dt),
            row_scale, a);
    b.push_back(row_scale * target);
  };
  for (int i = 0; i < m - 1; ++i) add(i, 0.0, 0, 1.0, waypoints[i]);
  add(last, 1.0, 0, 1.0, waypoints[m - 1]);
  if (boundary.use_start) {
    add(0, 0.0, 1, boundary.boundary_weight, boundary.v_start);
    add(0, 0.0, 2, boundary.boundary_weight, boundary.a_start);
  }
  if (boundary.use_end) {
    add(last, 1.0, 1, boundary.boundary_weight, boundary.v_end);
    add(last, 1.0, 2, boundary.boundary_weight, boundary.a_end);
  }
  for (int i = 0; i + 2 < n; ++i) {
    const int row = static_cast<int>(b.size());
    a.emplace_back(row, i, kSmoothnessWeight);
    a.emplace_back(row, i + 1, -2.0 * kSmoothnessWeight);
    a.emplace_back(row, i + 2, kSmoothnessWeight);
    b.push_back(Vec3::Zero());
  }

  return UniformBSpline(degree, knot_span_s, solve_rows(a, b, n));
}

}  // namespace tunnelfly
