// Attacks on the ground's real web server (Civetweb on a loopback port, in this process) with raw
// POSIX sockets: a browser that stops reading, idle and half-sent connections, WebDAV and other
// methods, WebSocket frames that break RFC 6455. The server is fed the way the ground feeds it: a
// pusher thread broadcasts state text at 25 Hz and a 512 KB binary "map" at 5 Hz, and every command
// a client sends is answered with an "ack" to that client (the ground's reply path).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include "ground/web_server.h"
#include "tests/integration/process_harness.h"
#include "tests/integration/raw_socket.h"
#include "tests/integration/ws_test_client.h"

namespace tunnelfly::testing {
namespace {

using nlohmann::json;
const std::string kToken = "0123456789abcdef0123456789abcdef";

double wall_s() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

class WebServerAttackTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = std::filesystem::temp_directory_path() / ("tf_web_" + std::to_string(getpid()));
    std::filesystem::create_directories(root_);
    std::ofstream(root_ / "index.html") << "<html><body>dashboard</body></html>\n";
    port_ = free_local_port();
  }

  void start(ground::WebServerConfig config = {}) {
    config.port = port_;
    config.document_root = root_.string();
    ground::WebHandlers h;
    h.on_text = [this](int id, std::string_view text) {
      const json cmd = json::parse(text, nullptr, false);
      if (cmd.is_object() && server_) {
        server_->send(id, false,
                      json{{"type", "ack"}, {"client_command_id", cmd.value("id", 0)}}.dump());
      }
    };
    server_ = std::make_unique<ground::WebServer>(config, std::move(h), kToken);
  }

  // Broadcasts like the ground: 25 Hz state, every fifth tick a 512 KB binary frame.
  void start_pusher(bool with_map = true) {
    pusher_ = std::thread([this, with_map] {
      const std::string map(512 * 1024, '\x5a');
      for (int k = 0; !stop_.load(); ++k) {
        server_->broadcast(false, json{{"type", "state"}, {"n", k}}.dump());
        pushed_bytes_ += 30;
        if (with_map && k % 5 == 0) {
          server_->broadcast(true, map);
          pushed_bytes_ += map.size();
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(40));
      }
    });
  }

  void TearDown() override {
    stop_ = true;
    if (pusher_.joinable()) pusher_.join();
    server_.reset();
    std::filesystem::remove_all(root_);
  }

  std::string origin() const { return "http://127.0.0.1:" + std::to_string(port_); }

