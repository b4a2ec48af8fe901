#include "ground/ws_frame_reader.h"

#include <algorithm>

namespace tunnelfly::ground {

void FrameReader::feed(const char* data, std::size_t n) {
  if (!error_.empty()) return;
  const std::size_t dropped = static_cast<std::size_t>(std::min<std::uint64_t>(skip_, n));
  skip_ -= dropped;
  buf_.append(data + dropped, n - dropped);
}

std::size_t FrameReader::parse_header(std::uint64_t* length) {
  if (buf_.size() < 2) return 0;
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(buf_[i]); };
  if (!(byte(1) & 0x80)) {
    error_ = "unmasked client frame";
    return 0;
  }
  const unsigned len7 = byte(1) & 0x7f;
  const std::size_t extra = len7 == 126 ? 2 : len7 == 127 ? 8 : 0;
  if (buf_.size() < 2 + extra + 4) return 0;
  std::uint64_t n = len7;
  if (extra > 0) {
    n = 0;
    for (std::size_t i = 0; i < extra; ++i) n = (n << 8) | byte(2 + i);
  }
  // Minimal encoding (RFC 6455 5.2); a 64-bit length has its top bit clear.
  if ((len7 == 126 && n < 126) || (len7 == 127 && (n <= 0xffff || (n >> 63) != 0))) {
    error_ = "length field of " + std::to_string(n) + " not minimally encoded or too large";
    return 0;
  }
  *length = n;
  return 2 + extra + 4;
}

std::optional<WsFrame> FrameReader::next() {
  if (!error_.empty() || skip_ > 0) return std::nullopt;
  std::uint64_t length = 0;
  const std::size_t header = parse_header(&length);
  if (header == 0) return std::nullopt;
  WsFrame f;
  f.bits = static_cast<unsigned char>(buf_[0]);
  f.length = length;
  if (length > max_payload_) {
    f.skipped = true;
    const std::uint64_t here = std::min<std::uint64_t>(length, buf_.size() - header);
    skip_ = length - here;
    buf_.erase(0, header + static_cast<std::size_t>(here));
    return f;
  }
  if (buf_.size() < header + length) return std::nullopt;
  const char* mask = buf_.data() + header - 4;
  f.payload.resize(static_cast<std::size_t>(length));
  for (std::size_t i = 0; i < f.payload.size(); ++i) {
    f.payload[i] = static_cast<char>(buf_[header + i] ^ mask[i & 3]);
  }
  buf_.erase(0, header + static_cast<std::size_t>(length));
  return f;
}

}  // namespace tunnelfly::ground
