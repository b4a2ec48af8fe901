#include "vehicle/app/truth_pose_estimator.h"

#include <cmath>

namespace tunnelfly::app {

void declare_params(ParamSet& p, TruthEstimatorConfig& c) {
  p.add(&c.position_noise_m, {"estimator.truth.position_noise_m", 0.0, 0.2, "m",
                              "std of the slowly varying position error (VIO-like, mm level)"});
  p.add(&c.velocity_noise_mps, {"estimator.truth.velocity_noise_mps", 0.0, 0.5, "m/s",
                                "std of the slowly varying velocity error"});
  p.add(&c.noise_time_constant_s, {"estimator.truth.noise_time_constant_s", 0.01, 10.0, "s",
                                   "correlation time of the errors (a VIO's errors are smooth, "
                                   "not white at the control rate)"});
  p.add(&c.drift_per_metre, {"estimator.truth.drift_per_metre", 0.0, 0.1, "m/sqrt(m)",
                             "random-walk drift std per sqrt(metre flown): ~1 cm after 10 m"});
}

TruthPoseEstimator::TruthPoseEstimator(const TruthEstimatorConfig& config, uint64_t seed)
    : config_(config), rng_(seed) {}

Vec3 TruthPoseEstimator::gauss3() { return Vec3(normal_(rng_), normal_(rng_), normal_(rng_)); }

void TruthPoseEstimator::observe_truth(const RigidBodyState& truth) {
  if (!started_) {
    started_ = true;
    last_t_ = truth.t_s;
    last_p_ = truth.p_world_body;
  }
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

  estimate_.state = truth;
  estimate_.state.p_world_body = truth.p_world_body + p_error_ + drift_;
  estimate_.state.v_world = truth.v_world + v_error_;
}

}  // namespace tunnelfly::app
