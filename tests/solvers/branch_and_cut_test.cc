// The project's branch-and-cut (solvers/branch_and_cut.h) on a catalogue of
// small MIPs with hand-checked optima and on random small MIPs, every test
// parameterised over the LP backends {clp, ipopt} and cross-checked against
// CBC (solvers/cbc_reference.h). Feasibility of returned solutions is
// checked here, independently of the solver, against rows, bounds and
// integrality.
#include "solvers/branch_and_cut.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iomanip>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "core/errors.h"
#include "core/interrupt.h"
#include "solvers/cbc_reference.h"
#include "solvers/lp_backend.h"
#include "solvers/lp_model.h"
#include "tests/solvers/lp_catalogue.h"
#include "tests/test_support.h"

namespace coverwalk {
namespace {

using testing::LpRng;
using testing::T;

constexpr double kRelTol = 1e-6;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Scale(double a, double b = 0.0) {
  return std::max({1.0, std::abs(a), std::abs(b)});
}
bool Near(double a, double b, double rel = kRelTol) {
  return std::abs(a - b) <= rel * Scale(a, b);
}

// "" when x satisfies the rows, the column bounds and the integrality of
// `p` within tol (scaled by max(1, |value|)), else the first violation.
std::string Violation(const MixedIntegerProblem& p, std::span<const double> x,
                      double tol = 1e-6) {
  const LpModel& lp = p.lp;
  if (static_cast<int32_t>(x.size()) != lp.num_cols()) return "wrong size";
  for (int32_t j = 0; j < lp.num_cols(); ++j) {
    const double s = tol * Scale(x[j]);
    if (!(x[j] >= lp.col_lo(j) - s && x[j] <= lp.col_hi(j) + s)) {
      return "column " + std::to_string(j) +
             " out of bounds: " + std::to_string(x[j]);
    }
    if (p.integer[j] && std::abs(x[j] - std::round(x[j])) > tol) {
      return "column " + std::to_string(j) +
             " not integral: " + std::to_string(x[j]);
    }
  }
  std::vector<double> ax(static_cast<size_t>(lp.num_rows()), 0.0);
  for (size_t e = 0; e < lp.entry_rows().size(); ++e) {
    ax[lp.entry_rows()[e]] += lp.entry_values()[e] * x[lp.entry_cols()[e]];
  }
  for (int32_t i = 0; i < lp.num_rows(); ++i) {
    const double s = tol * Scale(ax[i]);
    if (ax[i] < lp.row_lo(i) - s || ax[i] > lp.row_hi(i) + s) {
      return "row " + std::to_string(i) + " violated: activity " +
             std::to_string(ax[i]);
    }
  }
  return "";
}

double RowActivity(const LpRow& row, std::span<const double> x) {
  double a = 0.0;
  for (const LpTerm& t : row.terms) a += t.value * x[t.index];
  return a;
}
bool RowViolated(const LpRow& row, std::span<const double> x,
                 double tol = 1e-6) {
  const double a = RowActivity(row, x);
  return a < row.lo - tol || a > row.hi + tol;
}

// --- The MIP catalogue -------------------------------------------------------

struct MipExample {
  std::string name;
  MixedIntegerProblem problem;
  BranchAndCutStatus status = BranchAndCutStatus::kOptimal;
  double objective = kNaN;      // when kOptimal
  std::vector<double> x;        // the unique optimum, when it is unique
  bool root_integral = false;   // the root LP optimum is unique and integral
  double root_lp_bound = kNaN;  // the (rounded) root LP bound, when known
};

MixedIntegerProblem AllInteger(LpModel lp, const std::string& name) {
  MixedIntegerProblem p;
  p.integer.assign(static_cast<size_t>(lp.num_cols()), 1);
  p.lp = std::move(lp);
  p.name = name;
  return p;
}

// 0-1 knapsack: values (10, 13, 7, 8, 4), weights (3, 4, 2, 3, 1),
// capacity 7, as min of the negative values. By value/weight (4, 3.5, 3.33,
// 3.25, 2.67: items 4, 2, 0, 1, 3) the LP takes items 4, 2, 0 (weight 6,
// value 21) and 1/4 of item 1: -24.25, rounded up to -24 (integral costs).
// Weight-7 subsets: {1,2,4} = 24, {0,1} = 23, {0,3,4} = 22, {1,3} = 21,
// {0,2,4} (w 6) = 21; nothing reaches 25 (LP bound), and 24 is only {1,2,4}.
MipExample Knapsack() {
  LpModel m;
  const double value[] = {10, 13, 7, 8, 4}, weight[] = {3, 4, 2, 3, 1};
  for (double v : value) m.AddColumn(-v, 0, 1);
  std::vector<LpTerm> row;
  for (int32_t j = 0; j < 5; ++j) row.push_back(T(j, weight[j]));
  m.AddRow(-kLpInfinity, 7, row);
  MipExample e;
  e.name = "knapsack";
  e.problem = AllInteger(std::move(m), "knapsack");
  e.objective = -24;
  e.x = {0, 1, 1, 0, 1};
  e.root_lp_bound = -24;
  return e;
}

// Set cover of the triangle {a, b, c} by {a, b} (cost 2), {b, c} (cost 2),
// {a, c} (cost 3). Summing the three rows: 2 (x0 + x1 + x2) >= 3; the LP is
// 3.5 at (1/2, 1/2, 1/2) (dual y = (1.5, 0.5, 1.5) is feasible with value
// 3.5). Integer covers need two sets: {0, 1} costs 4, the others 5. The
// bound 3.5 is rounded up to 4 (integral costs), which proves the optimum.
MipExample TriangleSetCover() {
  LpModel m;
  m.AddColumn(2, 0, 1);                          // {a, b}
  m.AddColumn(2, 0, 1);                          // {b, c}
  m.AddColumn(3, 0, 1);                          // {a, c}
  m.AddRow(1, kLpInfinity, {T(0, 1), T(2, 1)});  // a
  m.AddRow(1, kLpInfinity, {T(0, 1), T(1, 1)});  // b
  m.AddRow(1, kLpInfinity, {T(1, 1), T(2, 1)});  // c
  MipExample e;
  e.name = "triangle_set_cover";
  e.problem = AllInteger(std::move(m), "set_cover");
  e.objective = 4;
  e.x = {1, 1, 0};
  e.root_lp_bound = 4;
  return e;
}

// max 5 x0 + 4 x1 s.t. 6 x0 + 4 x1 <= 24, x0 + 2 x1 <= 6, x in [0, 3.5]^2
// integer. LP: both rows tight at (3, 1.5), value 21 (x0 = 3.5 forces
// x1 <= 0.75: 20.5). Integer points: (3, 1) = 19, (2, 2) = 18, (1, 2) = 13,
// (0, 3) = 12; (4, 0) = 20 would be best but x0 <= 3.5 excludes it; 19 is
// only (3, 1) (5 a + 4 b = 19 with 0 <= a, b <= 3).
MipExample FractionalBoundsInteger() {
  LpModel m;
  m.AddColumn(-5, 0, 3.5);
  m.AddColumn(-4, 0, 3.5);
  m.AddRow(-kLpInfinity, 24, {T(0, 6), T(1, 4)});
  m.AddRow(-kLpInfinity, 6, {T(0, 1), T(1, 2)});
  MipExample e;
  e.name = "general_integer_fractional_bounds";
  e.problem = AllInteger(std::move(m), "general");
  e.objective = -19;
  e.x = {3, 1};
  e.root_lp_bound = -21;
  return e;
}

// min 2 x0 + 3 x1 s.t. x0 + x1 >= 3, x0 in [0, 2], x1 >= 0 integer: x0 is
// the cheaper unit, so the LP takes x0 = 2 and x1 = 1 (value 7), a unique,
// integral vertex (the reduced cost of x0 at its upper bound is -1): no
// branching.
MipExample RootIntegral() {
  LpModel m;
  m.AddColumn(2, 0, 2);
  m.AddColumn(3, 0, kLpInfinity);
  m.AddRow(3, kLpInfinity, {T(0, 1), T(1, 1)});
  MipExample e;
  e.name = "root_integral";
  e.problem = AllInteger(std::move(m), "root_integral");
  e.objective = 7;
  e.x = {2, 1};
  e.root_integral = true;
  e.root_lp_bound = 7;
  return e;
}

// min x0 + 2 x1 s.t. x0 + x1 >= -2.5, x0 in [-3.5, 5], x1 in [-1.5, 5]
// integer. The cost is (x0 + x1) + x1: LP -2.5 - 1.5 = -4 at (-1, -1.5);
// for integers x1 >= -1 and x0 + x1 >= -2, so -3 at (-1, -1) only.
MipExample NegativeBounds() {
  LpModel m;
  m.AddColumn(1, -3.5, 5);
  m.AddColumn(2, -1.5, 5);
  m.AddRow(-2.5, kLpInfinity, {T(0, 1), T(1, 1)});
  MipExample e;
  e.name = "negative_bounds";
  e.problem = AllInteger(std::move(m), "negative");
  e.objective = -3;
  e.x = {-1, -1};
  e.root_lp_bound = -4;
  return e;
}

// 2 x0 + 2 x1 = 3 with x in [0, 10]^2: the LP is feasible (min x0 + x1 =
// 1.5), no integer point is (the left side is even).
MipExample IntegerInfeasible() {
  LpModel m;
  m.AddColumn(1, 0, 10);
  m.AddColumn(1, 0, 10);
  m.AddRow(3, 3, {T(0, 2), T(1, 2)});
  MipExample e;
  e.name = "integer_infeasible";
  e.problem = AllInteger(std::move(m), "parity");
  e.status = BranchAndCutStatus::kInfeasible;
  return e;
}

// x0 + x1 >= 3 in the box [0, 1]^2: the LP itself is infeasible.
MipExample LpInfeasible() {
  LpModel m;
  m.AddColumn(1, 0, 1);
  m.AddColumn(1, 0, 1);
  m.AddRow(3, kLpInfinity, {T(0, 1), T(1, 1)});
  MipExample e;
  e.name = "lp_infeasible";
  e.problem = AllInteger(std::move(m), "box");
  e.status = BranchAndCutStatus::kInfeasible;
  return e;
}

// Mixed: min 2 x + 3 z s.t. x + z >= 2.4, x integer in [0, 10], z >= 0
// continuous. x is the cheaper unit: LP x = 2.4 (4.8). With x integer:
// x = 2, z = 0.4 costs 5.2; x = 3 costs 6; x <= 1 costs >= 2 + 4.2. The
// bound is not rounded (z is continuous with a cost): root LP bound 4.8.
MipExample MixedContinuous() {
  LpModel m;
  m.AddColumn(2, 0, 10);
  m.AddColumn(3, 0, kLpInfinity);
  m.AddRow(2.4, kLpInfinity, {T(0, 1), T(1, 1)});
  MipExample e;
  e.name = "mixed_continuous";
  e.problem.lp = std::move(m);
  e.problem.integer = {1, 0};
  e.problem.name = "mixed";
  e.objective = 5.2;
  e.x = {2, 0.4};
  e.root_lp_bound = 4.8;
  return e;
}

// Mixed with integral costs on the integer columns and a continuous column
// of cost 0, so the bound may still be rounded: min x0 + x1 s.t.
// 4 <= 3 x0 + 3 x1 - z <= 7, z in [0, 1] continuous, x integer >= 0.
// LP: 3 (x0 + x1) >= 4 + z, value 4/3 at z = 0, rounded up to 2; integer:
// x0 + x1 = 1 gives 3 - z < 4, x0 + x1 = 2 gives 6 - z in [5, 6]: 2.
MipExample MixedZeroCostContinuous() {
  LpModel m;
  m.AddColumn(1, 0, kLpInfinity);
  m.AddColumn(1, 0, kLpInfinity);
  m.AddColumn(0, 0, 1);
  m.AddRow(4, 7, {T(0, 3), T(1, 3), T(2, -1)});
  MipExample e;
  e.name = "mixed_zero_cost_continuous";
  e.problem.lp = std::move(m);
  e.problem.integer = {1, 1, 0};
  e.problem.name = "mixed0";
  e.objective = 2;
  e.root_lp_bound = 2;  // 4/3 rounded up
  return e;
}

std::vector<MipExample> MipCatalogue() {
  return {Knapsack(),     TriangleSetCover(), FractionalBoundsInteger(),
          RootIntegral(), NegativeBounds(),   IntegerInfeasible(),
          LpInfeasible(), MixedContinuous(),  MixedZeroCostContinuous()};
}

// --- Random MIPs
// ---------------------------------------------------------------

// Set cover: `cols` sets of integer cost in [1, 10] over `rows` elements,
// each element in a set with probability 0.25 and in at least two sets.
MixedIntegerProblem RandomSetCover(uint64_t seed, int32_t rows = 14,
                                   int32_t cols = 12) {
  LpRng rng(seed);
  LpModel m;
  for (int32_t j = 0; j < cols; ++j) {
    m.AddColumn(1 + rng.Index(10), 0, 1);
  }
  for (int32_t i = 0; i < rows; ++i) {
    std::vector<uint8_t> in(static_cast<size_t>(cols), 0);
    int32_t count = 0;
    for (int32_t j = 0; j < cols; ++j) {
      if (rng.Uniform() < 0.25) {
        in[j] = 1;
        ++count;
      }
    }
    while (count < 2) {
      const int32_t j = rng.Index(cols);
      if (!in[j]) {
        in[j] = 1;
        ++count;
      }
    }
    std::vector<LpTerm> terms;
    for (int32_t j = 0; j < cols; ++j) {
      if (in[j]) terms.push_back(T(j, 1));
    }
    m.AddRow(1, kLpInfinity, terms);
  }
  return AllInteger(std::move(m), "random_set_cover");
}

// Two-dimensional 0-1 knapsack: values in [1, 30], weights in [1, 20],
// capacities 40% of the total weight, as min of the negative values.
MixedIntegerProblem RandomKnapsack(uint64_t seed, int32_t items = 10) {
  LpRng rng(seed);
  LpModel m;
  for (int32_t j = 0; j < items; ++j) m.AddColumn(-(1 + rng.Index(30)), 0, 1);
  for (int32_t i = 0; i < 2; ++i) {
    std::vector<LpTerm> terms;
    double total = 0;
    for (int32_t j = 0; j < items; ++j) {
      const double w = 1 + rng.Index(20);
      total += w;
      terms.push_back(T(j, w));
    }
    m.AddRow(-kLpInfinity, std::floor(0.4 * total), terms);
  }
  return AllInteger(std::move(m), "random_knapsack");
}

// General integers in [0, 4] and two continuous columns in [0, 5] with
// fractional costs: min -c^T x s.t. A x <= b, A in [1, 9] integer, b
// fractional.
MixedIntegerProblem RandomMixedInteger(uint64_t seed) {
  LpRng rng(seed);
  LpModel m;
  MixedIntegerProblem p;
  for (int32_t j = 0; j < 6; ++j) {
    m.AddColumn(-(1 + rng.Index(9)), 0, 4);
    p.integer.push_back(1);
  }
  for (int32_t j = 0; j < 2; ++j) {
    m.AddColumn(-rng.Uniform(0.5, 3.0), 0, 5);
    p.integer.push_back(0);
  }
  for (int32_t i = 0; i < 4; ++i) {
    std::vector<LpTerm> terms;
    for (int32_t j = 0; j < 8; ++j) {
      if (rng.Uniform() < 0.7) terms.push_back(T(j, 1 + rng.Index(9)));
    }
    m.AddRow(-kLpInfinity, rng.Uniform(10, 30), terms);
  }
  p.lp = std::move(m);
  p.name = "random_mixed";
  return p;
}

struct RandomMip {
  std::string name;
  MixedIntegerProblem problem;
};

std::vector<RandomMip> RandomMips() {
  std::vector<RandomMip> out;
  for (uint64_t seed : {101, 102, 103, 104, 105, 106, 107}) {
    out.push_back({"set_cover_" + std::to_string(seed), RandomSetCover(seed)});
  }
  for (uint64_t seed : {201, 202, 203, 204, 205, 206, 207}) {
    out.push_back({"knapsack_" + std::to_string(seed), RandomKnapsack(seed)});
  }
  for (uint64_t seed : {301, 302, 303, 304, 305, 306}) {
    out.push_back({"mixed_" + std::to_string(seed), RandomMixedInteger(seed)});
  }
  return out;
}

// Every third random MIP (7 of 20: all three families), for the limit tests.
std::vector<RandomMip> SomeRandomMips() {
  std::vector<RandomMip> all = RandomMips(), out;
  for (size_t k = 0; k < all.size(); k += 3) out.push_back(std::move(all[k]));
  return out;
}

// --- Running the solver ------------------------------------------------------

BranchAndCutResult Solve(LpBackendKind kind, const MixedIntegerProblem& p,
                         const BranchAndCutOptions& options = {},
                         BranchAndCutCallbacks* callbacks = nullptr,
                         const std::vector<double>* incumbent = nullptr) {
  std::unique_ptr<LpBackend> backend = MakeLpBackend(kind);
  BranchAndCut bc(p, backend.get(), callbacks, options);
  if (incumbent != nullptr) bc.SetIncumbent(*incumbent);
  return bc.Solve();
}

// The facts every result must satisfy: a solution (when there is one) that
// is feasible and has the reported objective, and bound <= objective.
void ExpectConsistent(const MixedIntegerProblem& p,
                      const BranchAndCutResult& r) {
  if (r.has_solution) {
    EXPECT_EQ(Violation(p, r.solution), "") << r.BriefReport();
    EXPECT_TRUE(Near(p.lp.Objective(r.solution), r.objective))
        << p.lp.Objective(r.solution) << " vs " << r.objective;
    EXPECT_LE(r.bound, r.objective + kRelTol * Scale(r.objective))
        << r.BriefReport();
  }
  if (r.status == BranchAndCutStatus::kOptimal) {
    EXPECT_TRUE(r.has_solution);
    EXPECT_LE(r.gap, kRelTol) << r.BriefReport();
  }
}

std::string BackendName(const ::testing::TestParamInfo<LpBackendKind>& info) {
  return LpBackendKindName(info.param);
}

const auto kBackends =
    ::testing::Values(LpBackendKind::kClp, LpBackendKind::kIpopt);

// --- Catalogue
// -----------------------------------------------------------------

// Parameters: backend, catalogue index, strong branching on (the default
// options) or off (strong_branching_candidates = 0: pseudocosts only).
class MipCatalogueTest
    : public ::testing::TestWithParam<std::tuple<LpBackendKind, int, bool>> {
 protected:
  BranchAndCutOptions Options() const {
    BranchAndCutOptions options;
    if (!std::get<2>(GetParam())) options.strong_branching_candidates = 0;
    return options;
  }
};

TEST_P(MipCatalogueTest, SolvesToTheHandCheckedOptimumAndAgreesWithCbc) {
  const auto [kind, index, strong] = GetParam();
  const MipExample e = MipCatalogue()[static_cast<size_t>(index)];
  SCOPED_TRACE(e.name);
  const BranchAndCutResult r = Solve(kind, e.problem, Options());
  ExpectConsistent(e.problem, r);
  EXPECT_EQ(BranchAndCutStatusName(r.status),
            std::string(BranchAndCutStatusName(e.status)))
      << r.FullReport();
  EXPECT_EQ(r.lp_failures, 0);

  const CbcReferenceResult cbc =
      SolveMilpWithCbc(e.problem.lp, e.problem.integer);
  if (e.status == BranchAndCutStatus::kInfeasible) {
    EXPECT_FALSE(r.has_solution);
    EXPECT_EQ(r.bound, kLpInfinity);
    EXPECT_EQ(cbc.status, CbcReferenceStatus::kInfeasible) << cbc.message;
    return;
  }
  ASSERT_TRUE(r.has_solution) << r.FullReport();
  EXPECT_TRUE(Near(r.objective, e.objective)) << r.objective;
  EXPECT_TRUE(Near(r.bound, e.objective)) << r.bound;
  if (!e.x.empty()) {
    for (size_t j = 0; j < e.x.size(); ++j) {
      EXPECT_NEAR(r.solution[j], e.x[j], 1e-6) << "column " << j;
    }
  }
  ASSERT_EQ(cbc.status, CbcReferenceStatus::kOptimal) << cbc.message;
  EXPECT_TRUE(Near(cbc.objective, e.objective)) << cbc.objective;
  if (e.root_integral) {
    EXPECT_EQ(r.nodes, 1);
    EXPECT_EQ(r.max_depth, 0);
  }
  if (!std::isnan(e.root_lp_bound)) {
    // Clp's bound is exact; Ipopt's safe bound may sit a little lower
    // (unless rounded up to an integer).
    EXPECT_LE(r.root_lp_bound, e.root_lp_bound + 1e-9 * Scale(e.root_lp_bound));
    EXPECT_GE(r.root_lp_bound, e.root_lp_bound - 1e-5 * Scale(e.root_lp_bound));
  }
}

// Over the catalogue entries with an all-integer objective that solve to
// optimality (the others do not apply), with both backends and both
// branching rules.
TEST(MipCatalogue, IntegralCostsRoundTheRootBoundUpExactly) {
  int applicable = 0;
  for (const LpBackendKind kind : {LpBackendKind::kClp, LpBackendKind::kIpopt}) {
    for (const MipExample& e : MipCatalogue()) {
      if (e.status != BranchAndCutStatus::kOptimal) continue;
      bool integral = true;
      for (int32_t j = 0; j < e.problem.lp.num_cols(); ++j) {
        const double c = e.problem.lp.cost(j);
        if (c != 0 && (!e.problem.integer[j] || c != std::round(c))) {
          integral = false;
        }
      }
      if (!integral) continue;
      ++applicable;
      const BranchAndCutResult r = Solve(kind, e.problem);
      EXPECT_EQ(r.root_lp_bound, std::round(r.root_lp_bound))
          << e.name << " " << LpBackendKindName(kind) << ": " << r.root_lp_bound;
      EXPECT_EQ(r.bound, std::round(r.bound))
          << e.name << " " << LpBackendKindName(kind) << ": " << r.bound;
    }
  }
  EXPECT_GE(applicable, 4);
}

std::string CatalogueName(
    const ::testing::TestParamInfo<std::tuple<LpBackendKind, int, bool>>&
        info) {
  return std::string(LpBackendKindName(std::get<0>(info.param))) + "_" +
         MipCatalogue()[static_cast<size_t>(std::get<1>(info.param))].name +
         (std::get<2>(info.param) ? "" : "_no_strong_branching");
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, MipCatalogueTest,
    ::testing::Combine(
        kBackends, ::testing::Range(0, static_cast<int>(MipCatalogue().size())),
        ::testing::Bool()),
    CatalogueName);

// The triangle's LP bound 3.5 is rounded to 4, which already proves the
// optimum found at the first integral point.
TEST(BranchAndCutRounding, TriangleRootBoundIsRoundedFromThreeAndAHalfToFour) {
  const MipExample e = TriangleSetCover();
  const BranchAndCutResult r = Solve(LpBackendKind::kClp, e.problem);
  EXPECT_EQ(r.root_lp_bound, 4.0);
  // Costs scaled by 1.1 are not integral: the bound stays 3.5 * 1.1.
  MixedIntegerProblem scaled = e.problem;
  for (int32_t j = 0; j < 3; ++j) {
    scaled.lp.SetCost(j, 1.1 * scaled.lp.cost(j));
  }
  const BranchAndCutResult s = Solve(LpBackendKind::kClp, scaled);
  EXPECT_NEAR(s.root_lp_bound, 3.85, 1e-9);
  EXPECT_TRUE(s.optimal());
  EXPECT_NEAR(s.objective, 4.4, 1e-9);
}

// --- Random MIPs against CBC
// ----------------------------------------------------

class RandomMipTest : public ::testing::TestWithParam<LpBackendKind> {};

TEST_P(RandomMipTest, OptimaEqualCbcOnTwentyFixedSeeds) {
  for (const RandomMip& m : RandomMips()) {
    SCOPED_TRACE(m.name);
    const CbcReferenceResult cbc =
        SolveMilpWithCbc(m.problem.lp, m.problem.integer);
    ASSERT_EQ(cbc.status, CbcReferenceStatus::kOptimal) << cbc.message;
    const BranchAndCutResult r = Solve(GetParam(), m.problem);
    ExpectConsistent(m.problem, r);
    ASSERT_TRUE(r.optimal()) << r.FullReport();
    EXPECT_TRUE(Near(r.objective, cbc.objective))
        << r.objective << " vs CBC " << cbc.objective;
    EXPECT_LE(r.bound, cbc.objective + kRelTol * Scale(cbc.objective));
    EXPECT_LE(r.root_lp_bound, cbc.objective + kRelTol * Scale(cbc.objective));
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, RandomMipTest, kBackends, BackendName);

// Strong branching on two threads, and probes capped at a few pivots: the
// same optima as CBC; with two threads the very same search as with one
// (the probes of a node are solved on backends of their own, branching.h).
TEST(RandomMipStrongBranching, TwoThreadsGiveTheSameSearchAsOne) {
  for (const RandomMip& m : RandomMips()) {
    SCOPED_TRACE(m.name);
    BranchAndCutOptions one;
    one.strong_branching_threads = 1;
    BranchAndCutOptions two = one;
    two.strong_branching_threads = 2;
    const BranchAndCutResult a = Solve(LpBackendKind::kClp, m.problem, one);
    const BranchAndCutResult b = Solve(LpBackendKind::kClp, m.problem, two);
    ASSERT_TRUE(a.optimal()) << a.FullReport();
    EXPECT_EQ(a.objective, b.objective);
    EXPECT_EQ(a.bound, b.bound);
    EXPECT_EQ(a.solution, b.solution);
    EXPECT_EQ(a.nodes, b.nodes);
    EXPECT_EQ(a.lp_solves, b.lp_solves);
    EXPECT_EQ(a.strong_branching_lps, b.strong_branching_lps);
    EXPECT_EQ(a.lp_iterations, b.lp_iterations);
  }
}

TEST(RandomMipStrongBranching, CappedProbesKeepTheOptimaOfCbc) {
  for (const RandomMip& m : RandomMips()) {
    SCOPED_TRACE(m.name);
    const CbcReferenceResult cbc =
        SolveMilpWithCbc(m.problem.lp, m.problem.integer);
    ASSERT_EQ(cbc.status, CbcReferenceStatus::kOptimal) << cbc.message;
    BranchAndCutOptions options;
    options.strong_branching_iteration_limit = 1;
    options.strong_branching_threads = 2;
    const BranchAndCutResult r = Solve(LpBackendKind::kClp, m.problem, options);
    ExpectConsistent(m.problem, r);
    ASSERT_TRUE(r.optimal()) << r.FullReport();
    EXPECT_TRUE(Near(r.objective, cbc.objective))
        << r.objective << " vs CBC " << cbc.objective;
  }
}

// --- Limits ------------------------------------------------------------------

class BranchAndCutLimitsTest : public ::testing::TestWithParam<LpBackendKind> {
};

TEST_P(BranchAndCutLimitsTest, NodeLimitOneStopsAfterTheRootWithAValidBound) {
  // Knapsack: the root LP is fractional (item 1 at 1/4), so it must branch.
  const MipExample e = Knapsack();
  BranchAndCutOptions options;
  options.node_limit = 1;
  const BranchAndCutResult r = Solve(GetParam(), e.problem, options);
  ExpectConsistent(e.problem, r);
  EXPECT_EQ(r.status, BranchAndCutStatus::kNodeLimit) << r.FullReport();
  EXPECT_EQ(r.nodes, 1);
  EXPECT_GE(r.open_nodes, 1);
  EXPECT_LE(r.bound, e.objective + kRelTol);
  EXPECT_GE(r.bound, -25.0);  // not vacuous: at least the LP bound -24.25
  for (const RandomMip& m : SomeRandomMips()) {
    SCOPED_TRACE(m.name);
    const CbcReferenceResult cbc =
        SolveMilpWithCbc(m.problem.lp, m.problem.integer);
    const BranchAndCutResult rr = Solve(GetParam(), m.problem, options);
    ExpectConsistent(m.problem, rr);
    EXPECT_EQ(rr.nodes, 1);
    EXPECT_TRUE(rr.status == BranchAndCutStatus::kNodeLimit ||
                rr.status == BranchAndCutStatus::kOptimal)
        << rr.BriefReport();
    EXPECT_LE(rr.bound, cbc.objective + kRelTol * Scale(cbc.objective));
    if (rr.has_solution) {
      EXPECT_GE(rr.objective, cbc.objective - kRelTol * Scale(cbc.objective));
    }
  }
}

TEST_P(BranchAndCutLimitsTest, KnownLowerBoundRaisesTheReportedBound) {
  // Knapsack, root only: the root bound is -24 (rounded); a known bound of
  // -24 is met, -30 is weaker and changes nothing, and with no node at all
  // processed (tiny time limit) the known bound is what is reported.
  const MipExample e = Knapsack();
  BranchAndCutOptions options;
  options.node_limit = 1;
  options.known_lower_bound = -30;
  BranchAndCutResult r = Solve(GetParam(), e.problem, options);
  EXPECT_GE(r.bound, -24.0 - 1e-9);
  EXPECT_LE(r.bound, -24.0 + 1e-9);
  options.node_limit = std::numeric_limits<int64_t>::max();
  options.time_limit_seconds = 1e-9;
  options.known_lower_bound = -24.5;
  r = Solve(GetParam(), e.problem, options);
  EXPECT_GE(r.bound, -24.5);
  EXPECT_LE(r.bound, -24.0);
}

TEST_P(BranchAndCutLimitsTest,
       TinyTimeLimitEndsWithAnAllowedStatusAndValidBound) {
  for (const RandomMip& m : SomeRandomMips()) {
    SCOPED_TRACE(m.name);
    const CbcReferenceResult cbc =
        SolveMilpWithCbc(m.problem.lp, m.problem.integer);
    BranchAndCutOptions options;
    options.time_limit_seconds = 1e-9;
    const BranchAndCutResult r = Solve(GetParam(), m.problem, options);
    ExpectConsistent(m.problem, r);
    EXPECT_TRUE(r.status == BranchAndCutStatus::kTimeLimit ||
                r.status == BranchAndCutStatus::kOptimal)
        << r.BriefReport();
    EXPECT_LE(r.bound, cbc.objective + kRelTol * Scale(cbc.objective));
  }
}

TEST_P(BranchAndCutLimitsTest, RelativeGapHalfStopsWithinHalfOfTheOptimum) {
  for (const RandomMip& m : SomeRandomMips()) {
    SCOPED_TRACE(m.name);
    const CbcReferenceResult cbc =
        SolveMilpWithCbc(m.problem.lp, m.problem.integer);
    BranchAndCutOptions options;
    options.relative_gap = 0.5;
    const BranchAndCutResult r = Solve(GetParam(), m.problem, options);
    ExpectConsistent(m.problem, r);
    ASSERT_TRUE(r.has_solution);
    EXPECT_TRUE(r.status == BranchAndCutStatus::kGapReached ||
                r.status == BranchAndCutStatus::kOptimal)
        << r.BriefReport();
    EXPECT_LE(r.gap, 0.5 + 1e-9);
    EXPECT_LE(r.bound, cbc.objective + kRelTol * Scale(cbc.objective));
    EXPECT_GE(r.objective, cbc.objective - kRelTol * Scale(cbc.objective));
    EXPECT_LE(r.objective - cbc.objective,
              0.5 * std::abs(r.objective) + kRelTol * Scale(r.objective));
  }
}

// Header: kOptimal means "the incumbent is optimal (gap within 1e-6
// relative)". With relative_gap 0.5 and a suboptimal first incumbent (-23;
// the optimum is -24) the root (bound -24) is pruned by the gap tolerance
// and the search ends: that is kGapReached with gap 1/23, not kOptimal.
TEST_P(BranchAndCutLimitsTest, GapStopWithSuboptimalIncumbentIsNotOptimal) {
  const MipExample e = Knapsack();
  BranchAndCutOptions options;
  options.relative_gap = 0.5;
  const std::vector<double> incumbent = {1, 1, 0, 0, 0};  // value -23
  const BranchAndCutResult r =
      Solve(GetParam(), e.problem, options, nullptr, &incumbent);
  ASSERT_TRUE(r.has_solution);
  EXPECT_LE(r.bound, -24.0 + 1e-9);
  EXPECT_LE(r.gap, 0.5);
  if (r.objective > -24.0 + 1e-9) {
    // The incumbent is not optimal: the status must not say it is.
    EXPECT_EQ(
        BranchAndCutStatusName(r.status),
        std::string(BranchAndCutStatusName(BranchAndCutStatus::kGapReached)))
        << r.FullReport();
  }
  if (r.status == BranchAndCutStatus::kOptimal) {
    EXPECT_LE(r.gap, kRelTol) << r.FullReport();
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, BranchAndCutLimitsTest, kBackends,
                         BackendName);

// --- SetIncumbent ------------------------------------------------------------

TEST(BranchAndCutSetIncumbent, InfeasibleVectorsThrowNamingTheRowOrColumn) {
  const MipExample e = Knapsack();
  std::unique_ptr<LpBackend> backend = MakeLpBackend(LpBackendKind::kClp);
  BranchAndCut bc(e.problem, backend.get(), nullptr, {});
  const std::vector<double> overweight = {1, 1, 1, 1, 1};  // weight 13 > 7
  EXPECT_TRUE(test::Contains(
      test::ErrorOf([&] { bc.SetIncumbent(overweight); }), "row 0"));
  const std::vector<double> fractional = {0, 0.5, 0, 0, 0};
  const std::string f = test::ErrorOf([&] { bc.SetIncumbent(fractional); });
  EXPECT_TRUE(test::Contains(f, "column 1")) << f;
  const std::vector<double> above = {0, 0, 2, 0, 0};  // binary column at 2
  const std::string a = test::ErrorOf([&] { bc.SetIncumbent(above); });
  EXPECT_TRUE(test::Contains(a, "column 2")) << a;
  const std::vector<double> below = {0, 0, 0, -1, 0};
  const std::string b = test::ErrorOf([&] { bc.SetIncumbent(below); });
  EXPECT_TRUE(test::Contains(b, "column 3")) << b;
  const std::vector<double> short_vector = {0, 0, 0};
  const std::string s = test::ErrorOf([&] { bc.SetIncumbent(short_vector); });
  EXPECT_TRUE(test::Contains(s, "3")) << s;
  // None of them was kept: the search still finds the optimum.
  const BranchAndCutResult r = bc.Solve();
  EXPECT_TRUE(r.optimal());
  EXPECT_DOUBLE_EQ(r.objective, -24.0);
}

class SetIncumbentTest : public ::testing::TestWithParam<LpBackendKind> {};

TEST_P(SetIncumbentTest, FeasibleIncumbentIsKeptWhenNothingBetterIsFound) {
  const MipExample e = Knapsack();
  BranchAndCutOptions options;
  options.node_limit = 1;
  // Suboptimal (-23): the root alone finds nothing better.
  const std::vector<double> second = {1, 1, 0, 0, 0};
  const BranchAndCutResult r =
      Solve(GetParam(), e.problem, options, nullptr, &second);
  ExpectConsistent(e.problem, r);
  ASSERT_TRUE(r.has_solution);
  EXPECT_EQ(r.status, BranchAndCutStatus::kNodeLimit) << r.FullReport();
  EXPECT_DOUBLE_EQ(r.objective, -23.0);
  EXPECT_EQ(r.solution, second);
  EXPECT_EQ(r.incumbent_updates, 0);
  // The optimum as incumbent: the root bound (-24 after rounding) proves it.
  const BranchAndCutResult o =
      Solve(GetParam(), e.problem, options, nullptr, &e.x);
  EXPECT_TRUE(o.optimal()) << o.FullReport();
  EXPECT_EQ(o.solution, e.x);
  EXPECT_EQ(o.nodes, 1);
}

TEST_P(SetIncumbentTest, StopRequestEndsTheSearchWithItsIncumbent) {
  const MipExample e = Knapsack();
  const std::vector<double> second = {1, 1, 0, 0, 0};  // -23, not optimal
  RequestStop();
  const BranchAndCutResult r =
      Solve(GetParam(), e.problem, {}, nullptr, &second);
  ClearStopRequest();
  EXPECT_EQ(r.status, BranchAndCutStatus::kInterrupted) << r.FullReport();
  EXPECT_STREQ(BranchAndCutStatusName(r.status), "interrupted");
  ASSERT_TRUE(r.has_solution);
  EXPECT_EQ(r.solution, second);
  EXPECT_LE(r.nodes, 1);
  // Without the request the same search proves the optimum.
  const BranchAndCutResult o =
      Solve(GetParam(), e.problem, {}, nullptr, &second);
  EXPECT_TRUE(o.optimal()) << o.FullReport();
}

TEST_P(SetIncumbentTest, BetterSolutionsReplaceTheIncumbent) {
  const MipExample e = Knapsack();
  const std::vector<double> poor = {0, 0, 0, 0, 1};  // value -4
  const BranchAndCutResult r = Solve(GetParam(), e.problem, {}, nullptr, &poor);
  EXPECT_TRUE(r.optimal()) << r.FullReport();
  EXPECT_DOUBLE_EQ(r.objective, -24.0);
  EXPECT_GE(r.incumbent_updates, 1);
}

INSTANTIATE_TEST_SUITE_P(Backends, SetIncumbentTest, kBackends, BackendName);

// --- Callbacks ---------------------------------------------------------------

// A row only the callback knows: integral points violating it are rejected
// with the row as a lazy cut; optionally it is also separated at fractional
// points.
class HiddenRowCallbacks : public BranchAndCutCallbacks {
 public:
  HiddenRowCallbacks(std::vector<LpRow> rows, bool separate_fractional)
      : rows_(std::move(rows)), separate_fractional_(separate_fractional) {}
  bool CheckIntegral(std::span<const double> x, std::vector<double>* solution,
                     std::vector<LpRow>* cuts) override {
    ++integral_calls;
    // The contract: x is integral (exactly: rounded) on the integer columns,
    // here all of them.
    for (const double v : x) non_integral_seen |= v != std::round(v);
    for (const LpRow& row : rows_) {
      if (RowViolated(row, x)) cuts->push_back(row);
    }
    if (!cuts->empty()) {
      ++rejections;
      return false;
    }
    solution->assign(x.begin(), x.end());
    return true;
  }
  void SeparateFractional(std::span<const double> x,
                          std::vector<LpRow>* cuts) override {
    ++fractional_calls;
    if (!separate_fractional_) return;
    for (const LpRow& row : rows_) {
      if (RowViolated(row, x)) cuts->push_back(row);
    }
  }
  int64_t integral_calls = 0, fractional_calls = 0, rejections = 0;
  bool non_integral_seen = false;

 private:
  std::vector<LpRow> rows_;
  bool separate_fractional_;
};

MixedIntegerProblem WithRows(MixedIntegerProblem p,
                             const std::vector<LpRow>& rows) {
  for (const LpRow& row : rows) p.lp.AddRow(row);
  return p;
}

class LazyConstraintTest
    : public ::testing::TestWithParam<std::tuple<LpBackendKind, bool>> {};

// Knapsack with the hidden row x1 + x2 <= 1: the unconstrained optimum
// {1, 2, 4} (-24) violates it; with the row the optimum is {0, 1} (-23).
TEST_P(LazyConstraintTest, HiddenRowGivesTheOptimumOfTheExplicitProblem) {
  const auto [kind, fractional] = GetParam();
  const MipExample e = Knapsack();
  const std::vector<LpRow> hidden = {
      LpRow{-kLpInfinity, 1, {T(1, 1), T(2, 1)}}};
  const MixedIntegerProblem explicit_problem = WithRows(e.problem, hidden);
  const CbcReferenceResult cbc =
      SolveMilpWithCbc(explicit_problem.lp, explicit_problem.integer);
  ASSERT_EQ(cbc.status, CbcReferenceStatus::kOptimal);
  EXPECT_DOUBLE_EQ(cbc.objective, -23.0);

  HiddenRowCallbacks callbacks(hidden, fractional);
  const BranchAndCutResult r = Solve(kind, e.problem, {}, &callbacks);
  ExpectConsistent(explicit_problem, r);
  ASSERT_TRUE(r.optimal()) << r.FullReport();
  EXPECT_TRUE(Near(r.objective, cbc.objective)) << r.objective;
  EXPECT_LE(r.bound, cbc.objective + kRelTol);
  EXPECT_GT(callbacks.integral_calls, 0);
  EXPECT_FALSE(callbacks.non_integral_seen);
  if (!fractional) {
    // The optimum of the LP without the row is integral somewhere on the way
    // only as {1, 2, 4}: it must have been rejected.
    EXPECT_GT(r.lazy_rejections, 0) << r.FullReport();
    EXPECT_EQ(r.lazy_rejections, callbacks.rejections);
    EXPECT_GE(r.cuts_added, 1);
  } else {
    EXPECT_GT(callbacks.fractional_calls, 0);
    EXPECT_GE(r.cuts_added, 1);
  }
}

// Random set covers with two hidden conflicts each (x_a + x_b <= 1 for
// pairs of cheap columns): the same optimum as CBC on the explicit problem.
TEST_P(LazyConstraintTest, RandomHiddenConflictsMatchCbcOnTheExplicitProblem) {
  const auto [kind, fractional] = GetParam();
  for (uint64_t seed : {401, 402, 403, 404}) {
    SCOPED_TRACE(seed);
    const MixedIntegerProblem p = RandomSetCover(seed, 8, 12);
    LpRng rng(seed + 1000);
    std::vector<LpRow> hidden;
    for (int k = 0; k < 3; ++k) {
      const int32_t a = rng.Index(12);
      int32_t b = rng.Index(12);
      if (b == a) b = (a + 1) % 12;
      hidden.push_back(
          LpRow{-kLpInfinity, 1, {T(std::min(a, b), 1), T(std::max(a, b), 1)}});
    }
    const MixedIntegerProblem explicit_problem = WithRows(p, hidden);
    const CbcReferenceResult cbc =
        SolveMilpWithCbc(explicit_problem.lp, explicit_problem.integer);
    HiddenRowCallbacks callbacks(hidden, fractional);
    const BranchAndCutResult r = Solve(kind, p, {}, &callbacks);
    if (cbc.status == CbcReferenceStatus::kInfeasible) {
      EXPECT_EQ(r.status, BranchAndCutStatus::kInfeasible) << r.FullReport();
      continue;
    }
    ASSERT_EQ(cbc.status, CbcReferenceStatus::kOptimal);
    ExpectConsistent(explicit_problem, r);
    ASSERT_TRUE(r.optimal()) << r.FullReport();
    EXPECT_TRUE(Near(r.objective, cbc.objective))
        << r.objective << " vs CBC " << cbc.objective;
  }
}

std::string LazyName(
    const ::testing::TestParamInfo<std::tuple<LpBackendKind, bool>>& info) {
  return std::string(LpBackendKindName(std::get<0>(info.param))) +
         (std::get<1>(info.param) ? "_fractional_too" : "_integral_only");
}

INSTANTIATE_TEST_SUITE_P(Backends, LazyConstraintTest,
                         ::testing::Combine(kBackends, ::testing::Bool()),
                         LazyName);

// A heuristic that returns a fixed, known solution.
class FixedHeuristic : public BranchAndCutCallbacks {
 public:
  explicit FixedHeuristic(std::vector<double> solution)
      : solution_(std::move(solution)) {}
  bool Heuristic(std::span<const double>,
                 std::vector<double>* solution) override {
    ++calls;
    *solution = solution_;
    return true;
  }
  int64_t calls = 0;

 private:
  std::vector<double> solution_;
};

class HeuristicTest : public ::testing::TestWithParam<LpBackendKind> {};

TEST_P(HeuristicTest, HeuristicSolutionBecomesTheIncumbent) {
  const MipExample e = Knapsack();
  FixedHeuristic heuristic(e.x);
  const BranchAndCutResult r = Solve(GetParam(), e.problem, {}, &heuristic);
  ExpectConsistent(e.problem, r);
  EXPECT_TRUE(r.optimal()) << r.FullReport();
  EXPECT_GE(heuristic.calls, 1);
  EXPECT_EQ(r.heuristic_calls, heuristic.calls);
  EXPECT_GE(r.heuristic_solutions, 1);
  EXPECT_GE(r.incumbent_updates, r.heuristic_solutions);
  EXPECT_EQ(r.solution, e.x);
  // The root is fractional; the heuristic's -24 meets the rounded root
  // bound -24, so nothing is branched.
  EXPECT_EQ(r.nodes, 1);
}

TEST_P(HeuristicTest, WorseHeuristicSolutionIsReplacedByTheOptimum) {
  const MipExample e = Knapsack();
  FixedHeuristic heuristic({0, 0, 1, 1, 1});  // value -19
  const BranchAndCutResult r = Solve(GetParam(), e.problem, {}, &heuristic);
  ExpectConsistent(e.problem, r);
  EXPECT_TRUE(r.optimal()) << r.FullReport();
  EXPECT_DOUBLE_EQ(r.objective, -24.0);
  EXPECT_EQ(r.heuristic_solutions, 1);  // only the first -19 improved
  EXPECT_GE(r.incumbent_updates, 2);
}

INSTANTIATE_TEST_SUITE_P(Backends, HeuristicTest, kBackends, BackendName);

// --- Options and construction
// ----------------------------------------------------

TEST(BranchAndCutOptions, DefaultsAreValid) {
  std::string error = "untouched";
  EXPECT_TRUE(BranchAndCutOptions{}.IsValid(&error));
  EXPECT_TRUE(BranchAndCutOptions{}.IsValid(nullptr));
}

TEST(BranchAndCutOptions, EachInvalidFieldIsRejectedByName) {
  struct Case {
    const char* field;
    std::function<void(BranchAndCutOptions&)> set;
  };
  const double nan = kNaN, inf = kLpInfinity;
  const std::vector<Case> cases = {
      {"time_limit_seconds", [](auto& o) { o.time_limit_seconds = 0; }},
      {"time_limit_seconds", [](auto& o) { o.time_limit_seconds = -1; }},
      {"time_limit_seconds", [=](auto& o) { o.time_limit_seconds = nan; }},
      {"node_limit", [](auto& o) { o.node_limit = 0; }},
      {"relative_gap", [](auto& o) { o.relative_gap = -0.1; }},
      {"relative_gap", [](auto& o) { o.relative_gap = 1.0; }},
      {"relative_gap", [=](auto& o) { o.relative_gap = nan; }},
      {"absolute_gap", [](auto& o) { o.absolute_gap = -1; }},
      {"absolute_gap", [=](auto& o) { o.absolute_gap = inf; }},
      {"integrality_tolerance", [](auto& o) { o.integrality_tolerance = 0; }},
      {"integrality_tolerance", [](auto& o) { o.integrality_tolerance = 0.2; }},
      {"cut_violation_tolerance",
       [](auto& o) { o.cut_violation_tolerance = 0; }},
      {"cut_violation_tolerance",
       [](auto& o) { o.cut_violation_tolerance = 0.5; }},
      {"max_cut_rounds_root", [](auto& o) { o.max_cut_rounds_root = -1; }},
      {"max_cut_rounds_node", [](auto& o) { o.max_cut_rounds_node = -1; }},
      {"tailing_off_relative_gain",
       [](auto& o) { o.tailing_off_relative_gain = -1e-3; }},
      {"tailing_off_relative_gain",
       [=](auto& o) { o.tailing_off_relative_gain = inf; }},
      {"tailing_off_relative_gain",
       [=](auto& o) { o.tailing_off_relative_gain = nan; }},
      {"tailing_off_rounds", [](auto& o) { o.tailing_off_rounds = 0; }},
      {"cut_age_limit", [](auto& o) { o.cut_age_limit = 0; }},
      {"strong_branching_candidates",
       [](auto& o) { o.strong_branching_candidates = -1; }},
      {"strong_branching_reliability",
       [](auto& o) { o.strong_branching_reliability = -1; }},
      {"strong_branching_threads",
       [](auto& o) { o.strong_branching_threads = -1; }},
      {"strong_branching_iteration_limit",
       [](auto& o) { o.strong_branching_iteration_limit = -1; }},
      {"heuristic_frequency", [](auto& o) { o.heuristic_frequency = 0; }},
      {"known_lower_bound", [=](auto& o) { o.known_lower_bound = nan; }},
      {"known_lower_bound", [=](auto& o) { o.known_lower_bound = inf; }},
      {"verbosity", [](auto& o) { o.verbosity = -1; }},
      {"verbosity", [](auto& o) { o.verbosity = 3; }},
      {"log_interval_seconds", [](auto& o) { o.log_interval_seconds = 0; }},
  };
  const MipExample e = Knapsack();
  std::unique_ptr<LpBackend> backend = MakeLpBackend(LpBackendKind::kClp);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.field);
    BranchAndCutOptions o;
    c.set(o);
    std::string error;
    EXPECT_FALSE(o.IsValid(&error));
    EXPECT_TRUE(test::Contains(error, c.field)) << error;
    EXPECT_FALSE(o.IsValid(nullptr));
    const std::string thrown = test::ErrorOf(
        [&] { BranchAndCut bc(e.problem, backend.get(), nullptr, o); });
    EXPECT_TRUE(test::Contains(thrown, c.field)) << thrown;
  }
  // Limits that are valid: infinite time, minus-infinity known bound.
  BranchAndCutOptions o;
  o.time_limit_seconds = inf;
  o.known_lower_bound = -inf;
  o.max_cut_rounds_root = 0;
  o.max_cut_rounds_node = 0;
  EXPECT_TRUE(o.IsValid(nullptr));
}

TEST(BranchAndCutConstruction, MismatchedProblemVectorsThrow) {
  std::unique_ptr<LpBackend> backend = MakeLpBackend(LpBackendKind::kClp);
  MixedIntegerProblem p = Knapsack().problem;
  p.integer.pop_back();
  EXPECT_TRUE(test::Contains(
      test::ErrorOf([&] { BranchAndCut bc(p, backend.get(), nullptr, {}); }),
      "integer"));
  p = Knapsack().problem;
  p.branch_priority = {1, 2};
  EXPECT_TRUE(test::Contains(
      test::ErrorOf([&] { BranchAndCut bc(p, backend.get(), nullptr, {}); }),
      "branch_priority"));
  p = Knapsack().problem;
  p.implications = {{0, 7}};
  EXPECT_TRUE(test::Contains(
      test::ErrorOf([&] { BranchAndCut bc(p, backend.get(), nullptr, {}); }),
      "implication"));
  p = Knapsack().problem;
  EXPECT_TRUE(test::Contains(
      test::ErrorOf([&] { BranchAndCut bc(p, nullptr, nullptr, {}); }),
      "backend"));
}

// Implications x_b <= x_c with b binary: the optimum is that of the problem
// with the rows x_b - x_c <= 0 (they are part of the LP here, as in the
// exact postman model; the implications only add bound propagation).
TEST(BranchAndCutImplications, PropagationKeepsTheOptimum) {
  for (LpBackendKind kind : {LpBackendKind::kClp, LpBackendKind::kIpopt}) {
    SCOPED_TRACE(LpBackendKindName(kind));
    // Facility-location-like: y_k binary "open" (usage), x_k integer
    // amount; each of 3 customers row needs sum over its facilities of
    // y >= 1; x_k >= y_k with cost on x only: cost c_k x_k.
    LpModel m;
    const double cost[] = {3, 2, 4, 2};
    for (double c : cost) m.AddColumn(c, 0, 3);        // x0..x3
    for (int k = 0; k < 4; ++k) m.AddColumn(0, 0, 1);  // y0..y3 (cols 4..7)
    for (int k = 0; k < 4; ++k) {
      m.AddRow(-kLpInfinity, 0, {T(k, -1), T(4 + k, 1)});
    }
    m.AddRow(1, kLpInfinity, {T(4, 1), T(5, 1)});
    m.AddRow(1, kLpInfinity, {T(5, 1), T(6, 1)});
    m.AddRow(1, kLpInfinity, {T(6, 1), T(7, 1), T(4, 1)});
    MixedIntegerProblem p = AllInteger(std::move(m), "implications");
    p.branch_priority = {0, 0, 0, 0, 1, 1, 1, 1};
    p.implications = {{4, 0}, {5, 1}, {6, 2}, {7, 3}};
    const CbcReferenceResult cbc = SolveMilpWithCbc(p.lp, p.integer);
    ASSERT_EQ(cbc.status, CbcReferenceStatus::kOptimal);
    // y1 and y3 (2 + 2) cover rows 1, 2 and 3.
    EXPECT_DOUBLE_EQ(cbc.objective, 4.0);
    const BranchAndCutResult r = Solve(kind, p);
    ExpectConsistent(p, r);
    EXPECT_TRUE(r.optimal()) << r.FullReport();
    EXPECT_TRUE(Near(r.objective, cbc.objective)) << r.objective;
  }
}

TEST(BranchAndCutReports, ReportsNameTheStatusAndObjective) {
  const BranchAndCutResult r = Solve(LpBackendKind::kClp, Knapsack().problem);
  EXPECT_TRUE(test::StartsWith(r.BriefReport(), "optimal")) << r.BriefReport();
  EXPECT_TRUE(test::Contains(r.BriefReport(), "-24")) << r.BriefReport();
  EXPECT_TRUE(test::Contains(r.FullReport(), "branch-and-cut"))
      << r.FullReport();
  EXPECT_TRUE(test::Contains(r.message, "knapsack")) << r.message;
}

// --- SafeLpDualBound
// -------------------------------------------------------------

class SafeLpDualBoundTest : public ::testing::TestWithParam<LpBackendKind> {};

TEST_P(SafeLpDualBoundTest, EqualsTheObjectiveForClpAndIsBelowItForIpopt) {
  int checked = 0;
  for (const testing::LpExample& e : testing::LpCatalogue()) {
    if (e.status != LpStatus::kOptimal) continue;
    SCOPED_TRACE(e.name);
    std::unique_ptr<LpBackend> backend = MakeLpBackend(GetParam());
    backend->Load(e.model);
    const LpResult lp = backend->Solve();
    ASSERT_TRUE(lp.optimal()) << lp.BriefReport();
    const double bound = SafeLpDualBound(e.model, lp, 1e-6);
    const double s = Scale(lp.objective);
    if (GetParam() == LpBackendKind::kClp) {
      EXPECT_NEAR(bound, lp.objective, 1e-9 * s);
    } else {
      EXPECT_LE(bound, lp.objective + 1e-12 * s);
      EXPECT_GE(bound, lp.objective - 1e-5 * s);
    }
    if (e.objective.has_value()) {
      // Against the true optimum: exact for Clp; Ipopt's near-optimal duals
      // (reduced costs below the tolerance count as 0) can overstate it by
      // round-off (measured 2.3e-9 relative on equality_rows).
      const double slack = GetParam() == LpBackendKind::kClp ? 1e-9 : 1e-8;
      EXPECT_LE(bound, *e.objective + slack * Scale(*e.objective))
          << std::setprecision(17) << bound << " vs " << *e.objective
          << " (objective " << lp.objective << ")";
    }
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

INSTANTIATE_TEST_SUITE_P(Backends, SafeLpDualBoundTest, kBackends, BackendName);

TEST(SafeLpDualBound, NonZeroReducedCostOnAnInfiniteBoundFallsBack) {
  // min x over x >= 0 (one column, no rows), with a reduced cost 1 claimed
  // on a free column: D(y) would be -infinity.
  LpModel m;
  m.AddColumn(1, -kLpInfinity, kLpInfinity);
  LpResult r;
  r.status = LpStatus::kOptimal;
  r.objective = 5.0;
  r.x = {5.0};
  r.reduced_costs = {1.0};
  EXPECT_DOUBLE_EQ(SafeLpDualBound(m, r, 1e-7), 5.0 - 5e-6);
  // Below the tolerance the reduced cost counts as 0: D(y) = 0 <= 5.
  r.reduced_costs = {1e-8};
  EXPECT_DOUBLE_EQ(SafeLpDualBound(m, r, 1e-7), 0.0);
}

TEST(SafeLpDualBound, NeverExceedsTheObjective) {
  // min x s.t. x >= 1 (row), with an overstated dual y = 2: D(y) = 2 > 1.
  LpModel m;
  m.AddColumn(1, 0, kLpInfinity);
  m.AddRow(1, kLpInfinity, {T(0, 1)});
  LpResult r;
  r.status = LpStatus::kOptimal;
  r.objective = 1.0;
  r.x = {1.0};
  r.row_activity = {1.0};
  r.row_duals = {2.0};
  r.reduced_costs = {-1.0};  // c - A^T y; at x = 1 (no upper bound)
  // d < 0 meets col_hi = inf: the fallback.
  EXPECT_DOUBLE_EQ(SafeLpDualBound(m, r, 1e-7), 1.0 - 1e-6);
  r.row_duals = {1.0};
  r.reduced_costs = {0.0};
  EXPECT_DOUBLE_EQ(SafeLpDualBound(m, r, 1e-7), 1.0);
}

}  // namespace
}  // namespace coverwalk

namespace coverwalk {
namespace {

TEST(FormatGapPercent, ShowsThreeSignificantDigitsAndZeroBelowDisplayPrecision) {
  EXPECT_EQ(FormatGapPercent(0.0958), "9.58%");
  EXPECT_EQ(FormatGapPercent(0.167), "16.7%");
  EXPECT_EQ(FormatGapPercent(0.000123), "0.0123%");
  EXPECT_EQ(FormatGapPercent(2.1e-16), "0%");  // round-off, not "2.1e-14%"
  EXPECT_EQ(FormatGapPercent(0.0), "0%");
  EXPECT_EQ(FormatGapPercent(-1e-12), "0%");
  EXPECT_EQ(FormatGapPercent(std::numeric_limits<double>::infinity()), "-");
}

// min x0 + x1, x0 + x1 >= 1.5, integers in [0, 10]: optimum 2, LP 1.5.
MixedIntegerProblem HalfCover() {
  LpModel m;
  m.AddColumn(1, 0, 10);
  m.AddColumn(1, 0, 10);
  m.AddRow(1.5, kLpInfinity, {{0, 1.0}, {1, 1.0}});
  MixedIntegerProblem p;
  p.lp = std::move(m);
  p.integer = {1, 1};
  p.name = "half";
  return p;
}

TEST(BranchAndCutLog, StartLineShowsNoBoundBeforeOneIsProvenAndDoneNoOpenNodes) {
  auto backend = MakeLpBackend(LpBackendKind::kClp);
  BranchAndCutOptions options;
  options.verbosity = 1;
  BranchAndCut bc(HalfCover(), backend.get(), nullptr, options);
  const std::vector<double> start = {3.0, 0.0};  // incumbent 3
  bc.SetIncumbent(start);
  ::testing::internal::CaptureStderr();
  const BranchAndCutResult r = bc.Solve();
  const std::string log = ::testing::internal::GetCapturedStderr();
  ASSERT_TRUE(r.optimal());
  EXPECT_DOUBLE_EQ(r.objective, 2.0);
  EXPECT_EQ(r.open_nodes, 0);
  const std::string first = log.substr(0, log.find('\n'));
  EXPECT_NE(first.find("[half] start"), std::string::npos) << log;
  EXPECT_NE(first.find("incumbent 3 bound -"), std::string::npos) << first;
  EXPECT_EQ(first.find("gap"), std::string::npos) << first;
  const size_t done = log.find("[half] done");
  ASSERT_NE(done, std::string::npos) << log;
  const std::string last = log.substr(done, log.find('\n', done) - done);
  EXPECT_NE(last.find(" open 0 "), std::string::npos) << last;
  EXPECT_NE(last.find("gap 0%"), std::string::npos) << last;
}

TEST(BranchAndCutLog, KnownLowerBoundIsShownFromTheStart) {
  auto backend = MakeLpBackend(LpBackendKind::kClp);
  BranchAndCutOptions options;
  options.verbosity = 1;
  options.known_lower_bound = 1.0;
  BranchAndCut bc(HalfCover(), backend.get(), nullptr, options);
  const std::vector<double> start = {3.0, 0.0};
  bc.SetIncumbent(start);
  ::testing::internal::CaptureStderr();
  bc.Solve();
  const std::string log = ::testing::internal::GetCapturedStderr();
  const std::string first = log.substr(0, log.find('\n'));
  EXPECT_NE(first.find("incumbent 3 bound 1 gap 66.7%"), std::string::npos)
      << first;
}

}  // namespace
}  // namespace coverwalk
