#pragma once
// Splits image rows into contiguous blocks over a few threads. Each block writes only its own
// rows, so the result is the same for any thread count.
#include <algorithm>
#include <thread>
#include <vector>

namespace tunnelfly::sim {

template <typename RowBlockFn>
void for_row_blocks(int height, int threads, const RowBlockFn& fn) {
  const int n = std::clamp(threads, 1, std::max(1, height));
  if (n == 1) {
    fn(0, height);
    return;
  }
  std::vector<std::thread> workers;
  workers.reserve(n - 1);
  for (int i = 1; i < n; ++i) {
    workers.emplace_back([&fn, i, n, height] { fn(height * i / n, height * (i + 1) / n); });
  }
  fn(0, height / n);
  for (std::thread& w : workers) w.join();
}

}  // namespace tunnelfly::sim
