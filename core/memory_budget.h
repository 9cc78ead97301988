// Memory checks before large allocations whose size comes from input.
//
// A count read from a file or implied by a config (nodes, arcs, targets,
// observations, structure nodes for a spacing) is turned into an estimate of
// the bytes the pipeline will hold for it, and compared with what this
// process may use: the smaller of the machine's physical memory and the
// address-space and data limits (ulimit -v / -d). An estimate above it is an
// InputError naming the counts, the estimate and the limit, raised before
// anything large is allocated (instead of std::bad_alloc or the OOM killer
// half-way through a run).
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>

namespace coverwalk {

// One term of an estimate: `count` items of about `bytes_each` bytes.
struct MemoryItem {
  const char* what;  // "structure nodes", "arcs", ...
  double count = 0.0;
  double bytes_each = 0.0;
};

// Bytes this process may allocate: min(physical memory, RLIMIT_AS,
// RLIMIT_DATA) (limits that are unlimited do not count).
double MemoryLimitBytes();

// "12.3 GiB", "512 MiB", "40 KiB", "100 B".
std::string FormatBytes(double bytes);

// Throws InputError "<context>: <count> <what> (~<bytes> at <each> B each)
// + ... needs about <total>, more than this process may use (<limit>,
// <which limit>)" when the sum of the items exceeds MemoryLimitBytes().
void CheckMemoryEstimate(const std::string& context,
                         std::initializer_list<MemoryItem> items);

}  // namespace coverwalk
