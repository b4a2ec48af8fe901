#pragma once
// The running ground station: DDS (GroundLink) + logic (StationCore) + HTTP/WebSocket (WebServer),
// with one DDS thread. run() returns when stop() is called (e.g. from a signal handler thread).
#include <atomic>
#include <memory>
#include <string>

#include "ground/station_core.h"
#include "ground/web_server.h"

namespace tunnelfly::ground {

struct GroundStationConfig {
  StationConfig station;
  WebServerConfig web;
  int domain_id = 0;
  std::string token;  // empty: generate one
};

// 32 hex characters from std::random_device.
std::string generate_token();

class GroundStation {
 public:
  explicit GroundStation(const GroundStationConfig& config);
  ~GroundStation();

  const std::string& token() const;
  // Blocks: takes DDS data, ticks the core, sends heartbeats, until stop().
  void run();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tunnelfly::ground
