#pragma once
// RFC 6455 section 5 rules on the frames a browser sends that Civetweb 1.15 does not enforce
// (it hands every frame to the data handler): reserved opcodes, RSV bits without an extension,
// control frames over 125 bytes or fragmented, continuations out of place. One per connection.
// The mask bit and length fields are FrameReader's (ground/ws_frame_reader.h).
#include <cstddef>
#include <optional>
#include <string>

namespace tunnelfly::ground {

class FrameRules {
 public:
  // bits: the frame's first byte (FIN, RSV1-3, opcode) as Civetweb passes it; len: payload bytes.
  // Returns why the frame breaks the protocol (the connection must then be closed), or nothing.
  std::optional<std::string> violation(int bits, std::size_t len);

 private:
  bool in_message_ = false;  // a fragmented text/binary message is open
};

}  // namespace tunnelfly::ground
