#include "ground/web_server.h"

#include <arpa/inet.h>
#include <civetweb.h>
#include <dirent.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "common/log/log.h"
#include "ground/client_sender.h"
#include "ground/command_parser.h"
#include "ground/ws_session.h"

namespace tunnelfly::ground {
namespace {

bool is_loopback(const std::string& host) { return host == "127.0.0.1" || host == "localhost"; }

// Value of `key` in a query string "a=1&token=xyz" (no percent-decoding: tokens are hex).
std::string query_value(const char* query, std::string_view key) {
  if (!query) return {};
  std::string_view q(query);
  while (!q.empty()) {
    const std::size_t amp = q.find('&');
    const std::string_view pair = q.substr(0, amp);
    if (pair.size() > key.size() && pair.substr(0, key.size()) == key && pair[key.size()] == '=') {
      return std::string(pair.substr(key.size() + 1));
    }
    if (amp == std::string_view::npos) break;
    q.remove_prefix(amp + 1);
  }
  return {};
}

// The server-side socket of a WebSocket Civetweb accepted, found by its address pair. Civetweb
// 1.15 has no call that closes a server connection from another thread (its read loop ends only on
// received data, an error or server stop): shutting the socket down ends both that loop and a write
// stuck on a peer that does not read. -1 if not found (then a drop only stops the writes).
int find_socket(const mg_request_info* ri, int local_port) {
  sockaddr_in peer_want{};
  if (inet_pton(AF_INET, ri->remote_addr, &peer_want.sin_addr) != 1) return -1;
  DIR* dir = opendir("/proc/self/fd");
  if (!dir) return -1;
  int found = -1;
  while (const dirent* e = readdir(dir)) {
    const int fd = std::atoi(e->d_name);
    struct stat st {};
    if (fd <= 2 || fstat(fd, &st) != 0 || !S_ISSOCK(st.st_mode)) continue;
    sockaddr_in local{}, peer{};
    socklen_t n1 = sizeof(local), n2 = sizeof(peer);
    if (getsockname(fd, reinterpret_cast<sockaddr*>(&local), &n1) != 0 ||
        getpeername(fd, reinterpret_cast<sockaddr*>(&peer), &n2) != 0 ||
        local.sin_family != AF_INET || peer.sin_family != AF_INET) {
      continue;
    }
    if (ntohs(local.sin_port) == local_port && ntohs(peer.sin_port) == ri->remote_port &&
        peer.sin_addr.s_addr == peer_want.sin_addr.s_addr) {
      found = fd;
      break;
    }
  }
  closedir(dir);
  return found;
}

// Static files are GET/HEAD only: Civetweb would otherwise answer PROPFIND (207, WebDAV), list
// PUT/DELETE/MKCOL in OPTIONS and try PUT/DELETE against the document root.
int refuse_other_methods(mg_connection* conn) {
  const char* m = mg_get_request_info(conn)->request_method;
  if (std::strcmp(m, "GET") == 0 || std::strcmp(m, "HEAD") == 0) return 0;  // Civetweb serves it
  mg_printf(conn,
            "HTTP/1.1 405 Method Not Allowed\r\nAllow: GET, HEAD\r\nContent-Length: 0\r\n"
            "Connection: close\r\n\r\n");
  return 405;
}

struct Connection {
  int client_id = 0;
  int fd = -1;
  std::shared_ptr<ClientSender> sender;
  std::unique_ptr<WsSession> session;
  bool own_reader = false;  // read_socket() had the socket: Civetweb's reader must not go on
};

}  // namespace

struct WebServer::Impl {
  WebServerConfig config;
  WebHandlers handlers;
  std::string token;
  mg_context* ctx = nullptr;
  // Guards `clients`, `handshakes` and `next_client_id` only; never held while writing to a
  // socket.
  mutable std::mutex mutex;
  std::map<int, std::shared_ptr<ClientSender>> clients;
  // Handshakes accepted by on_connect and not yet ready, with their start time: they count
  // against the cap (parallel handshakes could overshoot it otherwise). One whose handshake
  // failed never reaches on_ready and expires.
  std::map<const mg_connection*, std::chrono::steady_clock::time_point> handshakes;
  int next_client_id = 1;
  std::atomic<bool> stopping{false};  // read_socket() loops end when set

  static int on_connect(const mg_connection* conn, void* cbdata) {
    Impl* self = static_cast<Impl*>(cbdata);
    const mg_request_info* ri = mg_get_request_info(conn);
    const char* origin = mg_get_header(conn, "Origin");
    const char* host = mg_get_header(conn, "Host");
    if (!origin || !self->allowed(origin, host ? host : "")) return 1;  // non-zero: refuse
    if (!tokens_equal(query_value(ri->query_string, "token"), self->token)) return 1;
    if (!self->reserve(conn)) {
      log::warn("WebSocket refused: " + std::to_string(self->config.max_ws_clients) +
                " clients already open");
      return 1;
    }
    return 0;
  }

