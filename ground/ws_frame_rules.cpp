#include "ground/ws_frame_rules.h"

namespace tunnelfly::ground {
namespace {

constexpr int kContinuation = 0x0, kBinary = 0x2, kClose = 0x8, kPong = 0xA;

bool reserved(int opcode) { return (opcode > kBinary && opcode < kClose) || opcode > kPong; }

}  // namespace

std::optional<std::string> FrameRules::violation(int bits, std::size_t len) {
  const int opcode = bits & 0x0f;
  const bool fin = (bits & 0x80) != 0;
  if (bits & 0x70) return "RSV bits set without a negotiated extension";
  if (reserved(opcode)) return "reserved opcode " + std::to_string(opcode);
  if (opcode >= kClose) {
    if (!fin) return "fragmented control frame";
    if (len > 125) return "control frame of " + std::to_string(len) + " bytes (at most 125)";
    return std::nullopt;  // control frames may come between fragments
  }
  if (opcode == kContinuation && !in_message_) return "continuation frame outside a message";
  if (opcode != kContinuation && in_message_) return "new message inside a fragmented one";
  in_message_ = !fin;
  return std::nullopt;
}

}  // namespace tunnelfly::ground
