#pragma once
// Civetweb behind a small interface: serves the dashboard's static files (GET/HEAD only) and the
// WebSocket /ws. The WebSocket handshake is refused unless Origin is this server (a WebSocket is
// not covered by the same-origin policy), the query carries the right token (?token=...) and
// fewer than max_ws_clients are open. Large messages are reassembled from fragments and refused
// past a size cap; frames that break RFC 6455 close the connection (each WebSocket's worker reads
// its frames itself: ground/ws_session.h). Each client has a bounded
// send queue drained by its own writer thread (ground/client_sender.h): send() and broadcast()
// never wait for the network, and a client that stops reading is dropped. Civetweb stays in
// web_server.cpp.
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

namespace tunnelfly::ground {

struct WebServerConfig {
  std::string host = "127.0.0.1";  // listening address; loopback unless bind_any
  int port = 8080;
  bool bind_any = false;      // allow a non-loopback host (e.g. 0.0.0.0) for a real network
  std::string document_root;  // the built dashboard (web/ in the build tree)
  // Civetweb workers. Each open WebSocket holds one and so does every connection still sending
  // its request headers (for at most request_timeout_ms): far more workers than WebSockets, so
  // idle or half-sent connections cannot take the last one the operator needs.
  int num_threads = 96;
  int max_ws_clients = 8;         // WebSocket handshakes beyond this are refused
  int request_timeout_ms = 3000;  // whole request headers (and a stuck write) within this
  // A WebSocket silent this long is closed (pinged after a third of it; browsers answer pings),
  // so a dead tab's connection does not hold one of the max_ws_clients slots for ever.
  int ws_idle_timeout_ms = 30000;
  std::size_t max_message_bytes = 65536;  // reassembled WebSocket messages beyond this are refused
  // A client whose unsent messages exceed this is dropped (well above a full map of a long
  // tunnel, which a newcomer gets at once).
  std::size_t max_queued_bytes = 8u << 20;
};

struct WebHandlers {
  std::function<void(int client_id)> on_open;
  std::function<void(int client_id, std::string_view text)> on_text;
  std::function<void(int client_id, const std::string& code, const std::string& message)>
      on_refused;
  std::function<void(int client_id)> on_close;
};

class WebServer {
 public:
  // Throws std::invalid_argument for a bad config (naming it) and std::runtime_error when the port
  // cannot be opened.
  WebServer(const WebServerConfig& config, WebHandlers handlers, std::string token);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  // Safe from any thread and never blocks on a client; unknown or closed clients are ignored.
  void send(int client_id, bool binary, const std::string& data);
  void broadcast(bool binary, const std::string& data);
  std::size_t client_count() const;
  // Origins a browser may connect from, e.g. "http://127.0.0.1:8080".
  bool origin_allowed(std::string_view origin, std::string_view host_header) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tunnelfly::ground
