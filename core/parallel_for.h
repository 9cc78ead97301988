// A minimal fork-join loop: body(i) for i in [0, n) on `threads` threads.
// Work is handed out dynamically, so the body must write only to slot i of
// its outputs; results are then independent of the thread count.
#pragma once

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace coverwalk {

// 0 -> the hardware's thread count (at least 1).
inline int ResolveThreadCount(int threads) {
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

template <class Body>
void ParallelFor(int n, int threads, Body&& body) {
  const int workers = std::min(ResolveThreadCount(threads), n);
  if (workers <= 1) {
    for (int i = 0; i < n; ++i) body(i);
    return;
  }
  std::atomic<int> next{0};
  auto work = [&] {
    for (int i = next++; i < n; i = next++) body(i);
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (int t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (std::thread& thread : pool) thread.join();
}

}  // namespace coverwalk
