// The sliding window's two per-measurement factors with analytic Jacobians (VINS-Mono's IMUFactor
// and ProjectionFactor do likewise): they are evaluated hundreds of times per frame, and automatic
// differentiation of the 32-parameter IMU factor cost more than the rest of the solve's
// evaluation. Each Jacobian is derived in the manifold's tangent (left, half-angle rotation:
// q <- (1, dtheta) * q, so R <- (I + 2 [dtheta]x) R to first order) and handed to Ceres in the
// ambient quaternion coordinates as J_tangent * P^T, P = the manifold's PlusJacobian; P^T P = I at
// a unit quaternion, so Ceres' product J_ambient * P gives back J_tangent exactly.
// tests/unit/estimation/vio_factors_test.cpp checks every block against central differences.
#include <ceres/manifold.h>
#include <ceres/sized_cost_function.h>

#include <cmath>

#include "vehicle/estimation/vio_factors.h"

namespace tunnelfly::estimation {
namespace {

using Mat34 = Eigen::Matrix<double, 3, 4>;
using Mat4 = Eigen::Matrix4d;
template <int Rows, int Cols>
using RowMajor = Eigen::Matrix<double, Rows, Cols, Eigen::RowMajor>;

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// a * b = left(a) b = right(b) a, on (w, x, y, z) vectors.
Mat4 left(const Quat& a) {
  Mat4 m;
  m << a.w(), -a.x(), -a.y(), -a.z(), a.x(), a.w(), -a.z(), a.y(), a.y(), a.z(), a.w(), -a.x(),
      a.z(), -a.y(), a.x(), a.w();
  return m;
}
Mat4 right(const Quat& b) {
  Mat4 m;
  m << b.w(), -b.x(), -b.y(), -b.z(), b.x(), b.w(), b.z(), -b.y(), b.y(), -b.z(), b.w(), b.x(),
      b.z(), b.y(), -b.x(), b.w();
  return m;
}

// P^T of ceres::EigenQuaternionManifold at q (x y z w storage): maps a tangent Jacobian to the
// ambient one Ceres expects.
Mat34 plus_jacobian_transpose(const double* q) {
  static const ceres::EigenQuaternionManifold manifold;
  RowMajor<4, 3> P;
  manifold.PlusJacobian(q, P.data());
  return P.transpose();
}

// Writes J (rows x cols) to a row-major Ceres Jacobian block, if Ceres asked for it.
template <int Rows, int Cols>
void write_block(double** jacobians, int index, const Eigen::Matrix<double, Rows, Cols>& J) {
  if (jacobians == nullptr || jacobians[index] == nullptr) return;
  Eigen::Map<RowMajor<Rows, Cols>> out(jacobians[index]);
  out = J;
}

// The same for a quaternion block: J is the tangent Jacobian (rows x 3) at quaternion q.
template <int Rows>
void write_rotation_block(double** jacobians, int index, const Eigen::Matrix<double, Rows, 3>& J,
                          const double* q) {
  if (jacobians == nullptr || jacobians[index] == nullptr) return;
  Eigen::Map<RowMajor<Rows, 4>> out(jacobians[index]);
  out = J * plus_jacobian_transpose(q);
}

// Always three residuals, the third zero without a depth: every row block that holds a landmark
// then has the same shape (3 rows, 3-dof landmark, 3-dof position and rotation), so Ceres' Schur
// eliminator runs its fixed-size <3, 3, 3> specialisation instead of the dynamic one.
class FeatureCost final : public ceres::SizedCostFunction<3, 3, 4, 3> {
 public:
  FeatureCost(const FeatureObservation& obs, const CameraExtrinsics& ext, double sigma_norm,
              double sigma_depth)
      : obs_(obs),
        R_cam_body_(ext.R_body_cam.transpose()),
        p_body_cam_(ext.p_body_cam),
        inv_sigma_norm_(1.0 / sigma_norm),
        inv_sigma_depth_(obs.depth_m > 0.0 ? 1.0 / sigma_depth : 0.0) {}

