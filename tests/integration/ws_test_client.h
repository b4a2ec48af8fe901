#pragma once
// Test harness: a WebSocket client (Civetweb's client API) that plays the browser: it keeps every
// JSON message the ground sends and mirrors the voxel map from the binary frames exactly as the
// dashboard does (full frame: replace all; delta: add, then remove). Each JSON message gets the
// wall-clock time it arrived as "_rx_wall_s" (for latency figures).
#include <nlohmann/json.hpp>

#include <array>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <vector>

struct mg_connection;

namespace tunnelfly::testing {

class WsTestClient {
 public:
  // Connects to ws://127.0.0.1:port/ws?token=... with the given Origin header. connected() tells
  // whether the handshake succeeded.
  WsTestClient(int port, const std::string& token, const std::string& origin);
  ~WsTestClient();

  bool connected() const { return conn_ != nullptr; }
  const std::string& connect_error() const { return error_; }
  bool send_text(const std::string& text);

  // Waits until pred(messages) is true; returns false on timeout.
  bool wait_until(const std::function<bool(const std::vector<nlohmann::json>&)>& pred,
                  double timeout_s);
  bool wait_map(const std::function<bool(std::size_t voxels, uint64_t seq)>& pred,
                double timeout_s);
  std::vector<nlohmann::json> messages() const;
  std::set<std::array<int, 3>> map_voxels() const;
  uint64_t map_sequence() const;
  std::size_t map_frames() const;
  std::size_t map_bytes() const;  // binary frame bytes received
  // What the same frames would have taken in the old TFM2 format (52-byte header + 12 bytes a
  // voxel): the benchmarks' baseline.
  std::size_t map_tfm2_bytes() const;
  // Binary frames decode_map_frame refused, and the reason for the last one.
  std::size_t bad_map_frames(std::string* last_error = nullptr) const;
  bool closed() const;

 private:
  static int on_data(mg_connection* conn, int bits, char* data, std::size_t len, void* self);
  static void on_close(const mg_connection* conn, void* self);
  void apply_frame(const std::string& bytes);

  mg_connection* conn_ = nullptr;
  std::string error_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<nlohmann::json> messages_;
  std::set<std::array<int, 3>> voxels_;  // centres quantised at 1 mm
  uint64_t map_seq_ = 0;
  std::size_t map_frames_ = 0;
  std::size_t map_bytes_ = 0;
  std::size_t map_tfm2_bytes_ = 0;
  std::size_t bad_frames_ = 0;
  std::string last_frame_error_;
  bool closed_ = false;
  std::string partial_;  // fragments, touched only by Civetweb's client thread
  bool partial_binary_ = false;
};

}  // namespace tunnelfly::testing
