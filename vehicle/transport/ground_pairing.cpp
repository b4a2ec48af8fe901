#include "vehicle/transport/ground_pairing.h"

#include <cstdio>

namespace tunnelfly::transport {
namespace {

// A flood of made-up session ids must not grow memory: past this many, foreign sessions are
// still refused, just no longer reported one by one.
constexpr std::size_t kMaxReported = 64;

}  // namespace

std::string session_text(uint64_t session_id) {
  char text[20];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(session_id));
  return text;
}

PairingVerdict GroundPairing::on_heartbeat(uint64_t session_id, double now_s) {
  PairingVerdict v;
  if (paired_ && *paired_ == session_id) {
    last_rx_s_ = now_s;
    v.accept = true;
    return v;
  }
  if (!paired_) {
    paired_ = session_id;
    last_rx_s_ = now_s;
    v.accept = true;
    v.event = "paired with ground session " + session_text(session_id);
    return v;
  }
  const double silent_s = now_s - last_rx_s_;
  if (silent_s > timeout_s_) {
    v.event = "ground session changed from " + session_text(*paired_) + " to " +
              session_text(session_id) + " after " + std::to_string(static_cast<int>(silent_s)) +
              " s of silence (a restarted ground): paired with the new session";
    v.warning = true;
    paired_ = session_id;
    last_rx_s_ = now_s;
    v.accept = true;
    reported_.erase(session_id);
    return v;
  }
  if (reported_.size() < kMaxReported && reported_.insert(session_id).second) {
    v.warning = true;
    v.event = "a second ground station (session " + session_text(session_id) +
              ") is on the link and is ignored: this vehicle is paired with session " +
              session_text(*paired_);
  }
  return v;
}

PairingVerdict GroundPairing::on_command(uint64_t session_id, std::string* reason_out) {
  PairingVerdict v;
  if (paired_ && *paired_ == session_id) {
    v.accept = true;
    return v;
  }
  const std::string reason =
      paired_ ? "command from ground session " + session_text(session_id) +
                    " refused: this vehicle is paired with session " + session_text(*paired_)
              : "command from ground session " + session_text(session_id) +
                    " refused: no ground paired yet (no heartbeat heard)";
  if (reason_out) *reason_out = reason;
  if (refused_.size() < kMaxReported && refused_.insert(session_id).second) {
    v.warning = true;
    v.event = reason + " (further commands from it are refused without an event)";
  }
  return v;
}

CommandAdmission admit_command(GroundPairing& pairing, uint64_t session_id,
                               const OperatorCommand& command, uint8_t raw_kind, bool kind_valid) {
  CommandAdmission a;
  std::string refused;
  const uint64_t id = command.command_id;
  a.pairing = pairing.on_command(session_id, &refused);
  if (!a.pairing.accept) {
    a.refusal = CommandAck{id, CommandResult::kRejected, refused};
  } else if (!kind_valid) {
    a.unknown_kind = true;
    a.refusal = CommandAck{id, CommandResult::kRejected,
                           "unknown command kind " + std::to_string(raw_kind)};
  } else if (is_internal_issuer(command.issuer)) {
    a.refusal = CommandAck{id, CommandResult::kRejected,
                           "issuer '" + command.issuer + "' is the vehicle's own"};
  }
  return a;
}

}  // namespace tunnelfly::transport