  bool Evaluate(const double* const* x, double* residual, double** jacobians) const override {
    const Eigen::Map<const Vec3> p_world_body(x[0]), p_world_landmark(x[2]);
    const Mat3 R_body_world = Eigen::Map<const Quat>(x[1]).toRotationMatrix().transpose();
    const Vec3 w = p_world_landmark - p_world_body;
    const Vec3 p_cam = R_cam_body_ * (R_body_world * w - p_body_cam_);
    const double iz = 1.0 / p_cam.z();
    residual[0] = (p_cam.x() * iz - obs_.x_norm) * inv_sigma_norm_;
    residual[1] = (p_cam.y() * iz - obs_.y_norm) * inv_sigma_norm_;
    residual[2] = obs_.depth_m > 0.0 ? (p_cam.z() - obs_.depth_m) * inv_sigma_depth_ : 0.0;
    if (jacobians == nullptr) return true;
    Mat3 projection;  // d residual / d p_cam
    projection << iz * inv_sigma_norm_, 0.0, -p_cam.x() * iz * iz * inv_sigma_norm_, 0.0,
        iz * inv_sigma_norm_, -p_cam.y() * iz * iz * inv_sigma_norm_, 0.0, 0.0, inv_sigma_depth_;
    const Mat3 d_landmark = projection * R_cam_body_ * R_body_world;
    write_block<3, 3>(jacobians, 0, -d_landmark);
    write_rotation_block<3>(jacobians, 1, 2.0 * d_landmark * skew(w), x[1]);
    write_block<3, 3>(jacobians, 2, d_landmark);
    return true;
  }

 private:
  FeatureObservation obs_;
  Mat3 R_cam_body_;
  Vec3 p_body_cam_;
  double inv_sigma_norm_, inv_sigma_depth_;
};

// Added to every variance of a preintegration before it is inverted; far below any real variance
// of a 400 Hz IMU over a frame interval (>= 1e-9 in m^2, rad^2, (m/s)^2).
constexpr double kCovarianceFloor = 1e-14;

// VINS-Mono's IMU factor on (p_i, q_i, [v_i ba_i bg_i], p_j, q_j, [v_j ba_j bg_j]).
class ImuCost final : public ceres::SizedCostFunction<15, 3, 4, 9, 3, 4, 9> {
 public:
  explicit ImuCost(const ImuPreintegration& m)
      : T_s_(m.duration_s()),
        dp_(m.delta_p()),
        dv_(m.delta_v()),
        dq_(m.delta_q()),
        ba0_(m.accel_bias()),
        bg0_(m.gyro_bias()),
        dp_dba_(m.dp_dba()),
        dp_dbg_(m.dp_dbg()),
        dv_dba_(m.dv_dba()),
        dv_dbg_(m.dv_dbg()),
        dq_dbg_(m.dq_dbg()) {
    // The information's Cholesky factor, transposed: r^T Sigma^-1 r = |L^T r|^2.
    // A floor on the variances: an interval of one IMU step has a rank-12 covariance (12 noise
    // inputs, 15 states), which no inverse survives (the IMU falling silent makes such steps).
    const Mat15 info = (m.covariance() + kCovarianceFloor * Mat15::Identity()).inverse();
    sqrt_info_ = Eigen::LLT<Mat15>(0.5 * (info + info.transpose())).matrixL().transpose();
    // Rows 0..8 (position, rotation, velocity) whiten the deltas: a widened preintegration's
    // deltas weigh 1/sqrt(widening) as much.
    sqrt_info_.topRows<9>() /= std::sqrt(m.widening());
  }

  bool Evaluate(const double* const* x, double* residual, double** jacobians) const override;

