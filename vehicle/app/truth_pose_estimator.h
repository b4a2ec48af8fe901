#pragma once
// TruthPoseEstimator: the debugging stand-in for a visual-inertial estimator, in simulation only
// (today every simulated mission flies it). Position, velocity and attitude are the simulator's
// TRUE state plus a documented error model: slowly varying (Gauss-Markov) position and velocity
// error like a VIO's, and a random-walk position drift that grows with distance flown (VINS-Mono
// drifts ~0.5-1 % of distance in benign scenes). From the IMU seam it takes what any estimator
// takes from it: the body rate is the latest gyro sample, and an IMU that falls silent makes the
// estimate unhealthy (the mission holds before the tunnel and stops safely inside it).
#include <cstdint>
#include <random>

#include "common/params/param_set.h"
#include "common/types/estimator.h"

namespace tunnelfly::app {

struct TruthEstimatorConfig {
  double position_noise_m = 0.005;     // std of the Gauss-Markov position error
  double velocity_noise_mps = 0.01;    // std of the Gauss-Markov velocity error
  double noise_time_constant_s = 0.5;  // correlation time of both
  double drift_per_metre = 0.003;      // random-walk position drift std per sqrt(metre flown)
  double imu_timeout_s = 0.05;         // no IMU sample for longer: the estimate is unhealthy
  int stand_in = 0;  // 1: missions fly this stand-in; 0: the visual-inertial odometry
};
void declare_params(ParamSet& params, TruthEstimatorConfig& config);

class TruthPoseEstimator : public PoseEstimator {
 public:
  // `truth` is the simulator's true state, read at each estimate(); it must outlive the estimator.
  TruthPoseEstimator(const TruthEstimatorConfig& config, uint64_t seed,
                     const RigidBodyState& truth);
  void add_imu(const ImuSample& sample) override;
  // Steps the error model to the true state's time (call at the control rate).
  PoseEstimate estimate(double t_s) override;

 private:
  Vec3 gauss3();
  void step_errors();
  TruthEstimatorConfig config_;
  const RigidBodyState& truth_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Vec3 p_error_ = Vec3::Zero(), v_error_ = Vec3::Zero(), drift_ = Vec3::Zero();
  Vec3 last_p_ = Vec3::Zero();
  double last_t_ = 0.0;
  bool started_ = false;
  double t_first_estimate_s_ = 0.0;
  bool have_imu_ = false;
  ImuSample last_imu_;
};

}  // namespace tunnelfly::app
