// Memory checks before large allocations (core/memory_budget.h): byte
// formatting, the limit under ulimit -v, and the errors that name the counts
// and the estimate.
#include "core/memory_budget.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <string>

#include "core/errors.h"
#include "tests/test_support.h"

namespace coverwalk {
namespace {

using test::Contains;
using test::ErrorOf;

TEST(MemoryBudget, FormatsBytesInBinaryUnits) {
  EXPECT_EQ(FormatBytes(100), "100 B");
  EXPECT_EQ(FormatBytes(2048), "2.0 KiB");
  EXPECT_EQ(FormatBytes(1.5 * 1024 * 1024 * 1024), "1.5 GiB");
}

TEST(MemoryBudget, LimitIsPositiveAndAtMostThePhysicalMemory) {
  const double physical = static_cast<double>(sysconf(_SC_PHYS_PAGES)) *
                          static_cast<double>(sysconf(_SC_PAGE_SIZE));
  EXPECT_GT(MemoryLimitBytes(), 0.0);
  EXPECT_LE(MemoryLimitBytes(), physical);
}

TEST(MemoryBudget, SmallEstimatesPassAndHugeOnesNameTheirCounts) {
  CheckMemoryEstimate("small", {{"nodes", 1000, 128}});
  const std::string e = ErrorOf([] {
    CheckMemoryEstimate("reader 'x.txt'",
                        {{"nodes", 1e12, 128}, {"arcs", 5, 256}});
  });
  EXPECT_TRUE(Contains(e, "reader 'x.txt': 1000000000000 nodes (~116.4 TiB)"))
      << e;
  EXPECT_TRUE(Contains(e, "5 arcs (~1.2 KiB)")) << e;
  EXPECT_TRUE(Contains(e, "more than this process may use")) << e;
}

TEST(MemoryBudget, AddressSpaceLimitIsTheBindingOneUnderUlimitV) {
  // In a child: 2 GiB of address space; an estimate of 3 GiB is refused
  // naming ulimit -v, 1 GiB passes.
  EXPECT_EXIT(
      {
        struct rlimit r = {};
        r.rlim_cur = r.rlim_max = 2ull << 30;
        if (setrlimit(RLIMIT_AS, &r) != 0) _exit(2);
        if (MemoryLimitBytes() > static_cast<double>(2ull << 30)) _exit(3);
        CheckMemoryEstimate("one", {{"bytes", 1.0 * (1ull << 30), 1.0}});
        try {
          CheckMemoryEstimate("three", {{"bytes", 3.0 * (1ull << 30), 1.0}});
        } catch (const InputError& e) {
          _exit(Contains(e.what(),
                         "2.0 GiB, the address-space limit "
                         "(ulimit -v)")
                    ? 0
                    : 4);
        }
        _exit(5);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace coverwalk