 private:
  double T_s_;
  Vec3 dp_, dv_;
  Quat dq_;
  Vec3 ba0_, bg0_;
  Mat3 dp_dba_, dp_dbg_, dv_dba_, dv_dbg_, dq_dbg_;
  Mat15 sqrt_info_;
};

bool ImuCost::Evaluate(const double* const* x, double* residual, double** jacobians) const {
  const Eigen::Map<const Vec3> p_i(x[0]), v_i(x[2]), p_j(x[3]), v_j(x[5]);
  const Eigen::Map<const Quat> q_i(x[1]), q_j(x[4]);
  const Eigen::Map<const Vec3> ba_i(x[2] + 3), bg_i(x[2] + 6), ba_j(x[5] + 3), bg_j(x[5] + 6);
  const Vec3 dba = ba_i - ba0_, dbg = bg_i - bg0_;
  const Vec3 half = 0.5 * (dq_dbg_ * dbg);
  // First-order bias correction of the rotation, unnormalised as VINS-Mono's (its Jacobian in
  // the gyro bias below is exact for this form).
  const Quat dq_c = dq_ * Quat(1.0, half.x(), half.y(), half.z());
  const Vec3 g = gravity_world();
  const Mat3 R_i_t = q_i.toRotationMatrix().transpose();
  const Vec3 a = p_j - p_i - v_i * T_s_ - 0.5 * g * T_s_ * T_s_;
  const Vec3 b = v_j - v_i - g * T_s_;
  const Quat q_ij = q_i.conjugate() * q_j;
  Vec15 r;
  r.segment<3>(0) = R_i_t * a - (dp_ + dp_dba_ * dba + dp_dbg_ * dbg);
  r.segment<3>(3) = 2.0 * (dq_c.conjugate() * q_ij).vec();
  r.segment<3>(6) = R_i_t * b - (dv_ + dv_dba_ * dba + dv_dbg_ * dbg);
  r.segment<3>(9) = ba_j - ba_i;
  r.segment<3>(12) = bg_j - bg_i;
  Eigen::Map<Vec15> whitened(residual);
  whitened = sqrt_info_ * r;
  if (jacobians == nullptr) return true;

  using Mat15x3 = Eigen::Matrix<double, 15, 3>;
  using Mat15x9 = Eigen::Matrix<double, 15, 9>;
  const Mat4 rot_j = left(dq_c.conjugate() * q_i.conjugate()) * right(q_j);
  Mat15x3 J_p_i = Mat15x3::Zero(), J_q_i = Mat15x3::Zero();
  Mat15x3 J_p_j = Mat15x3::Zero(), J_q_j = Mat15x3::Zero();
  Mat15x9 J_vb_i = Mat15x9::Zero(), J_vb_j = Mat15x9::Zero();
  J_p_i.block<3, 3>(0, 0) = -R_i_t;
  J_p_j.block<3, 3>(0, 0) = R_i_t;
  J_q_i.block<3, 3>(0, 0) = 2.0 * R_i_t * skew(a);
  J_q_i.block<3, 3>(3, 0) = -2.0 * rot_j.block<3, 3>(1, 1);  // q_i^* picks up (1, -dtheta)
  J_q_i.block<3, 3>(6, 0) = 2.0 * R_i_t * skew(b);
  J_q_j.block<3, 3>(3, 0) = 2.0 * rot_j.block<3, 3>(1, 1);
  J_vb_i.block<3, 3>(0, 0) = -R_i_t * T_s_;
  J_vb_i.block<3, 3>(0, 3) = -dp_dba_;
  J_vb_i.block<3, 3>(0, 6) = -dp_dbg_;
  // r_q = 2 vec((1, -half) * C), C = dq^* q_i^* q_j, linear in half = dq_dbg dbg / 2.
  J_vb_i.block<3, 3>(3, 6) = -right(dq_.conjugate() * q_ij).block<3, 3>(1, 1) * dq_dbg_;
  J_vb_i.block<3, 3>(6, 0) = -R_i_t;
  J_vb_i.block<3, 3>(6, 3) = -dv_dba_;
  J_vb_i.block<3, 3>(6, 6) = -dv_dbg_;
  J_vb_i.block<6, 6>(9, 3) = -Eigen::Matrix<double, 6, 6>::Identity();
  J_vb_j.block<3, 3>(6, 0) = R_i_t;
  J_vb_j.block<6, 6>(9, 3) = Eigen::Matrix<double, 6, 6>::Identity();
  write_block<15, 3>(jacobians, 0, sqrt_info_ * J_p_i);
  write_rotation_block<15>(jacobians, 1, sqrt_info_ * J_q_i, x[1]);
  write_block<15, 9>(jacobians, 2, sqrt_info_ * J_vb_i);
  write_block<15, 3>(jacobians, 3, sqrt_info_ * J_p_j);
  write_rotation_block<15>(jacobians, 4, sqrt_info_ * J_q_j, x[4]);
  write_block<15, 9>(jacobians, 5, sqrt_info_ * J_vb_j);
  return true;
}

}  // namespace

ceres::CostFunction* make_imu_factor(const ImuPreintegration& m) { return new ImuCost(m); }

ceres::CostFunction* make_feature_factor(const FeatureObservation& obs, const CameraExtrinsics& ext,
                                         double sigma_norm, double sigma_depth_m) {
  return new FeatureCost(obs, ext, sigma_norm, sigma_depth_m);
}

Eigen::Vector3d feature_residual(const FeatureObservation& obs, const CameraExtrinsics& ext,
                                 double sigma_norm, double sigma_depth_m, const FrameParams& x,
                                 const Vec3& landmark) {
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  const double* blocks[3] = {x.p.data(), x.q.data(), landmark.data()};
  FeatureCost(obs, ext, sigma_norm, sigma_depth_m).Evaluate(blocks, r.data(), nullptr);
  return r;
}

double imu_chi2(const ImuPreintegration& m, const FrameParams& i, const FrameParams& j) {
  const double* blocks[6] = {i.p.data(), i.q.data(), i.vb.data(),
                             j.p.data(), j.q.data(), j.vb.data()};
  Vec15 r = Vec15::Zero();
  ImuCost(m).Evaluate(blocks, r.data(), nullptr);
  return r.squaredNorm();
}

}  // namespace tunnelfly::estimation
