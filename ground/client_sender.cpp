#include "ground/client_sender.h"

namespace tunnelfly::ground {

ClientSender::ClientSender(std::size_t max_queued_bytes, WriteFn write, DropFn drop)
    : max_queued_bytes_(max_queued_bytes), write_(std::move(write)), drop_(std::move(drop)) {
  writer_ = std::thread([this] { run(); });
}

ClientSender::~ClientSender() { stop(); }

bool ClientSender::enqueue(int opcode, std::shared_ptr<const std::string> data) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (stopping_) return false;
  queued_bytes_ += data->size();
  queue_.push_back({opcode, std::move(data)});
  if (queued_bytes_ > max_queued_bytes_) {
    fail(lock, "send queue over " + std::to_string(max_queued_bytes_) +
                   " bytes (the browser is not reading)");
    return false;
  }
  cv_.notify_all();
  return true;
}

// Marks the client dropped, frees its queue and tells the owner (outside the lock: drop_ closes
// the socket and logs). stop() waits for a drop_ in flight: once the connection is closed its
// socket number may belong to another connection.
void ClientSender::fail(std::unique_lock<std::mutex>& lock, const std::string& reason) {
  const bool first = !dropped_;
  dropped_ = true;
  stopping_ = true;
  queue_.clear();
  queued_bytes_ = 0;
  cv_.notify_all();
  if (!first) return;
  ++drops_in_flight_;
  lock.unlock();
  drop_(reason);
  lock.lock();
  --drops_in_flight_;
  cv_.notify_all();
}

void ClientSender::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (stopping_) return;
    Frame f = std::move(queue_.front());
    queue_.pop_front();
    queued_bytes_ -= f.data->size();
    writing_ = true;
    lock.unlock();
    const bool ok = write_(f.opcode, *f.data);
    lock.lock();
    writing_ = false;
    if (!ok && !stopping_) fail(lock, "write failed (connection broken or send timed out)");
  }
}

void ClientSender::stop() {
  std::unique_lock<std::mutex> lock(mutex_);
  stopping_ = true;
  cv_.notify_all();
  if (writing_ && !dropped_) {
    // The write may be stuck on a peer that does not read: ending the socket ends it.
    dropped_ = true;
    lock.unlock();
    drop_("closed");
    lock.lock();
  }
  cv_.wait(lock, [&] { return drops_in_flight_ == 0; });
  lock.unlock();
  if (writer_.joinable() && writer_.get_id() != std::this_thread::get_id()) writer_.join();
}

bool ClientSender::dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

std::size_t ClientSender::queued_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queued_bytes_;
}

}  // namespace tunnelfly::ground
