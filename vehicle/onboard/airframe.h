#pragma once
// The hardware seams of the onboard stack: everything the scheduler (onboard_stack.h) knows of the
// vehicle it runs on. The simulator implements them in vehicle/app (simulated_vehicle.h); a real
// airframe implements the same three with its IMU, its flight-controller link and its RGB-D camera.
// No ground truth crosses these seams: what a real driver cannot deliver is not here.
#include <optional>
#include <vector>

#include "common/types/sensor.h"
#include "common/types/state.h"

namespace tunnelfly::onboard {

// The airframe's clock, inertial sensor and actuation.
class Airframe {
 public:
  virtual ~Airframe() = default;
  // The vehicle's clock [s]: simulated time in simulation, the hardware clock on a real airframe.
  virtual double now_s() const = 0;
  // The scheduler's base tick [s]: every onboard rate is a whole number of ticks.
  virtual double tick_s() const = 0;
  // Lets one tick pass: the simulator integrates the physics over it (pacing itself to the wall
  // clock in real-time mode); a hardware driver blocks until the tick has elapsed.
  virtual void advance() = 0;
  // IMU samples that arrived since the last call, oldest first.
  virtual std::vector<ImuSample> take_imu() = 0;
  virtual FlightController& flight_controller() = 0;
};

// The RGB-D camera. A real driver has both images of a frame in hand when it arrives; the simulator
// renders them on demand, so the scheduler asks only for the images some module needs.
class RgbdCameraDriver {
 public:
  virtual ~RgbdCameraDriver() = default;
  virtual double frame_period_s() const = 0;
  // Called once per frame period: whether a frame arrived now (false: the camera delivered
  // nothing, e.g. a USB dropout). The images below are this frame's.
  virtual bool frame_arrived() = 0;
  virtual DepthFrame depth() = 0;
  virtual GreyFrame grey() = 0;
};

}  // namespace tunnelfly::onboard
