#pragma once
// The simulated airframe behind the seams a real one implements (vehicle/onboard/airframe.h): the
// clock, IMU samples and a FlightController to command. Beside the seams, for judging flights only,
// the true state, the clearance and the contacts.
#include <chrono>
#include <cstdint>
#include <vector>

#include "common/types/state.h"
#include "vehicle/app/flight_metrics.h"
#include "vehicle/app/vehicle_config.h"
#include "vehicle/onboard/airframe.h"
#include "vehicle/sim/flight_controller/sim_flight_controller.h"
#include "vehicle/sim/physics/imu.h"
#include "vehicle/sim/physics/quadrotor_sim.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::app {

class SimulatedVehicle : public onboard::Airframe {
 public:
  // Hovers at the world's start pose. Seeds: physics/aero from seed, IMU from a derived stream.
  // With realtime, advance() paces simulated time to the wall clock (the operator demo).
  SimulatedVehicle(const sim::World& world, const VehicleConfig& config, uint64_t seed,
                   bool realtime = false);

  // The seams.
  double now_s() const override { return quad_.state().t_s; }
  double tick_s() const override { return dt_s_; }
  // One physics step of 1/physics_rate_hz: inner loop, motors, rigid body, aero, IMU.
  void advance() override;
  std::vector<ImuSample> take_imu() override;
  FlightController& flight_controller() override { return flight_controller_; }
  // Wall time spent integrating (the real-time pacing excluded) [s].
  double physics_wall_s() const { return physics_wall_s_; }

  const RigidBodyState& true_state() const { return quad_.state(); }
  double clearance_m() const { return quad_.clearance(); }
  const sim::QuadrotorSim& physics() const { return quad_; }
  // The IMU's true biases now (truth, for judging an estimator's initialisation).
  const sim::ImuModel& imu_model() const { return imu_model_; }
  // The IMU spike of sim.fault.* acts on the samples above.
  const sim::FaultCounts& fault_counts() const { return imu_faults_.counts(); }
  // The flight is over: a hard impact, or the integration left the finite numbers (a model fault
  // that must end the flight as a crash rather than feed NaN poses to the sensors).
  bool crashed() const { return quad_.crashed() || !finite_; }

 private:
  sim::QuadrotorSim quad_;
  sim::ImuModel imu_model_;
  sim::FaultInjector imu_faults_;
  sim::SimFlightController flight_controller_;
  double dt_s_;
  double imu_period_s_;
  double imu_accumulator_s_ = 0.0;
  std::vector<ImuSample> imu_samples_;  // produced since the last take_imu()
  bool finite_ = true;
  bool realtime_;
  bool pacing_started_ = false;
  std::chrono::steady_clock::time_point wall_start_;
  double physics_wall_s_ = 0.0;
};

RigidBodyState start_hover_state(const sim::World& world);

// Truth for judging flights: the commanded point's place in the tunnel, the frame the tracking
// error is decomposed in, and whether it counts (inside the tunnel's length; in the open world,
// along the same reference line). s_out: arc length along the axis [m].
TunnelFrame tunnel_frame_at(const sim::World& world, const Vec3& p_cmd, double* s_out = nullptr);

}  // namespace tunnelfly::app
