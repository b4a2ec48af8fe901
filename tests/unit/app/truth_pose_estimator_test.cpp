// The debugging estimator takes what any estimator takes from the IMU seam: the body rate, and the
// IMU's silence as a health signal.
#include <gtest/gtest.h>

#include "vehicle/app/truth_pose_estimator.h"

namespace tunnelfly::app {
namespace {

ImuSample gyro_sample(double t_s, const Vec3& w_body) {
  ImuSample s;
  s.t_s = t_s;
  s.w_body = w_body;
  return s;
}

TEST(TruthPoseEstimator, TheBodyRateIsTheLatestGyroSample) {
  RigidBodyState truth;
  truth.w_body = Vec3(9, 9, 9);  // the truth's rate must not leak through
  TruthPoseEstimator estimator(TruthEstimatorConfig{}, 1, truth);
  estimator.add_imu(gyro_sample(0.0, Vec3(0.1, 0.2, 0.3)));
  estimator.add_imu(gyro_sample(0.0025, Vec3(0.4, 0.5, 0.6)));
  truth.t_s = 0.003;
  const PoseEstimate e = estimator.estimate(truth.t_s);
  EXPECT_TRUE(e.healthy);
  EXPECT_EQ(e.state.w_body, Vec3(0.4, 0.5, 0.6));
}

TEST(TruthPoseEstimator, BeforeTheFirstSampleThereIsNoRate) {
  RigidBodyState truth;
  truth.w_body = Vec3(9, 9, 9);
  TruthPoseEstimator estimator(TruthEstimatorConfig{}, 1, truth);
  EXPECT_EQ(estimator.estimate(0.0).state.w_body, Vec3::Zero());
}

TEST(TruthPoseEstimator, AnImuSilentBeyondTheTimeoutMakesTheEstimateUnhealthy) {
  TruthEstimatorConfig config;
  config.imu_timeout_s = 0.05;
  RigidBodyState truth;
  TruthPoseEstimator estimator(config, 1, truth);
  EXPECT_TRUE(estimator.estimate(0.0).healthy);  // no sample yet, but no time has passed
  estimator.add_imu(gyro_sample(0.01, Vec3::Zero()));
  truth.t_s = 0.059;
  EXPECT_TRUE(estimator.estimate(truth.t_s).healthy);
  truth.t_s = 0.07;
  const PoseEstimate silent = estimator.estimate(truth.t_s);
  EXPECT_FALSE(silent.healthy);
  EXPECT_NE(silent.health.find("IMU silent for 0.060 s"), std::string::npos) << silent.health;
  estimator.add_imu(gyro_sample(0.0725, Vec3::Zero()));
  truth.t_s = 0.075;
  EXPECT_TRUE(estimator.estimate(truth.t_s).healthy);
}

TEST(TruthPoseEstimator, AnImuThatNeverSpeaksIsUnhealthyAfterTheTimeout) {
  RigidBodyState truth;
  TruthPoseEstimator estimator(TruthEstimatorConfig{}, 1, truth);
  EXPECT_TRUE(estimator.estimate(0.0).healthy);
  truth.t_s = 1.0;
  EXPECT_FALSE(estimator.estimate(truth.t_s).healthy);
}

}  // namespace
}  // namespace tunnelfly::app
