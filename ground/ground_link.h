#pragma once
// The ground side of the DDS link: readers for everything the vehicle sends, writers for commands
// and the ground heartbeat. Plain C++ API; DDS stays in ground_link.cpp.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/messages/samples.h"

namespace tunnelfly::ground {

template <class T>
struct FromVehicle {
  std::string vehicle_id;
  T sample;
  double source_wall_s = 0.0;  // DDS source timestamp (vehicle wall clock) [s since the epoch]
};

// Everything taken from DDS in one wait.
struct GroundInbox {
  std::vector<FromVehicle<messages::StateSample>> states;
  std::vector<FromVehicle<messages::MapSample>> maps;
  std::vector<FromVehicle<messages::TrajectorySample>> trajectories;
  std::vector<FromVehicle<messages::MarkerSample>> markers;
  std::vector<FromVehicle<messages::EntranceSample>> entrances;
  std::vector<FromVehicle<messages::EventSample>> events;
  std::vector<messages::AckSample> acks;
  std::vector<messages::HeartbeatSample> heartbeats;
  bool empty() const;
};

class GroundLink {
 public:
  // Throws std::runtime_error if DDS cannot start.
  explicit GroundLink(int domain_id);
  ~GroundLink();
  GroundLink(const GroundLink&) = delete;
  GroundLink& operator=(const GroundLink&) = delete;

  // Blocks up to timeout_s for data, then takes everything available.
  GroundInbox wait_and_take(double timeout_s);
  // Thread-safe (DDS writers are). Return false when dds_write failed; *error gets the code.
  bool send_command(const messages::CommandSample& command, std::string* error = nullptr);
  bool send_heartbeat(const messages::HeartbeatSample& heartbeat, std::string* error = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tunnelfly::ground
