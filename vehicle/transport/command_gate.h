#pragma once
// Validates operator commands against the mission state and the configured limits, and produces the
// ack the vehicle sends back. Plain C++ (no DDS): the mission wires it between VehicleLink and its
// inbox, and it is unit-tested on its own.
//
// Rules: hold and abort are always accepted; confirm-entrance only in AWAIT_OPERATOR; set-speed
// only with a finite value inside [speed_min_mps, speed_max_mps] and not after an abort; resume
// only after an accepted hold and not after an abort. A command id seen before is answered once
// only: the duplicate is neither executed nor acked again.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <unordered_set>

#include "common/types/mission.h"

namespace tunnelfly {
class ParamSet;
}

namespace tunnelfly::transport {

struct CommandGateConfig {
  double speed_min_mps = 0.5;  // accepted speed setpoint range [m/s]
  double speed_max_mps = 2.0;
  int remembered_ids = 4096;  // command ids kept for duplicate detection
};

// Declares transport.gate.* parameters with defaults, ranges and reasons.
void declare_params(ParamSet& params, CommandGateConfig& config);

struct GateDecision {
  bool duplicate = false;  // seen before: do not execute, do not ack again
  bool execute = false;    // hand the command to the mission
  CommandAck ack;          // send this (unless duplicate)
};

class CommandGate {
 public:
  // Throws std::invalid_argument when the speed range is empty or not positive.
  explicit CommandGate(const CommandGateConfig& config);

  GateDecision evaluate(const OperatorCommand& command, MissionState state);

  bool held() const { return held_; }
  // The mission left the hold by itself (e.g. it aborted): resume is no longer meaningful.
  void clear_hold() { held_ = false; }
  const CommandGateConfig& config() const { return config_; }

 private:
  bool remember(uint64_t command_id);  // false if already seen
  CommandAck decide(const OperatorCommand& command, MissionState state);

  CommandGateConfig config_;
  bool held_ = false;
  std::unordered_set<uint64_t> seen_;
  std::deque<uint64_t> seen_order_;
};

}  // namespace tunnelfly::transport
