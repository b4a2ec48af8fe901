#include "vehicle/sim/faults/fault_schedule.h"

#include <cmath>
#include <string>

namespace tunnelfly::sim {
namespace {

void declare_window(ParamSet& p, const std::string& name, FaultWindow& w, const char* what) {
  const std::string k = "sim.fault." + name;
  p.add(&w.start_s, {k + "_start_s", -1.0, 3600.0, "s",
                     std::string("simulated time ") + what + " begins; -1 = never (default off)"});
  p.add(&w.duration_s,
        {k + "_duration_s", 0.0, 60.0, "s", std::string("how long ") + what + " lasts"});
}

}  // namespace

void declare_params(ParamSet& p, FaultConfig& c) {
  declare_window(p, "camera_blackout", c.camera_blackout,
                 "the RGB-D driver delivers no depth or grey frame (a USB/firmware dropout)");
  declare_window(p, "depth_noise", c.depth_noise,
                 "depth noise is multiplied (sunlight, dust or a wet wall in front of the LiDAR)");
  p.add(&c.depth_noise_factor,
        {"sim.fault.depth_noise_factor", 1.0, 100.0, "1",
         "range-noise std multiplier during the burst (10: ~2.5 cm at 1 m)"});
  declare_window(p, "imu_spike", c.imu_spike,
                 "IMU samples carry an outlier (a shock or a saturated MEMS sample)");
  p.add(&c.imu_spike_accel_mps2, {"sim.fault.imu_spike_accel_mps2", 0.0, 2000.0, "m/s^2",
                                  "added to every accelerometer axis during the spike (a 16 g "
                                  "MEMS range is ~157 m/s^2)"});
  p.add(&c.imu_spike_gyro_radps, {"sim.fault.imu_spike_gyro_radps", 0.0, 100.0, "rad/s",
                                  "added to every gyro axis during the spike (2000 deg/s ~ 35)"});
  declare_window(p, "mapping_stall", c.mapping_stall,
                 "the mapping worker hands over no frame (a stalled thread: the map freezes)");
  declare_window(p, "imu_dropout", c.imu_dropout,
                 "the IMU delivers no samples (a bus fault, or the sensor resetting)");
}

FaultInjector::FaultInjector(const FaultConfig& config, uint64_t seed)
    : config_(config), rng_(seed) {}

bool FaultInjector::drop_camera_frame(double t_s) {
  if (!config_.camera_blackout.active(t_s)) return false;
  ++counts_.camera_frames_dropped;
  return true;
}

bool FaultInjector::mapping_stalled(double t_s) {
  if (!config_.mapping_stall.active(t_s)) return false;
  ++counts_.mapping_ticks_stalled;
  return true;
}

void FaultInjector::degrade_depth(DepthFrame& f, double sigma_1m_m, double range_exponent) {
  if (!config_.depth_noise.active(f.t_s) || config_.depth_noise_factor <= 1.0) return;
  ++counts_.depth_frames_noised;
  const double k = std::sqrt(config_.depth_noise_factor * config_.depth_noise_factor - 1.0);
  const CameraIntrinsics& in = f.intrinsics;
  for (int row = 0; row < in.height; ++row) {
    for (int col = 0; col < in.width; ++col) {
      float& z = f.depth_m[size_t(row) * in.width + col];
      if (!(z > 0.0f)) continue;
      // The camera's noise is along the ray: range = z * |(x, y, 1)|.
      const double x = (col + 0.5 - in.cx) / in.fx, y = (row + 0.5 - in.cy) / in.fy;
      const double len = std::sqrt(x * x + y * y + 1.0);
      const double range = z * len;
      const double sigma = k * sigma_1m_m * std::pow(range, range_exponent);
      const double measured = range + sigma * normal_(rng_);
      z = measured > 0.0 ? float(measured / len) : 0.0f;
    }
  }
}

bool FaultInjector::drop_imu_sample(double t_s) {
  if (!config_.imu_dropout.active(t_s)) return false;
  ++counts_.imu_samples_dropped;
  return true;
}

void FaultInjector::spike_imu(ImuSample& s) {
  if (!config_.imu_spike.active(s.t_s)) return;
  const double sign = (counts_.imu_samples_spiked % 2 == 0) ? 1.0 : -1.0;
  ++counts_.imu_samples_spiked;
  s.specific_force_body += Vec3::Constant(sign * config_.imu_spike_accel_mps2);
  s.w_body += Vec3::Constant(sign * config_.imu_spike_gyro_radps);
}

}  // namespace tunnelfly::sim
