// The LP backends against the catalogue of tests/solvers/lp_catalogue.h:
// every test parameterised over {ipopt, clp}. Optimal points are checked
// against their KKT conditions here, independently of the backends, with the
// sign convention of solvers/lp_backend.h.
#include "solvers/lp_backend.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "core/errors.h"
#include "solvers/clp_lp_backend.h"
#include "solvers/ipopt_lp_backend.h"
#include "solvers/lp_model.h"
#include "tests/solvers/lp_catalogue.h"

namespace coverwalk {
namespace {

using testing::LpCatalogue;
using testing::LpExample;

constexpr double kRelTol = 1e-6;

double Scale(double a, double b = 0.0) {
  return std::max({1.0, std::abs(a), std::abs(b)});
}

bool Near(double a, double b, double rel = kRelTol) {
  if (std::isinf(a) || std::isinf(b)) return a == b;
  return std::abs(a - b) <= rel * Scale(a, b);
}

// Scale of a bound pair for absolute tolerances: 1 + the finite magnitudes.
double BoundScale(double lo, double hi) {
  double s = 1.0;
  if (std::isfinite(lo)) s = std::max(s, std::abs(lo));
  if (std::isfinite(hi)) s = std::max(s, std::abs(hi));
  return s;
}

// Checks that (x, y, d) of `r` is optimal for `lp` under the convention
// d = c - A^T y, y_i > 0 only at an active lower row bound, y_i < 0 only at an
// active upper one (likewise d for columns), with zero duality gap. Returns
// "" when it holds, else the first violation.
std::string KktViolation(const LpModel& lp, const LpResult& r,
                         double tol = kRelTol) {
  const int32_t n = lp.num_cols(), m = lp.num_rows();
  char buf[256];
  if (static_cast<int32_t>(r.x.size()) != n ||
      static_cast<int32_t>(r.row_duals.size()) != m ||
      static_cast<int32_t>(r.reduced_costs.size()) != n) {
    return "wrong vector sizes";
  }
  // Primal feasibility, with A x recomputed here.
  std::vector<double> ax(m, 0.0);
  for (size_t e = 0; e < lp.entry_rows().size(); ++e) {
    ax[lp.entry_rows()[e]] += lp.entry_values()[e] * r.x[lp.entry_cols()[e]];
  }
  for (int32_t j = 0; j < n; ++j) {
    const double s = tol * BoundScale(lp.col_lo(j), lp.col_hi(j));
    if (r.x[j] < lp.col_lo(j) - s || r.x[j] > lp.col_hi(j) + s) {
      std::snprintf(buf, sizeof buf, "x[%d] = %g outside [%g, %g]", j, r.x[j],
                    lp.col_lo(j), lp.col_hi(j));
      return buf;
    }
  }
  for (int32_t i = 0; i < m; ++i) {
    const double s = tol * BoundScale(lp.row_lo(i), lp.row_hi(i));
    if (ax[i] < lp.row_lo(i) - s || ax[i] > lp.row_hi(i) + s) {
      std::snprintf(buf, sizeof buf, "row %d: A x = %g outside [%g, %g]", i,
                    ax[i], lp.row_lo(i), lp.row_hi(i));
      return buf;
    }
    if (std::abs(ax[i] - r.row_activity[i]) > tol * Scale(ax[i])) {
      std::snprintf(buf, sizeof buf, "row %d: row_activity %g != A x %g", i,
                    r.row_activity[i], ax[i]);
      return buf;
    }
  }
  // Stationarity: d = c - A^T y, recomputed here.
  std::vector<double> d(lp.costs());
  for (size_t e = 0; e < lp.entry_rows().size(); ++e) {
    d[lp.entry_cols()[e]] -=
        lp.entry_values()[e] * r.row_duals[lp.entry_rows()[e]];
  }
  for (int32_t j = 0; j < n; ++j) {
    if (std::abs(d[j] - r.reduced_costs[j]) > tol * Scale(lp.cost(j))) {
      std::snprintf(buf, sizeof buf,
                    "column %d: reduced cost %g != c - A^T y = %g", j,
                    r.reduced_costs[j], d[j]);
      return buf;
    }
  }
  // Dual signs and complementary slackness; the gap c^T x - D(y) is the sum
  // of the complementarity products.
  double primal = 0.0, dual = 0.0;
  for (int32_t j = 0; j < n; ++j) primal += lp.cost(j) * r.x[j];
  auto side = [&](const char* what, int32_t k, double mult, double value,
                  double lo, double hi, std::string* error) {
    const double s = BoundScale(lo, hi);
    double bound = value;  // a zero multiplier contributes mult * value
    if (mult > tol) {
      if (!std::isfinite(lo)) {
        std::snprintf(buf, sizeof buf,
                      "%s %d: multiplier %g > 0 without a lower bound", what, k,
                      mult);
        *error = buf;
      }
      bound = lo;
    } else if (mult < -tol) {
      if (!std::isfinite(hi)) {
        std::snprintf(buf, sizeof buf,
                      "%s %d: multiplier %g < 0 without an upper bound", what,
                      k, mult);
        *error = buf;
      }
      bound = hi;
    }
    if (std::isfinite(bound) &&
        std::abs(mult * (value - bound)) > tol * s * Scale(mult)) {
      std::snprintf(buf, sizeof buf,
                    "%s %d: complementarity %g * (%g - %g) is not 0", what, k,
                    mult, value, bound);
      *error = buf;
    }
    dual += mult * (std::isfinite(bound) ? bound : value);
  };
  std::string error;
  for (int32_t i = 0; i < m && error.empty(); ++i) {
    side("row", i, r.row_duals[i], ax[i], lp.row_lo(i), lp.row_hi(i), &error);
  }
  for (int32_t j = 0; j < n && error.empty(); ++j) {
    side("column", j, d[j], r.x[j], lp.col_lo(j), lp.col_hi(j), &error);
  }
  if (!error.empty()) return error;
  if (!Near(primal, dual)) {
    std::snprintf(buf, sizeof buf, "duality gap: primal %.12g, dual %.12g",
                  primal, dual);
    return buf;
  }
  if (!Near(primal, r.objective)) {
    std::snprintf(buf, sizeof buf, "objective %.12g != c^T x = %.12g",
                  r.objective, primal);
    return buf;
  }
  return "";
}

LpResult SolveFresh(LpBackendKind kind, const LpModel& lp,
                    const LpBackendOptions& options = {}) {
  std::unique_ptr<LpBackend> backend = MakeLpBackend(kind, options);
  backend->Load(lp);
  return backend->Solve();
}

// The first `keep` rows as a model, and the others as LpRows.
std::pair<LpModel, std::vector<LpRow>> SplitRows(const LpModel& lp,
                                                 int32_t keep) {
  const LpSparseMatrix csr = lp.RowMajor();
  LpModel head;
  for (int32_t j = 0; j < lp.num_cols(); ++j) {
    head.AddColumn(lp.cost(j), lp.col_lo(j), lp.col_hi(j));
  }
  std::vector<LpRow> tail;
  for (int32_t i = 0; i < lp.num_rows(); ++i) {
    LpRow row{lp.row_lo(i), lp.row_hi(i), {}};
    for (int64_t k = csr.start[i]; k < csr.start[i + 1]; ++k) {
      row.terms.push_back({csr.index[k], csr.value[k]});
    }
    if (i < keep) {
      head.AddRow(row);
    } else {
      tail.push_back(std::move(row));
    }
  }
  return {std::move(head), std::move(tail)};
}

// Same status, and for optimal results the same objective.
void ExpectSameOutcome(const LpResult& a, const LpResult& b) {
  EXPECT_EQ(LpStatusName(a.status), std::string(LpStatusName(b.status)))
      << a.BriefReport() << " vs " << b.BriefReport();
  if (a.optimal() && b.optimal()) {
    EXPECT_TRUE(Near(a.objective, b.objective))
        << a.objective << " vs " << b.objective;
  }
}

// `r` (from a modified, warm-started backend) has the outcome of solving
// `lp` from scratch, with each backend.
void ExpectMatchesFreshSolves(const LpResult& r, const LpModel& lp) {
  for (LpBackendKind kind : {LpBackendKind::kIpopt, LpBackendKind::kClp}) {
    SCOPED_TRACE(std::string("fresh ") + LpBackendKindName(kind));
    ExpectSameOutcome(r, SolveFresh(kind, lp));
  }
}

class LpBackendTest : public ::testing::TestWithParam<LpBackendKind> {
 protected:
  LpBackendKind kind() const { return GetParam(); }
  std::unique_ptr<LpBackend> Make(const LpBackendOptions& options = {}) const {
    return MakeLpBackend(kind(), options);
  }
  // Start-up variants worth running: Ipopt with (default) and without its
  // warm start;
  // Clp with its first solve by initialSolve and by dual simplex from the
  // slack basis (re-solves always start from the previous basis).
  std::vector<LpBackendOptions> Variants() const {
    LpBackendOptions plain, variant;
    if (kind() == LpBackendKind::kIpopt) {
      variant.ipopt_warm_start = false;
    } else {
      variant.clp_initial_solve = false;
    }
    return {plain, variant};
  }
  static std::string VariantName(const LpBackendOptions& o) {
    return !o.ipopt_warm_start    ? "ipopt cold start"
           : !o.clp_initial_solve ? "clp dual from slacks"
                                  : "default options";
  }
};

std::string KindName(const ::testing::TestParamInfo<LpBackendKind>& info) {
  return LpBackendKindName(info.param);
}

TEST_P(LpBackendTest, SolvesEveryCatalogueLpToItsKnownOptimum) {
  for (const LpExample& e : LpCatalogue()) {
    SCOPED_TRACE(e.name);
    const LpResult r = SolveFresh(kind(), e.model);
    ASSERT_EQ(LpStatusName(r.status), std::string(LpStatusName(e.status)))
        << r.FullReport();
    if (!r.optimal()) continue;
    // Objective: the known value, or for the random family Clp's (certified
    // by LpCatalogue.RandomLpOptimaAreCertifiedByDuality).
    const double expected =
        e.objective ? *e.objective
                    : SolveFresh(LpBackendKind::kClp, e.model).objective;
    EXPECT_TRUE(Near(r.objective, expected))
        << r.objective << " vs " << expected;
    if (e.x) {
      for (size_t j = 0; j < e.x->size(); ++j) {
        EXPECT_NEAR(r.x[j], (*e.x)[j], kRelTol * Scale((*e.x)[j])) << "x" << j;
      }
    }
  }
}

// Exactly, not within a tolerance: LpBackend::Solve clips the library's
// point (Clp returned -1.5e-6 on a column >= 0 in a ship stern search, which
// the rounding heuristic rejects as out of range).
TEST_P(LpBackendTest, OptimalPointsLieWithinTheColumnBoundsExactly) {
  int checked = 0;
  for (const LpExample& e : LpCatalogue()) {
    SCOPED_TRACE(e.name);
    const LpResult r = SolveFresh(kind(), e.model);
    if (!r.optimal()) continue;
    ++checked;
    for (int32_t j = 0; j < e.model.num_cols(); ++j) {
      EXPECT_GE(r.x[static_cast<size_t>(j)], e.model.col_lo(j)) << "x" << j;
      EXPECT_LE(r.x[static_cast<size_t>(j)], e.model.col_hi(j)) << "x" << j;
    }
  }
  EXPECT_GT(checked, 5);
}

TEST_P(LpBackendTest, OptimalPointsSatisfyKktWithTheDocumentedDualSigns) {
  for (const LpExample& e : LpCatalogue()) {
    if (e.status != LpStatus::kOptimal) continue;
    SCOPED_TRACE(e.name);
    const LpResult r = SolveFresh(kind(), e.model);
    ASSERT_TRUE(r.optimal()) << r.FullReport();
    EXPECT_EQ(KktViolation(e.model, r), "");
  }
}

TEST_P(LpBackendTest, RowDualsEqualTheUniqueDualsOfTheCatalogue) {
  int checked = 0;
  for (const LpExample& e : LpCatalogue()) {
    if (!e.row_duals) continue;
    SCOPED_TRACE(e.name);
    const LpResult r = SolveFresh(kind(), e.model);
    ASSERT_TRUE(r.optimal()) << r.FullReport();
    ASSERT_EQ(r.row_duals.size(), e.row_duals->size());
    for (size_t i = 0; i < r.row_duals.size(); ++i) {
      EXPECT_NEAR(r.row_duals[i], (*e.row_duals)[i], kRelTol) << "row " << i;
    }
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

TEST_P(LpBackendTest, ReportsInfeasibleAndUnboundedLpsAsStatuses) {
  const LpResult infeasible = SolveFresh(kind(), testing::InfeasibleLp().model);
  EXPECT_EQ(infeasible.status, LpStatus::kInfeasible)
      << infeasible.FullReport();
  EXPECT_EQ(infeasible.objective, kLpInfinity);
  const LpResult box = SolveFresh(kind(), testing::InfeasibleBoxLp().model);
  EXPECT_EQ(box.status, LpStatus::kInfeasible) << box.FullReport();
  const LpResult combined =
      SolveFresh(kind(), testing::InfeasibleCombinationLp().model);
  EXPECT_EQ(combined.status, LpStatus::kInfeasible) << combined.FullReport();
  const LpResult unbounded = SolveFresh(kind(), testing::UnboundedLp().model);
  EXPECT_EQ(unbounded.status, LpStatus::kUnbounded) << unbounded.FullReport();
  EXPECT_EQ(unbounded.objective, -kLpInfinity);
}

TEST_P(LpBackendTest, AddRowsThenResolveEqualsFreshSolveOfTheBiggerLp) {
  for (const LpBackendOptions& options : Variants()) {
    for (const LpExample& e : LpCatalogue()) {
      if (e.model.num_rows() < 2) continue;
      SCOPED_TRACE(e.name + ", " + VariantName(options));
      auto [head, tail] = SplitRows(e.model, e.model.num_rows() / 2);
      std::unique_ptr<LpBackend> backend = Make(options);
      backend->Load(head);
      backend->Solve();
      EXPECT_EQ(backend->AddRows(tail), head.num_rows());
      EXPECT_EQ(backend->num_rows(), e.model.num_rows());
      const LpResult r = backend->Solve();
      ExpectMatchesFreshSolves(r, e.model);
      if (r.optimal()) {
        EXPECT_EQ(KktViolation(e.model, r), "");
      }
    }
  }
}

// New bounds for column j that cut off the current value x_j.
std::pair<double, double> BoundsCuttingOff(const LpModel& lp, int32_t j,
                                           double xj) {
  const double lo = lp.col_lo(j), hi = lp.col_hi(j);
  if (lo == hi) return {lo, hi};
  if (xj - 0.5 >= lo) return {lo, std::floor(xj - 0.5)};
  return {std::min(hi, std::ceil(xj + 0.5)), hi};
}

// Clp's basis saved at an optimum and restored after the LP was moved away
// and back restarts at that optimum: the re-solve takes no pivots and gives
// the same objective. Ipopt keeps no basis: nothing to save or restore.
TEST_P(LpBackendTest, RestoredWarmStartRestartsAtTheSavedOptimum) {
  int checked = 0;
  for (const LpExample& e : LpCatalogue()) {
    if (e.status != LpStatus::kOptimal) continue;
    SCOPED_TRACE(e.name);
    std::unique_ptr<LpBackend> backend = Make();
    backend->Load(e.model);
    EXPECT_TRUE(backend->SaveWarmStart().empty());  // nothing solved yet
    const LpResult first = backend->Solve();
    ASSERT_TRUE(first.optimal()) << first.FullReport();
    const LpWarmStart saved = backend->SaveWarmStart();
    if (kind() == LpBackendKind::kIpopt) {
      EXPECT_TRUE(saved.empty());
      EXPECT_FALSE(backend->RestoreWarmStart(saved));
      continue;
    }
    ASSERT_FALSE(saved.empty());
    EXPECT_EQ(saved.num_cols, e.model.num_cols());
    EXPECT_EQ(saved.num_rows, e.model.num_rows());
    // Move away: cut off x_0, solve, put the bound back.
    const auto [lo, hi] = BoundsCuttingOff(e.model, 0, first.x[0]);
    backend->SetColumnBounds(0, lo, hi);
    backend->Solve();
    backend->SetColumnBounds(0, e.model.col_lo(0), e.model.col_hi(0));
    ASSERT_TRUE(backend->RestoreWarmStart(saved));
    const LpResult again = backend->Solve();
    ASSERT_TRUE(again.optimal()) << again.FullReport();
    EXPECT_EQ(again.iterations, 0);
    EXPECT_NEAR(again.objective, first.objective,
                1e-9 * std::max(1.0, std::abs(first.objective)));
    ++checked;
  }
  if (kind() == LpBackendKind::kClp) {
    EXPECT_GE(checked, 5);
  }
}

TEST_P(LpBackendTest, WarmStartOfAnotherSizeIsRefusedAndChangesNothing) {
  const LpExample e = LpCatalogue().front();
  std::unique_ptr<LpBackend> backend = Make();
  backend->Load(e.model);
  backend->Solve();
  LpWarmStart other = backend->SaveWarmStart();
  other.num_rows += 1;
  other.data.push_back(0);
  EXPECT_FALSE(backend->RestoreWarmStart(other));
  EXPECT_FALSE(backend->RestoreWarmStart(LpWarmStart{}));
  EXPECT_TRUE(backend->Solve().optimal());
}


TEST_P(LpBackendTest, SetColumnBoundsThenResolveEqualsFreshSolve) {
  for (const LpBackendOptions& options : Variants()) {
    for (const LpExample& e : LpCatalogue()) {
      if (e.status != LpStatus::kOptimal) continue;
      SCOPED_TRACE(e.name + ", " + VariantName(options));
      std::unique_ptr<LpBackend> backend = Make(options);
      backend->Load(e.model);
      LpResult r = backend->Solve();
      ASSERT_TRUE(r.optimal());
      LpModel changed = e.model;
      // Single form on column 0, then the batch form on the last two.
      auto [lo0, hi0] = BoundsCuttingOff(changed, 0, r.x[0]);
      if (lo0 > hi0) continue;
      changed.SetColumnBounds(0, lo0, hi0);
      backend->SetColumnBounds(0, lo0, hi0);
      r = backend->Solve();
      ExpectMatchesFreshSolves(r, changed);
      if (!r.optimal() || changed.num_cols() < 3) continue;
      std::vector<int32_t> cols;
      std::vector<double> lo, hi;
      for (int32_t j : {changed.num_cols() - 1, changed.num_cols() - 2}) {
        const auto [l, h] = BoundsCuttingOff(changed, j, r.x[j]);
        if (l > h) continue;
        cols.push_back(j);
        lo.push_back(l);
        hi.push_back(h);
        changed.SetColumnBounds(j, l, h);
      }
      backend->SetColumnBounds(cols, lo, hi);
      r = backend->Solve();
      ExpectMatchesFreshSolves(r, changed);
      if (r.optimal()) {
        EXPECT_EQ(KktViolation(changed, r), "");
      }
      // Relaxing back to the original bounds restores the original optimum.
      for (int32_t j = 0; j < changed.num_cols(); ++j) {
        backend->SetColumnBounds(j, e.model.col_lo(j), e.model.col_hi(j));
      }
      ExpectMatchesFreshSolves(backend->Solve(), e.model);
    }
  }
}

TEST_P(LpBackendTest, RemoveRowsThenResolveEqualsFreshSolve) {
  for (const LpExample& e : LpCatalogue()) {
    if (e.model.num_rows() < 2) continue;
    SCOPED_TRACE(e.name);
    std::unique_ptr<LpBackend> backend = Make();
    backend->Load(e.model);
    backend->Solve();
    std::vector<int32_t> odd;
    for (int32_t i = e.model.num_rows() - 1; i >= 1; i -= 2) odd.push_back(i);
    LpModel smaller = e.model;
    smaller.RemoveRows(odd);
    backend->RemoveRows(odd);
    EXPECT_EQ(backend->num_rows(), smaller.num_rows());
    const LpResult r = backend->Solve();
    ExpectMatchesFreshSolves(r, smaller);
    if (r.optimal()) {
      EXPECT_EQ(KktViolation(smaller, r), "");
    }
  }
}

// "Visit" cuts sum_{a in out(v)} x_a >= 1 for nodes v whose out-flow in x is
// below 1: valid for the instance's LP as an LP row, and violated by x.
std::vector<LpRow> ViolatedVisitCuts(const testing::RandomCirculation& g,
                                     const std::vector<double>& x,
                                     size_t max_cuts) {
  std::vector<double> out_flow(g.num_nodes, 0.0);
  std::vector<std::vector<LpTerm>> out_arcs(g.num_nodes);
  for (size_t a = 0; a < g.arcs.size(); ++a) {
    out_flow[g.arcs[a].tail] += x[a];
    out_arcs[g.arcs[a].tail].push_back({static_cast<int32_t>(a), 1.0});
  }
  std::vector<LpRow> cuts;
  for (int32_t v = 0; v < g.num_nodes && cuts.size() < max_cuts; ++v) {
    if (out_flow[v] < 1.0 - 1e-6)
      cuts.push_back({1.0, kLpInfinity, out_arcs[v]});
  }
  return cuts;
}

// 60 nodes, 4 neighbours, 50 targets, seed 31: many nodes the LP optimum
// does not visit, so there are violated visit cuts for several rounds.
testing::RandomCirculation CutTestCirculation() {
  testing::RandomCirculationSpec spec;
  spec.nodes = 60;
  spec.targets = 50;
  spec.side = 30.0;
  spec.seed = 31;
  return testing::MakeRandomCirculation(spec);
}

// A branch-and-cut-like sequence on a random circulation LP: add violated
// cuts, branch on a fractional column, drop cuts, relax the branch; after
// every step the warm re-solve equals a fresh solve of the same LP.
TEST_P(LpBackendTest, ACutAndBranchSequenceMatchesFreshSolvesAtEveryStep) {
  for (const LpBackendOptions& options : Variants()) {
    SCOPED_TRACE(VariantName(options));
    const testing::RandomCirculation g = CutTestCirculation();
    std::unique_ptr<LpBackend> backend = Make(options);
    backend->Load(g.model);
    LpResult r = backend->Solve();
    ASSERT_TRUE(r.optimal());
    const int32_t base_rows = g.model.num_rows();
    for (int step = 0; step < 3; ++step) {
      const std::vector<LpRow> cuts = ViolatedVisitCuts(g, r.x, 4);
      ASSERT_FALSE(cuts.empty());
      backend->AddRows(cuts);
      r = backend->Solve();
      ExpectMatchesFreshSolves(r, backend->model());
      ASSERT_TRUE(r.optimal());
      EXPECT_EQ(KktViolation(backend->model(), r), "");
      // Branch: x_j <= floor(x_j) on the most fractional column.
      int32_t j = 0;
      double best = -1.0;
      for (int32_t k = 0; k < backend->num_cols(); ++k) {
        const double f = std::abs(r.x[k] - std::round(r.x[k]));
        if (f > best) {
          best = f;
          j = k;
        }
      }
      if (best > 1e-6) {
        backend->SetColumnBounds(j, 0.0, std::floor(r.x[j]));
        r = backend->Solve();
        ExpectMatchesFreshSolves(r, backend->model());
        ASSERT_TRUE(r.optimal());
      }
    }
    // Age out: drop every cut that is slack, then relax all bounds.
    std::vector<int32_t> slack;
    for (int32_t i = base_rows; i < backend->num_rows(); ++i) {
      if (r.row_activity[i] > 1.0 + 1e-6) slack.push_back(i);
    }
    backend->RemoveRows(slack);
    for (int32_t k = 0; k < backend->num_cols(); ++k) {
      backend->SetColumnBounds(k, 0.0, kLpInfinity);
    }
    r = backend->Solve();
    ExpectMatchesFreshSolves(r, backend->model());
    EXPECT_EQ(KktViolation(backend->model(), r), "");
  }
}

TEST_P(LpBackendTest, InvalidCallsThrowInputErrorAndChangeNothing) {
  std::unique_ptr<LpBackend> backend = Make();
  EXPECT_FALSE(backend->loaded());
  EXPECT_THROW(backend->Solve(), InputError);
  EXPECT_THROW(backend->AddRows({}), InputError);
  EXPECT_THROW(backend->Load(LpModel()), InputError);  // no columns

  const LpExample e = testing::TextbookLp();
  backend->Load(e.model);
  const LpResult before = backend->Solve();
  const std::vector<LpRow> bad_col = {{0, 1, {{0, 1.0}}}, {0, 1, {{2, 1.0}}}};
  EXPECT_THROW(backend->AddRows(bad_col), InputError);
  const std::vector<LpRow> inverted = {{2, 1, {{0, 1.0}}}};
  EXPECT_THROW(backend->AddRows(inverted), InputError);
  const std::vector<LpRow> nan_coef = {{0, 1, {{0, std::nan("")}}}};
  EXPECT_THROW(backend->AddRows(nan_coef), InputError);
  const std::vector<LpRow> duplicate = {{0, 1, {{0, 1.0}, {0, 2.0}}}};
  EXPECT_THROW(backend->AddRows(duplicate), InputError);
  EXPECT_THROW(backend->RemoveRows(std::vector<int32_t>{3}), InputError);
  EXPECT_THROW(backend->RemoveRows(std::vector<int32_t>{1, 1}), InputError);
  EXPECT_THROW(backend->SetColumnBounds(2, 0, 1), InputError);
  EXPECT_THROW(backend->SetColumnBounds(0, 1, 0), InputError);
  EXPECT_THROW(backend->SetColumnBounds(0, kLpInfinity, kLpInfinity),
               InputError);
  const std::vector<int32_t> cols = {0, 1};
  const std::vector<double> one = {0.0};
  EXPECT_THROW(backend->SetColumnBounds(cols, one, one), InputError);
  const std::vector<int32_t> twice = {0, 0};
  const std::vector<double> two = {0.0, 0.0};
  EXPECT_THROW(backend->SetColumnBounds(twice, two, two), InputError);
  LpBackendOptions bad;
  bad.ipopt_tol = 0.0;
  EXPECT_THROW(backend->SetOptions(bad), InputError);

  EXPECT_EQ(backend->num_rows(), e.model.num_rows());
  EXPECT_EQ(backend->model().col_hi(0), kLpInfinity);
  const LpResult after = backend->Solve();
  ExpectSameOutcome(after, before);
  EXPECT_TRUE(Near(after.objective, -36.0));
}

TEST_P(LpBackendTest, CountsSolvesIterationsAndTime) {
  std::unique_ptr<LpBackend> backend = Make();
  backend->Load(testing::TextbookLp().model);
  const LpResult a = backend->Solve();
  backend->SetColumnBounds(0, 0, 1);
  const LpResult b = backend->Solve();
  const LpBackendStats& s = backend->stats();
  EXPECT_EQ(s.loads, 1);
  EXPECT_EQ(s.solves, 2);
  EXPECT_EQ(s.optimal_solves, 2);
  EXPECT_EQ(s.bound_changes, 1);
  EXPECT_EQ(s.iterations, a.iterations + b.iterations);
  if (kind() == LpBackendKind::kIpopt) {
    EXPECT_GT(a.iterations, 0);
  }
  EXPECT_GT(a.seconds, 0.0);
  EXPECT_DOUBLE_EQ(s.solve_seconds, a.seconds + b.seconds);
  EXPECT_EQ(a.backend, kind());
  EXPECT_NE(a.BriefReport().find(LpBackendKindName(kind())), std::string::npos);
}

TEST_P(LpBackendTest, StopsAtTheIterationLimitWithThatStatus) {
  LpBackendOptions options;
  options.simplex_iteration_limit = 1;
  options.ipopt_iteration_limit = 1;
  const LpModel lp = testing::RandomFeasibleLp(14, 22, 0.3, 11);
  const LpResult r = SolveFresh(kind(), lp, options);
  EXPECT_EQ(r.status, LpStatus::kIterationLimit) << r.FullReport();
  EXPECT_LE(r.iterations, 1);
  EXPECT_EQ(r.x.size(), static_cast<size_t>(lp.num_cols()));
}

INSTANTIATE_TEST_SUITE_P(Backends, LpBackendTest,
                         ::testing::Values(LpBackendKind::kIpopt,
                                           LpBackendKind::kClp),
                         KindName);

// --- The catalogue itself ----------------------------------------------------

TEST(LpCatalogue, RandomLpOptimaAreCertifiedByDuality) {
  for (const LpExample& e : testing::RandomLps()) {
    SCOPED_TRACE(e.name);
    const LpResult r = SolveFresh(LpBackendKind::kClp, e.model);
    ASSERT_TRUE(r.optimal()) << r.FullReport();
    EXPECT_EQ(KktViolation(e.model, r, 1e-9), "");
  }
}

TEST(LpCatalogue, HalfIntegralCirculationHasAllArcsAtOneHalf) {
  // The integer optimum of the same instance is 4: the LP bound 3 is weak.
  const LpResult r = SolveFresh(LpBackendKind::kClp,
                                testing::HalfIntegralCirculationLp().model);
  ASSERT_TRUE(r.optimal());
  for (double v : r.x) EXPECT_NEAR(v, 0.5, 1e-9);
}

// --- LpModel -----------------------------------------------------------------

TEST(LpModel, RejectsNonFiniteCostsAndEmptyBounds) {
  LpModel m;
  EXPECT_THROW(m.AddColumn(kLpInfinity, 0, 1), InputError);
  EXPECT_THROW(m.AddColumn(std::nan(""), 0, 1), InputError);
  EXPECT_THROW(m.AddColumn(1, 2, 1), InputError);
  EXPECT_THROW(m.AddColumn(1, kLpInfinity, kLpInfinity), InputError);
  EXPECT_THROW(m.AddColumn(1, -kLpInfinity, -kLpInfinity), InputError);
  EXPECT_THROW(m.AddColumn(1, std::nan(""), 1), InputError);
  EXPECT_EQ(m.num_cols(), 0);
  EXPECT_EQ(m.AddColumn(1, -kLpInfinity, kLpInfinity), 0);
  EXPECT_THROW(m.AddRow(1, 0, {}), InputError);
  EXPECT_THROW(m.SetCost(0, kLpInfinity), InputError);
  EXPECT_THROW(m.SetColumnBounds(0, 1, 0), InputError);
}

TEST(LpModel, RejectsIndicesOutOfRangeDuplicatesAndNonFiniteCoefficients) {
  LpModel m;
  m.AddColumn(1, 0, 1);
  m.AddColumn(1, 0, 1);
  EXPECT_THROW(m.AddRow(0, 1, {{2, 1.0}}), InputError);
  EXPECT_THROW(m.AddRow(0, 1, {{-1, 1.0}}), InputError);
  EXPECT_THROW(m.AddRow(0, 1, {{0, 1.0}, {0, 1.0}}), InputError);
  EXPECT_THROW(m.AddRow(0, 1, {{0, kLpInfinity}}), InputError);
  EXPECT_THROW(m.AddColumn(1, 0, 1, {{0, 1.0}}), InputError);  // no row 0
  EXPECT_THROW(m.RemoveRows(std::vector<int32_t>{0}), InputError);
  EXPECT_EQ(m.num_rows(), 0);
  EXPECT_EQ(m.num_nonzeros(), 0);
  try {
    m.AddRow(0, 1, {{0, 1.0}, {5, 1.0}});
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    // The message names the row, the term and the accepted range.
    EXPECT_NE(
        std::string(error.what()).find("column index 5 out of range [0, 2)"),
        std::string::npos)
        << error.what();
  }
}

TEST(LpModel, DropsZeroCoefficientsAndStoresBothOrientations) {
  LpModel m;
  m.AddRow(-kLpInfinity, 1, {});                   // row 0
  m.AddColumn(1, 0, 1, {{0, 2.0}});                // column 0
  m.AddColumn(2, 0, 1, {});                        // column 1
  m.AddRow(0, 0, {{1, 3.0}, {0, 0.0}});            // the zero is dropped
  m.AddRow(0, kLpInfinity, {{1, 5.0}, {0, 4.0}});  // row 2
  EXPECT_EQ(m.num_nonzeros(), 4);
  const LpSparseMatrix csc = m.ColumnMajor();
  EXPECT_EQ(csc.start, (std::vector<int64_t>{0, 2, 4}));
  EXPECT_EQ(csc.index, (std::vector<int32_t>{0, 2, 1, 2}));
  EXPECT_EQ(csc.value, (std::vector<double>{2, 4, 3, 5}));
  const LpSparseMatrix csr = m.RowMajor();
  EXPECT_EQ(csr.start, (std::vector<int64_t>{0, 1, 2, 4}));
  EXPECT_EQ(csr.index, (std::vector<int32_t>{0, 1, 0, 1}));
  EXPECT_EQ(csr.value, (std::vector<double>{2, 3, 4, 5}));
}

TEST(LpModel, AZeroDuplicateIsDroppedANonZeroDuplicateRejected) {
  // Zeros are dropped before the duplicate check.
  LpModel m;
  m.AddColumn(1, 0, 1);
  EXPECT_NO_THROW(m.AddRow(0, 1, {{0, 1.0}, {0, 0.0}}));
  EXPECT_THROW(m.AddRow(0, 1, {{0, 1.0}, {0, -1.0}}), InputError);
}

TEST(LpModel, RemoveRowsKeepsTheOrderOfTheRest) {
  LpModel m;
  m.AddColumn(1, 0, 1);
  for (int i = 0; i < 5; ++i) m.AddRow(i, i + 10, {{0, i + 1.0}});
  m.RemoveRows(std::vector<int32_t>{3, 0});
  ASSERT_EQ(m.num_rows(), 3);
  EXPECT_EQ(m.row_lo(), (std::vector<double>{1, 2, 4}));
  EXPECT_EQ(m.RowMajor().value, (std::vector<double>{2, 3, 5}));
}

TEST(LpModel, ObjectiveActivityAndReducedCostsFollowTheirFormulas) {
  const LpModel m = testing::TextbookLp().model;
  const std::vector<double> x = {2, 6}, y = {0, -1.5, -1};
  EXPECT_DOUBLE_EQ(m.Objective(x), -36.0);
  EXPECT_EQ(m.RowActivity(x), (std::vector<double>{2, 12, 18}));
  EXPECT_EQ(m.ReducedCosts(y), (std::vector<double>{0, 0}));  // c - A^T y
}

// --- Options and names -------------------------------------------------------

TEST(LpBackendOptions, DefaultsAreValid) {
  std::string error = "x";
  EXPECT_TRUE(LpBackendOptions().IsValid(&error));
  EXPECT_EQ(error, "");
}

TEST(LpBackendOptions, EachInvalidValueIsRejectedByName) {
  struct Case {
    const char* field;
    void (*set)(LpBackendOptions&);
  };
  const Case cases[] = {
      {"time_limit_seconds",
       [](LpBackendOptions& o) { o.time_limit_seconds = 0; }},
      {"time_limit_seconds",
       [](LpBackendOptions& o) { o.time_limit_seconds = std::nan(""); }},
      {"simplex_iteration_limit",
       [](LpBackendOptions& o) { o.simplex_iteration_limit = 0; }},
      {"ipopt_iteration_limit",
       [](LpBackendOptions& o) { o.ipopt_iteration_limit = -3; }},
      {"ipopt_mehrotra_iterations",
       [](LpBackendOptions& o) { o.ipopt_mehrotra_iterations = 0; }},
      {"primal_tolerance", [](LpBackendOptions& o) { o.primal_tolerance = 0; }},
      {"primal_tolerance",
       [](LpBackendOptions& o) { o.primal_tolerance = 0.5; }},
      {"dual_tolerance", [](LpBackendOptions& o) { o.dual_tolerance = -1e-7; }},
      {"ipopt_tol", [](LpBackendOptions& o) { o.ipopt_tol = 1.0; }},
      {"ipopt_bound_snap",
       [](LpBackendOptions& o) { o.ipopt_bound_snap = -1; }},
      {"ipopt_warm_start_push",
       [](LpBackendOptions& o) { o.ipopt_warm_start_push = 0.0; }},
      {"verbosity", [](LpBackendOptions& o) { o.verbosity = 3; }},
  };
  for (const Case& c : cases) {
    LpBackendOptions o;
    c.set(o);
    std::string error;
    EXPECT_FALSE(o.IsValid(&error)) << c.field;
    EXPECT_NE(error.find(c.field), std::string::npos) << error;
    for (LpBackendKind kind : {LpBackendKind::kIpopt, LpBackendKind::kClp}) {
      EXPECT_THROW(MakeLpBackend(kind, o), InputError) << c.field;
    }
    EXPECT_THROW({ ClpLpBackend clp(o); }, InputError);
    EXPECT_THROW({ IpoptLpBackend ipopt(o); }, InputError);
  }
}

TEST(ParseLpBackendKind, AcceptsIpoptAndClp) {
  EXPECT_EQ(ParseLpBackendKind("ipopt"), LpBackendKind::kIpopt);
  EXPECT_EQ(ParseLpBackendKind("clp"), LpBackendKind::kClp);
  EXPECT_STREQ(LpBackendKindName(ParseLpBackendKind("clp")), "clp");
}

TEST(ParseLpBackendKind, RejectsOtherNamesListingTheAcceptedOnes) {
  for (const char* name : {"gurobi", "Clp", "", "ipopt "}) {
    try {
      ParseLpBackendKind(name);
      FAIL() << name;
    } catch (const InputError& error) {
      const std::string what = error.what();
      EXPECT_NE(what.find("'ipopt'"), std::string::npos) << what;
      EXPECT_NE(what.find("'clp'"), std::string::npos) << what;
      EXPECT_NE(what.find(std::string("'") + name + "'"), std::string::npos);
    }
  }
}

// --- Backend-specific facts --------------------------------------------------

// On CutTestCirculation() plus 8 violated visit cuts, Clp's warm re-solve from
// the previous basis takes far fewer dual simplex pivots than solving the
// bigger LP from a slack basis (Clp 1.17.6: 29 against 116).
TEST(ClpLpBackend, WarmStartAfterAddedCutsTakesFewerPivotsThanAColdSolve) {
  const testing::RandomCirculation g = CutTestCirculation();
  ClpLpBackend warm;
  warm.Load(g.model);
  const LpResult first = warm.Solve();
  ASSERT_TRUE(first.optimal());
  const std::vector<LpRow> cuts = ViolatedVisitCuts(g, first.x, 8);
  ASSERT_EQ(cuts.size(), 8u);
  warm.AddRows(cuts);
  const LpResult resolved = warm.Solve();
  ASSERT_TRUE(resolved.optimal());

  LpBackendOptions slack_basis;
  slack_basis.clp_initial_solve = false;  // count every pivot of the cold solve
  ClpLpBackend cold(slack_basis);
  cold.Load(warm.model());
  const LpResult scratch = cold.Solve();
  ASSERT_TRUE(scratch.optimal());
  EXPECT_TRUE(Near(resolved.objective, scratch.objective));
  std::printf("Clp pivots: first solve %lld, warm re-solve %lld, cold %lld\n",
              static_cast<long long>(first.iterations),
              static_cast<long long>(resolved.iterations),
              static_cast<long long>(scratch.iterations));
  EXPECT_LT(resolved.iterations * 3, scratch.iterations);
}

// min x + y s.t. x + y >= 1 over [0, 1]^2: the optimal face is the segment
// from (1, 0) to (0, 1). Clp returns one of its vertices; Ipopt, by symmetry,
// the centre (1/2, 1/2), which is not a vertex.
TEST(IpoptLpBackend, ReturnsAPointInsideTheOptimalFaceNotAVertex) {
  LpModel m;
  m.AddColumn(1, 0, 1);
  m.AddColumn(1, 0, 1);
  m.AddRow(1, kLpInfinity, {{0, 1.0}, {1, 1.0}});
  const LpResult ipopt = SolveFresh(LpBackendKind::kIpopt, m);
  const LpResult clp = SolveFresh(LpBackendKind::kClp, m);
  ASSERT_TRUE(ipopt.optimal() && clp.optimal());
  EXPECT_NEAR(ipopt.x[0], 0.5, 1e-6);
  EXPECT_NEAR(ipopt.x[1], 0.5, 1e-6);
  EXPECT_EQ(std::min(clp.x[0], clp.x[1]), 0.0);
  EXPECT_EQ(std::max(clp.x[0], clp.x[1]), 1.0);
  EXPECT_NEAR(ipopt.objective, 1.0, 1e-8);
}

TEST(IpoptLpBackend, SnapsValuesNextToABoundExactlyOntoIt) {
  const LpExample e = testing::ColumnBoundOptimumLp();
  const LpResult r = SolveFresh(LpBackendKind::kIpopt, e.model);
  ASSERT_TRUE(r.optimal());
  EXPECT_EQ(r.x, *e.x);  // exact: -1, 5 and 1 are column bounds
  const LpResult circ =
      SolveFresh(LpBackendKind::kIpopt, testing::IntegralCirculationLp().model);
  ASSERT_TRUE(circ.optimal());
  EXPECT_EQ(circ.x[2], 0.0);
  EXPECT_EQ(circ.x[5], 0.0);
  EXPECT_EQ(circ.x[6], 0.0);
}

// --- Paper-scale comparison (a measurement, not a pass/fail timing) ----------
//
// Run by hand (one line):
//   build-lp/tests/lp_backend_test --gtest_also_run_disabled_tests
//     --gtest_filter='LpBackendBenchmark.*'
// A random IP (1) relaxation of the paper's size (15,722 arcs, 4,031 rows).
// For each backend configuration: the cold solve, then a re-solve after 20
// violated visit cuts, then one after branching (x_j <= floor(x_j)) on the 5
// most fractional columns. Prints wall and process CPU times and iterations;
// fails only if the backends disagree on an objective.
TEST(LpBackendBenchmark, DISABLED_PaperScaleCirculationCoveringLp) {
  testing::RandomCirculationSpec spec;
  spec.nodes = 1030;
  spec.neighbours = 13;
  spec.targets = 3000;
  spec.side = 60.0;
  spec.view_radius = 4.0;
  spec.seed = 2010;
  const testing::RandomCirculation g = testing::MakeRandomCirculation(spec);
  std::printf("LP: %d columns, %d rows, %lld non-zeros\n", g.model.num_cols(),
              g.model.num_rows(),
              static_cast<long long>(g.model.num_nonzeros()));
  struct Config {
    const char* name;
    LpBackendKind kind;
    LpBackendOptions options;
  };
  std::vector<Config> configs(4);
  configs[0] = {"ipopt cold re-solves", LpBackendKind::kIpopt, {}};
  configs[0].options.ipopt_warm_start = false;
  configs[1] = {"ipopt warm re-solves", LpBackendKind::kIpopt, {}};
  configs[1].options.ipopt_warm_start = true;
  configs[2] = {"clp initialSolve", LpBackendKind::kClp, {}};
  configs[3] = {"clp dual from slacks", LpBackendKind::kClp, {}};
  configs[3].options.clp_initial_solve = false;
  std::vector<double> objectives[3];
  std::vector<LpRow> cuts;
  std::vector<int32_t> branch_cols;
  for (const Config& c : configs) {
    std::unique_ptr<LpBackend> backend = MakeLpBackend(c.kind, c.options);
    backend->Load(g.model);
    double cpu[3];
    std::clock_t c0 = std::clock();
    const LpResult first = backend->Solve();
    cpu[0] = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    ASSERT_TRUE(first.optimal()) << first.FullReport();
    if (cuts.empty()) cuts = ViolatedVisitCuts(g, first.x, 20);
    backend->AddRows(cuts);
    c0 = std::clock();
    const LpResult cut = backend->Solve();
    cpu[1] = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    ASSERT_TRUE(cut.optimal()) << cut.FullReport();
    if (branch_cols.empty()) {
      std::vector<std::pair<double, int32_t>> frac;
      for (int32_t j = 0; j < backend->num_cols(); ++j) {
        frac.emplace_back(-std::abs(cut.x[j] - std::round(cut.x[j])), j);
      }
      std::sort(frac.begin(), frac.end());
      for (int k = 0; k < 5; ++k) branch_cols.push_back(frac[k].second);
    }
    for (int32_t j : branch_cols) {
      backend->SetColumnBounds(j, 0.0, std::floor(cut.x[j]));
    }
    c0 = std::clock();
    const LpResult branch = backend->Solve();
    cpu[2] = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    ASSERT_TRUE(branch.optimal()) << branch.FullReport();
    std::printf(
        "%-21s first %6.2f s (cpu %6.2f) %5lld it | +%zu cuts %6.2f s (cpu "
        "%6.2f) %5lld it | branch %6.2f s (cpu %6.2f) %5lld it\n",
        c.name, first.seconds, cpu[0], static_cast<long long>(first.iterations),
        cuts.size(), cut.seconds, cpu[1],
        static_cast<long long>(cut.iterations), branch.seconds, cpu[2],
        static_cast<long long>(branch.iterations));
    objectives[0].push_back(first.objective);
    objectives[1].push_back(cut.objective);
    objectives[2].push_back(branch.objective);
  }
  std::printf("objectives: first %.6f, cuts %.6f, branch %.6f\n",
              objectives[0][0], objectives[1][0], objectives[2][0]);
  for (const std::vector<double>& v : objectives) {
    for (double o : v) EXPECT_TRUE(Near(o, v[0])) << o << " vs " << v[0];
  }
}

}  // namespace
}  // namespace coverwalk
