#include "ground/ws_session.h"

#include <poll.h>
#include <sys/socket.h>

#include <cerrno>
#include <chrono>
#include <vector>

#include "common/log/log.h"
#include "ground/ws_frame_reader.h"

namespace tunnelfly::ground {
namespace {

constexpr int kText = 0x1, kBinary = 0x2, kClose = 0x8, kPing = 0x9, kPong = 0xA;

}  // namespace

WsSession::WsSession(int client_id, std::size_t max_message_bytes, int idle_timeout_ms,
                     Callbacks callbacks)
    : client_id_(client_id),
      max_message_bytes_(max_message_bytes),
      idle_timeout_ms_(idle_timeout_ms),
      callbacks_(std::move(callbacks)) {}

bool WsSession::on_frame(int bits, std::string_view payload, std::uint64_t length, bool skipped) {
  const std::size_t len = length > SIZE_MAX ? SIZE_MAX : static_cast<std::size_t>(length);
  if (const auto bad = rules_.violation(bits, len)) {
    log::warn("web client " + std::to_string(client_id_) + " closed: " + *bad);
    return false;
  }
  const int opcode = bits & 0x0f;
  if (opcode == kClose) return false;
  if (opcode == kPing) {
    if (callbacks_.on_ping) callbacks_.on_ping(std::string(payload));
    return true;
  }
  if (opcode == kPong) return true;
  assemble(opcode, (bits & 0x80) != 0, payload, skipped);
  return true;
}

// Appends a data frame to the message being received and hands over complete messages.
void WsSession::assemble(int opcode, bool fin, std::string_view data, bool skipped) {
  if (opcode == kText || opcode == kBinary) {
    partial_.clear();
    overflow_ = false;
    partial_binary_ = opcode == kBinary;
  }
  if (!overflow_) {
    if (skipped || partial_.size() + data.size() > max_message_bytes_) {
      overflow_ = true;
      partial_.clear();
    } else {
      partial_.append(data);
    }
  }
  if (!fin) return;
  if (overflow_) {
    refuse("too_large", "message exceeds " + std::to_string(max_message_bytes_) + " bytes");
  } else if (partial_binary_) {
    refuse("binary_not_accepted", "commands are JSON text messages");
  } else if (callbacks_.on_text) {
    callbacks_.on_text(partial_);
  }
  partial_.clear();
  overflow_ = false;
}

void WsSession::refuse(const std::string& code, const std::string& message) {
  if (callbacks_.on_refused) callbacks_.on_refused(code, message);
}

std::string WsSession::read_socket(int fd, const std::atomic<bool>& stop) {
  FrameReader reader(max_message_bytes_);
  std::vector<char> buf(16384);
  using Clock = std::chrono::steady_clock;
  const auto idle = std::chrono::milliseconds(idle_timeout_ms_);
  auto last_rx = Clock::now(), last_ping = last_rx;
  while (!stop.load()) {
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, 200);
    if (r < 0 && errno != EINTR) return "poll failed";
    if (r <= 0) {
      const auto now = Clock::now();
      if (now - last_rx > idle) {
        log::warn("web client " + std::to_string(client_id_) + " closed: silent for " +
                  std::to_string(idle_timeout_ms_) + " ms");
        return "idle";
      }
      if (now - last_rx > idle / 3 && now - last_ping > idle / 3 && callbacks_.send_ping) {
        callbacks_.send_ping();
        last_ping = now;
      }
      continue;
    }
    const ssize_t n = ::recv(fd, buf.data(), buf.size(), 0);
    if (n == 0) return "closed by the peer";
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) continue;
      return "receive failed";
    }
    last_rx = Clock::now();
    reader.feed(buf.data(), static_cast<std::size_t>(n));
    while (auto f = reader.next()) {
      if (!on_frame(f->bits, f->payload, f->length, f->skipped)) return "closed";
    }
    if (!reader.error().empty()) {
      log::warn("web client " + std::to_string(client_id_) + " closed: " + reader.error());
      return reader.error();
    }
  }
  return "server stopping";
}

}  // namespace tunnelfly::ground
