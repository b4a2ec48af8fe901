#include "common/math/plane_fit.h"

#include <Eigen/SVD>
#include <cmath>

namespace tunnelfly {
namespace {

// Below this in-plane spread ratio the set is treated as collinear: the normal is then any vector
// perpendicular to the line, so it carries no information.
constexpr double kMinConditioning = 1e-6;

}  // namespace

PlaneFit fit_plane(const std::vector<Vec3>& points) {
  PlaneFit fit;
  const int n = static_cast<int>(points.size());
  if (n == 0) return fit;
  Eigen::MatrixX3d centred(n, 3);
  for (int i = 0; i < n; ++i) centred.row(i) = points[i].transpose();
  if (!centred.allFinite()) return fit;
  fit.centroid = centred.colwise().mean().transpose();
  if (n < 3) return fit;
  centred.rowwise() -= fit.centroid.transpose();

  const Eigen::JacobiSVD<Eigen::MatrixX3d> svd(centred, Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();  // descending, n >= 3 so all three exist
  fit.singular_values = s;
  fit.normal = svd.matrixV().col(2).normalized();
  fit.rms_residual = s(2) / std::sqrt(static_cast<double>(n));
  fit.conditioning = s(0) > 0.0 ? s(1) / s(0) : 0.0;
  fit.ok = fit.conditioning >= kMinConditioning;
  return fit;
}

}  // namespace tunnelfly
