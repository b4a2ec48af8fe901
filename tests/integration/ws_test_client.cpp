#include "tests/integration/ws_test_client.h"

#include <civetweb.h>

#include <chrono>
#include <cmath>

#include "ground/map_frame.h"

namespace tunnelfly::testing {
namespace {

// The voxel's centre as the dashboard computes it, quantised at 1 mm.
std::array<int, 3> quantise(const ground::Cell& cell, float voxel_size_m) {
  const std::array<float, 3> p = ground::cell_centre(cell, voxel_size_m);
  return {static_cast<int>(std::lround(p[0] * 1000)), static_cast<int>(std::lround(p[1] * 1000)),
          static_cast<int>(std::lround(p[2] * 1000))};
}

}  // namespace

WsTestClient::WsTestClient(int port, const std::string& token, const std::string& origin) {
  mg_init_library(0);
  char error[256] = {0};
  const std::string path = "/ws?token=" + token;
  conn_ = mg_connect_websocket_client("127.0.0.1", port, 0, error, sizeof(error), path.c_str(),
                                      origin.c_str(), &WsTestClient::on_data,
                                      &WsTestClient::on_close, this);
  if (!conn_) error_ = error;
}

WsTestClient::~WsTestClient() {
  if (conn_) {
    mg_websocket_client_write(conn_, MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE, "", 0);
    mg_close_connection(conn_);
  }
}

bool WsTestClient::send_text(const std::string& text) {
  if (!conn_) return false;
  return mg_websocket_client_write(conn_, MG_WEBSOCKET_OPCODE_TEXT, text.data(), text.size()) > 0;
}

int WsTestClient::on_data(mg_connection* conn, int bits, char* data, std::size_t len, void* user) {
  auto* self = static_cast<WsTestClient*>(user);
  const int opcode = bits & 0x0f;
  if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
  if (opcode == MG_WEBSOCKET_OPCODE_PING) {  // as a browser does (the ground closes silent peers)
    mg_websocket_client_write(conn, MG_WEBSOCKET_OPCODE_PONG, data, len);
    return 1;
  }
  if (opcode != MG_WEBSOCKET_OPCODE_TEXT && opcode != MG_WEBSOCKET_OPCODE_BINARY &&
      opcode != MG_WEBSOCKET_OPCODE_CONTINUATION) {
    return 1;
  }
  if (opcode != MG_WEBSOCKET_OPCODE_CONTINUATION) {
    self->partial_.clear();
    self->partial_binary_ = opcode == MG_WEBSOCKET_OPCODE_BINARY;
  }
  self->partial_.append(data, len);
  if (!(bits & 0x80)) return 1;
  std::lock_guard<std::mutex> lock(self->mutex_);
  if (self->partial_binary_) {
    self->apply_frame(self->partial_);
  } else {
    nlohmann::json m = nlohmann::json::parse(self->partial_, nullptr, false);
    if (m.is_object()) {
      m["_rx_wall_s"] =
          std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
              .count();
    }
    self->messages_.push_back(std::move(m));
  }
  self->cv_.notify_all();
  return 1;
}

void WsTestClient::on_close(const mg_connection*, void* user) {
  auto* self = static_cast<WsTestClient*>(user);
  std::lock_guard<std::mutex> lock(self->mutex_);
  self->closed_ = true;
  self->cv_.notify_all();
}

void WsTestClient::apply_frame(const std::string& bytes) {
  std::string error;
  const auto frame = ground::decode_map_frame(bytes, &error);
  if (!frame) {
    ++bad_frames_;
    last_frame_error_ = error;
    return;
  }
  if (frame->kind == ground::MapFrameKind::kFull) voxels_.clear();
  for (const ground::Cell& c : frame->added) voxels_.insert(quantise(c, frame->voxel_size_m));
  for (const ground::Cell& c : frame->removed) voxels_.erase(quantise(c, frame->voxel_size_m));
  map_seq_ = frame->sequence;
  ++map_frames_;
  map_bytes_ += bytes.size();
  map_tfm2_bytes_ += 52 + 12 * (frame->added.size() + frame->removed.size());
}

std::size_t WsTestClient::bad_map_frames(std::string* last_error) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (last_error) *last_error = last_frame_error_;
  return bad_frames_;
}

bool WsTestClient::wait_until(const std::function<bool(const std::vector<nlohmann::json>&)>& pred,
                              double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                      [&] { return pred(messages_); });
}

bool WsTestClient::wait_map(const std::function<bool(std::size_t, uint64_t)>& pred,
                            double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                      [&] { return pred(voxels_.size(), map_seq_); });
}

std::vector<nlohmann::json> WsTestClient::messages() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return messages_;
}

std::set<std::array<int, 3>> WsTestClient::map_voxels() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return voxels_;
}

uint64_t WsTestClient::map_sequence() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return map_seq_;
}

std::size_t WsTestClient::map_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return map_bytes_;
}

std::size_t WsTestClient::map_tfm2_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return map_tfm2_bytes_;
}

std::size_t WsTestClient::map_frames() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return map_frames_;
}

bool WsTestClient::closed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closed_;
}

}  // namespace tunnelfly::testing
