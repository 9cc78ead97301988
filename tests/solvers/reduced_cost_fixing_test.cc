// Reduced-cost fixing (solvers/reduced_cost_fixing.h) on hand-made root LP
// data: x_j <= l_j + floor((U - L) / d_j) at the lower bound, the mirror
// image at the upper bound, and the cases that tighten nothing.
#include "solvers/reduced_cost_fixing.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <vector>

namespace coverwalk {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One integer column at root point x with reduced cost d, bounds [lo, hi],
// root bound L = 10.
std::vector<ColumnTightening> Fix(double x, double d, double lo, double hi,
                                  double incumbent, uint8_t integer = 1) {
  const RootLpSolution root{10.0, {x}, {d}};
  const std::vector<uint8_t> is_int = {integer};
  const std::vector<double> l = {lo}, h = {hi};
  return ReducedCostTightenings(root, incumbent, is_int, l, h);
}

TEST(ReducedCostFixing, ColumnAtItsLowerBoundGetsLowerPlusFloorOfSlackOverD) {
  // U - L = 7, d = 2: x <= 0 + floor(3.5) = 3.
  const std::vector<ColumnTightening> t = Fix(0, 2.0, 0, 10, 17.0);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].col, 0);
  EXPECT_EQ(t[0].lo, 0.0);
  EXPECT_EQ(t[0].hi, 3.0);
}

TEST(ReducedCostFixing, ColumnAtItsUpperBoundGetsUpperMinusFloorOfSlackOverD) {
  // U - L = 7, d = -3: x >= 10 - floor(7 / 3) = 8.
  const std::vector<ColumnTightening> t = Fix(10, -3.0, 0, 10, 17.0);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].lo, 8.0);
  EXPECT_EQ(t[0].hi, 10.0);
}

TEST(ReducedCostFixing, SlackBelowTheReducedCostFixesTheColumnAtItsBound) {
  // U - L = 1 < d = 4: x <= 2 + 0 (the binary-like case: fixed).
  const std::vector<ColumnTightening> t = Fix(2, 4.0, 2, 5, 11.0);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].lo, 2.0);
  EXPECT_EQ(t[0].hi, 2.0);
}

TEST(ReducedCostFixing, ExactQuotientIsNotLostToRoundOff) {
  // (U - L) / d = 0.3 / 0.1 is 2.9999999999999996 in doubles; the 1e-6
  // allowance keeps x <= 3, which a solution of cost U may need.
  const RootLpSolution root{0.0, {0.0}, {0.1}};
  const std::vector<uint8_t> is_int = {1};
  const std::vector<double> lo = {0}, hi = {10};
  const std::vector<ColumnTightening> t =
      ReducedCostTightenings(root, 0.3, is_int, lo, hi);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].hi, 3.0);
}

TEST(ReducedCostFixing, NothingWhenTheBoundWouldNotMove) {
  EXPECT_TRUE(Fix(0, 2.0, 0, 3, 17.0).empty());   // already x <= 3
  EXPECT_TRUE(Fix(0, 1.0, 0, 3, 100.0).empty());  // reach beyond hi
}

TEST(ReducedCostFixing, NothingForSmallReducedCostsOrColumnsOffTheirBound) {
  EXPECT_TRUE(Fix(0, 1e-7, 0, 10, 10.5).empty());    // |d| <= 1e-7
  EXPECT_TRUE(Fix(0.5, 2.0, 0, 10, 11.0).empty());   // not at the lower bound
  EXPECT_TRUE(Fix(9.5, -2.0, 0, 10, 11.0).empty());  // not at the upper bound
  EXPECT_TRUE(Fix(0, -2.0, 0, 10, 11.0).empty());    // d < 0 at the lower bound
  EXPECT_TRUE(Fix(0, 2.0, -kInf, 10, 11.0).empty());  // infinite bound
}

TEST(ReducedCostFixing, ContinuousColumnsAreNotTightened) {
  EXPECT_TRUE(Fix(0, 2.0, 0, 10, 11.0, /*integer=*/0).empty());
}

TEST(ReducedCostFixing, NothingWhenTheIncumbentIsBelowTheBoundOrInfinite) {
  EXPECT_TRUE(Fix(0, 2.0, 0, 10, 9.0).empty());  // U < L
  EXPECT_TRUE(Fix(0, 2.0, 0, 10, kInf).empty());
}

TEST(ReducedCostFixing, TighteningsAreListedInColumnOrder) {
  const RootLpSolution root{0.0, {0, 0.5, 4, 0}, {1.0, 1.0, -1.0, 2.0}};
  const std::vector<uint8_t> is_int = {1, 1, 1, 1};
  const std::vector<double> lo = {0, 0, 0, 0}, hi = {4, 4, 4, 4};
  const std::vector<ColumnTightening> t =
      ReducedCostTightenings(root, 2.0, is_int, lo, hi);
  ASSERT_EQ(t.size(), 3u);  // column 1 is off its bounds
  EXPECT_EQ(t[0].col, 0);
  EXPECT_EQ(t[0].hi, 2.0);
  EXPECT_EQ(t[1].col, 2);
  EXPECT_EQ(t[1].lo, 2.0);
  EXPECT_EQ(t[2].col, 3);
  EXPECT_EQ(t[2].hi, 1.0);
}

}  // namespace
}  // namespace coverwalk
