#pragma once
// The operator link: the thin adapter between the onboard stack and the DDS link. Publishes
// telemetry from a running OnboardStack at bounded rates, feeds operator commands into the
// mission's one inbox and sends their acks, and applies the link-loss policy. It knows the stack,
// not the simulator, so a real airframe's loop uses it as the simulated one does. Single threaded:
// call service() between ticks.
#include <cstdint>
#include <string>

#include "vehicle/app/ground_bridge_config.h"
#include "vehicle/onboard/onboard_stack.h"
#include "vehicle/transport/vehicle_link.h"

namespace tunnelfly::app {

class GroundBridge {
 public:
  GroundBridge(const GroundBridgeConfig& config, transport::VehicleLink& link,
               const std::string& vehicle_id);
  // Publishes what is due at the stack's current time, takes commands, heartbeats.
  void service(onboard::OnboardStack& flight);

 private:
  void publish_state(onboard::OnboardStack& flight, double t);
  void publish_map(onboard::OnboardStack& flight, double t);
  void publish_entrance(const onboard::OnboardStack& flight, double t);
  void publish_plan(const onboard::OnboardStack& flight, double t);
  void publish_events(onboard::OnboardStack& flight);
  void take_commands(onboard::OnboardStack& flight);
  void watch_link(onboard::OnboardStack& flight, double t);

  GroundBridgeConfig config_;
  transport::VehicleLink& link_;
  std::string vehicle_id_;
  double next_state_s_ = 0.0, next_map_s_ = 0.0, next_entrance_s_ = 0.0;
  double published_plan_start_s_ = -1.0;
  uint64_t trajectory_id_ = 0;
  bool link_was_lost_ = false;
  bool link_ever_up_ = false;
  uint64_t link_command_id_ = 0;
};

}  // namespace tunnelfly::app
