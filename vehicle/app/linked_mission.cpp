#include "vehicle/app/linked_mission.h"

#include <chrono>
#include <thread>

#include "vehicle/app/ground_bridge.h"
#include "vehicle/transport/vehicle_link.h"

namespace tunnelfly::app {

MissionResult fly_mission_linked(const sim::World& world, const VehicleConfig& config,
                                 const MissionOptions& options, const std::string& vehicle_id) {
  transport::VehicleLinkConfig link_config = config.link;
  link_config.vehicle_id = vehicle_id;
  // The slider range the ground offers is the range the mission accepts.
  link_config.speed_min_mps = config.onboard.mission.speed_min_mps;
  link_config.speed_max_mps = config.onboard.mission.speed_max_mps;
  transport::VehicleLink link(link_config);
  GroundBridge bridge(config.bridge, link, vehicle_id);
  MissionFlight flight(world, config, options);
  const double period = 1.0 / config.bridge.service_rate_hz;
  double next_service = 0.0;
  while (flight.step()) {
    if (flight.now_s() >= next_service) {
      bridge.service(flight.stack());
      next_service = flight.now_s() + period;
    }
  }
  flight.write_map_file();
  const MissionResult result = flight.result();
  const auto linger_end =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(config.bridge.linger_s);
  while (std::chrono::steady_clock::now() < linger_end) {
    bridge.service(flight.stack());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return result;
}

}  // namespace tunnelfly::app
