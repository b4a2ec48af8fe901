#include "vehicle/sim/sensors/row_parallel.h"

#include <algorithm>

namespace tunnelfly::sim {

RowWorkers::RowWorkers(int threads) {
  const int n = std::max(1, threads);
  helpers_.reserve(static_cast<size_t>(n - 1));
  try {
    for (int i = 1; i < n; ++i) helpers_.emplace_back([this, i] { helper_loop(i); });
  } catch (...) {
    stop_helpers();  // joinable threads must not be destroyed
    throw;
  }
}

RowWorkers::~RowWorkers() { stop_helpers(); }

void RowWorkers::stop_helpers() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : helpers_) t.join();
  helpers_.clear();
}

void RowWorkers::run_block(int index, int blocks) {
  try {
    if (index < blocks) (*job_)(height_ * index / blocks, height_ * (index + 1) / blocks);
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = std::current_exception();
  }
}

void RowWorkers::run(int height, const BlockFn& fn) {
  const int blocks = std::clamp(threads(), 1, std::max(1, height));
  if (blocks == 1) {
    fn(0, height);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    height_ = height;
    blocks_ = blocks;
    pending_ = static_cast<int>(helpers_.size());
    error_ = nullptr;
    ++generation_;
  }
  start_.notify_all();
  run_block(0, blocks);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return pending_ == 0; });
  job_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

void RowWorkers::helper_loop(int index) {
  std::uint64_t seen = 0;
  for (;;) {
    int blocks = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      blocks = blocks_;
    }
    run_block(index, blocks);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --pending_;
    }
    done_.notify_one();
  }
}

}  // namespace tunnelfly::sim
