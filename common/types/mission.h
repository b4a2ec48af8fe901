#pragma once
// Mission states and operator decisions: shared by the mission state machine, the DDS adapter and the
// ground station, so either side can land first. The wire form is in common/messages (IDL).
#include <cstdint>
#include <string>
#include <string_view>

namespace tunnelfly {

// Pre-tunnel: INIT -> TAKEOFF_HOVER -> LOCALISE_ENTRANCE -> AWAIT_OPERATOR -> APPROACH;
// intra-tunnel: IN_TUNNEL <-> RECOVER (stopped in known free space, mapping and replanning until a
// plan succeeds) -> STUCK after a bounded time; post-tunnel: EXIT -> HOVER. ABORT from anywhere
// (hold outside, or decelerate to a stop inside), for safety or by the operator.
enum class MissionState : uint8_t {
  kInit = 0,
  kTakeoffHover = 1,
  kLocaliseEntrance = 2,
  kAwaitOperator = 3,
  kApproach = 4,
  kInTunnel = 5,
  kExit = 6,
  kHover = 7,
  kAbort = 8,
  kRecover = 9,
  kStuck = 10,
};

constexpr std::string_view to_string(MissionState s) {
  switch (s) {
    case MissionState::kInit: return "INIT";
    case MissionState::kTakeoffHover: return "TAKEOFF_HOVER";
    case MissionState::kLocaliseEntrance: return "LOCALISE_ENTRANCE";
    case MissionState::kAwaitOperator: return "AWAIT_OPERATOR";
    case MissionState::kApproach: return "APPROACH";
    case MissionState::kInTunnel: return "IN_TUNNEL";
    case MissionState::kExit: return "EXIT";
    case MissionState::kHover: return "HOVER";
    case MissionState::kAbort: return "ABORT";
    case MissionState::kRecover: return "RECOVER";
    case MissionState::kStuck: return "STUCK";
  }
  return "UNKNOWN";
}

enum class CommandKind : uint8_t {
  kConfirmEntrance = 0,
  kSetSpeed = 1,     // value = desired speed [m/s]
  kHold = 2,
  kAbort = 3,
  kResume = 4,
};

// The names the dashboard's JSON and the logs use.
constexpr std::string_view to_string(CommandKind k) {
  switch (k) {
    case CommandKind::kConfirmEntrance: return "confirm_entrance";
    case CommandKind::kSetSpeed: return "set_speed";
    case CommandKind::kHold: return "hold";
    case CommandKind::kAbort: return "abort";
    case CommandKind::kResume: return "resume";
  }
  return "unknown";
}

// Issuers of the commands the vehicle gives itself (--auto-confirm; the hold on a link loss before
// the tunnel). A command from the network may not carry them: duplicates are told apart by
// (issuer, id), so a forged "link-loss" #1 would make the vehicle's own later hold a duplicate.
inline constexpr std::string_view kIssuerAutoConfirm = "auto-confirm";
inline constexpr std::string_view kIssuerLinkLoss = "link-loss";
constexpr bool is_internal_issuer(std::string_view issuer) {
  return issuer == kIssuerAutoConfirm || issuer == kIssuerLinkLoss;
}

enum class CommandResult : uint8_t { kAccepted = 0, kRejected = 1, kInProgress = 2 };

struct OperatorCommand {
  uint64_t command_id = 0;  // unique per issuer; duplicates are acked once
  CommandKind kind = CommandKind::kHold;
  double value = 0.0;
  std::string issuer;
};

struct CommandAck {
  uint64_t command_id = 0;
  CommandResult result = CommandResult::kRejected;
  std::string reason;
};

}  // namespace tunnelfly
