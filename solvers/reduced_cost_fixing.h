// Reduced-cost fixing for the branch-and-cut (branch_and_cut.h): bounds that
// every solution better than the incumbent satisfies, read off the root LP.
//
// Let L be the root LP bound (after its cuts), d its reduced costs, x its
// point, and U the incumbent's cost. For an integer column j at its lower
// bound l_j in the root LP with d_j > 0, moving x_j up by t raises the LP
// bound by at least d_j t, so a solution of cost below U has
//
//   x_j <= l_j + floor((U - L) / d_j),
//
// and symmetrically x_j >= u_j - floor((U - L) / -d_j) for d_j < 0 at the
// upper bound u_j. Tolerances: |d_j| <= 1e-7 counts as zero, x_j within
// 1e-6 of a bound is at it, and the floor is taken of (U - L) / |d_j| +
// 1e-6 (so round-off cannot cut off a solution at the limit).
//
// The search calls this whenever the incumbent improves, with the root
// bounds as tightened so far; only the bounds are the function's, the
// search applies them to its root bounds and to the LP.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace coverwalk {

// The root LP after its cut loop, as reduced-cost fixing reads it.
struct RootLpSolution {
  double bound = -std::numeric_limits<double>::infinity();  // L
  std::vector<double> x;                                    // size n
  std::vector<double> reduced_costs;  // d, size n (lp_backend.h's signs)
};

// New bounds [lo, hi] of column `col` (one side tightened).
struct ColumnTightening {
  int32_t col = -1;
  double lo = 0.0;
  double hi = 0.0;
};

// The integer columns (integer[j] != 0) whose bounds [lo_j, hi_j] the
// argument above tightens, in column order, with their new bounds. None
// when U - L is negative or not finite. lo, hi are the current (root)
// bounds; all spans have size n.
std::vector<ColumnTightening> ReducedCostTightenings(
    const RootLpSolution& root, double incumbent,
    std::span<const uint8_t> integer, std::span<const double> lo,
    std::span<const double> hi);

}  // namespace coverwalk
