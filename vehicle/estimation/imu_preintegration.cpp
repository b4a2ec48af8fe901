#include "vehicle/estimation/imu_preintegration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/text/number_format.h"

namespace tunnelfly::estimation {
namespace {

// Error-state order of the covariance: dp, dtheta, dv, dba, dbg.
constexpr int kP = 0, kTheta = 3, kV = 6, kBa = 9, kBg = 12;

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// Right Jacobian of SO(3): how a small change of phi moves Exp(phi), seen on its right.
Mat3 right_jacobian(const Vec3& phi) {
  const double a = phi.norm();
  const Mat3 k = skew(phi);
  if (a < 1e-6) return Mat3::Identity() - 0.5 * k;
  return Mat3::Identity() - (1.0 - std::cos(a)) / (a * a) * k +
         (a - std::sin(a)) / (a * a * a) * k * k;
}

void check_sample(const ImuSample& s) {
  if (!std::isfinite(s.t_s) || !s.specific_force_body.allFinite() || !s.w_body.allFinite()) {
    throw std::invalid_argument("ImuPreintegration: IMU sample at t = " +
                                text::format_number("%g", s.t_s) + " s is not finite");
  }
}

}  // namespace

Quat exp_quat(const Vec3& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Quat(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z()).normalized();
  return Quat(Eigen::AngleAxisd(angle, phi / angle));
}

ImuPreintegration::ImuPreintegration(const ImuSample& first, const Vec3& accel_bias,
                                     const Vec3& gyro_bias, const ImuNoise& noise)
    : noise_(noise), ba_(accel_bias), bg_(gyro_bias) {
  check_sample(first);
  samples_.push_back(first);
}

void ImuPreintegration::add(const ImuSample& sample) {
  check_sample(sample);
  if (!(sample.t_s > samples_.back().t_s)) {
    throw std::invalid_argument(
        "ImuPreintegration: sample at t = " + text::format_number("%.6f", sample.t_s) +
        " s is not later than the last, " + text::format_number("%.6f", samples_.back().t_s) +
        " s");
  }
  samples_.push_back(sample);
  integrate(samples_[samples_.size() - 2], sample);
}

void ImuPreintegration::widen(double factor) {
  if (!(factor >= 1.0)) {
    throw std::invalid_argument("ImuPreintegration::widen: factor " +
                                text::format_number("%g", factor) + " is below 1");
  }
  widening_ = factor;
}

void ImuPreintegration::append(const ImuPreintegration& later) {
  for (const ImuSample& s : later.samples_) {
    if (s.t_s > samples_.back().t_s) add(s);  // its first sample is this one's last
  }
  widening_ = std::max(widening_, later.widening_);
}

void ImuPreintegration::reset() {
  dt_s_ = 0.0;
  dp_ = dv_ = Vec3::Zero();
  dq_ = Quat::Identity();
  dp_dba_ = dp_dbg_ = dv_dba_ = dv_dbg_ = dq_dbg_ = Mat3::Zero();
  covariance_ = Mat15::Zero();
}

void ImuPreintegration::repropagate(const Vec3& accel_bias, const Vec3& gyro_bias) {
  ba_ = accel_bias;
  bg_ = gyro_bias;
  reset();
  for (size_t k = 1; k < samples_.size(); ++k) integrate(samples_[k - 1], samples_[k]);
}

// One midpoint step from sample `from` to sample `to`: the mean body rate turns the frame, the mean
// of the two specific forces (each rotated by its own frame) moves it.
void ImuPreintegration::integrate(const ImuSample& from, const ImuSample& to) {
  const double dt = to.t_s - from.t_s;
  const Vec3 w = 0.5 * (from.w_body + to.w_body) - bg_;
  const Quat dq_step = exp_quat(w * dt);
  const Quat dq_next = (dq_ * dq_step).normalized();
  const Vec3 f_mid = 0.5 * (from.specific_force_body + to.specific_force_body) - ba_;
  const Vec3 acc =
      0.5 * (dq_ * (from.specific_force_body - ba_) + dq_next * (to.specific_force_body - ba_));
  const Mat3 R = dq_.toRotationMatrix();
  const Mat3 R_f = R * skew(f_mid);
  const Mat3 Jr = right_jacobian(w * dt);
  const Mat3 dR_t = dq_step.toRotationMatrix().transpose();

  // Covariance: x' = A x + B n, n = (accel noise, gyro noise, accel bias walk, gyro bias walk).
  Mat15 A = Mat15::Identity();
  A.block<3, 3>(kP, kTheta) = -0.5 * R_f * dt * dt;
  A.block<3, 3>(kP, kV) = Mat3::Identity() * dt;
  A.block<3, 3>(kP, kBa) = -0.5 * R * dt * dt;
  A.block<3, 3>(kTheta, kTheta) = dR_t;
  A.block<3, 3>(kTheta, kBg) = -Jr * dt;
  A.block<3, 3>(kV, kTheta) = -R_f * dt;
  A.block<3, 3>(kV, kBa) = -R * dt;
  Eigen::Matrix<double, 15, 12> B = Eigen::Matrix<double, 15, 12>::Zero();
  B.block<3, 3>(kP, 0) = 0.5 * R * dt * dt;
  B.block<3, 3>(kTheta, 3) = Jr * dt;
  B.block<3, 3>(kV, 0) = R * dt;
  B.block<3, 3>(kBa, 6) = Mat3::Identity();
  B.block<3, 3>(kBg, 9) = Mat3::Identity();
  Eigen::Matrix<double, 12, 1> q;
  const double na = noise_.accel_noise_density, ng = noise_.gyro_noise_density;
  const double wa = noise_.accel_bias_random_walk, wg = noise_.gyro_bias_random_walk;
  q << Vec3::Constant(na * na / dt), Vec3::Constant(ng * ng / dt), Vec3::Constant(wa * wa * dt),
      Vec3::Constant(wg * wg * dt);
  covariance_ = A * covariance_ * A.transpose() + B * q.asDiagonal() * B.transpose();

  // Bias Jacobians (position first: it reads the velocity's of the previous step).
  dp_dba_ += dv_dba_ * dt - 0.5 * R * dt * dt;
  dp_dbg_ += dv_dbg_ * dt - 0.5 * R_f * dq_dbg_ * dt * dt;
  dv_dba_ += -R * dt;
  dv_dbg_ += -R_f * dq_dbg_ * dt;
  dq_dbg_ = dR_t * dq_dbg_ - Jr * dt;

  dp_ += dv_ * dt + 0.5 * acc * dt * dt;
  dv_ += acc * dt;
  dq_ = dq_next;
  dt_s_ += dt;
}

Vec3 ImuPreintegration::corrected_delta_p(const Vec3& ba, const Vec3& bg) const {
  return dp_ + dp_dba_ * (ba - ba_) + dp_dbg_ * (bg - bg_);
}

Vec3 ImuPreintegration::corrected_delta_v(const Vec3& ba, const Vec3& bg) const {
  return dv_ + dv_dba_ * (ba - ba_) + dv_dbg_ * (bg - bg_);
}

Quat ImuPreintegration::corrected_delta_q(const Vec3& bg) const {
  return (dq_ * exp_quat(dq_dbg_ * (bg - bg_))).normalized();
}

NavState ImuPreintegration::predict(const NavState& i) const {
  const double T = dt_s_;
  const Vec3 g = gravity_world();
  NavState j;
  j.t_s = i.t_s + T;
  j.p_world_body = i.p_world_body + i.v_world * T + 0.5 * g * T * T + i.q_world_body * dp_;
  j.v_world = i.v_world + g * T + i.q_world_body * dv_;
  j.q_world_body = (i.q_world_body * dq_).normalized();
  return j;
}

}  // namespace tunnelfly::estimation
