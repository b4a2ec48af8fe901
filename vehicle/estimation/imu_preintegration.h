#pragma once
// IMU preintegration between two keyframes (Forster et al. 2017; VINS-Mono's midpoint form): the
// samples between times i and j summarised as a relative motion (dp, dv, dq) in the body frame at
// i, independent of the state at i, so a sliding-window optimiser can relinearise the states
// without re-integrating. Biases enter to first order (the Jacobians below); a bias estimate that
// moved far from the one integrated with calls for repropagate(). The covariance of the 15-vector
// (dp, dtheta, dv, dba, dbg) follows the IMU's noise densities and bias random walks.
//
// Conventions: ImuSample::specific_force_body = R_world_body^T (a_world - g_world), with
// g_world = (0, 0, -kGravity) m/s^2, standard gravity (at hover +9.81 along body z); w_body is the
// body rate.
// The visual-inertial odometry's IMU factor (vio_factors.h) is built from it.
#include <vector>

#include "common/math/types.h"
#include "common/types/state.h"

namespace tunnelfly::estimation {

struct ImuNoise {  // the IMU's datasheet figures (defaults: BMI088-class, as the simulated IMU)
  double accel_noise_density = 1.7e-3;     // [m/s^2/sqrt(Hz)]
  double gyro_noise_density = 2.44e-4;     // [rad/s/sqrt(Hz)]
  double accel_bias_random_walk = 2.0e-4;  // [m/s^3/sqrt(Hz)]
  double gyro_bias_random_walk = 2.0e-5;   // [rad/s^2/sqrt(Hz)]
};

// Position, velocity and attitude of the body in the world, at one time.
struct NavState {
  double t_s = 0.0;
  Vec3 p_world_body = Vec3::Zero();
  Vec3 v_world = Vec3::Zero();
  Quat q_world_body = Quat::Identity();
};

using Mat15 = Eigen::Matrix<double, 15, 15>;

class ImuPreintegration {
 public:
  // Starts at the first sample; biases are those the integration uses (held constant over it).
  ImuPreintegration(const ImuSample& first, const Vec3& accel_bias, const Vec3& gyro_bias,
                    const ImuNoise& noise = {});

  // Integrates to the next sample (midpoint rule between the previous sample and this one).
  // Throws std::invalid_argument for a sample not later than the last or with non-finite values.
  void add(const ImuSample& sample);
  // Marks the deltas (not the bias walks) `factor` >= 1 times less certain than covariance() says:
  // the samples did not cover the interval (the IMU fell silent), so the deltas say little. Kept
  // apart from the covariance, whose inverse would lose its precision.
  void widen(double factor);
  double widening() const { return widening_; }
  // Continues with the samples of `later`, which starts where this one ends (a keyframe between
  // them was dropped): afterwards this spans both intervals, integrated with this one's biases.
  // The widening is the larger of the two.
  void append(const ImuPreintegration& later);
  // Integrates the same samples again with new biases (after a large bias update).
  void repropagate(const Vec3& accel_bias, const Vec3& gyro_bias);

  double duration_s() const { return dt_s_; }
  const Vec3& delta_p() const { return dp_; }
  const Vec3& delta_v() const { return dv_; }
  const Quat& delta_q() const { return dq_; }
  const Mat15& covariance() const { return covariance_; }
  // The biases integrated with, and the deltas' first-order sensitivity to them.
  const Vec3& accel_bias() const { return ba_; }
  const Vec3& gyro_bias() const { return bg_; }
  const Mat3& dp_dba() const { return dp_dba_; }
  const Mat3& dp_dbg() const { return dp_dbg_; }
  const Mat3& dv_dba() const { return dv_dba_; }
  const Mat3& dv_dbg() const { return dv_dbg_; }
  const Mat3& dq_dbg() const { return dq_dbg_; }

  // The deltas for other biases, to first order in the bias change (what an optimiser uses).
  Vec3 corrected_delta_p(const Vec3& accel_bias, const Vec3& gyro_bias) const;
  Vec3 corrected_delta_v(const Vec3& accel_bias, const Vec3& gyro_bias) const;
  Quat corrected_delta_q(const Vec3& gyro_bias) const;

  // The state at the last sample from the state at the first (with the integration's biases).
  NavState predict(const NavState& at_first) const;

 private:
  void reset();
  void integrate(const ImuSample& from, const ImuSample& to);

  ImuNoise noise_;
  Vec3 ba_, bg_;
  std::vector<ImuSample> samples_;
  double dt_s_ = 0.0;
  Vec3 dp_ = Vec3::Zero(), dv_ = Vec3::Zero();
  Quat dq_ = Quat::Identity();
  Mat3 dp_dba_ = Mat3::Zero(), dp_dbg_ = Mat3::Zero();
  Mat3 dv_dba_ = Mat3::Zero(), dv_dbg_ = Mat3::Zero();
  Mat3 dq_dbg_ = Mat3::Zero();
  Mat15 covariance_ = Mat15::Zero();
  double widening_ = 1.0;
};

// The rotation by the rotation vector phi [rad] (SO(3) exponential), as the integration uses it.
Quat exp_quat(const Vec3& phi);

// The world's gravity [m/s^2] in the conventions above.
inline Vec3 gravity_world() { return Vec3(0.0, 0.0, -kGravity); }

}  // namespace tunnelfly::estimation
