// A minimal fork-join loop: body(i) for i in [0, n) on `threads` threads.
// Work is handed out dynamically, so the body must write only to slot i of
// its outputs; results are then independent of the thread count.
#pragma once

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace coverwalk {

// The CPUs the calling thread may run on (its affinity mask: what taskset,
// numactl, Slurm's task/affinity or a cgroup cpuset allow), at least 1; the
// hardware's thread count when the mask cannot be read. A Slurm task given
// --cpus-per-task=2 on a 64-core node thus sees 2 when Slurm binds tasks to
// their CPUs.
inline int AvailableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) {
    return std::max(1, CPU_COUNT(&set));
  }
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// 0 -> AvailableCores().
inline int ResolveThreadCount(int threads) {
  if (threads > 0) return threads;
  return AvailableCores();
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
