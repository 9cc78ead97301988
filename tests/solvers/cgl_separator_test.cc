// Cgl's general-purpose cuts as a separator (solvers/cgl_separator.h): the
// basis copy re-solves without pivots, every returned cut is violated at the
// LP point and satisfied by CBC's optimal solutions (IP (1) on random
// instances), the Ipopt path returns only valid row-based cuts, and the
// postman solvers give CBC's optima with Cgl on and off.
#include "solvers/cgl_separator.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "core/errors.h"
#include "solvers/cbc_reference.h"
#include "solvers/lp_backend.h"
#include "solvers/postman_model.h"
#include "solvers/postman_solver.h"
#include "tests/solvers/postman_catalogue.h"
#include "tests/solvers/separation_support.h"

namespace coverwalk {
namespace {

using test::Activity;

bool Satisfied(const LpRow& row, std::span<const double> x, double tol) {
  const double a = Activity(row, x);
  return a >= row.lo - tol && a <= row.hi + tol;
}

std::unique_ptr<test::SolvedRelaxation> Solve(const CoverageGraph& g,
                                              LpBackendKind kind) {
  return test::SolveRelaxation(g, kind);
}

test::RandomInstanceOptions Bigger() {
  test::RandomInstanceOptions o;
  o.min_nodes = 12;
  o.max_nodes = 25;
  o.min_targets = 8;
  o.max_targets = 16;
  return o;
}

TEST(CglSeparator, CutsAreViolatedAtTheLpPointAndHoldAtCbcsOptimum) {
  int64_t cuts = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const CoverageGraph g = test::RandomPostmanInstance(seed, Bigger());
    const auto lp = Solve(g, LpBackendKind::kClp);
    const CbcReferenceResult cbc = SolvePostmanIpWithCbc(g);
    ASSERT_EQ(cbc.status, CbcReferenceStatus::kOptimal) << cbc.message;
    CglSeparator separator;
    std::vector<LpRow> found;
    separator.Separate(lp->Context(), &found);
    // The copied basis is Clp's optimal one: no pivots to re-solve.
    EXPECT_EQ(separator.cgl_stats().basis_resolves, 1);
    EXPECT_EQ(separator.cgl_stats().resolve_pivots, 0) << seed;
    for (const LpRow& cut : found) {
      EXPECT_FALSE(Satisfied(cut, lp->result.x, 1e-7)) << "seed " << seed;
      EXPECT_TRUE(Satisfied(cut, cbc.solution, 1e-6)) << "seed " << seed;
    }
    cuts += static_cast<int64_t>(found.size());
  }
  EXPECT_GT(cuts, 0);  // the check is not vacuous
}

TEST(CglSeparator, IpoptPointGetsOnlyValidRowBasedCuts) {
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const CoverageGraph g = test::RandomPostmanInstance(seed, Bigger());
    const auto lp = Solve(g, LpBackendKind::kIpopt);
    const CbcReferenceResult cbc = SolvePostmanIpWithCbc(g);
    ASSERT_EQ(cbc.status, CbcReferenceStatus::kOptimal) << cbc.message;
    CglSeparator separator;
    std::vector<LpRow> found;
    separator.Separate(lp->Context(), &found);
    EXPECT_EQ(separator.cgl_stats().basis_resolves, 0);  // no basis
    for (const LpRow& cut : found) {
      EXPECT_TRUE(Satisfied(cut, cbc.solution, 1e-6)) << "seed " << seed;
    }
  }
}

TEST(CglSeparator, ThreadsGiveTheSameCutsInTheSameOrder) {
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const CoverageGraph g = test::RandomPostmanInstance(seed, Bigger());
    const auto lp = Solve(g, LpBackendKind::kClp);
    std::vector<LpRow> cuts[2];
    for (const int threads : {1, 3}) {
      CglSeparatorOptions options;
      options.threads = threads;
      CglSeparator separator(options);
      separator.Separate(lp->Context(), &cuts[threads == 1 ? 0 : 1]);
    }
    ASSERT_EQ(cuts[0].size(), cuts[1].size()) << seed;
    for (size_t i = 0; i < cuts[0].size(); ++i) {
      EXPECT_EQ(cuts[0][i].lo, cuts[1][i].lo);
      EXPECT_EQ(cuts[0][i].hi, cuts[1][i].hi);
      ASSERT_EQ(cuts[0][i].terms.size(), cuts[1][i].terms.size());
      for (size_t k = 0; k < cuts[0][i].terms.size(); ++k) {
        EXPECT_EQ(cuts[0][i].terms[k].index, cuts[1][i].terms[k].index);
        EXPECT_EQ(cuts[0][i].terms[k].value, cuts[1][i].terms[k].value);
      }
    }
  }
}

TEST(CglSeparator, RunsAtTheRootOnlyAndStopsAfterItsRounds) {
  const CoverageGraph g = test::RandomPostmanInstance(3, Bigger());
  const auto lp = Solve(g, LpBackendKind::kClp);
  CglSeparatorOptions options;
  options.max_rounds = 1;
  CglSeparator separator(options);
  EXPECT_EQ(separator.scope(), CutScope::kRootOnly);
  SeparationContext node = lp->Context();
  node.depth = 2;
  std::vector<LpRow> found;
  separator.Separate(node, &found);
  EXPECT_EQ(separator.cgl_stats().rounds, 0);
  separator.Separate(lp->Context(), &found);
  separator.Separate(lp->Context(), &found);
  EXPECT_EQ(separator.cgl_stats().rounds, 1);
}

TEST(CglSeparator, InvalidOptionsNameTheField) {
  CglSeparatorOptions options;
  options.max_cuts_per_round = 0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("max_cuts_per_round"), std::string::npos) << error;
  EXPECT_THROW(CglSeparator{options}, InputError);
}

TEST(CglSeparator, PostmanOptimaWithAndWithoutCglEqualCbcs) {
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const CoverageGraph g = test::RandomPostmanInstance(100 + seed);
    const CbcReferenceResult ip1 = SolvePostmanIpWithCbc(g);
    const CbcReferenceResult exact = SolveConnectedPostmanWithCbc(g);
    ASSERT_EQ(ip1.status, CbcReferenceStatus::kOptimal) << ip1.message;
    ASSERT_EQ(exact.status, CbcReferenceStatus::kOptimal) << exact.message;
    for (const bool cgl : {false, true}) {
      PostmanSolverOptions options;
      options.cgl_cuts = cgl;
      const PostmanSolution a = SolveApproximatePostman(g, options);
      ASSERT_EQ(a.status, PostmanStatus::kOptimal) << a.message;
      EXPECT_NEAR(a.ip1_objective, ip1.objective, 1e-6) << seed;
      EXPECT_LE(a.search.root_bound, ip1.objective + 1e-6) << seed;
      const PostmanSolution e = SolveExactPostman(g, options, &a);
      ASSERT_EQ(e.status, PostmanStatus::kOptimal) << e.message;
      EXPECT_NEAR(e.cost, exact.objective, 1e-6) << seed;
      EXPECT_LE(e.search.root_bound, exact.objective + 1e-6) << seed;
    }
  }
}

}  // namespace
}  // namespace coverwalk
