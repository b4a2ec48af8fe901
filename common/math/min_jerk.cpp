#include "common/math/min_jerk.h"

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tunnelfly {
namespace {

using Coeffs = Eigen::Matrix<double, 6, 3>;  // rows: tau^0..tau^5, columns: x, y, z
using Mat6 = Eigen::Matrix<double, 6, 6>;

// Shortest segment allocate_durations() returns [s]: keeps coincident waypoints from producing a
// zero-length (singular) segment; 10 ms is one controller period at 100 Hz.
constexpr double kMinSegmentDuration = 0.01;
// Allowed mismatch between start.p / end.p and the first / last waypoint [m].
constexpr double kEndpointTolerance = 1e-9;

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

std::string field_value(const std::string& field, double value, const std::string& limit) {
  std::ostringstream os;
  os << field << " = " << value << " " << limit;
  return os.str();
}

// Rows c3, c4, c5 of the quintic as linear maps of the endpoint state s = (p0 v0 a0 p1 v1 a1)
// (c0 = p0, c1 = v0, c2 = a0 / 2 are trivial): the solution of x, x', x'' matching at tau = 0, T.
Eigen::Matrix<double, 3, 6> high_coeff_map(double T) {
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  Eigen::Matrix<double, 3, 6> m;
  m << -20.0, -12.0 * T, -3.0 * T2, 20.0, -8.0 * T, T2,      //
      30.0, 16.0 * T, 3.0 * T2, -30.0, 14.0 * T, -2.0 * T2,  //
      -12.0, -6.0 * T, -T2, 12.0, -6.0 * T, T2;
  m.row(0) /= 2.0 * T3;
  m.row(1) /= 2.0 * T4;
  m.row(2) /= 2.0 * T5;
  return m;
}

// Integral over [0, T] of (x''')^2 as a quadratic form in (c3, c4, c5).
Eigen::Matrix3d jerk_gram(double T) {
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  Eigen::Matrix3d q;
  q << 36.0 * T, 72.0 * T2, 120.0 * T3,   //
      72.0 * T2, 192.0 * T3, 360.0 * T4,  //
      120.0 * T3, 360.0 * T4, 720.0 * T5;
  return q;
}

// Jerk cost Hessian of one segment in its endpoint state (p0 v0 a0 p1 v1 a1).
Mat6 segment_hessian(double T) {
  const Eigen::Matrix<double, 3, 6> m = high_coeff_map(T);
  return m.transpose() * jerk_gram(T) * m;
}

Coeffs segment_coeffs(double T, const Eigen::Matrix<double, 6, 3>& state) {
  Coeffs c;
  c.row(0) = state.row(0);
  c.row(1) = state.row(1);
  c.row(2) = 0.5 * state.row(2);
  c.bottomRows<3>() = high_coeff_map(T) * state;
  return c;
}

void check_finite(const Vec3& v, const std::string& field) {
  if (!v.allFinite()) fail("solve_min_jerk: " + field + " is not finite");
}

void check_endpoint(const Vec3& state_p, const Vec3& waypoint, const std::string& field) {
  const double gap = (state_p - waypoint).norm();
  if (gap > kEndpointTolerance) {
    fail("solve_min_jerk: " +
         field_value(field + " - waypoint distance", gap, "[m] must be <= 1e-9"));
  }
}

void validate(const MinJerkProblem& pr) {
  const size_t m = pr.waypoints.size();
  if (m < 2) fail("solve_min_jerk: " + field_value("waypoints.size()", m, "must be >= 2"));
  if (pr.durations.size() != m - 1) {
    fail("solve_min_jerk: " +
         field_value("durations.size()", pr.durations.size(),
                     "must equal waypoints.size() - 1 = " + std::to_string(m - 1)));
  }
  for (size_t i = 0; i < pr.durations.size(); ++i) {
    const double T = pr.durations[i];
    if (!(T > 0.0) || !std::isfinite(T)) {
      fail("solve_min_jerk: " +
           field_value("durations[" + std::to_string(i) + "]", T, "[s] must be finite and > 0"));
    }
  }
  for (size_t i = 0; i < m; ++i)
    check_finite(pr.waypoints[i], "waypoints[" + std::to_string(i) + "]");
  check_finite(pr.start.p, "start.p");
  check_finite(pr.start.v, "start.v");
  check_finite(pr.start.a, "start.a");
  check_finite(pr.end.p, "end.p");
  check_finite(pr.end.v, "end.v");
  check_finite(pr.end.a, "end.a");
  check_endpoint(pr.start.p, pr.waypoints.front(), "start.p");
  check_endpoint(pr.end.p, pr.waypoints.back(), "end.p");
}

// Global state vector: waypoint i holds (p, v, a) at indices 3i, 3i + 1, 3i + 2; one row per index,
// one column per axis. Known entries are filled; free ones (interior v and a) are solved for.
Eigen::MatrixX3d known_states(const MinJerkProblem& pr) {
  const int m = static_cast<int>(pr.waypoints.size());
  Eigen::MatrixX3d x = Eigen::MatrixX3d::Zero(3 * m, 3);
  for (int i = 0; i < m; ++i) x.row(3 * i) = pr.waypoints[i].transpose();
  x.row(1) = pr.start.v.transpose();
  x.row(2) = pr.start.a.transpose();
  x.row(3 * m - 2) = pr.end.v.transpose();
  x.row(3 * m - 1) = pr.end.a.transpose();
  return x;
}

// Index among the free unknowns of global index g, or -1 when g is known.
int free_index(int g, int m) {
  const int waypoint = g / 3, component = g % 3;
  if (component == 0 || waypoint == 0 || waypoint == m - 1) return -1;
  return 2 * (waypoint - 1) + (component - 1);
}

// Sets the free entries of x to the minimiser of the summed segment jerk costs. The reduced Hessian
// is block tridiagonal (2x2 blocks) and positive definite; sparse LDLT solves it in O(N).
void solve_free_states(const std::vector<double>& durations, Eigen::MatrixX3d& x) {
  const int m = static_cast<int>(durations.size()) + 1;
  const int n_free = 2 * (m - 2);
  if (n_free == 0) return;
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(n_free, 3);
  for (int seg = 0; seg < m - 1; ++seg) {
    const Mat6 h = segment_hessian(durations[seg]);
    for (int r = 0; r < 6; ++r) {
      const int fr = free_index(3 * seg + r, m);
      if (fr < 0) continue;
      for (int c = 0; c < 6; ++c) {
        const int fc = free_index(3 * seg + c, m);
        if (fc >= 0) {
          triplets.emplace_back(fr, fc, h(r, c));
        } else {
          rhs.row(fr) -= h(r, c) * x.row(3 * seg + c);
        }
      }
    }
  }
  Eigen::SparseMatrix<double> hff(n_free, n_free);
  hff.setFromTriplets(triplets.begin(), triplets.end());
  // Jacobi scaling: velocities and accelerations enter with T^-3 and T^-1 weights; equilibrating
  // the diagonal keeps LDLT accurate for short segments.
  const Eigen::VectorXd d = hff.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::SparseMatrix<double> scaled = d.asDiagonal() * hff * d.asDiagonal();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(scaled);
  if (ldlt.info() != Eigen::Success)
    fail("solve_min_jerk: reduced Hessian is not positive definite");
  const Eigen::MatrixX3d y = ldlt.solve(d.asDiagonal() * rhs);
  const Eigen::MatrixX3d free = d.asDiagonal() * y;
  for (int i = 1; i < m - 1; ++i) {
    x.row(3 * i + 1) = free.row(2 * (i - 1));
    x.row(3 * i + 2) = free.row(2 * (i - 1) + 1);
  }
}

// x, x', x'', x''' of one quintic at local time tau.
FlatState evaluate_quintic(const Coeffs& c, double tau) {
  FlatState s;
  const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau;
  s.p = (c.row(0) + c.row(1) * tau + c.row(2) * t2 + c.row(3) * t3 + c.row(4) * t4 + c.row(5) * t5)
            .transpose();
  s.v = (c.row(1) + 2.0 * c.row(2) * tau + 3.0 * c.row(3) * t2 + 4.0 * c.row(4) * t3 +
         5.0 * c.row(5) * t4)
            .transpose();
  s.a = (2.0 * c.row(2) + 6.0 * c.row(3) * tau + 12.0 * c.row(4) * t2 + 20.0 * c.row(5) * t3)
            .transpose();
  s.j = (6.0 * c.row(3) + 24.0 * c.row(4) * tau + 60.0 * c.row(5) * t2).transpose();
  return s;
}

// Time along the polyline of a trapezoidal speed profile: accelerate at a from v0 to vp over
// [0, s1], cruise at vp to s2, decelerate at a to v1 at L.
struct SpeedProfile {
  double a = 0, v0 = 0, v1 = 0, vp = 0, s1 = 0, s2 = 0, length = 0;

  double time_at(double s) const {
    const double t1 = (vp - v0) / a;
    if (s <= s1) return (std::sqrt(v0 * v0 + 2.0 * a * s) - v0) / a;
    const double t2 = t1 + (s2 - s1) / vp;
    if (s <= s2) return t1 + (s - s1) / vp;
    return t2 + (vp - std::sqrt(v1 * v1 + 2.0 * a * std::max(length - s, 0.0))) / a;
  }
};

SpeedProfile make_profile(double length, double v_cruise, double v_start, double v_end, double a) {
  SpeedProfile pr;
  pr.a = a;
  pr.length = length;
  pr.v0 = std::min(v_start, v_cruise);
  pr.v1 = std::min(v_end, v_cruise);
  // An end speed that cannot be reached within the length becomes the speed actually reached.
  const double v0_sq = pr.v0 * pr.v0;
  if (pr.v1 * pr.v1 > v0_sq + 2.0 * a * length) pr.v1 = std::sqrt(v0_sq + 2.0 * a * length);
  if (v0_sq > pr.v1 * pr.v1 + 2.0 * a * length) pr.v1 = std::sqrt(v0_sq - 2.0 * a * length);
  const double v1_sq = pr.v1 * pr.v1;
  pr.vp = std::min(v_cruise, std::sqrt((2.0 * a * length + v0_sq + v1_sq) / 2.0));
  pr.vp = std::max({pr.vp, pr.v0, pr.v1});
  pr.s1 = std::clamp((pr.vp * pr.vp - v0_sq) / (2.0 * a), 0.0, length);
  pr.s2 = std::clamp(length - (pr.vp * pr.vp - v1_sq) / (2.0 * a), pr.s1, length);
  return pr;
}

void check_positive(double value, const std::string& field, bool allow_zero) {
  const bool ok = std::isfinite(value) && (allow_zero ? value >= 0.0 : value > 0.0);
  if (!ok) {
    fail("allocate_durations: " +
         field_value(field, value,
                     allow_zero ? "must be finite and >= 0" : "must be finite and > 0"));
  }
}

}  // namespace

PiecewiseQuintic::PiecewiseQuintic(std::vector<double> durations, std::vector<Coeffs> coeffs)
    : durations_(std::move(durations)), coeffs_(std::move(coeffs)) {
  if (durations_.empty() || durations_.size() != coeffs_.size()) {
    fail("PiecewiseQuintic: " +
         field_value("durations.size()", durations_.size(),
                     "must be > 0 and equal coeffs.size() = " + std::to_string(coeffs_.size())));
  }
  for (size_t i = 0; i < durations_.size(); ++i) {
    if (!(durations_[i] > 0.0) || !std::isfinite(durations_[i])) {
      fail("PiecewiseQuintic: " + field_value("durations[" + std::to_string(i) + "]", durations_[i],
                                              "[s] must be finite and > 0"));
    }
    total_ += durations_[i];
  }
}

FlatState PiecewiseQuintic::sample(double t) const {
  if (t > total_) {  // Hold the end position at rest after the end (Trajectory contract).
    FlatState s;
    s.p = evaluate_quintic(coeffs_.back(), durations_.back()).p;
    return s;
  }
  double tau = std::max(t, 0.0);
  size_t seg = 0;
  while (seg + 1 < durations_.size() && tau > durations_[seg]) {
    tau -= durations_[seg];
    ++seg;
  }
  return evaluate_quintic(coeffs_[seg], std::min(tau, durations_[seg]));
}

double PiecewiseQuintic::jerk_cost() const {
  double cost = 0.0;
  for (size_t i = 0; i < coeffs_.size(); ++i) {
    const Eigen::Matrix3d q = jerk_gram(durations_[i]);
    const Eigen::Matrix3d high = coeffs_[i].bottomRows<3>();  // rows c3..c5, columns axes
    cost += (high.transpose() * q * high).trace();
  }
  return cost;
}

PiecewiseQuintic solve_min_jerk(const MinJerkProblem& problem) {
  validate(problem);
  Eigen::MatrixX3d x = known_states(problem);
  solve_free_states(problem.durations, x);
  std::vector<Coeffs> coeffs(problem.durations.size());
  for (size_t seg = 0; seg < coeffs.size(); ++seg) {
    coeffs[seg] = segment_coeffs(problem.durations[seg], x.middleRows<6>(3 * seg));
  }
  return PiecewiseQuintic(problem.durations, std::move(coeffs));
}

std::vector<double> allocate_durations(const std::vector<Vec3>& waypoints, double v_cruise,
                                       double start_speed, double end_speed, double a_max) {
  if (waypoints.size() < 2) {
    fail("allocate_durations: " +
         field_value("waypoints.size()", waypoints.size(), "must be >= 2"));
  }
  for (size_t i = 0; i < waypoints.size(); ++i) {
    if (!waypoints[i].allFinite()) {
      fail("allocate_durations: waypoints[" + std::to_string(i) + "] is not finite");
    }
  }
  check_positive(v_cruise, "v_cruise", false);
  check_positive(a_max, "a_max", false);
  check_positive(start_speed, "start_speed", true);
  check_positive(end_speed, "end_speed", true);

  std::vector<double> arc(waypoints.size(), 0.0);  // distance along the polyline [m]
  for (size_t i = 1; i < waypoints.size(); ++i) {
    arc[i] = arc[i - 1] + (waypoints[i] - waypoints[i - 1]).norm();
  }
  std::vector<double> durations(waypoints.size() - 1, kMinSegmentDuration);
  if (arc.back() <= 0.0) return durations;
  const SpeedProfile profile = make_profile(arc.back(), v_cruise, start_speed, end_speed, a_max);
  for (size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const double dt = profile.time_at(arc[i + 1]) - profile.time_at(arc[i]);
    durations[i] = std::max(dt, kMinSegmentDuration);
  }
  return durations;
}

}  // namespace tunnelfly
