#pragma once
// The measurements of the visual-inertial odometry's sliding window as Ceres cost functions, and
// the marginalisation of its oldest frame into a prior. Ceres stays in the .cpp: this header only
// names ceres::CostFunction, which the caller hands to a ceres::Problem (it takes ownership).
//
// A frame's parameter blocks: p_world_body [3], q_world_body [4, Eigen's x y z w order, on
// ceres::EigenQuaternionManifold], and [v_world, accel bias, gyro bias] [9]. Its 15 tangent
// coordinates, the order of every prior: dp, dtheta (the manifold's left, half-angle tangent),
// dv, dba, dbg.
#include <array>

#include "common/math/types.h"
#include "common/types/estimator.h"
#include "vehicle/estimation/imu_preintegration.h"

namespace ceres {
class CostFunction;
}

namespace tunnelfly::estimation {

using Vec15 = Eigen::Matrix<double, 15, 1>;

// One frame's state as Ceres' parameter blocks.
struct FrameParams {
  std::array<double, 3> p{};
  std::array<double, 4> q{0.0, 0.0, 0.0, 1.0};
  std::array<double, 9> vb{};

  static FrameParams from(const NavState& x, const Vec3& accel_bias, const Vec3& gyro_bias);
  NavState nav(double t_s) const;
  Vec3 accel_bias() const { return Vec3(vb[3], vb[4], vb[5]); }
  Vec3 gyro_bias() const { return Vec3(vb[6], vb[7], vb[8]); }
};

// A Gaussian prior on one frame, linearised: cost || S (x [-] x_lin) + e ||^2.
struct FramePrior {
  FrameParams linearised_at;
  Mat15 S = Mat15::Zero();
  Vec15 e = Vec15::Zero();
};

// A prior with independent 1-sigma values in the tangent coordinates above (the start of the
// window: the static initialisation's state and its uncertainty).
FramePrior independent_prior(const FrameParams& x, const Vec15& sigmas);

// Blocks (p, q, vb) of the frame the prior is on; 15 residuals.
ceres::CostFunction* make_prior_factor(const FramePrior& prior);
// Blocks (p_i, q_i, vb_i, p_j, q_j, vb_j); 15 residuals whitened by the preintegration's
// covariance (VINS-Mono's IMU factor). The preintegration is copied.
ceres::CostFunction* make_imu_factor(const ImuPreintegration& preintegration);
// Blocks (p, q, landmark p_world [3]); 3 residuals: image x, y and depth, whitened (the depth
// residual is 0 when the observation has no depth).
ceres::CostFunction* make_feature_factor(const FeatureObservation& observation,
                                         const CameraExtrinsics& extrinsics, double sigma_norm,
                                         double sigma_depth_m);
// The feature factor's whitened residual at given states (for outlier rejection).
Eigen::Vector3d feature_residual(const FeatureObservation& observation,
                                 const CameraExtrinsics& extrinsics, double sigma_norm,
                                 double sigma_depth_m, const FrameParams& frame,
                                 const Vec3& p_world_landmark);

// The IMU factor's whitened squared residual at given states: ~15 when the frames agree with the
// IMU as its noise model says, far more when the visual solution contradicts it.
double imu_chi2(const ImuPreintegration& preintegration, const FrameParams& i,
                const FrameParams& j);

// Marginalises frame 0 out of { prior on frame 0, IMU factor 0 -> 1 } (Schur complement at the
// current estimates): the prior on frame 1 that keeps what they said about it.
FramePrior marginalize_first(const FramePrior& prior_0, const ImuPreintegration& imu_01,
                             const FrameParams& x0, const FrameParams& x1);

}  // namespace tunnelfly::estimation