  // Civetweb sends the 101 before the server registers the client: a client may see its
  // handshake done a moment before client_count() counts it.
  bool wait_clients(std::size_t n, double timeout_s = 2.0) const {
    const double end = wall_s() + timeout_s;
    while (server_->client_count() != n && wall_s() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return server_->client_count() == n;
  }

  static std::size_t count_states(const std::vector<json>& ms, double from, double to) {
    std::size_t n = 0;
    for (const json& m : ms) {
      if (!m.is_object() || m.value("type", "") != "state") continue;
      const double t = m.value("_rx_wall_s", 0.0);
      n += t >= from && t < to;
    }
    return n;
  }

  // Sends a command and returns the seconds until its ack arrived (infinity if none in 2 s).
  static double ack_latency_s(WsTestClient& c, int id) {
    const double sent = wall_s();
    c.send_text(json{{"id", id}}.dump());
    double rx = 0.0;
    c.wait_until(
        [&](const std::vector<json>& ms) {
          for (auto it = ms.rbegin(); it != ms.rend(); ++it) {
            if (it->is_object() && it->value("type", "") == "ack" &&
                it->value("client_command_id", 0) == id) {
              rx = it->value("_rx_wall_s", 0.0);
              return true;
            }
          }
          return false;
        },
        2.0);
    return rx > 0.0 ? rx - sent : 1e9;
  }

  std::filesystem::path root_;
  int port_ = 0;
  std::unique_ptr<ground::WebServer> server_;
  std::thread pusher_;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> pushed_bytes_{0};
};

TEST_F(WebServerAttackTest, BrowserThatStopsReadingIsDroppedWhileOthersKeepTheirRate) {
  ground::WebServerConfig config;
  config.max_queued_bytes = 24u << 20;  // the slow client stays long enough to be measured with
  start(config);
  WsTestClient good(port_, kToken, origin());
  ASSERT_TRUE(good.connected()) << good.connect_error();
  RawSocket slow(port_, 4096);  // a tiny window: it stops reading right after the handshake
  ASSERT_TRUE(slow.websocket_handshake(port_, kToken));
  ASSERT_TRUE(wait_clients(2));
  start_pusher();
  const double t0 = wall_s();

  // By t0 + 3 s about 7.5 MB have been pushed: the slow peer's socket buffers (4 MB at most
  // here) are full and its writes are stuck. Measure the good client over the next 3 s.
  std::this_thread::sleep_for(std::chrono::seconds(3));
  double worst_ack_s = 0.0;
  for (int i = 1; i <= 12; ++i) {
    worst_ack_s = std::max(worst_ack_s, ack_latency_s(good, i));
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  const double t1 = wall_s();
  const std::size_t states = count_states(good.messages(), t0 + 3.0, t1);
  const double rate_hz = states / (t1 - t0 - 3.0);
  ASSERT_EQ(server_->client_count(), 2u) << "the slow client must still be there while measured";
  std::printf(
      "[measure] good client %.1f Hz state, worst ack %.0f ms, with a stuck peer; %.1f MB "
      "pushed\n",
      rate_hz, 1e3 * worst_ack_s, pushed_bytes_ / 1e6);
  EXPECT_GE(rate_hz, 15.0);
  EXPECT_LT(worst_ack_s, 1.0);

  // The queue bound (24 MB past the socket buffers, ~10 s at 2.6 MB/s) ends the slow client.
  const double wait_until = wall_s() + 15.0;
  while (server_->client_count() > 1 && wall_s() < wait_until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(server_->client_count(), 1u) << "slow client not dropped";
  EXPECT_TRUE(slow.wait_closed(10.0)) << "the server did not close the slow client's socket";
  EXPECT_LT(ack_latency_s(good, 100), 1.0);
}

TEST_F(WebServerAttackTest, BrowserThatReadsTooSlowlyIsDroppedAtTheQueueBound) {
  start();  // default bound: 8 MB
  WsTestClient good(port_, kToken, origin());
  ASSERT_TRUE(good.connected()) << good.connect_error();
  RawSocket slow(port_, 4096);
  ASSERT_TRUE(slow.websocket_handshake(port_, kToken));
  ASSERT_TRUE(wait_clients(2));
  // 80 KB/s: every write makes progress (no send timeout), yet 2.6 MB/s arrive for it.
  std::atomic<bool> reading{true};
  std::thread reader([&] {
    while (reading.load()) {
      slow.read_up_to(8192, 0.1);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  ::testing::internal::CaptureStderr();
  start_pusher();
  const double t0 = wall_s();
  while (server_->client_count() > 1 && wall_s() < t0 + 15.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const double dropped_after_s = wall_s() - t0;
  const std::string log = ::testing::internal::GetCapturedStderr();
  reading = false;
  reader.join();
  std::printf("[measure] slow reader dropped after %.1f s\n", dropped_after_s);
  EXPECT_EQ(server_->client_count(), 1u);
  EXPECT_NE(log.find("dropped: send queue over 8388608 bytes"), std::string::npos) << log;
  EXPECT_LT(ack_latency_s(good, 1), 1.0);
}

TEST_F(WebServerAttackTest, IdleAndHalfSentConnectionsDoNotLockOutTheOperator) {
  start();
  start_pusher(false);
  std::vector<std::unique_ptr<RawSocket>> attackers;
  for (int i = 0; i < 40; ++i) attackers.push_back(std::make_unique<RawSocket>(port_));
  for (int i = 0; i < 10; ++i) {
    attackers.push_back(std::make_unique<RawSocket>(port_));
    attackers.back()->send_all("GET /index.html HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ");
  }
  for (int i = 0; i < 10; ++i) {  // unauthenticated WebSocket upgrades, never finished
    attackers.push_back(std::make_unique<RawSocket>(port_));
    attackers.back()->send_all("GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\n");
  }
  for (const auto& a : attackers) ASSERT_TRUE(a->ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let the server take them all

  const double t0 = wall_s();
  RawSocket page(port_);
  ASSERT_TRUE(page.send_all(http_request("GET", "/")));
  const std::string answer = page.read_for(5.0, "dashboard");
  const double page_s = wall_s() - t0;
  WsTestClient op(port_, kToken, origin());
  ASSERT_TRUE(op.connected()) << op.connect_error();
  const bool got_state = op.wait_until(
      [](const std::vector<json>& ms) {
        for (const json& m : ms) {
          if (m.is_object() && m.value("type", "") == "state") return true;
        }
        return false;
      },
      5.0);
  const double state_s = wall_s() - t0;
  std::printf("[measure] under 40 idle + 20 half-sent: page in %.0f ms, first state in %.0f ms\n",
              1e3 * page_s, 1e3 * state_s);
  EXPECT_NE(answer.find("200 OK"), std::string::npos) << answer.substr(0, 200);
  EXPECT_NE(answer.find("dashboard"), std::string::npos);
  EXPECT_TRUE(got_state);
  EXPECT_LT(page_s, 1.0);
  EXPECT_LT(state_s, 2.0);

  // The header timeout closes the half-sent requests (request_timeout_ms 3 s by default).
  for (std::size_t i = 40; i < attackers.size(); ++i) {
    EXPECT_TRUE(attackers[i]->wait_closed(6.0)) << "half-sent request " << i << " still open";
  }
}

TEST_F(WebServerAttackTest, WebSocketsBeyondTheCapAreRefusedAndThePageStillLoads) {
  ground::WebServerConfig config;
  start(config);
  std::vector<std::unique_ptr<WsTestClient>> clients;
  int connected = 0;
  for (int i = 0; i < config.max_ws_clients + 8; ++i) {
    clients.push_back(std::make_unique<WsTestClient>(port_, kToken, origin()));
    connected += clients.back()->connected();
  }
  EXPECT_EQ(connected, config.max_ws_clients);
  EXPECT_TRUE(wait_clients(static_cast<std::size_t>(config.max_ws_clients)));
  RawSocket page(port_);
  ASSERT_TRUE(page.send_all(http_request("GET", "/")));
  const double t0 = wall_s();
  const std::string answer = page.read_for(3.0, "dashboard");
  EXPECT_NE(answer.find("dashboard"), std::string::npos);
  EXPECT_LT(wall_s() - t0, 1.0);
  clients.erase(clients.begin());  // a slot frees up: the operator gets in again
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  WsTestClient op(port_, kToken, origin());
  EXPECT_TRUE(op.connected()) << op.connect_error();
}

TEST_F(WebServerAttackTest, OnlyGetAndHeadReachTheStaticFiles) {
  start();
  for (const std::string method : {"PROPFIND", "OPTIONS", "PUT", "DELETE", "MKCOL", "POST"}) {
    RawSocket s(port_);
    ASSERT_TRUE(s.send_all(http_request(method, "/index.html")));
    const std::string answer = s.read_for(3.0);
    EXPECT_EQ(answer.rfind("HTTP/1.1 405", 0), 0u) << method << ": " << answer.substr(0, 300);
    EXPECT_NE(answer.find("Allow: GET, HEAD\r\n"), std::string::npos) << method;
    EXPECT_EQ(answer.find("PROPFIND"), std::string::npos) << method << " advertises WebDAV";
    EXPECT_EQ(answer.find("207"), std::string::npos) << method;
  }
  RawSocket get(port_);
  get.send_all(http_request("GET", "/index.html"));
  EXPECT_NE(get.read_for(3.0, "dashboard").find("dashboard"), std::string::npos);
  RawSocket head(port_);
  head.send_all(http_request("HEAD", "/index.html"));
  const std::string h = head.read_for(3.0);
  EXPECT_EQ(h.rfind("HTTP/1.1 200", 0), 0u) << h;
  EXPECT_EQ(h.find("dashboard"), std::string::npos);
}

TEST_F(WebServerAttackTest, SilentWebSocketIsPingedThenClosed) {
  ground::WebServerConfig config;
  config.ws_idle_timeout_ms = 3000;
  start(config);
  RawSocket silent(port_);
  ASSERT_TRUE(silent.websocket_handshake(port_, kToken));
  RawSocket answering(port_);
  ASSERT_TRUE(answering.websocket_handshake(port_, kToken));
  const std::string ping("\x89\x00", 2);
  // After a third of the timeout both get a ping; one answers every ping it gets.
  EXPECT_NE(silent.read_for(2.5, ping).find(ping), std::string::npos) << "no ping";
  const double t0 = wall_s();
  while (wall_s() < t0 + 5.0) {
    if (answering.read_for(0.2, ping).find(ping) != std::string::npos) {
      answering.send_all(ws_frame(0x8A, ""));
    }
  }
  EXPECT_TRUE(silent.wait_closed(2.0)) << "silent peer still open after the idle timeout";
  EXPECT_FALSE(answering.wait_closed(0.5)) << "a peer answering pings was closed";
  EXPECT_TRUE(wait_clients(1));
}

TEST_F(WebServerAttackTest, ProtocolViolationsCloseTheWebSocket) {
  start();
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"RSV1 set", ws_frame(0xC1, "{}")},
      {"reserved opcode 3", ws_frame(0x83, "{}")},
      {"reserved opcode 0xB", ws_frame(0x8B, "")},
      {"ping of 126 bytes", ws_frame(0x89, std::string(126, 'p'))},
      {"fragmented ping", ws_frame(0x09, "x")},
      {"continuation without a message", ws_frame(0x80, "{}")},
      {"text inside a fragmented text", ws_frame(0x01, "{") + ws_frame(0x81, "{}")},
      {"unmasked text", ws_frame(0x81, "{\"id\":1}", false)},
      {"length 5 in a 16-bit field", std::string("\x81\xfe\x00\x05", 4) + "abcd" + "hello"},
  };
  for (const auto& [what, frames] : bad) {
    RawSocket s(port_);
    ASSERT_TRUE(s.websocket_handshake(port_, kToken)) << what;
    ASSERT_TRUE(s.send_all(frames)) << what;
    EXPECT_TRUE(s.wait_closed(3.0)) << what << ": connection left open";
  }
  // A well-formed client keeps its connection, and its ping is answered with a pong.
  RawSocket s(port_);
  ASSERT_TRUE(s.websocket_handshake(port_, kToken));
  ASSERT_TRUE(s.send_all(ws_frame(0x81, "{\"id\":7}") + ws_frame(0x89, "hi")));
  const std::string got = s.read_for(3.0, std::string("\x8a\x02hi", 4));
  EXPECT_NE(got.find("\"client_command_id\":7"), std::string::npos);
  EXPECT_NE(got.find(std::string("\x8a\x02hi", 4)), std::string::npos) << "no pong";
  EXPECT_FALSE(s.wait_closed(0.5));
}

}  // namespace
}  // namespace tunnelfly::testing
