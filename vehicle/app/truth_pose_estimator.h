#pragma once
// TruthPoseEstimator: stands in for the visual-inertial estimator until one exists. It is the TRUE
// state from the simulator plus a documented error model: slowly varying (Gauss-Markov) position and
// velocity error like a VIO's, and a random-walk position drift that grows with distance flown
// (VINS-Mono drifts ~0.5-1 % of distance in benign scenes). Only the simulated app uses it.
#include <cstdint>
#include <random>

#include "common/params/param_set.h"
#include "common/types/estimator.h"

namespace tunnelfly::app {

struct TruthEstimatorConfig {
  double position_noise_m = 0.005;       // std of the Gauss-Markov position error
  double velocity_noise_mps = 0.01;     // std of the Gauss-Markov velocity error
  double noise_time_constant_s = 0.5;  // correlation time of both
  double drift_per_metre = 0.003;        // random-walk position drift std per sqrt(metre flown)
};
void declare_params(ParamSet& params, TruthEstimatorConfig& config);

class TruthPoseEstimator : public PoseEstimator {
 public:
  TruthPoseEstimator(const TruthEstimatorConfig& config, uint64_t seed);
  void add_imu(const ImuSample&) override {}
  // Feeds the simulator's true state; call at the control rate.
  void observe_truth(const RigidBodyState& truth);
  PoseEstimate estimate() const override { return estimate_; }

 private:
  Vec3 gauss3();
  TruthEstimatorConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Vec3 p_error_ = Vec3::Zero(), v_error_ = Vec3::Zero(), drift_ = Vec3::Zero();
  Vec3 last_p_ = Vec3::Zero();
  double last_t_ = 0.0;
  bool started_ = false;
  PoseEstimate estimate_;
};

}  // namespace tunnelfly::app
