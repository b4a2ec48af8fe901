#pragma once
// Which ground station this vehicle obeys. DDS Security already keeps processes without the
// ground's identity off the command topic; pairing is the second wall: the vehicle pairs with the
// first ground session whose heartbeat it hears and obeys only that session's commands. Another
// ground session is reported (once) and ignored while the paired one is alive; after the paired
// ground has been silent for the link-loss timeout, the next session to appear is a restarted
// ground and the vehicle re-pairs with it, saying so. Plain logic, no DDS: unit-tested alone.
#include <cstdint>
#include <optional>
#include <set>
#include <string>

#include "common/types/mission.h"

namespace tunnelfly::transport {

struct PairingVerdict {
  bool accept = false;  // treat the heartbeat / obey the command
  bool warning = false; // the event below is a warning (otherwise information)
  std::string event;    // something the operator should know; empty: nothing new
};

class GroundPairing {
 public:
  explicit GroundPairing(double link_loss_timeout_s) : timeout_s_(link_loss_timeout_s) {}

  PairingVerdict on_heartbeat(uint64_t session_id, double now_s);
  // reason_out: why a refused command is refused (for its ack).
  PairingVerdict on_command(uint64_t session_id, std::string* reason_out);

  std::optional<uint64_t> paired() const { return paired_; }

 private:
  double timeout_s_;
  std::optional<uint64_t> paired_;
  double last_rx_s_ = 0.0;
  std::set<uint64_t> reported_;  // foreign heartbeat sessions already reported (bounded)
  std::set<uint64_t> refused_;   // sessions whose refused commands were already reported
};

std::string session_text(uint64_t session_id);  // 16 hex digits, as the ground prints it

// The vehicle's checks on a received command, before the mission's policy (Mission::handle): it
// must come from the paired ground session, name a command kind this vehicle knows (kind_valid;
// raw_kind is the octet as received, for the refusal's reason) and not carry one of the vehicle's
// own issuers (is_internal_issuer).
struct CommandAdmission {
  PairingVerdict pairing;             // its event, if any, is for the operator
  std::optional<CommandAck> refusal;  // set: ack this and do not hand the command on
  bool unknown_kind = false;          // refused for the kind (the session was the paired one)
};
CommandAdmission admit_command(GroundPairing& pairing, uint64_t session_id,
                               const OperatorCommand& command, uint8_t raw_kind, bool kind_valid);

}  // namespace tunnelfly::transport
