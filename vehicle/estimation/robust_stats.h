#pragma once
// Robust location of repeated 3-D measurements: per-axis median and MAD, samples beyond k robust
// sigmas on any axis dropped, mean of the rest.
#include <vector>

#include "common/math/types.h"

namespace tunnelfly::estimation {

struct RobustPoint {
  Vec3 mean = Vec3::Zero();    // mean of the inliers [m]
  Vec3 median = Vec3::Zero();  // per-axis median of all samples [m]
  Vec3 sigma = Vec3::Zero();   // per-axis robust sigma, 1.4826 * MAD [m]
  double spread_m = 0.0;       // |sigma|: robust 3-D spread [m]
  int inliers = 0;
  std::vector<bool> is_inlier;  // per sample
};

// A sample is an outlier if on any axis |x - median| > max(k * sigma, floor_m). The floor keeps
// the gate from collapsing to zero when good samples agree to far below the sensor noise.
// Empty input gives inliers = 0.
RobustPoint robust_mean(const std::vector<Vec3>& samples, double k, double floor_m);

double median(std::vector<double> values);  // 0 for an empty set

// How many independent samples a time-ordered series is worth. Successive marker positions share
// the pose estimate's slowly varying error, so 60 frames over 2 s may hold only a few independent
// looks. AR(1) model: n_eff = n (1 - rho) / (1 + rho), rho the lag-1 autocorrelation pooled over
// the axes, corrected for its small-sample bias (E[rho_hat] ~ rho - (1 + 4 rho) / n,
// Kendall/Marriott- Pope) so a short series is not taken for a white one; rho is clamped to [0,
// 0.99]. In [1, n].
double effective_sample_count(const std::vector<Vec3>& series);

}  // namespace tunnelfly::estimation
