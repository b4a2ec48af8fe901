#pragma once
// Validation of operator commands arriving from the browser as JSON text
//   {"token": "...", "kind": "set_speed", "value": 1.2, "command_id": 17}
// Checks, in order: size, JSON syntax, object shape, token, kind, command_id, value. Every refusal
// has a stable code (for tests and the dashboard) and a message naming the field and the limit.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "common/types/mission.h"

namespace tunnelfly::ground {

struct ParsedCommand {
  uint64_t client_command_id = 0;  // the browser's id (unique per browser connection)
  CommandKind kind = CommandKind::kHold;
  double value = 0.0;
};

struct CommandError {
  std::string code;  // too_large, malformed_json, not_an_object, bad_token, unknown_kind,
                     // bad_command_id, bad_value
  std::string message;
  uint64_t client_command_id = 0;  // when it could be read
};

struct CommandParseResult {
  std::optional<ParsedCommand> command;
  std::optional<CommandError> error;
};

constexpr std::size_t kMaxCommandBytes = 4096;
constexpr uint64_t kMaxClientCommandId = (uint64_t{1} << 53);  // exact in a JS number

// Names used on the browser side.
std::string_view command_kind_name(CommandKind kind);
std::optional<CommandKind> parse_command_kind(std::string_view name);

CommandParseResult parse_command(std::string_view text, std::string_view expected_token);

// Length-independent comparison of secrets.
bool tokens_equal(std::string_view a, std::string_view b);

// Token bucket: `rate_per_s` commands per second on average, bursts of `burst`.
class RateLimiter {
 public:
  RateLimiter(double rate_per_s, double burst);
  // True (and one token spent) if a command may pass at time now_s [s, monotonic].
  bool allow(double now_s);

 private:
  double rate_per_s_;
  double burst_;
  double tokens_;
  double last_s_ = -1.0;
};

}  // namespace tunnelfly::ground
