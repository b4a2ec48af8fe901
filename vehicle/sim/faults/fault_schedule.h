#pragma once
// The simulator's fault schedule: windows of simulated time in which a simulated driver misbehaves
// the way real hardware does. Deterministic: a window depends only on simulated time, and the
// noise burst draws from its own seeded stream, so the same seed and schedule fly the same flight.
// Every fault is off by default (start = -1). The app applies them at the driver seams; onboard
// modules never see this header, only the degraded data (or its absence).
#include <cstdint>
#include <random>

#include "common/params/param_set.h"
#include "common/types/sensor.h"
#include "common/types/state.h"

namespace tunnelfly::sim {

struct FaultWindow {
  double start_s = -1.0;  // simulated time the fault begins; < 0 = never
  double duration_s = 0.0;
  bool active(double t_s) const {
    return start_s >= 0.0 && t_s >= start_s && t_s < start_s + duration_s;
  }
};

struct FaultConfig {
  FaultWindow camera_blackout;  // the RGB-D driver delivers no depth and no grey frames
  FaultWindow depth_noise;      // depth noise multiplied by depth_noise_factor
  double depth_noise_factor = 10.0;
  FaultWindow imu_spike;  // accelerometer and gyro samples carry a large outlier
  double imu_spike_accel_mps2 = 150.0;
  double imu_spike_gyro_radps = 30.0;
  FaultWindow mapping_stall;  // the mapping worker hands over no frame (the map freezes)
  FaultWindow imu_dropout;    // the IMU delivers no samples
};
void declare_params(ParamSet& params, FaultConfig& config);

// How often each fault acted in a flight: a test proves the fault happened, not only its outcome.
struct FaultCounts {
  int camera_frames_dropped = 0;
  int depth_frames_noised = 0;
  int imu_samples_spiked = 0;
  int mapping_ticks_stalled = 0;
  int imu_samples_dropped = 0;
};

class FaultInjector {
 public:
  FaultInjector(const FaultConfig& config, uint64_t seed);
  // The camera driver drops the frame due at t (a real driver's USB or firmware hiccup).
  bool drop_camera_frame(double t_s);
  // The mapping worker is stalled at t: it hands over nothing (and takes nothing new).
  bool mapping_stalled(double t_s);
  // Adds range noise so the total is depth_noise_factor x the camera's own (independent Gaussian
  // terms add in variance): sigma_extra = sigma(r) * sqrt(factor^2 - 1), sigma(r) the camera's
  // range-dependent model. Invalid pixels stay invalid; a return pushed below 0 becomes invalid.
  void degrade_depth(DepthFrame& frame, double sigma_1m_m, double range_exponent);
  // An accelerometer / gyro outlier on the sample (sign alternating per sample, every axis).
  void spike_imu(ImuSample& sample);
  // The IMU driver loses the sample taken at t (a bus fault or a reset of the sensor).
  bool drop_imu_sample(double t_s);
  const FaultCounts& counts() const { return counts_; }

 private:
  FaultConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  FaultCounts counts_;
};

}  // namespace tunnelfly::sim
