#pragma once
// The normal equations J^T J dx = -J^T r of a least-squares problem whose residuals each touch a
// few consecutive variables, stored as a symmetric band and solved by banded Cholesky. The
// B-spline problem's residuals reach at most degree + 1 consecutive control points (3 variables
// each), so with N control points a solve costs O(N * band^2): ~15k flops for 40 points, where a
// general sparse solver spends most of its time on symbolic analysis of the same pattern.
#include <vector>

namespace tunnelfly::planning {

class BandedNormalEquations {
 public:
  // n variables; entries (i, j) with |i - j| <= half_bandwidth may be non-zero.
  BandedNormalEquations(int n, int half_bandwidth);

  void set_zero();
  int size() const { return n_; }
  int half_bandwidth() const { return kd_; }
  // H(i, j) += value for i >= j within the band (the symmetric half is implied).
  void add(int i, int j, double value) { band_[index(i, j)] += value; }
  double diagonal(int i) const { return band_[index(i, i)]; }
  void add_diagonal(int i, double value) { band_[index(i, i)] += value; }
  // x^T H x for the stored symmetric matrix.
  double quadratic_form(const std::vector<double>& x) const;

  // Solves H x = b in place of a copy of H (H itself is kept); false if H is not positive
  // definite (a pivot <= 0), in which case x is left unspecified.
  bool solve(const std::vector<double>& b, std::vector<double>* x) const;

 private:
  int index(int i, int j) const { return j * (kd_ + 1) + (i - j); }
  int n_, kd_;
  std::vector<double> band_;            // column-major lower band: (i, j) at j*(kd+1) + i-j
  mutable std::vector<double> factor_;  // scratch for the Cholesky factor
};

}  // namespace tunnelfly::planning
