#pragma once
// Civetweb behind a small interface: serves the dashboard's static files and the WebSocket /ws.
// The WebSocket handshake is refused unless Origin is this server (a WebSocket is not covered by
// the same-origin policy) and the query carries the right token (?token=...). Large messages are
// reassembled from fragments and refused past a size cap. Civetweb stays in web_server.cpp.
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
  int num_threads = 16;       // Civetweb workers; each open WebSocket holds one
  std::size_t max_message_bytes = 65536;  // reassembled WebSocket messages beyond this are refused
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

  // Safe from any thread; unknown or closed clients are ignored.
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
