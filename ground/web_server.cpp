#include "ground/web_server.h"

#include <civetweb.h>

#include <map>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "ground/command_parser.h"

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

struct Connection {
  int client_id = 0;
  std::string partial;  // fragments of the message being received
  bool partial_binary = false;
  bool overflow = false;  // current message exceeded the cap: drop until FIN
};

}  // namespace

struct WebServer::Impl {
  WebServerConfig config;
  WebHandlers handlers;
  std::string token;
  mg_context* ctx = nullptr;
  mutable std::mutex mutex;
  std::map<int, mg_connection*> clients;
  int next_client_id = 1;

  static int on_connect(const mg_connection* conn, void* cbdata) {
    Impl* self = static_cast<Impl*>(cbdata);
    const mg_request_info* ri = mg_get_request_info(conn);
    const char* origin = mg_get_header(conn, "Origin");
    const char* host = mg_get_header(conn, "Host");
    if (!origin || !self->allowed(origin, host ? host : "")) return 1;  // non-zero: refuse
    if (!tokens_equal(query_value(ri->query_string, "token"), self->token)) return 1;
    auto* c = new Connection();
    {
      std::lock_guard<std::mutex> lock(self->mutex);
      c->client_id = self->next_client_id++;
    }
    mg_set_user_connection_data(conn, c);
    return 0;
  }

  static void on_ready(mg_connection* conn, void* cbdata) {
    Impl* self = static_cast<Impl*>(cbdata);
    auto* c = static_cast<Connection*>(mg_get_user_connection_data(conn));
    {
      std::lock_guard<std::mutex> lock(self->mutex);
      self->clients[c->client_id] = conn;
    }
    if (self->handlers.on_open) self->handlers.on_open(c->client_id);
  }

  static int on_data(mg_connection* conn, int bits, char* data, size_t len, void* cbdata) {
    Impl* self = static_cast<Impl*>(cbdata);
    auto* c = static_cast<Connection*>(mg_get_user_connection_data(conn));
    if (!c) return 1;
    const int opcode = bits & 0x0f;
    const bool fin = (bits & 0x80) != 0;
    if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
    if (opcode == MG_WEBSOCKET_OPCODE_PING || opcode == MG_WEBSOCKET_OPCODE_PONG) return 1;
    if (opcode == MG_WEBSOCKET_OPCODE_TEXT || opcode == MG_WEBSOCKET_OPCODE_BINARY) {
      c->partial.clear();
      c->overflow = false;
      c->partial_binary = opcode == MG_WEBSOCKET_OPCODE_BINARY;
    }
    if (!c->overflow) {
      if (c->partial.size() + len > self->config.max_message_bytes) {
        c->overflow = true;
        c->partial.clear();
      } else {
        c->partial.append(data, len);
      }
    }
    if (!fin) return 1;
    if (c->overflow) {
      if (self->handlers.on_refused) {
        self->handlers.on_refused(
            c->client_id, "too_large",
            "message exceeds " + std::to_string(self->config.max_message_bytes) + " bytes");
      }
    } else if (c->partial_binary) {
      if (self->handlers.on_refused) {
        self->handlers.on_refused(c->client_id, "binary_not_accepted",
                                  "commands are JSON text messages");
      }
    } else if (self->handlers.on_text) {
      self->handlers.on_text(c->client_id, c->partial);
    }
    c->partial.clear();
    c->overflow = false;
    return 1;
  }

  static void on_close(const mg_connection* conn, void* cbdata) {
    Impl* self = static_cast<Impl*>(cbdata);
    auto* c = static_cast<Connection*>(mg_get_user_connection_data(conn));
    if (!c) return;
    {
      std::lock_guard<std::mutex> lock(self->mutex);
      self->clients.erase(c->client_id);
    }
    if (self->handlers.on_close) self->handlers.on_close(c->client_id);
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

  void write(mg_connection* conn, bool binary, const std::string& data) {
    mg_websocket_write(conn, binary ? MG_WEBSOCKET_OPCODE_BINARY : MG_WEBSOCKET_OPCODE_TEXT,
                       data.data(), data.size());
  }
};

WebServer::WebServer(const WebServerConfig& config, WebHandlers handlers, std::string token)
    : impl_(std::make_unique<Impl>()) {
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
  impl_->config = config;
  impl_->handlers = std::move(handlers);
  impl_->token = std::move(token);

  const std::string listen =
      (config.host == "localhost" ? "127.0.0.1" : config.host) + ":" + std::to_string(config.port);
  const std::string self_origin = "http://127.0.0.1:" + std::to_string(config.port);
  const std::string threads = std::to_string(config.num_threads);
  const char* options[] = {"listening_ports",
                           listen.c_str(),
                           "document_root",
                           config.document_root.c_str(),
                           "enable_directory_listing",
                           "no",
                           "access_control_allow_origin",
                           self_origin.c_str(),
                           "num_threads",
                           threads.c_str(),
                           "websocket_timeout_ms",
                           "3600000",
                           "enable_websocket_ping_pong",
                           "yes",
                           "additional_header",
                           "X-Content-Type-Options: nosniff",
                           "static_file_max_age",
                           "0",
                           nullptr};
  mg_init_library(0);
  mg_callbacks callbacks{};
  impl_->ctx = mg_start(&callbacks, nullptr, options);
  if (!impl_->ctx) {
    throw std::runtime_error("cannot listen on " + listen + " (port in use or no permission)");
  }
  mg_set_websocket_handler(impl_->ctx, "/ws", &Impl::on_connect, &Impl::on_ready, &Impl::on_data,
                           &Impl::on_close, impl_.get());
}

WebServer::~WebServer() {
  if (impl_->ctx) mg_stop(impl_->ctx);
}

void WebServer::send(int client_id, bool binary, const std::string& data) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const auto it = impl_->clients.find(client_id);
  if (it != impl_->clients.end()) impl_->write(it->second, binary, data);
}

void WebServer::broadcast(bool binary, const std::string& data) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (const auto& [id, conn] : impl_->clients) impl_->write(conn, binary, data);
}

std::size_t WebServer::client_count() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->clients.size();
}

bool WebServer::origin_allowed(std::string_view origin, std::string_view host_header) const {
  return impl_->allowed(origin, host_header);
}

}  // namespace tunnelfly::ground
