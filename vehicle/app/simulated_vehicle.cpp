#include "vehicle/app/simulated_vehicle.h"

#include <cmath>
#include <thread>

namespace tunnelfly::app {

TunnelFrame tunnel_frame_at(const sim::World& world, const Vec3& p_cmd, double* s_out) {
  const sim::SectionQuery q = world.section(p_cmd);
  if (s_out) *s_out = q.s;
  TunnelFrame f;
  f.tangent = q.tangent;
  f.left = q.left;
  f.up = q.up;
  f.inside = q.along == 0.0 && q.s > 0.0 && q.s < world.length();
  return f;
}

RigidBodyState start_hover_state(const sim::World& world) {
  RigidBodyState s;
  s.p_world_body = world.spec().start_position;
  s.q_world_body = Quat(Eigen::AngleAxisd(world.spec().start_yaw_rad, Vec3::UnitZ()));
  return s;
}

SimulatedVehicle::SimulatedVehicle(const sim::World& world, const VehicleConfig& config,
                                   uint64_t seed, bool realtime)
    : quad_(config.quad, config.aero, &world, seed),
      imu_model_(config.imu, seed ^ 0x9e3779b97f4a7c15ULL),
      imu_faults_(config.faults, seed),
      flight_controller_(config.flight_controller, config.quad),
      dt_s_(1.0 / config.run.physics_rate_hz),
      imu_period_s_(1.0 / config.imu.rate_hz),
      realtime_(realtime) {
  quad_.reset(start_hover_state(world));
}

std::vector<ImuSample> SimulatedVehicle::take_imu() {
  std::vector<ImuSample> out;
  out.swap(imu_samples_);
  return out;
}

void SimulatedVehicle::advance() {
  const auto t0 = std::chrono::steady_clock::now();
  if (!pacing_started_) {  // real time starts with the first tick, not at construction
    pacing_started_ = true;
    wall_start_ = t0;
  }
  const sim::MotorCommand cmd = flight_controller_.update(quad_.state(), dt_s_);
  quad_.step(dt_s_, cmd);
  const RigidBodyState& x = quad_.state();
  finite_ = finite_ && x.p_world_body.allFinite() && x.v_world.allFinite() &&
            x.q_world_body.coeffs().allFinite() && x.w_body.allFinite();
  imu_accumulator_s_ += dt_s_;
  if (imu_accumulator_s_ + 1e-12 >= imu_period_s_) {
    imu_accumulator_s_ -= imu_period_s_;
    const RigidBodyState& s = quad_.state();
    ImuSample sample = imu_model_.sample(s.t_s, quad_.specific_force_body(), s.w_body);
    imu_faults_.spike_imu(sample);
    if (!imu_faults_.drop_imu_sample(sample.t_s)) imu_samples_.push_back(sample);
  }
  const auto t1 = std::chrono::steady_clock::now();
  physics_wall_s_ += std::chrono::duration<double>(t1 - t0).count();
  if (realtime_) {
    std::this_thread::sleep_until(wall_start_ + std::chrono::duration<double>(now_s()));
  }
}

}  // namespace tunnelfly::app
