#include "vehicle/estimation/vio_factors.h"

#include <ceres/autodiff_cost_function.h>
#include <ceres/manifold.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <memory>

namespace tunnelfly::estimation {
namespace {

template <typename T>
using V3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Q = Eigen::Quaternion<T>;

// The manifold's tangent of y [-] x (left, half-angle; first order, as its Plus).
template <typename T>
V3<T> quat_minus(const Q<T>& y, const Q<T>& x) {
  const Q<T> d = y * x.conjugate();
  return d.w() < T(0) ? V3<T>(-d.vec()) : V3<T>(d.vec());
}

struct PriorFunctor {
  FramePrior prior;
  template <typename T>
  bool operator()(const T* p, const T* q, const T* vb, T* residual) const {
    const FrameParams& x = prior.linearised_at;
    Eigen::Matrix<T, 15, 1> dx;
    for (int k = 0; k < 3; ++k) dx(k) = p[k] - T(x.p[k]);
    const Q<T> q_lin(T(x.q[3]), T(x.q[0]), T(x.q[1]), T(x.q[2]));
    dx.template segment<3>(3) = quat_minus(Q<T>(Eigen::Map<const Q<T>>(q)), q_lin);
    for (int k = 0; k < 9; ++k) dx(6 + k) = vb[k] - T(x.vb[k]);
    Eigen::Map<Eigen::Matrix<T, 15, 1>> r(residual);
    r = prior.S.cast<T>() * dx + prior.e.cast<T>();
    return true;
  }
};

// Tangent Jacobian of a block: ambient Jacobian (row-major, rows x ambient) times PlusJacobian.
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

Eigen::MatrixXd tangent_jacobian(const RowMat& ambient, const double* x, int block_size) {
  if (block_size != 4) return ambient;
  ceres::EigenQuaternionManifold manifold;
  Eigen::Matrix<double, 4, 3, Eigen::RowMajor> plus;
  manifold.PlusJacobian(x, plus.data());
  return ambient * plus;
}

// Adds one cost function's whitened J^T J and J^T r over the listed blocks to (H, b); offsets are
// the blocks' first tangent column.
void accumulate(const ceres::CostFunction& f, const std::vector<const double*>& blocks,
                const std::vector<int>& offsets, Eigen::MatrixXd& H, Eigen::VectorXd& b) {
  const int m = f.num_residuals();
  const std::vector<int32_t>& sizes = f.parameter_block_sizes();
  std::vector<RowMat> ambient;
  std::vector<double*> jac_ptrs;
  for (int32_t s : sizes) ambient.emplace_back(m, s);
  for (RowMat& a : ambient) jac_ptrs.push_back(a.data());
  Eigen::VectorXd r(m);
  f.Evaluate(blocks.data(), r.data(), jac_ptrs.data());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, H.cols());
  for (size_t k = 0; k < blocks.size(); ++k) {
    const Eigen::MatrixXd t = tangent_jacobian(ambient[k], blocks[k], sizes[k]);
    J.middleCols(offsets[k], t.cols()) = t;
  }
  H += J.transpose() * J;
  b += J.transpose() * r;
}

}  // namespace

FrameParams FrameParams::from(const NavState& x, const Vec3& ba, const Vec3& bg) {
  FrameParams f;
  for (int k = 0; k < 3; ++k) {
    f.p[k] = x.p_world_body[k];
    f.vb[k] = x.v_world[k];
    f.vb[3 + k] = ba[k];
    f.vb[6 + k] = bg[k];
  }
  const Quat q = x.q_world_body.normalized();
  f.q = {q.x(), q.y(), q.z(), q.w()};
  return f;
}

NavState FrameParams::nav(double t_s) const {
  NavState x;
  x.t_s = t_s;
  x.p_world_body = Vec3(p[0], p[1], p[2]);
  x.v_world = Vec3(vb[0], vb[1], vb[2]);
  x.q_world_body = Quat(q[3], q[0], q[1], q[2]).normalized();
  return x;
}

FramePrior independent_prior(const FrameParams& x, const Vec15& sigmas) {
  FramePrior prior;
  prior.linearised_at = x;
  prior.S = sigmas.cwiseInverse().asDiagonal();
  return prior;
}

ceres::CostFunction* make_prior_factor(const FramePrior& prior) {
  return new ceres::AutoDiffCostFunction<PriorFunctor, 15, 3, 4, 9>(new PriorFunctor{prior});
}

FramePrior marginalize_first(const FramePrior& prior_0, const ImuPreintegration& imu_01,
                             const FrameParams& x0, const FrameParams& x1) {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(30, 30);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(30);
  const std::unique_ptr<ceres::CostFunction> prior(make_prior_factor(prior_0));
  accumulate(*prior, {x0.p.data(), x0.q.data(), x0.vb.data()}, {0, 3, 6}, H, b);
  const std::unique_ptr<ceres::CostFunction> imu(make_imu_factor(imu_01));
  accumulate(*imu, {x0.p.data(), x0.q.data(), x0.vb.data(), x1.p.data(), x1.q.data(), x1.vb.data()},
             {0, 3, 6, 15, 18, 21}, H, b);
  // Schur complement onto frame 1; frame 0's block is inverted through its eigenvalues (it is
  // symmetric positive definite up to round-off).
  const Mat15 Hmm = 0.5 * (H.topLeftCorner<15, 15>() + H.topLeftCorner<15, 15>().transpose());
  const Eigen::SelfAdjointEigenSolver<Mat15> eig_m(Hmm);
  const Vec15 inv_m =
      (eig_m.eigenvalues().array() > 1e-8).select(eig_m.eigenvalues().cwiseInverse(), 0.0);
  const Mat15 Hmm_inv =
      eig_m.eigenvectors() * inv_m.asDiagonal() * eig_m.eigenvectors().transpose();
  const Mat15 Hrm = H.bottomLeftCorner<15, 15>();
  Mat15 Hp = H.bottomRightCorner<15, 15>() - Hrm * Hmm_inv * Hrm.transpose();
  Hp = 0.5 * (Hp + Hp.transpose());
  const Vec15 bp = b.tail<15>() - Hrm * Hmm_inv * b.head<15>();
  // H = S^T S with S = sqrt(L) V^T; the constant e = S^-T b makes |S dx + e|^2 match to second
  // order (VINS-Mono's MarginalizationFactor).
  const Eigen::SelfAdjointEigenSolver<Mat15> eig(Hp);
  const Vec15 lambda = (eig.eigenvalues().array() > 1e-8).select(eig.eigenvalues(), 0.0);
  const Vec15 sqrt_l = lambda.cwiseSqrt();
  const Vec15 inv_sqrt_l = (lambda.array() > 0.0).select(sqrt_l.cwiseInverse(), 0.0);
  FramePrior out;
  out.linearised_at = x1;
  out.S = sqrt_l.asDiagonal() * eig.eigenvectors().transpose();
  out.e = inv_sqrt_l.asDiagonal() * eig.eigenvectors().transpose() * bp;
  return out;
}

}  // namespace tunnelfly::estimation
