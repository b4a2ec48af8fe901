#pragma once
// Least-squares plane through 3-D points by SVD of the centred points.
#include <vector>

#include "common/math/types.h"

namespace tunnelfly {

struct PlaneFit {
  bool ok = false;                 // false for < 3 points or a degenerate (collinear) set
  Vec3 centroid = Vec3::Zero();    // [m]
  Vec3 normal = Vec3::UnitZ();     // unit; direction of the smallest singular value
  double rms_residual = 0.0;       // [m] RMS point-to-plane distance
  Vec3 singular_values = Vec3::Zero();  // descending
  // Ratio of the smallest in-plane singular value to the largest (1 = well spread, 0 = collinear).
  double conditioning = 0.0;
};

PlaneFit fit_plane(const std::vector<Vec3>& points);

}  // namespace tunnelfly
