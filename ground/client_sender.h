#pragma once
// One browser's outgoing messages: a queue bounded in bytes, drained by a writer thread of its own.
// A browser that stops reading then blocks only its own writer: the broadcaster (and with it the
// DDS loop and the ground's heartbeats) only ever enqueues. Past the byte bound the client is
// dropped: the queue is cleared and `drop` is called once with the reason (the web server closes
// the socket, which also ends a write stuck on it).
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace tunnelfly::ground {

class ClientSender {
 public:
  // Blocking write of one whole frame; false when the connection is broken.
  using WriteFn = std::function<bool(int opcode, const std::string& data)>;
  using DropFn = std::function<void(const std::string& reason)>;

  ClientSender(std::size_t max_queued_bytes, WriteFn write, DropFn drop);
  ~ClientSender();  // stop()
  ClientSender(const ClientSender&) = delete;
  ClientSender& operator=(const ClientSender&) = delete;

  // Never waits for the network. False if the client is (now) dropped or stopped.
  bool enqueue(int opcode, std::shared_ptr<const std::string> data);
  // Ends the writer (a write in progress is ended through drop("closed")) and joins it.
  void stop();
  bool dropped() const;
  std::size_t queued_bytes() const;

 private:
  struct Frame {
    int opcode;
    std::shared_ptr<const std::string> data;
  };
  void run();
  void fail(std::unique_lock<std::mutex>& lock, const std::string& reason);

  const std::size_t max_queued_bytes_;
  WriteFn write_;
  DropFn drop_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Frame> queue_;
  std::size_t queued_bytes_ = 0;
  bool stopping_ = false;
  bool dropped_ = false;
  bool writing_ = false;
  int drops_in_flight_ = 0;  // drop_ calls running outside the lock
  std::thread writer_;
};

}  // namespace tunnelfly::ground
