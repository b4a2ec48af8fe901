// ClientSender with a fake blocking write: order, the byte bound, and that nothing a caller does
// (enqueue, stop) waits for a write stuck on the network.
#include "ground/client_sender.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace tunnelfly::ground {
namespace {

// A peer whose writes block until it is "shut down" (what the web server's drop does).
struct FakePeer {
  std::mutex m;
  std::condition_variable cv;
  bool blocked = false;
  bool shut = false;
  std::vector<std::string> written;
  std::vector<std::string> drops;

  ClientSender::WriteFn write() {
    return [this](int, const std::string& d) {
      std::unique_lock<std::mutex> lock(m);
      cv.wait(lock, [&] { return !blocked || shut; });
      if (shut) return false;
      written.push_back(d);
      cv.notify_all();
      return true;
    };
  }
  ClientSender::DropFn drop() {
    return [this](const std::string& reason) {
      std::lock_guard<std::mutex> lock(m);
      drops.push_back(reason);
      shut = true;
      cv.notify_all();
    };
  }
  bool wait_written(std::size_t n) {
    std::unique_lock<std::mutex> lock(m);
    return cv.wait_for(lock, std::chrono::seconds(5), [&] { return written.size() >= n; });
  }
};

auto text(const std::string& s) { return std::make_shared<const std::string>(s); }

TEST(ClientSender, WritesInOrder) {
  FakePeer peer;
  ClientSender sender(1000, peer.write(), peer.drop());
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(sender.enqueue(1, text(std::to_string(i))));
  ASSERT_TRUE(peer.wait_written(50));
  for (int i = 0; i < 50; ++i) EXPECT_EQ(peer.written[i], std::to_string(i));
  sender.stop();
  // A healthy peer is never dropped for a failure. stop() itself may close it: the 50th write can
  // still be returning when wait_written() wakes, and a write in flight at stop() is ended by
  // closing the connection (it could be stuck). That race made this test flaky under load.
  for (const std::string& reason : peer.drops) EXPECT_EQ(reason, "closed");
}

TEST(ClientSender, StuckPeerIsDroppedAtTheBoundWithoutBlockingTheCaller) {
  FakePeer peer;
  peer.blocked = true;
  ClientSender sender(10'000, peer.write(), peer.drop());
  const auto t0 = std::chrono::steady_clock::now();
  int accepted = 0;
  while (sender.enqueue(2, text(std::string(1000, 'x')))) ++accepted;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(500));
  EXPECT_GE(accepted, 10);  // the one being written + 10'000 bytes queued
  EXPECT_LE(accepted, 11);
  EXPECT_TRUE(sender.dropped());
  EXPECT_EQ(sender.queued_bytes(), 0u);  // the memory is given back at once
  EXPECT_FALSE(sender.enqueue(1, text("late")));
  sender.stop();
  ASSERT_EQ(peer.drops.size(), 1u);
  EXPECT_NE(peer.drops[0].find("send queue over 10000 bytes"), std::string::npos);
}

TEST(ClientSender, StopEndsAWriteStuckOnThePeer) {
  FakePeer peer;
  peer.blocked = true;
  ClientSender sender(1 << 20, peer.write(), peer.drop());
  sender.enqueue(1, text("stuck"));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // let the writer take it
  sender.stop();  // returns only because drop("closed") unblocked the write
  ASSERT_EQ(peer.drops.size(), 1u);
  EXPECT_EQ(peer.drops[0], "closed");
}

TEST(ClientSender, FailedWriteDropsTheClient) {
  std::atomic<int> drops{0};
  std::string reason;
  ClientSender sender(
      1000, [](int, const std::string&) { return false; },
      [&](const std::string& r) {
        reason = r;
        ++drops;
      });
  sender.enqueue(1, text("a"));
  for (int i = 0; i < 100 && !sender.dropped(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  sender.stop();
  EXPECT_EQ(drops.load(), 1);
  EXPECT_NE(reason.find("write failed"), std::string::npos);
}

}  // namespace
}  // namespace tunnelfly::ground
