#pragma once
// Splits image rows into contiguous blocks over a fixed team of threads. Each block writes only its
// own rows, so the result is the same for any thread count. The team lives as long as the camera:
// a frame is 4-5 row passes (depth, 3 blur sub-frames, exposure), and starting threads for each
// pass cost more than the short passes of a 320x240 image gain.
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tunnelfly::sim {

class RowWorkers {
 public:
  using BlockFn = std::function<void(int row_begin, int row_end)>;

  // threads >= 1: the caller runs the first block, threads - 1 helpers the others.
  explicit RowWorkers(int threads);
  ~RowWorkers();
  RowWorkers(const RowWorkers&) = delete;
  RowWorkers& operator=(const RowWorkers&) = delete;

  // Runs fn over [0, height) in blocks and returns when all are done; an exception thrown by any
  // block is rethrown here (the first one).
  void run(int height, const BlockFn& fn);
  int threads() const { return static_cast<int>(helpers_.size()) + 1; }

 private:
  void helper_loop(int index);
  void stop_helpers();
  void run_block(int index, int blocks);

  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const BlockFn* job_ = nullptr;
  int height_ = 0, blocks_ = 1, pending_ = 0;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace tunnelfly::sim
