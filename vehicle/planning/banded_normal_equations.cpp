#include "vehicle/planning/banded_normal_equations.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tunnelfly::planning {

BandedNormalEquations::BandedNormalEquations(int n, int half_bandwidth)
    : n_(n), kd_(half_bandwidth) {
  if (n < 1 || half_bandwidth < 0) {
    throw std::invalid_argument(
        "BandedNormalEquations: n = " + std::to_string(n) +
        " must be >= 1 and half_bandwidth = " + std::to_string(half_bandwidth) + " >= 0");
  }
  band_.assign(static_cast<size_t>(n) * (kd_ + 1), 0.0);
}

void BandedNormalEquations::set_zero() { std::fill(band_.begin(), band_.end(), 0.0); }

double BandedNormalEquations::quadratic_form(const std::vector<double>& x) const {
  double sum = 0.0;
  for (int j = 0; j < n_; ++j) {
    sum += band_[index(j, j)] * x[j] * x[j];
    const int last = std::min(n_ - 1, j + kd_);
    for (int i = j + 1; i <= last; ++i) sum += 2.0 * band_[index(i, j)] * x[i] * x[j];
  }
  return sum;
}

bool BandedNormalEquations::solve(const std::vector<double>& b, std::vector<double>* x) const {
  factor_ = band_;
  auto L = [&](int i, int j) -> double& { return factor_[index(i, j)]; };
  // Cholesky H = L L^T, column by column; L(i, k) is zero for i - k > kd.
  for (int j = 0; j < n_; ++j) {
    const int first = std::max(0, j - kd_);
    double pivot = L(j, j);
    for (int k = first; k < j; ++k) pivot -= L(j, k) * L(j, k);
    if (!(pivot > 0.0)) return false;
    const double l_jj = std::sqrt(pivot);
    L(j, j) = l_jj;
    const int last = std::min(n_ - 1, j + kd_);
    for (int i = j + 1; i <= last; ++i) {
      double value = L(i, j);
      for (int k = std::max(first, i - kd_); k < j; ++k) value -= L(i, k) * L(j, k);
      L(i, j) = value / l_jj;
    }
  }
  std::vector<double>& y = *x;
  y = b;
  for (int i = 0; i < n_; ++i) {  // L y = b
    for (int k = std::max(0, i - kd_); k < i; ++k) y[i] -= L(i, k) * y[k];
    y[i] /= L(i, i);
  }
  for (int i = n_ - 1; i >= 0; --i) {  // L^T x = y
    const int last = std::min(n_ - 1, i + kd_);
    for (int k = i + 1; k <= last; ++k) y[i] -= L(k, i) * y[k];
    y[i] /= L(i, i);
  }
  return true;
}

}  // namespace tunnelfly::planning
