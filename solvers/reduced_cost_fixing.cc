#include "solvers/reduced_cost_fixing.h"

#include <algorithm>
#include <cmath>

namespace coverwalk {

std::vector<ColumnTightening> ReducedCostTightenings(
    const RootLpSolution& root, double incumbent,
    std::span<const uint8_t> integer, std::span<const double> lo,
    std::span<const double> hi) {
  std::vector<ColumnTightening> out;
  const double slack = incumbent - root.bound;
  if (!(slack >= 0.0) || !std::isfinite(slack)) return out;
  const int32_t n = static_cast<int32_t>(integer.size());
  for (int32_t j = 0; j < n; ++j) {
    if (!integer[j]) continue;
    const double d = root.reduced_costs[static_cast<size_t>(j)];
    if (std::abs(d) <= 1e-7) continue;
    const double reach = std::floor(slack / std::abs(d) + 1e-6);
    double new_lo = lo[j], new_hi = hi[j];
    if (d > 0 && std::isfinite(lo[j]) && std::abs(root.x[j] - lo[j]) <= 1e-6) {
      new_hi = std::min(new_hi, lo[j] + reach);
    } else if (d < 0 && std::isfinite(hi[j]) &&
               std::abs(root.x[j] - hi[j]) <= 1e-6) {
      new_lo = std::max(new_lo, hi[j] - reach);
    } else {
      continue;
    }
    if (new_lo == lo[j] && new_hi == hi[j]) continue;
    out.push_back({j, new_lo, new_hi});
  }
  return out;
}

}  // namespace coverwalk
