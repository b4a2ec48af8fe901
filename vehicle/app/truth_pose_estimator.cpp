#include "vehicle/app/truth_pose_estimator.h"

#include <cmath>

#include "common/text/number_format.h"

namespace tunnelfly::app {

void declare_params(ParamSet& p, TruthEstimatorConfig& c) {
  p.add_int(&c.stand_in, {"estimator.truth_stand_in", 0, 1, "1",
                          "1: the mission flies the TruthPoseEstimator (true state plus an error "
                          "model; debugging); 0: the visual-inertial odometry "
                          "(estimation.vio.*, needs run.feature_rate_hz > 0)"});
  p.add(&c.position_noise_m, {"estimator.truth.position_noise_m", 0.0, 0.2, "m",
                              "std of the slowly varying position error (VIO-like, mm level)"});
  p.add(&c.velocity_noise_mps, {"estimator.truth.velocity_noise_mps", 0.0, 0.5, "m/s",
                                "std of the slowly varying velocity error"});
  p.add(&c.noise_time_constant_s, {"estimator.truth.noise_time_constant_s", 0.01, 10.0, "s",
                                   "correlation time of the errors (a VIO's errors are smooth, "
                                   "not white at the control rate)"});
  p.add(&c.drift_per_metre, {"estimator.truth.drift_per_metre", 0.0, 0.1, "m/sqrt(m)",
                             "random-walk drift std per sqrt(metre flown): ~1 cm after 10 m"});
  p.add(&c.imu_timeout_s, {"estimator.imu_timeout_s", 0.005, 1.0, "s",
                           "an IMU silent for longer makes the estimate unhealthy: 20 periods of "
                           "the 400 Hz IMU, far beyond its jitter, well inside what an "
                           "IMU-propagated pose survives"});
}

TruthPoseEstimator::TruthPoseEstimator(const TruthEstimatorConfig& config, uint64_t seed,
                                       const RigidBodyState& truth)
    : config_(config), truth_(truth), rng_(seed) {}

Vec3 TruthPoseEstimator::gauss3() { return Vec3(normal_(rng_), normal_(rng_), normal_(rng_)); }

void TruthPoseEstimator::add_imu(const ImuSample& sample) {
  have_imu_ = true;
  last_imu_ = sample;
}

void TruthPoseEstimator::step_errors() {
  const RigidBodyState& truth = truth_;
  const double dt = std::max(0.0, truth.t_s - last_t_);
  // First-order Gauss-Markov: x' = -x/tau + w, discretised exactly so the stationary std is sigma.
  const double phi = std::exp(-dt / config_.noise_time_constant_s);
  const double q = std::sqrt(std::max(0.0, 1.0 - phi * phi));
  p_error_ = phi * p_error_ + q * config_.position_noise_m * gauss3();
  v_error_ = phi * v_error_ + q * config_.velocity_noise_mps * gauss3();
  const double flown = (truth.p_world_body - last_p_).norm();
  drift_ += config_.drift_per_metre * std::sqrt(flown) * gauss3();
  last_t_ = truth.t_s;
  last_p_ = truth.p_world_body;
}

PoseEstimate TruthPoseEstimator::estimate(double t_s) {
  if (!started_) {
    started_ = true;
    last_t_ = truth_.t_s;
    last_p_ = truth_.p_world_body;
    t_first_estimate_s_ = t_s;
  }
  step_errors();
  PoseEstimate e;
  e.state = truth_;
  e.state.p_world_body = truth_.p_world_body + p_error_ + drift_;
  e.state.v_world = truth_.v_world + v_error_;
  e.state.w_body = have_imu_ ? last_imu_.w_body : Vec3::Zero();  // no rate before the first sample
  const double silent_s = t_s - (have_imu_ ? last_imu_.t_s : t_first_estimate_s_);
  if (silent_s > config_.imu_timeout_s) {
    e.healthy = false;
    e.health = "IMU silent for " + text::format_number("%.3f", silent_s) + " s";
  }
  return e;
}

}  // namespace tunnelfly::app
