// GIVEN the sliding window's Ceres cost functions (IMU preintegration factor, linearised frame
// prior, feature reprojection + depth factor) and marginalize_first, evaluated through
// ceres::CostFunction::Evaluate at states built in closed form WHEN the states agree with the
// measurement, or are moved by a known amount THEN the whitened residuals are zero, or the move
// divided by its sigma; and the marginal prior on frame 1 equals the Schur complement of the
// joint information this test assembles itself (its own tangent Plus, the one vio_factors.h
// documents: dp, left half-angle dtheta, dv, dba, dbg).
#include <gtest/gtest.h>

#include <ceres/cost_function.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "vehicle/estimation/imu_preintegration.h"
#include "vehicle/estimation/vio_config.h"
#include "vehicle/estimation/vio_factors.h"

namespace tunnelfly::estimation {
namespace {

constexpr double kRateHz = 400.0;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

Quat quat_of(const FrameParams& x) { return Quat(x.q[3], x.q[0], x.q[1], x.q[2]); }

void set_quat(FrameParams& x, const Quat& q) { x.q = {q.x(), q.y(), q.z(), q.w()}; }

// The manifold's exponential: half-angle, (cos|d|, sin|d| d/|d|) (ceres::EigenQuaternionManifold).
Quat half_angle_exp(const Vec3& d) {
  const double a = d.norm();
  if (a < 1e-300) return Quat::Identity();
  const Vec3 v = std::sin(a) / a * d;
  return Quat(std::cos(a), v.x(), v.y(), v.z());
}

// x [+] d in the tangent order of vio_factors.h, the rotation applied on the left.
FrameParams plus(const FrameParams& x, const Vec15& d) {
  FrameParams y = x;
  for (int k = 0; k < 3; ++k) y.p[k] += d(k);
  set_quat(y, half_angle_exp(d.segment<3>(3)) * quat_of(x));
  for (int k = 0; k < 9; ++k) y.vb[k] += d(6 + k);
  return y;
}

// d(q [+] dtheta)/d(dtheta) at 0, in the ambient x y z w order, by central differences of plus().
Eigen::Matrix<double, 4, 3> plus_jacobian(const FrameParams& x) {
  Eigen::Matrix<double, 4, 3> P;
  const double h = 1e-6;
  for (int c = 0; c < 3; ++c) {
    Vec15 d = Vec15::Zero();
    d(3 + c) = h;
    const FrameParams a = plus(x, d), b = plus(x, -d);
    for (int r = 0; r < 4; ++r) P(r, c) = (a.q[r] - b.q[r]) / (2.0 * h);
  }
  return P;
}

std::vector<const double*> blocks_of(const std::vector<const FrameParams*>& frames) {
  std::vector<const double*> blocks;
  for (const FrameParams* f : frames) {
    blocks.push_back(f->p.data());
    blocks.push_back(f->q.data());
    blocks.push_back(f->vb.data());
  }
  return blocks;
}

Eigen::VectorXd residual_of_blocks(const ceres::CostFunction& f,
                                   std::vector<const double*> blocks) {
  Eigen::VectorXd r(f.num_residuals());
  EXPECT_TRUE(f.Evaluate(blocks.data(), r.data(), nullptr));
  return r;
}

Eigen::VectorXd residual(const ceres::CostFunction& f,
                         const std::vector<const FrameParams*>& frames) {
  return residual_of_blocks(f, blocks_of(frames));
}

// A cost function over whole frames linearised in the tangent coordinates: ceres' (exact,
// automatic) ambient Jacobians, the quaternion columns mapped by this test's own plus_jacobian.
struct Linearised {
  Eigen::MatrixXd J;
  Eigen::VectorXd r;
};

Linearised linearise(const ceres::CostFunction& f, const std::vector<const FrameParams*>& frames) {
  const int m = f.num_residuals();
  const std::vector<const double*> blocks = blocks_of(frames);
  const std::vector<int32_t>& sizes = f.parameter_block_sizes();
  EXPECT_EQ(sizes.size(), blocks.size());
  std::vector<RowMat> ambient;
  for (int32_t s : sizes) ambient.emplace_back(m, s);
  std::vector<double*> jac;
  for (RowMat& a : ambient) jac.push_back(a.data());
  Linearised out;
  out.r.resize(m);
  EXPECT_TRUE(f.Evaluate(blocks.data(), out.r.data(), jac.data()));
  out.J = Eigen::MatrixXd::Zero(m, 15 * static_cast<int>(frames.size()));
  for (size_t k = 0; k < frames.size(); ++k) {
    const int c = 15 * static_cast<int>(k);
    out.J.middleCols(c, 3) = ambient[3 * k];
    out.J.middleCols(c + 3, 3) = ambient[3 * k + 1] * plus_jacobian(*frames[k]);
    out.J.middleCols(c + 6, 9) = ambient[3 * k + 2];
  }
  return out;
}

// A rotating, accelerating body: constant body rate from q0, a smooth world acceleration.
struct Motion {
  Quat q0 = Quat(Eigen::AngleAxisd(0.4, Vec3(0.3, -0.2, 1.0).normalized()));
  Vec3 w = Vec3(0.3, -0.2, 0.5);
  Quat q(double t) const { return (q0 * Quat(Eigen::AngleAxisd(w.norm() * t, w.normalized()))); }
  Vec3 a_world(double t) const {
    return Vec3(0.8 * std::cos(2.0 * t), 0.4, -0.3 * std::sin(3.0 * t));
  }
  ImuSample reading(double t) const {
    ImuSample s;
    s.t_s = t;
    s.specific_force_body = q(t).conjugate() * (a_world(t) - gravity_world());
    s.w_body = w;
    return s;
  }
};

const Vec3 kAccelBias(0.04, -0.03, 0.02), kGyroBias(2e-3, -1e-3, 3e-3);

ImuPreintegration preintegrate(double duration_s, const Vec3& ba = kAccelBias,
                               const Vec3& bg = kGyroBias) {
  const Motion m;
  const ImuNoise noise = VioConfig{}.imu;  // the VIO's (inflated) noise: realistic weights
  ImuPreintegration pre(m.reading(0.0), ba, bg, noise);
  for (int k = 1; k <= std::lround(duration_s * kRateHz); ++k) pre.add(m.reading(k / kRateHz));
  return pre;
}

NavState start_state() {
  NavState x;
  x.p_world_body = Vec3(1.2, -0.3, 0.8);
  x.v_world = Vec3(0.7, 0.2, -0.1);
  x.q_world_body = Motion{}.q0;
  return x;
}

TEST(ImuFactor, ResidualVanishesAtThePreintegrationsOwnPredictionAndGrowsWhenMoved) {
  const ImuPreintegration pre = preintegrate(0.2);
  const NavState i = start_state();
  const NavState j = pre.predict(i);
  const FrameParams xi = FrameParams::from(i, kAccelBias, kGyroBias);
  FrameParams xj = FrameParams::from(j, kAccelBias, kGyroBias);
  const std::unique_ptr<ceres::CostFunction> f(make_imu_factor(pre));
  ASSERT_EQ(f->num_residuals(), 15);
  ASSERT_EQ(f->parameter_block_sizes(), (std::vector<int32_t>{3, 4, 9, 3, 4, 9}));
  EXPECT_LT(residual(*f, {&xi, &xj}).norm(), 1e-6);

  // 1 cm on p_j: the raw position residual is R_i^T dp, so |r|^2 = e^T Sigma^-1 e.
  const Vec3 moved(0.006, -0.008, 0.0);  // 1 cm
  for (int k = 0; k < 3; ++k) xj.p[k] += moved[k];
  const Eigen::VectorXd r = residual(*f, {&xi, &xj});
  Vec15 e = Vec15::Zero();
  e.head<3>() = i.q_world_body.conjugate() * moved;
  const double expected = e.dot(pre.covariance().inverse() * e);
  EXPECT_GT(r.norm(), 3.0) << "1 cm in 0.2 s is many sigmas of the IMU";
  EXPECT_NEAR(r.squaredNorm(), expected, 1e-6 * expected);
  // imu_chi2, the window's consistency figure, is that squared norm.
  EXPECT_NEAR(imu_chi2(pre, xi, xj), expected, 1e-6 * expected);
  EXPECT_LT(imu_chi2(pre, xi, FrameParams::from(j, kAccelBias, kGyroBias)), 1e-12);
}

// The factor corrects its deltas for a bias estimate other than the one integrated with: the
// state predicted by integrating again with the new biases leaves only a second-order residual.
TEST(ImuFactor, ABiasChangeIsCorrectedToFirstOrder) {
  const Vec3 ba = kAccelBias + Vec3(0.05, -0.04, 0.03), bg = kGyroBias + Vec3(4e-3, 3e-3, -5e-3);
  const ImuPreintegration pre = preintegrate(0.3);
  ImuPreintegration again = preintegrate(0.3);
  again.repropagate(ba, bg);
  const NavState i = start_state();
  const FrameParams xi = FrameParams::from(i, ba, bg);
  const FrameParams xj_new = FrameParams::from(again.predict(i), ba, bg);
  const FrameParams xj_old = FrameParams::from(pre.predict(i), ba, bg);
  const std::unique_ptr<ceres::CostFunction> f(make_imu_factor(pre));
  const double corrected = residual(*f, {&xi, &xj_new}).norm();
  const double uncorrected = residual(*f, {&xi, &xj_old}).norm();
  // Measured: 2.8 uncorrected, 0.0035 corrected.
  EXPECT_GT(uncorrected, 1.0) << "the bias change must matter for the test to mean anything";
  EXPECT_LT(corrected, 0.02 * uncorrected);
}

TEST(PriorFactor, AnIndependentPriorIsZeroAtItsPointAndDeltaOverSigmaWhenMoved) {
  FrameParams x = FrameParams::from(start_state(), kAccelBias, kGyroBias);
  Vec15 sigmas;
  sigmas << 0.01, 0.02, 0.03, 1e-3, 2e-3, 3e-3, 0.1, 0.2, 0.3, 0.05, 0.06, 0.07, 1e-3, 2e-3, 4e-3;
  const FramePrior prior = independent_prior(x, sigmas);
  const std::unique_ptr<ceres::CostFunction> f(make_prior_factor(prior));
  ASSERT_EQ(f->num_residuals(), 15);
  EXPECT_LT(residual(*f, {&x}).norm(), 1e-12);

  Vec15 delta;
  delta << 0.01, -0.02, 0.005, 0, 0, 0, 0.05, -0.1, 0.2, 0.01, 0.02, -0.03, 1e-3, -2e-3, 3e-3;
  FrameParams moved = x;
  for (int k = 0; k < 3; ++k) moved.p[k] += delta(k);
  for (int k = 0; k < 9; ++k) moved.vb[k] += delta(6 + k);
  // A rotation of 0.02 rad about n, on the left (in the world): the tangent is sin(0.01) n.
  const Vec3 n = Vec3(1.0, -2.0, 0.5).normalized();
  set_quat(moved, Quat(Eigen::AngleAxisd(0.02, n)) * quat_of(x));
  delta.segment<3>(3) = std::sin(0.01) * n;
  const Eigen::VectorXd r = residual(*f, {&moved});
  const Vec15 expected = delta.cwiseQuotient(sigmas);
  EXPECT_LT((r - expected).norm(), 1e-9 * expected.norm()) << r.transpose();
}

// Frame 0 with a prior and an IMU factor to frame 1, both away from agreement with each other (so
// the gradient is not zero): the marginal prior must carry the Schur complement of the joint
// information, and its minimiser the joint minimiser's frame-1 part.
TEST(MarginalizeFirst, TheMarginalPriorIsTheSchurComplementOfTheJointInformation) {
  const ImuPreintegration pre = preintegrate(0.25);
  const NavState i = start_state();
  // Frame 0 at biases a little off the integration's, frame 1 off the prediction.
  const Vec3 ba0 = kAccelBias + Vec3(0.01, 0.0, -0.01), bg0 = kGyroBias + Vec3(0.0, 5e-4, 0.0);
  const FrameParams x0 = FrameParams::from(i, ba0, bg0);
  FrameParams x1 = FrameParams::from(pre.predict(i), kAccelBias, kGyroBias);
  Vec15 off1;
  off1 << 0.02, -0.01, 0.015, 2e-3, -1e-3, 3e-3, 0.05, 0.02, -0.03, 0.01, -0.02, 0.0, 1e-3, 0.0,
      -1e-3;
  x1 = plus(x1, off1);
  Vec15 sigmas;
  sigmas << 0.01, 0.01, 0.01, 0.005, 0.005, 0.01, 0.1, 0.1, 0.1, 0.05, 0.05, 0.05, 2e-3, 2e-3, 2e-3;
  Vec15 off0;
  off0 << -0.01, 0.02, 0.0, 1e-3, 0.0, -2e-3, 0.1, 0.0, -0.05, 0.02, 0.0, 0.01, 0.0, 1e-3, 0.0;
  const FramePrior prior0 = independent_prior(plus(x0, off0), sigmas);

  // The joint information over (frame 0, frame 1), assembled here.
  const std::unique_ptr<ceres::CostFunction> fp(make_prior_factor(prior0));
  const std::unique_ptr<ceres::CostFunction> fi(make_imu_factor(pre));
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(30, 30);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(30);
  const Linearised lp = linearise(*fp, {&x0});
  H.topLeftCorner(15, 15) += lp.J.transpose() * lp.J;
  b.head(15) += lp.J.transpose() * lp.r;
  const Linearised li = linearise(*fi, {&x0, &x1});
  H += li.J.transpose() * li.J;
  b += li.J.transpose() * li.r;
  ASSERT_GT(b.norm(), 1.0) << "the states must not already be the minimiser";

  const FramePrior marg = marginalize_first(prior0, pre, x0, x1);
  // Linearised at x1: its residual there is e.
  const std::unique_ptr<ceres::CostFunction> fm(make_prior_factor(marg));
  EXPECT_LT((residual(*fm, {&x1}) - marg.e).norm(), 1e-9 * (1.0 + marg.e.norm()));

  // Information: (H^-1)_11^-1, compared where it is whitened (its Cholesky factor L). Measured:
  // 2e-9 off the identity; the joint step is 4.7 sigmas and the two agree to 1e-9 of it.
  const Eigen::MatrixXd H_inv = H.inverse();
  const Mat15 expected = H_inv.bottomRightCorner(15, 15).inverse();
  const Mat15 got = marg.S.transpose() * marg.S;
  const Eigen::LLT<Mat15> llt(0.5 * (expected + expected.transpose()));
  ASSERT_EQ(llt.info(), Eigen::Success);
  const Mat15 L_inv = llt.matrixL().solve(Mat15::Identity());
  const Mat15 whitened = L_inv * got * L_inv.transpose();
  const double info_error = (whitened - Mat15::Identity()).norm();
  EXPECT_LT(info_error, 1e-6) << "whitened marginal information\n" << whitened;

  // Minimisers: the joint Gauss-Newton step's frame-1 part against argmin |S dx + e|^2.
  const Eigen::VectorXd joint_step = -H.ldlt().solve(b);
  const Vec15 d1 = joint_step.tail(15);
  const Vec15 dm = -(marg.S.transpose() * marg.S).ldlt().solve(marg.S.transpose() * marg.e);
  const auto mahalanobis = [&](const Vec15& v) { return std::sqrt(v.dot(expected * v)); };
  EXPECT_GT(mahalanobis(d1), 1.0) << "the step must be more than a sigma to mean anything";
  EXPECT_LT(mahalanobis(dm - d1), 1e-6 * mahalanobis(d1))
      << "joint: " << d1.transpose() << "\nmarginal: " << dm.transpose();
}

// The sim's camera: 0.1 m ahead of the body centre, optical z = body x, x = -body y, y = -body z.
CameraExtrinsics forward_camera() {
  CameraExtrinsics e;
  e.p_body_cam = Vec3(0.1, 0.0, 0.0);
  e.R_body_cam << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return e;
}

Vec3 world_point(const FrameParams& x, const CameraExtrinsics& e, const Vec3& p_cam) {
  return Vec3(x.p[0], x.p[1], x.p[2]) + quat_of(x) * (e.p_body_cam + e.R_body_cam * p_cam);
}

TEST(FeatureFactor, ZeroAtTheObservedRayAndDepthResidualIsTheDepthErrorOverSigma) {
  const FrameParams x = FrameParams::from(start_state(), kAccelBias, kGyroBias);
  const CameraExtrinsics e = forward_camera();
  FeatureObservation obs;
  obs.id = 7;
  obs.x_norm = 0.31;
  obs.y_norm = -0.22;
  obs.depth_m = 1.7;
  const double sigma_norm = 1.5 / 380.0, sigma_depth = 0.017;
  const std::unique_ptr<ceres::CostFunction> f(
      make_feature_factor(obs, e, sigma_norm, sigma_depth));
  ASSERT_EQ(f->num_residuals(), 3);
  ASSERT_EQ(f->parameter_block_sizes(), (std::vector<int32_t>{3, 4, 3}));
  const auto eval = [&](const ceres::CostFunction& c, const Vec3& landmark) {
    return residual_of_blocks(c, {x.p.data(), x.q.data(), landmark.data()});
  };

  const Vec3 exact = world_point(x, e, obs.depth_m * Vec3(obs.x_norm, obs.y_norm, 1.0));
  EXPECT_LT(eval(*f, exact).norm(), 1e-9);
  EXPECT_LT(feature_residual(obs, e, sigma_norm, sigma_depth, x, exact).norm(), 1e-9);

  // On the same ray 4 cm farther: the image residuals stay 0, depth reads (z - depth) / sigma.
  const double z = obs.depth_m + 0.04;
  const Vec3 farther = world_point(x, e, z * Vec3(obs.x_norm, obs.y_norm, 1.0));
  const Eigen::VectorXd r = eval(*f, farther);
  EXPECT_LT(r.head<2>().norm(), 1e-9);
  EXPECT_NEAR(r(2), (z - obs.depth_m) / sigma_depth, 1e-9);
  const Vec3 r_fn = feature_residual(obs, e, sigma_norm, sigma_depth, x, farther);
  EXPECT_NEAR(r_fn.z(), (z - obs.depth_m) / sigma_depth, 1e-9);

  // 1 cm along the camera's x at the observed depth: x residual 0.01 / depth / sigma_norm.
  const Vec3 beside =
      world_point(x, e, obs.depth_m * Vec3(obs.x_norm, obs.y_norm, 1.0) + Vec3(0.01, 0, 0));
  const Eigen::VectorXd rb = eval(*f, beside);
  EXPECT_NEAR(rb(0), 0.01 / obs.depth_m / sigma_norm, 1e-9);
  EXPECT_NEAR(rb(1), 0.0, 1e-9);
  EXPECT_NEAR(rb(2), 0.0, 1e-9);

  // Without depth: the depth residual is a constant zero (three rows, so the Schur eliminator keeps
  // its fixed-size kernel), and the image residuals are still zero on the ray at any range.
  FeatureObservation no_depth = obs;
  no_depth.depth_m = 0.0;
  const std::unique_ptr<ceres::CostFunction> f2(
      make_feature_factor(no_depth, e, sigma_norm, sigma_depth));
  ASSERT_EQ(f2->num_residuals(), 3);
  EXPECT_LT(eval(*f2, farther).norm(), 1e-9);
  EXPECT_EQ(eval(*f2, beside)(2), 0.0);
  EXPECT_NEAR(eval(*f2, beside)(0), 0.01 / obs.depth_m / sigma_norm, 1e-9);
  EXPECT_EQ(feature_residual(no_depth, e, sigma_norm, sigma_depth, x, farther).z(), 0.0);
}

// One IMU step has a rank-12 covariance (12 noise inputs, 15 states); the factor must still be
// finite (the IMU falling silent between two frames leaves such intervals). Widening the deltas by
// 1e6 weighs their residual 1000x less and leaves the bias-walk rows as they were.
TEST(ImuFactor, OneStepAndWidenedIntervalsGiveFiniteWeightedResiduals) {
  ImuSample a, b;
  a.t_s = 1.0;
  b.t_s = 1.066;
  a.specific_force_body = b.specific_force_body = Vec3(0.0, 0.0, 9.80665);
  ImuPreintegration m(a, Vec3::Zero(), Vec3::Zero());
  m.add(b);
  FrameParams xi, xj;
  xj.p = {0.01, 0.0, 0.0};  // 1 cm off the prediction (which is at rest)
  xj.vb[3] = 0.01;          // and an accelerometer bias step
  const std::unique_ptr<ceres::CostFunction> plain(make_imu_factor(m));
  const Eigen::VectorXd r = residual(*plain, {&xi, &xj});
  ASSERT_TRUE(r.allFinite()) << r.transpose();
  EXPECT_GT(r.head<9>().norm(), 1.0);
  ImuPreintegration widened = m;
  widened.widen(1e6);
  EXPECT_EQ(widened.widening(), 1e6);
  const std::unique_ptr<ceres::CostFunction> weak(make_imu_factor(widened));
  const Eigen::VectorXd rw = residual(*weak, {&xi, &xj});
  ASSERT_TRUE(rw.allFinite());
  EXPECT_NEAR(rw.head<9>().norm(), r.head<9>().norm() / 1e3, 1e-9 * r.head<9>().norm());
  EXPECT_NEAR((rw.tail<6>() - r.tail<6>()).norm(), 0.0, 1e-9 * r.tail<6>().norm());
  EXPECT_THROW(widened.widen(0.5), std::invalid_argument);
}

// The analytic Jacobians (vio_residuals.cpp) against central differences of the residual along
// this test's own tangent plus(): every block, away from the zero residual, with bias deviations
// so the bias-correction columns are exercised.
Eigen::MatrixXd numeric_frame_jacobian(const ceres::CostFunction& f,
                                       const std::vector<FrameParams>& frames) {
  const double h = 1e-6;
  Eigen::MatrixXd J(f.num_residuals(), 15 * static_cast<int>(frames.size()));
  for (size_t k = 0; k < frames.size(); ++k) {
    for (int c = 0; c < 15; ++c) {
      Vec15 d = Vec15::Zero();
      d(c) = h;
      std::vector<FrameParams> a = frames, b = frames;
      a[k] = plus(frames[k], d);
      b[k] = plus(frames[k], -d);
      const Eigen::VectorXd ra = residual(f, {&a[0], &a[1]}), rb = residual(f, {&b[0], &b[1]});
      J.col(15 * static_cast<int>(k) + c) = (ra - rb) / (2.0 * h);
    }
  }
  return J;
}

void expect_jacobians_match(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric) {
  ASSERT_EQ(analytic.rows(), numeric.rows());
  ASSERT_EQ(analytic.cols(), numeric.cols());
  const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
  for (int r = 0; r < analytic.rows(); ++r) {
    for (int c = 0; c < analytic.cols(); ++c) {
      EXPECT_NEAR(analytic(r, c), numeric(r, c), 1e-6 * scale) << "row " << r << " col " << c;
    }
  }
}

TEST(ImuFactor, AnalyticJacobiansMatchCentralDifferencesOnTheTangent) {
  const ImuPreintegration pre = preintegrate(0.25);
  const NavState i = start_state();
  Vec15 di, dj;
  di << 0.02, -0.01, 0.03, 0.01, -0.02, 0.015, 0.1, -0.05, 0.02, 0.03, -0.02, 0.01, 2e-3, -1e-3,
      3e-3;
  dj << -0.03, 0.02, 0.01, -0.01, 0.02, 0.03, -0.1, 0.04, 0.06, -0.02, 0.01, 0.03, -2e-3, 3e-3,
      1e-3;
  const std::vector<FrameParams> frames = {
      plus(FrameParams::from(i, kAccelBias, kGyroBias), di),
      plus(FrameParams::from(pre.predict(i), kAccelBias, kGyroBias), dj)};
  const std::unique_ptr<ceres::CostFunction> f(make_imu_factor(pre));
  const Linearised lin = linearise(*f, {&frames[0], &frames[1]});
  EXPECT_GT(lin.r.norm(), 10.0) << "the test must be away from the zero residual";
  expect_jacobians_match(lin.J, numeric_frame_jacobian(*f, frames));
}

TEST(FeatureFactor, AnalyticJacobiansMatchCentralDifferencesOnTheTangent) {
  Vec15 d;
  d << 0.01, 0.02, -0.01, 0.02, -0.01, 0.03, 0, 0, 0, 0, 0, 0, 0, 0, 0;
  const FrameParams x = plus(FrameParams::from(start_state(), kAccelBias, kGyroBias), d);
  const CameraExtrinsics e = forward_camera();
  for (double depth : {1.4, 0.0}) {
    FeatureObservation obs;
    obs.x_norm = 0.2;
    obs.y_norm = -0.1;
    obs.depth_m = depth;
    const std::unique_ptr<ceres::CostFunction> f(make_feature_factor(obs, e, 0.004, 0.014));
    const Vec3 landmark = world_point(x, e, Vec3(0.35, -0.1, 1.5));  // off the observed ray
    std::vector<RowMat> ambient = {RowMat(3, 3), RowMat(3, 4), RowMat(3, 3)};
    double* jac[3] = {ambient[0].data(), ambient[1].data(), ambient[2].data()};
    const double* blocks[3] = {x.p.data(), x.q.data(), landmark.data()};
    Vec3 r;
    ASSERT_TRUE(f->Evaluate(blocks, r.data(), jac));
    EXPECT_GT(r.head<2>().norm(), 10.0);
    Eigen::MatrixXd analytic(3, 9), numeric(3, 9);
    analytic << ambient[0], ambient[1] * plus_jacobian(x), ambient[2];
    const double h = 1e-6;
    for (int c = 0; c < 9; ++c) {
      Vec15 step = Vec15::Zero();
      Vec3 lp = landmark, lm = landmark;
      FrameParams xp = x, xm = x;
      if (c < 6) {
        step(c) = h;
        xp = plus(x, step);
        xm = plus(x, -step);
      } else {
        lp(c - 6) += h;
        lm(c - 6) -= h;
      }
      numeric.col(c) = (feature_residual(obs, e, 0.004, 0.014, xp, lp) -
                        feature_residual(obs, e, 0.004, 0.014, xm, lm)) /
                       (2.0 * h);
    }
    expect_jacobians_match(analytic, numeric);
  }
}

}  // namespace
}  // namespace tunnelfly::estimation
