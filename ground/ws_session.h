#pragma once
// The receiving side of one browser's WebSocket: frames -> RFC 6455 checks (FrameRules) ->
// messages reassembled under a size cap -> callbacks. read_socket() reads the frames from the
// socket itself (FrameReader: mask bit, length fields, no allocation beyond the cap); on_frame()
// also serves frames Civetweb has already parsed. Any violation closes the connection.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "ground/ws_frame_rules.h"

namespace tunnelfly::ground {

class WsSession {
 public:
  struct Callbacks {
    std::function<void(std::string_view text)> on_text;
    std::function<void(const std::string& code, const std::string& message)> on_refused;
    std::function<void(std::string payload)> on_ping;  // answer with a pong of this payload
    std::function<void()> send_ping;                   // the peer has been silent a while
  };

  // idle_timeout_ms: a peer silent this long is closed; it is pinged after a third of it (a
  // browser answers pings by itself), so only a dead or stalled peer is silent that long.
  WsSession(int client_id, std::size_t max_message_bytes, int idle_timeout_ms, Callbacks callbacks);

  // One frame (bits: FIN, RSV, opcode; length: declared payload length; skipped: payload over
  // the cap, not read). False when the connection must close (close frame or a violation).
  bool on_frame(int bits, std::string_view payload, std::uint64_t length, bool skipped);
  // Reads and handles frames from the socket until the peer closes, breaks the protocol, stays
  // silent past the idle timeout, the socket fails or `stop` is set (checked every 200 ms).
  // Returns why it ended.
  std::string read_socket(int fd, const std::atomic<bool>& stop);

 private:
  void assemble(int opcode, bool fin, std::string_view data, bool skipped);
  void refuse(const std::string& code, const std::string& message);

  int client_id_;
  std::size_t max_message_bytes_;
  int idle_timeout_ms_;
  Callbacks callbacks_;
  FrameRules rules_;
  std::string partial_;  // fragments of the message being received
  bool partial_binary_ = false;
  bool overflow_ = false;  // current message exceeded the cap: drop until FIN
};

}  // namespace tunnelfly::ground