  bool reserve(const mg_connection* conn) {
    const auto now = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> lock(mutex);
    std::erase_if(handshakes,
                  [&](const auto& h) { return now - h.second > std::chrono::seconds(10); });
    if (clients.size() + handshakes.size() >= static_cast<std::size_t>(config.max_ws_clients)) {
      return false;
    }
    handshakes[conn] = now;
    return true;
  }

  static void on_ready(mg_connection* conn, void* cbdata) {
    Impl* self = static_cast<Impl*>(cbdata);
    auto* c = new Connection();
    mg_set_user_connection_data(conn, c);
    c->fd = find_socket(mg_get_request_info(conn), self->config.port);
    {
      std::lock_guard<std::mutex> lock(self->mutex);
      self->handshakes.erase(conn);
      c->client_id = self->next_client_id++;
      c->sender = self->make_sender(conn, c->client_id, c->fd);
      self->clients[c->client_id] = c->sender;
    }
    c->session = self->make_session(c->client_id, c->sender);
    if (self->handlers.on_open) self->handlers.on_open(c->client_id);
    if (c->fd < 0) {
      log::warn("web client " + std::to_string(c->client_id) +
                ": socket not found, Civetweb reads");
      return;
    }
    // This worker reads the frames itself (Civetweb's reader would start after this returns);
    // then the socket is shut so that Civetweb's reader ends at once and on_close follows.
    c->own_reader = true;
    c->session->read_socket(c->fd, self->stopping);
    shutdown(c->fd, SHUT_RDWR);
  }

  std::unique_ptr<WsSession> make_session(int id, const std::shared_ptr<ClientSender>& sender) {
    WsSession::Callbacks cb;
    cb.on_text = [this, id](std::string_view text) {
      if (handlers.on_text) handlers.on_text(id, text);
    };
    cb.on_refused = [this, id](const std::string& code, const std::string& message) {
      if (handlers.on_refused) handlers.on_refused(id, code, message);
    };
    cb.on_ping = [sender](std::string payload) {
      sender->enqueue(MG_WEBSOCKET_OPCODE_PONG, std::make_shared<std::string>(std::move(payload)));
    };
    cb.send_ping = [sender] {
      sender->enqueue(MG_WEBSOCKET_OPCODE_PING, std::make_shared<std::string>());
    };
    return std::make_unique<WsSession>(id, config.max_message_bytes, config.ws_idle_timeout_ms,
                                       std::move(cb));
  }

  std::shared_ptr<ClientSender> make_sender(mg_connection* conn, int id, int fd) {
    auto write = [conn](int opcode, const std::string& d) {
      const int n = mg_websocket_write(conn, opcode, d.data(), d.size());
      return d.empty() ? n > 0 : n == static_cast<int>(d.size());  // partial: timed out
    };
    auto drop = [id, fd](const std::string& reason) {
      if (reason != "closed") log::warn("web client " + std::to_string(id) + " dropped: " + reason);
      if (fd >= 0) shutdown(fd, SHUT_RDWR);
    };
    return std::make_shared<ClientSender>(config.max_queued_bytes, write, drop);
  }

  // Frames Civetweb parsed: only when the socket was not found (no mask-bit check then), or
  // bytes it buffered before read_socket() took over, which end the connection.
  static int on_data(mg_connection* conn, int bits, char* data, size_t len, void*) {
    auto* c = static_cast<Connection*>(mg_get_user_connection_data(conn));
    if (!c || !c->sender || c->own_reader) return 0;
    return c->session->on_frame(bits, std::string_view(data, len), len, false) ? 1 : 0;
  }

  static void on_close(const mg_connection* conn, void* cbdata) {
    Impl* self = static_cast<Impl*>(cbdata);
    auto* c = static_cast<Connection*>(mg_get_user_connection_data(conn));
    if (!c) return;
    if (c->sender) {
      {
        std::lock_guard<std::mutex> lock(self->mutex);
        self->clients.erase(c->client_id);
      }
      c->sender->stop();  // joins its writer: conn stays valid until Civetweb frees it after this
      if (self->handlers.on_close) self->handlers.on_close(c->client_id);
    }
    delete c;
  }

  bool allowed(std::string_view origin, std::string_view host_header) const {
    const std::string port = std::to_string(config.port);
    if (origin == "http://127.0.0.1:" + port || origin == "http://localhost:" + port) return true;
    if (origin == "http://" + config.host + ":" + port) return true;
    // On a real network the browser names this host as it reached it; the token still applies.
    return config.bind_any && !host_header.empty() &&
           origin == "http://" + std::string(host_header);
  }

