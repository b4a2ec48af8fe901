#pragma once
// The simulated RGB-D camera behind the onboard camera seam (vehicle/onboard/airframe.h): renders
// the depth and grey images of the vehicle's true pose when the scheduler asks for them, with the
// sim.fault.* camera blackout (no frame) and depth-noise faults applied as the driver would see
// them.
#include <cstdint>

#include "common/types/state.h"
#include "vehicle/onboard/airframe.h"
#include "vehicle/sim/faults/fault_schedule.h"
#include "vehicle/sim/sensors/rgbd_camera.h"

namespace tunnelfly::app {

class SimulatedCamera : public onboard::RgbdCameraDriver {
 public:
  // `truth` (the simulator's state) and `faults` must outlive the camera.
  SimulatedCamera(const sim::World& world, const sim::RgbdCameraConfig& config, uint64_t seed,
                  const RigidBodyState& truth, sim::FaultInjector& faults);

  double frame_period_s() const override { return 1.0 / config_.rate_hz; }
  bool frame_arrived() override { return !faults_.drop_camera_frame(truth_.t_s); }
  DepthFrame depth() override;
  // Blur follows the real motion: the camera extrapolates the state across the exposure.
  GreyFrame grey() override;

 private:
  sim::RgbdCameraConfig config_;
  sim::RgbdCamera camera_;
  const RigidBodyState& truth_;
  sim::FaultInjector& faults_;
};

}  // namespace tunnelfly::app
