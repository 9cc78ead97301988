// Facts about ParallelFor, the fork-join loop under the roadmap batches, the
// walk verifier's legs and the Cgl jobs; the tsan preset runs these under
// ThreadSanitizer.
#include "core/parallel_for.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <thread>
#include <vector>

namespace coverwalk {
namespace {

TEST(ParallelFor, ZeroMeansTheAvailableCoresAndAPositiveCountIsKept) {
  EXPECT_GE(ResolveThreadCount(0), 1);
  EXPECT_EQ(ResolveThreadCount(0), AvailableCores());
  EXPECT_LE(AvailableCores(),
            std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  EXPECT_EQ(ResolveThreadCount(1), 1);
  EXPECT_EQ(ResolveThreadCount(7), 7);
}

TEST(ParallelFor, AvailableCoresFollowsTheAffinityMask) {
  // A thread bound to one CPU (as taskset -c or Slurm's task binding binds
  // a task) sees one core.
  int seen = -1;
  std::thread bound([&] {
    cpu_set_t one;
    CPU_ZERO(&one);
    cpu_set_t current;
    ASSERT_EQ(sched_getaffinity(0, sizeof(current), &current), 0);
    for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
      if (CPU_ISSET(cpu, &current)) {
        CPU_SET(cpu, &one);
        break;
      }
    }
    ASSERT_EQ(sched_setaffinity(0, sizeof(one), &one), 0);
    seen = AvailableCores();
  });
  bound.join();
  EXPECT_EQ(seen, 1);
  EXPECT_EQ(ResolveThreadCount(0), AvailableCores());
}

TEST(ParallelFor, CallsTheBodyOnceForEveryIndexWhateverTheThreadCount) {
  for (const int threads : {1, 2, 3, 8}) {
    for (const int n : {0, 1, 2, 5, 1000}) {
      // Each call writes only its own slot, as the contract asks.
      std::vector<int> calls(n, 0);
      std::vector<std::thread::id> who(n);
      ParallelFor(n, threads, [&](int i) {
        ++calls[i];
        who[i] = std::this_thread::get_id();
      });
      EXPECT_EQ(calls, std::vector<int>(n, 1))
          << "threads " << threads << ", n " << n;
      const std::set<std::thread::id> distinct(who.begin(), who.end());
      EXPECT_LE(static_cast<int>(distinct.size()), std::max(1, std::min(threads, n)))
          << "threads " << threads << ", n " << n;
    }
  }
}

TEST(ParallelFor, OneWorkerRunsEveryIndexInOrderOnTheCallingThread) {
  std::vector<int> order;
  std::vector<std::thread::id> who;
  ParallelFor(4, 1, [&](int i) {
    order.push_back(i);
    who.push_back(std::this_thread::get_id());
  });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(std::set<std::thread::id>(who.begin(), who.end()),
            std::set<std::thread::id>{std::this_thread::get_id()});
  // More threads than indices: one index, so one worker, the caller.
  who.clear();
  ParallelFor(1, 4, [&](int) { who.push_back(std::this_thread::get_id()); });
  EXPECT_EQ(who, std::vector<std::thread::id>{std::this_thread::get_id()});
}

TEST(ParallelFor, ResultsReadAfterItReturnsAreTheWorkersWrites) {
  // Heavier bodies than a counter so that both workers take indices; the
  // sums are read on the calling thread after the join.
  constexpr int kN = 64;
  std::vector<double> sums(kN, 0.0);
  ParallelFor(kN, 2, [&](int i) {
    double s = 0;
    for (int k = 1; k <= 20000; ++k) s += 1.0 / (static_cast<double>(k) + i);
    sums[i] = s;
  });
  for (int i = 0; i < kN; ++i) {
    double s = 0;
    for (int k = 1; k <= 20000; ++k) s += 1.0 / (static_cast<double>(k) + i);
    EXPECT_EQ(sums[i], s) << "index " << i;
  }
}

}  // namespace
}  // namespace coverwalk
