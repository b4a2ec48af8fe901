#include "ground/command_parser.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace tunnelfly::ground {
namespace {

using nlohmann::json;

CommandParseResult fail(std::string code, std::string message, uint64_t id = 0) {
  CommandParseResult r;
  r.error = CommandError{std::move(code), std::move(message), id};
  return r;
}

// A JSON number that is a whole positive integer <= 2^53.
std::optional<uint64_t> read_command_id(const json& v) {
  if (v.is_number_unsigned()) {
    const uint64_t id = v.get<uint64_t>();
    if (id >= 1 && id <= kMaxClientCommandId) return id;
    return std::nullopt;
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (std::isfinite(d) && d >= 1.0 && d <= static_cast<double>(kMaxClientCommandId) &&
        std::floor(d) == d) {
      return static_cast<uint64_t>(d);
    }
  }
  return std::nullopt;
}

// At most max_bytes of s, cut before a UTF-8 continuation byte: the message is sent back as JSON,
// and nlohmann's dump() throws on a split character (found by tests/fuzz/fuzz_ws_command).
std::string utf8_prefix(const std::string& s, std::size_t max_bytes) {
  if (s.size() <= max_bytes) return s;
  std::size_t n = max_bytes;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  return s.substr(0, n);
}

}  // namespace

// The names are common/types/mission.h's (the vehicle's logs and events use the same).
std::string_view command_kind_name(CommandKind kind) { return to_string(kind); }

std::optional<CommandKind> parse_command_kind(std::string_view name) {
  for (CommandKind k : {CommandKind::kConfirmEntrance, CommandKind::kSetSpeed, CommandKind::kHold,
                        CommandKind::kAbort, CommandKind::kResume}) {
    if (command_kind_name(k) == name) return k;
  }
  return std::nullopt;
}

bool tokens_equal(std::string_view a, std::string_view b) {
  unsigned diff = a.size() == b.size() ? 0u : 1u;
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char ca = i < a.size() ? a[i] : 0;
    const unsigned char cb = i < b.size() ? b[i] : 0;
    diff |= static_cast<unsigned>(ca ^ cb);
  }
  return diff == 0;
}

CommandParseResult parse_command(std::string_view text, std::string_view expected_token) {
  if (text.size() > kMaxCommandBytes) {
    return fail("too_large", "command of " + std::to_string(text.size()) +
                                 " bytes exceeds the limit of " + std::to_string(kMaxCommandBytes) +
                                 " bytes");
  }
  const json doc = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return fail("malformed_json", "command is not valid JSON");
  if (!doc.is_object()) return fail("not_an_object", "command must be a JSON object");

  uint64_t id = 0;
  if (auto it = doc.find("command_id"); it != doc.end()) id = read_command_id(*it).value_or(0);

  const auto token = doc.find("token");
  if (token == doc.end() || !token->is_string() ||
      !tokens_equal(token->get_ref<const std::string&>(), expected_token)) {
    return fail("bad_token", "missing or wrong token", id);
  }
  const auto kind_field = doc.find("kind");
  if (kind_field == doc.end() || !kind_field->is_string()) {
    return fail("unknown_kind", "field 'kind' must be a string", id);
  }
  const auto kind = parse_command_kind(kind_field->get_ref<const std::string&>());
  if (!kind) {
    return fail("unknown_kind",
                "unknown kind '" + utf8_prefix(kind_field->get<std::string>(), 40) +
                    "' (confirm_entrance, set_speed, hold, abort, resume)",
                id);
  }
  if (id == 0) {
    return fail("bad_command_id", "field 'command_id' must be an integer in [1, 2^53]");
  }
  ParsedCommand c{id, *kind, 0.0};
  const auto value = doc.find("value");
  if (*kind == CommandKind::kSetSpeed) {
    if (value == doc.end() || !value->is_number() || !std::isfinite(value->get<double>())) {
      return fail("bad_value", "set_speed needs a finite number 'value' [m/s]", id);
    }
    c.value = value->get<double>();
  } else if (value != doc.end() && !value->is_null() && !value->is_number()) {
    return fail("bad_value", "field 'value' must be a number when given", id);
  }
  CommandParseResult r;
  r.command = c;
  return r;
}

RateLimiter::RateLimiter(double rate_per_s, double burst)
    : rate_per_s_(rate_per_s), burst_(burst), tokens_(burst) {
  if (!(rate_per_s > 0.0) || !(burst >= 1.0)) {
    throw std::invalid_argument("RateLimiter: rate_per_s = " + std::to_string(rate_per_s) +
                                " must be > 0 and burst = " + std::to_string(burst) +
                                " must be >= 1");
  }
}

bool RateLimiter::allow(double now_s) {
  if (last_s_ >= 0.0 && now_s > last_s_) {
    tokens_ = std::min(burst_, tokens_ + (now_s - last_s_) * rate_per_s_);
  }
  if (last_s_ < 0.0 || now_s > last_s_) last_s_ = now_s;
  if (tokens_ < 1.0) return false;
  tokens_ -= 1.0;
  return true;
}

}  // namespace tunnelfly::ground
