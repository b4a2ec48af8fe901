// libFuzzer target: what an operator's browser sends, twice per input: (1) as a command text for
// ground/command_parser, (2) as the raw bytes of its WebSocket (ground/ws_session: FrameReader,
// RFC 6455 rules, reassembly under the cap), each message again into the parser. Checks the
// promises: nothing throws or crashes, the parser gives exactly one of command / error, a command
// it accepts is sane, its error can be sent back as JSON the way StationCore does (dump() throws
// on invalid UTF-8), and no message or ping payload exceeds its cap. The seeds carry the right
// token so mutations get past the token check, some of them as masked frames.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "common/log/log.h"
#include "ground/command_parser.h"
#include "ground/ws_frame_reader.h"
#include "ground/ws_session.h"

namespace {

constexpr std::string_view kToken = "0123456789abcdef0123456789abcdef";

void require(bool ok) {
  if (!ok) std::abort();  // libFuzzer reports it as a crash with the input
}

void check_command(std::string_view text) {
  using namespace tunnelfly::ground;
  const CommandParseResult r = parse_command(text, kToken);
  require(r.command.has_value() != r.error.has_value());
  if (r.error) {
    require(!r.error->code.empty() && !r.error->message.empty());
    (void)nlohmann::json{{"type", "error"}, {"code", r.error->code}, {"message", r.error->message}}
        .dump();
    return;
  }
  const ParsedCommand& c = *r.command;
  require(text.size() <= kMaxCommandBytes);
  require(std::isfinite(c.value));
  require(c.client_command_id > 0 && c.client_command_id <= kMaxClientCommandId);
  require(parse_command_kind(command_kind_name(c.kind)) == c.kind);
}

// The bytes as a client's frame stream, fed in pieces of 1..64 bytes (the sizes come from the
// input) as recv() would split them.
void check_frames(const std::uint8_t* data, std::size_t size) {
  using namespace tunnelfly::ground;
  constexpr std::size_t kCap = 4096;
  WsSession::Callbacks cb;
  cb.on_text = [](std::string_view text) {
    require(text.size() <= kCap);
    check_command(text);
  };
  cb.on_ping = [](std::string payload) { require(payload.size() <= 125); };
  WsSession session(1, kCap, 30000, cb);
  FrameReader reader(kCap);
  for (std::size_t pos = 0; pos < size;) {
    const std::size_t n = std::min<std::size_t>(1 + data[pos] % 64, size - pos);
    reader.feed(reinterpret_cast<const char*>(data + pos), n);
    pos += n;
    while (auto f = reader.next()) {
      require(f->skipped || f->payload.size() == f->length);
      if (!session.on_frame(f->bits, f->payload, f->length, f->skipped)) return;
    }
    if (!reader.error().empty()) return;
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  tunnelfly::log::set_level(tunnelfly::log::Level::kError);  // violations are logged as warnings
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  check_command(std::string_view(reinterpret_cast<const char*>(data), size));
  check_frames(data, size);
  return 0;
}
