#pragma once
// The simulated airframe behind the same seams a real one would use: a FlightController to command,
// IMU samples and (for judging flights only) the true state. The app drives it one physics step at a
// time on simulated time.
#include <cstdint>
#include <optional>

#include "common/types/state.h"
#include "vehicle/app/vehicle_config.h"
#include "vehicle/sim/flight_controller/sim_flight_controller.h"
#include "vehicle/sim/physics/imu.h"
#include "vehicle/sim/physics/quadrotor_sim.h"
#include "vehicle/sim/world/world.h"

namespace tunnelfly::app {

class SimulatedVehicle {
 public:
  // Hovers at the world's start pose. Seeds: physics/aero from seed, IMU from a derived stream.
  SimulatedVehicle(const sim::World& world, const VehicleConfig& config, uint64_t seed);

  FlightController& flight_controller() { return flight_controller_; }
  // Advances physics by one step of 1/physics_rate_hz: inner loop, motors, rigid body, aero, IMU.
  void step();
  double dt_s() const { return dt_s_; }

  const RigidBodyState& true_state() const { return quad_.state(); }
  // The newest IMU sample produced during the last step, if the IMU ticked.
  const std::optional<ImuSample>& imu() const { return imu_sample_; }
  double clearance_m() const { return quad_.clearance(); }
  const sim::QuadrotorSim& physics() const { return quad_; }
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
  std::optional<ImuSample> imu_sample_;
  bool finite_ = true;
};

RigidBodyState start_hover_state(const sim::World& world);

}  // namespace tunnelfly::app
