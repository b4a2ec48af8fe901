#include "vehicle/transport/command_gate.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/params/param_set.h"

namespace tunnelfly::transport {
namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

CommandAck accepted(uint64_t id, std::string reason) {
  return {id, CommandResult::kAccepted, std::move(reason)};
}

CommandAck rejected(uint64_t id, std::string reason) {
  return {id, CommandResult::kRejected, std::move(reason)};
}

}  // namespace

void declare_params(ParamSet& params, CommandGateConfig& config) {
  params.add(&config.speed_min_mps,
             {"transport.gate.speed_min_mps", 0.5, 0.1, 3.0, "m/s",
              "Lowest speed setpoint an operator may set; below ~0.5 m/s the downwash makes the "
              "vehicle shake (paper, tracked-feature spread)"});
  params.add(&config.speed_max_mps,
             {"transport.gate.speed_max_mps", 2.0, 0.1, 3.0, "m/s",
              "Highest speed setpoint an operator may set; wall contact starts above 2.0 m/s in a "
              "0.6 m tunnel (paper: 0% fails up to 2.0, 10% at 2.1)"});
  params.add_int(
      &config.remembered_ids,
      {"transport.gate.remembered_ids", 4096, 16, 1 << 20, "1",
       "Command ids kept to answer duplicates once; far more than a flight issues", true});
}

CommandGate::CommandGate(const CommandGateConfig& config) : config_(config) {
  if (!(config.speed_min_mps > 0.0) || !(config.speed_min_mps <= config.speed_max_mps)) {
    throw std::invalid_argument("CommandGate: speed range [" + fmt(config.speed_min_mps) + ", " +
                                fmt(config.speed_max_mps) +
                                "] m/s must satisfy 0 < speed_min_mps <= speed_max_mps");
  }
  if (config.remembered_ids < 1) {
    throw std::invalid_argument(
        "CommandGate: remembered_ids = " + std::to_string(config.remembered_ids) + " must be >= 1");
  }
}

GateDecision CommandGate::evaluate(const OperatorCommand& command, MissionState state) {
  GateDecision d;
  if (!remember(command.command_id)) {
    d.duplicate = true;
    d.ack = rejected(command.command_id, "duplicate command id, already answered");
    return d;
  }
  d.ack = decide(command, state);
  d.execute = d.ack.result == CommandResult::kAccepted;
  if (d.execute && command.kind == CommandKind::kHold) held_ = true;
  if (d.execute && command.kind == CommandKind::kResume) held_ = false;
  if (d.execute && command.kind == CommandKind::kAbort) held_ = false;
  return d;
}

CommandAck CommandGate::decide(const OperatorCommand& c, MissionState state) {
  const std::string in_state = " in " + std::string(to_string(state));
  switch (c.kind) {
    case CommandKind::kHold:
      return accepted(c.command_id, "hold accepted" + in_state);
    case CommandKind::kAbort:
      return accepted(c.command_id, "abort accepted" + in_state);
    case CommandKind::kConfirmEntrance:
      if (state != MissionState::kAwaitOperator) {
        return rejected(c.command_id,
                        "confirm entrance only in AWAIT_OPERATOR, vehicle is" + in_state);
      }
      return accepted(c.command_id, "entrance confirmed");
    case CommandKind::kSetSpeed:
      if (state == MissionState::kAbort)
        return rejected(c.command_id, "set speed refused in ABORT");
      if (!std::isfinite(c.value) || c.value < config_.speed_min_mps ||
          c.value > config_.speed_max_mps) {
        return rejected(c.command_id, "speed " + fmt(c.value) + " m/s outside [" +
                                          fmt(config_.speed_min_mps) + ", " +
                                          fmt(config_.speed_max_mps) + "] m/s");
      }
      return accepted(c.command_id, "speed set to " + fmt(c.value) + " m/s");
    case CommandKind::kResume:
      if (state == MissionState::kAbort) return rejected(c.command_id, "resume refused in ABORT");
      if (!held_) return rejected(c.command_id, "resume only after a hold");
      return accepted(c.command_id, "resumed" + in_state);
  }
  return rejected(c.command_id, "unknown command kind " + std::to_string(static_cast<int>(c.kind)));
}

bool CommandGate::remember(uint64_t command_id) {
  if (!seen_.insert(command_id).second) return false;
  seen_order_.push_back(command_id);
  while (seen_order_.size() > static_cast<std::size_t>(config_.remembered_ids)) {
    seen_.erase(seen_order_.front());
    seen_order_.pop_front();
  }
  return true;
}

}  // namespace tunnelfly::transport
