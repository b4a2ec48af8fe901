#pragma once
// Test harness: a plain POSIX TCP client for attacking the ground's web server byte by byte
// (idle sockets, half-sent requests, odd HTTP methods, hand-made WebSocket frames, a reader that
// never reads). No HTTP or WebSocket library in between, so the test controls every byte.
#include <cstdint>
#include <string>

#include "tests/integration/ws_frame.h"

namespace tunnelfly::testing {

class RawSocket {
 public:
  // Connects to 127.0.0.1:port; rcvbuf > 0 sets SO_RCVBUF before connecting (a small window
  // makes a non-reading peer fill up sooner). ok() tells whether the connection was made.
  explicit RawSocket(int port, int rcvbuf = 0);
  ~RawSocket();
  RawSocket(const RawSocket&) = delete;
  RawSocket& operator=(const RawSocket&) = delete;

  bool ok() const { return fd_ >= 0; }
  bool send_all(const std::string& bytes);
  // Reads what arrives within timeout_s (stops early once `until` is seen, if given).
  std::string read_for(double timeout_s, const std::string& until = "");
  // One read of at most max_bytes (waiting up to timeout_s); bytes read, 0 on timeout or close.
  std::size_t read_up_to(std::size_t max_bytes, double timeout_s);
  // Reads and discards until the peer closes; true if that happened within timeout_s.
  bool wait_closed(double timeout_s);

  // Sends a WebSocket upgrade for /ws?token=... with a matching Origin and reads the answer's
  // headers; true on "101".
  bool websocket_handshake(int port, const std::string& token);

 private:
  int fd_ = -1;
};

// A complete HTTP/1.1 request with Connection: close.
std::string http_request(const std::string& method, const std::string& path);

}  // namespace tunnelfly::testing
