#pragma once
// Test helper: the bytes of one client WebSocket frame, header-only so that unit tests of the
// ground's frame reader and the raw-socket attack tests build frames the same way.
#include <cstdint>
#include <string>

namespace tunnelfly::testing {

// First byte `bits` (FIN/RSV/opcode), minimal length field, masked unless masked == false.
inline std::string ws_frame(int bits, const std::string& payload, bool masked = true) {
  std::string f(1, static_cast<char>(bits));
  const unsigned char mask_bit = masked ? 0x80 : 0x00;
  const std::size_t n = payload.size();
  if (n < 126) {
    f += static_cast<char>(mask_bit | n);
  } else if (n <= 0xffff) {
    f += static_cast<char>(mask_bit | 126);
    f += static_cast<char>(n >> 8);
    f += static_cast<char>(n & 0xff);
  } else {
    f += static_cast<char>(mask_bit | 127);
    for (int i = 7; i >= 0; --i)
      f += static_cast<char>((static_cast<uint64_t>(n) >> (8 * i)) & 0xff);
  }
  const char key[4] = {0x12, 0x34, 0x56, 0x78};
  if (masked) f.append(key, 4);
  for (std::size_t i = 0; i < n; ++i)
    f += masked ? static_cast<char>(payload[i] ^ key[i % 4]) : payload[i];
  return f;
}

}  // namespace tunnelfly::testing
