#include "core/memory_budget.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "core/errors.h"

namespace coverwalk {

namespace {

// The binding limit and its name.
double Limit(const char** name) {
  double limit = std::numeric_limits<double>::infinity();
  *name = "the machine's physical memory";
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) {
    limit = static_cast<double>(pages) * static_cast<double>(page);
  }
  struct rlimit r = {};
  if (getrlimit(RLIMIT_AS, &r) == 0 && r.rlim_cur != RLIM_INFINITY &&
      static_cast<double>(r.rlim_cur) < limit) {
    limit = static_cast<double>(r.rlim_cur);
    *name = "the address-space limit (ulimit -v)";
  }
  if (getrlimit(RLIMIT_DATA, &r) == 0 && r.rlim_cur != RLIM_INFINITY &&
      static_cast<double>(r.rlim_cur) < limit) {
    limit = static_cast<double>(r.rlim_cur);
    *name = "the data-segment limit (ulimit -d)";
  }
  return limit;
}

}  // namespace

double MemoryLimitBytes() {
  const char* name = nullptr;
  return Limit(&name);
}

std::string FormatBytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 5) {
    bytes /= 1024.0;
    ++u;
  }
  char text[64];
  std::snprintf(text, sizeof text, u == 0 ? "%.0f %s" : "%.1f %s", bytes,
                units[u]);
  return text;
}

void CheckMemoryEstimate(const std::string& context,
                         std::initializer_list<MemoryItem> items) {
  double total = 0.0;
  for (const MemoryItem& item : items) {
    total += std::max(0.0, item.count) * item.bytes_each;
  }
  const char* which = nullptr;
  const double limit = Limit(&which);
  if (!(total > limit)) return;
  std::ostringstream msg;
  msg << context << ": ";
  bool first = true;
  for (const MemoryItem& item : items) {
    if (item.count <= 0.0) continue;
    if (!first) msg << " + ";
    first = false;
    if (item.count < 9e18 && item.count == std::floor(item.count)) {
      msg << static_cast<int64_t>(item.count);
    } else {
      msg << item.count;
    }
    msg << " " << item.what << " (~"
        << FormatBytes(item.count * item.bytes_each) << ")";
  }
  msg << " need about " << FormatBytes(total)
      << " of memory, more than this process may use (" << FormatBytes(limit)
      << ", " << which << ")";
  throw InputError(msg.str());
}

}  // namespace coverwalk
