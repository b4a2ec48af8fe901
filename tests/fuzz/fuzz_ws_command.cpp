// libFuzzer target: the browser's WebSocket command text as ground/command_parser parses it (the
// first thing every byte an operator's browser sends meets). Checks the parser's promises: it never
// throws or crashes, gives exactly one of command / error, a command it accepts is sane, and its
// error can be sent back as JSON the way StationCore does (dump() throws on invalid UTF-8). The
// seeds carry the right token so mutations get past the token check.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include <nlohmann/json.hpp>

#include "ground/command_parser.h"

namespace {

constexpr std::string_view kToken = "0123456789abcdef0123456789abcdef";

void require(bool ok) {
  if (!ok) std::abort();  // libFuzzer reports it as a crash with the input
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tunnelfly::ground;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const CommandParseResult r = parse_command(text, kToken);
  require(r.command.has_value() != r.error.has_value());
  if (r.error) {
    require(!r.error->code.empty() && !r.error->message.empty());
    (void)nlohmann::json{{"type", "error"}, {"code", r.error->code}, {"message", r.error->message}}
        .dump();
    return 0;
  }
  const ParsedCommand& c = *r.command;
  require(size <= kMaxCommandBytes);
  require(std::isfinite(c.value));
  require(c.client_command_id > 0 && c.client_command_id <= kMaxClientCommandId);
  require(parse_command_kind(command_kind_name(c.kind)) == c.kind);
  return 0;
}
