#pragma once
// Incremental parser of the WebSocket frames a browser sends (RFC 6455 section 5.2), used instead
// of Civetweb's reader, which does not check the mask bit, does not pass it on, and allocates
// whatever length a header declares (up to 2 GB) before the data handler sees the frame. This
// one refuses unmasked frames and non-minimal or oversized length fields, and skips (does not
// buffer) a payload over the cap, so memory per connection stays within max_payload + one read.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace tunnelfly::ground {

struct WsFrame {
  int bits = 0;              // the first byte: FIN, RSV1-3, opcode
  std::uint64_t length = 0;  // declared payload length
  bool skipped = false;      // over the cap: the payload is discarded, `payload` is empty
  std::string payload;       // unmasked
};

class FrameReader {
 public:
  explicit FrameReader(std::size_t max_payload) : max_payload_(max_payload) {}

  void feed(const char* data, std::size_t n);
  // The next complete frame (a skipped one as soon as its header is read), or nothing until more
  // bytes arrive or after a violation (then error() says what).
  std::optional<WsFrame> next();
  const std::string& error() const { return error_; }

 private:
  // Header length and payload length if the buffer holds a whole valid header; 0 otherwise.
  std::size_t parse_header(std::uint64_t* length);

  std::size_t max_payload_;
  std::string buf_;
  std::uint64_t skip_ = 0;  // payload bytes of a skipped frame still to discard
  std::string error_;
};

}  // namespace tunnelfly::ground
