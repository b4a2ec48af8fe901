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

}  // namespace tunnelfly::estimation