  std::shared_ptr<ClientSender> find(int client_id) const {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = clients.find(client_id);
    return it == clients.end() ? nullptr : it->second;
  }

  std::vector<std::shared_ptr<ClientSender>> all() const {
    std::lock_guard<std::mutex> lock(mutex);
    std::vector<std::shared_ptr<ClientSender>> out;
    for (const auto& [id, sender] : clients) out.push_back(sender);
    return out;
  }
};

namespace {

void check_config(const WebServerConfig& config) {
  if (!config.bind_any && !is_loopback(config.host)) {
    throw std::invalid_argument("--http host '" + config.host +
                                "' is not loopback (127.0.0.1): pass --bind-any to listen on a "
                                "network interface");
  }
  if (config.port < 1 || config.port > 65535) {
    throw std::invalid_argument("--http port " + std::to_string(config.port) +
                                " outside [1, 65535]");
  }
  if (config.document_root.empty()) throw std::invalid_argument("web document_root is empty");
  if (config.max_ws_clients < 1 || config.num_threads < config.max_ws_clients + 8) {
    throw std::invalid_argument("web num_threads " + std::to_string(config.num_threads) +
                                " must exceed max_ws_clients " +
                                std::to_string(config.max_ws_clients) + " by 8 or more");
  }
}

mg_context* start_civetweb(const WebServerConfig& config, const std::string& listen) {
  const std::string self_origin = "http://127.0.0.1:" + std::to_string(config.port);
  const std::string threads = std::to_string(config.num_threads);
  const std::string request_timeout = std::to_string(config.request_timeout_ms);
  // clang-format off
  const char* options[] = {
      "listening_ports", listen.c_str(),
      "document_root", config.document_root.c_str(),
      "enable_directory_listing", "no",
      "access_control_allow_origin", self_origin.c_str(),
      "access_control_allow_methods", "GET, HEAD",
      "num_threads", threads.c_str(),
      // Bounds the whole request head (a half-sent request frees its worker) and each write
      // (a peer that stops reading).
      "request_timeout_ms", request_timeout.c_str(),
      "enable_keep_alive", "no",  // an idle keep-alive connection would hold a worker
      // Civetweb writes a WebSocket frame as two send()s, header then payload. With Nagle on,
      // the payload of a small frame (a state) waits for the ACK of its header, which the
      // browser delays by up to 40 ms: that was the state latency's tail (p99 15-32 ms).
      "tcp_nodelay", "1",
      "websocket_timeout_ms", "60000",
      // Pings then reach on_data, which checks them (RFC 6455) and answers them.
      "enable_websocket_ping_pong", "no",
      "additional_header", "X-Content-Type-Options: nosniff",
      "static_file_max_age", "0",
      nullptr};
  // clang-format on
  mg_init_library(0);
  mg_callbacks callbacks{};
  callbacks.begin_request = &refuse_other_methods;
  return mg_start(&callbacks, nullptr, options);
}

}  // namespace

WebServer::WebServer(const WebServerConfig& config, WebHandlers handlers, std::string token)
    : impl_(std::make_unique<Impl>()) {
  check_config(config);
  impl_->config = config;
  impl_->handlers = std::move(handlers);
  impl_->token = std::move(token);
  const std::string listen =
      (config.host == "localhost" ? "127.0.0.1" : config.host) + ":" + std::to_string(config.port);
  impl_->ctx = start_civetweb(config, listen);
  if (!impl_->ctx) {
    throw std::runtime_error("cannot listen on " + listen + " (port in use or no permission)");
  }
  mg_set_websocket_handler(impl_->ctx, "/ws", &Impl::on_connect, &Impl::on_ready, &Impl::on_data,
                           &Impl::on_close, impl_.get());
}

WebServer::~WebServer() {
  impl_->stopping = true;
  if (impl_->ctx) mg_stop(impl_->ctx);
}

void WebServer::send(int client_id, bool binary, const std::string& data) {
  if (const auto sender = impl_->find(client_id)) {
    sender->enqueue(binary ? MG_WEBSOCKET_OPCODE_BINARY : MG_WEBSOCKET_OPCODE_TEXT,
                    std::make_shared<std::string>(data));
  }
}

// One copy of the message shared by every client's queue.
void WebServer::broadcast(bool binary, const std::string& data) {
  const auto senders = impl_->all();
  if (senders.empty()) return;
  const auto shared = std::make_shared<const std::string>(data);
  for (const auto& s : senders) {
    s->enqueue(binary ? MG_WEBSOCKET_OPCODE_BINARY : MG_WEBSOCKET_OPCODE_TEXT, shared);
  }
}

std::size_t WebServer::client_count() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->clients.size();
}

bool WebServer::origin_allowed(std::string_view origin, std::string_view host_header) const {
  return impl_->allowed(origin, host_header);
}

}  // namespace tunnelfly::ground
