// The fault schedule acts only inside its simulated-time window, is off by default, and each fault
// does what the hardware it models does (no frame, x-fold noise, an outlier sample).
#include <gtest/gtest.h>

#include <cmath>

#include "vehicle/sim/faults/fault_schedule.h"

namespace tunnelfly::sim {
namespace {

FaultConfig declared(const std::vector<std::string>& overrides) {
  FaultConfig c;
  ParamSet params;
  declare_params(params, c);
  for (const std::string& kv : overrides) params.apply_override(kv);
  return c;
}

DepthFrame flat_frame(double t_s, float z) {
  DepthFrame f;
  f.t_s = t_s;
  f.intrinsics = {64, 48, 50.0, 50.0, 32.0, 24.0};
  f.depth_m.assign(64 * 48, z);
  f.depth_m[0] = 0.0f;  // an invalid pixel
  return f;
}

TEST(FaultSchedule, EveryFaultIsOffByDefault) {
  FaultInjector faults(declared({}), 1);
  DepthFrame f = flat_frame(5.0, 1.0f);
  const DepthFrame before = f;
  ImuSample s{5.0, Vec3(0, 0, 9.81), Vec3::Zero()};
  for (double t = 0.0; t < 100.0; t += 0.5) {
    EXPECT_FALSE(faults.drop_camera_frame(t));
    EXPECT_FALSE(faults.mapping_stalled(t));
  }
  faults.degrade_depth(f, 0.0025, 0.8);
  faults.spike_imu(s);
  EXPECT_EQ(f.depth_m, before.depth_m);
  EXPECT_EQ(s.specific_force_body, Vec3(0, 0, 9.81));
  EXPECT_EQ(faults.counts().camera_frames_dropped + faults.counts().mapping_ticks_stalled +
                faults.counts().depth_frames_noised + faults.counts().imu_samples_spiked,
            0);
}

TEST(FaultSchedule, BlackoutAndStallActOnlyInsideTheirWindow) {
  FaultInjector faults(declared({"sim.fault.camera_blackout_start_s=10",
                                 "sim.fault.camera_blackout_duration_s=0.5",
                                 "sim.fault.mapping_stall_start_s=20",
                                 "sim.fault.mapping_stall_duration_s=2"}),
                       1);
  EXPECT_FALSE(faults.drop_camera_frame(9.99));
  EXPECT_TRUE(faults.drop_camera_frame(10.0));
  EXPECT_TRUE(faults.drop_camera_frame(10.49));
  EXPECT_FALSE(faults.drop_camera_frame(10.5));
  EXPECT_FALSE(faults.mapping_stalled(10.2));
  EXPECT_TRUE(faults.mapping_stalled(21.9));
  EXPECT_FALSE(faults.mapping_stalled(22.0));
  EXPECT_EQ(faults.counts().camera_frames_dropped, 2);
  EXPECT_EQ(faults.counts().mapping_ticks_stalled, 1);
}

TEST(FaultSchedule, DepthNoiseBurstMultipliesTheRangeNoise) {
  FaultInjector faults(declared({"sim.fault.depth_noise_start_s=1",
                                 "sim.fault.depth_noise_duration_s=1",
                                 "sim.fault.depth_noise_factor=10"}),
                       7);
  DepthFrame f = flat_frame(1.5, 1.0f);
  faults.degrade_depth(f, 0.0025, 0.0);  // sigma 2.5 mm at every range
  // The centre pixels have range ~ z: the added std is 2.5 mm * sqrt(99) ~ 24.9 mm.
  double sum2 = 0.0;
  int n = 0;
  for (int row = 16; row < 32; ++row) {
    for (int col = 24; col < 40; ++col) {
      const double e = f.depth_m[row * 64 + col] - 1.0;
      sum2 += e * e;
      ++n;
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.0025 * std::sqrt(99.0), 0.004);
  EXPECT_EQ(f.depth_m[0], 0.0f) << "an invalid pixel stays invalid";
  DepthFrame outside = flat_frame(2.0, 1.0f);
  faults.degrade_depth(outside, 0.0025, 0.0);
  EXPECT_EQ(outside.depth_m[100], 1.0f);
  EXPECT_EQ(faults.counts().depth_frames_noised, 1);
}

TEST(FaultSchedule, ImuSpikeIsALargeAlternatingOutlier) {
  FaultInjector faults(declared({"sim.fault.imu_spike_start_s=3",
                                 "sim.fault.imu_spike_duration_s=0.01"}),
                       1);
  ImuSample a{3.0, Vec3(0, 0, 9.81), Vec3::Zero()};
  ImuSample b{3.0025, Vec3(0, 0, 9.81), Vec3::Zero()};
  ImuSample after{3.02, Vec3(0, 0, 9.81), Vec3::Zero()};
  faults.spike_imu(a);
  faults.spike_imu(b);
  faults.spike_imu(after);
  EXPECT_DOUBLE_EQ(a.specific_force_body.x(), 150.0);
  EXPECT_DOUBLE_EQ(b.specific_force_body.x(), -150.0);
  EXPECT_DOUBLE_EQ(a.w_body.z(), 30.0);
  EXPECT_EQ(after.specific_force_body, Vec3(0, 0, 9.81));
  EXPECT_EQ(faults.counts().imu_samples_spiked, 2);
}

}  // namespace
}  // namespace tunnelfly::sim
