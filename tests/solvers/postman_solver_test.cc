#include "solvers/postman_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/coverage_graph.h"
#include "core/errors.h"
#include "solvers/cbc_reference.h"
#include "solvers/lp_backend.h"
#include "solvers/postman_mip.h"
#include "solvers/postman_presolve.h"
#include "solvers/walk.h"
#include "tests/solvers/postman_catalogue.h"
#include "tests/test_support.h"

namespace coverwalk {
namespace {

using test::Arc;
using test::CatalogueInstance;
using test::Contains;
using test::ErrorOf;
using test::MakeGraph;
using test::PostmanCatalogue;
using test::RandomInstanceOptions;
using test::RandomPostmanInstance;

constexpr double kTol = 1e-6;       // relative, on optimal objectives
constexpr double kCountTol = 1e-9;  // relative, on sums of the same costs
constexpr uint64_t kNumRandomSeeds = 50;

// |a - b| <= tol * max(1, |a|, |b|).
::testing::AssertionResult NearRel(double a, double b, double tol) {
  const double scale = std::max({1.0, std::abs(a), std::abs(b)});
  if (std::abs(a - b) <= tol * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << a << " and " << b << " differ by " << std::abs(a - b) << " > "
         << tol << " * " << scale;
}

// a <= b up to tol * max(1, |a|, |b|).
::testing::AssertionResult AtMostRel(double a, double b, double tol) {
  const double scale = std::max({1.0, std::abs(a), std::abs(b)});
  if (a <= b + tol * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << a << " exceeds " << b << " by " << a - b;
}

// True when `arcs` is empty or a closed walk that starts and ends at the
// depot with consecutive arcs meeting.
::testing::AssertionResult ClosedAtDepot(const CoverageGraph& g,
                                         const std::vector<int32_t>& arcs) {
  if (arcs.empty()) return ::testing::AssertionSuccess();
  for (const int32_t a : arcs) {
    if (a < 0 || a >= g.num_arcs()) {
      return ::testing::AssertionFailure() << "arc id " << a << " out of range";
    }
  }
  if (g.arcs[static_cast<size_t>(arcs.front())].tail != g.depot) {
    return ::testing::AssertionFailure()
           << "starts at node "
           << g.arcs[static_cast<size_t>(arcs.front())].tail << ", depot "
           << g.depot;
  }
  for (size_t i = 0; i + 1 < arcs.size(); ++i) {
    if (g.arcs[static_cast<size_t>(arcs[i])].head !=
        g.arcs[static_cast<size_t>(arcs[i + 1])].tail) {
      return ::testing::AssertionFailure()
             << "arcs " << i << " and " << i + 1 << " do not meet";
    }
  }
  if (g.arcs[static_cast<size_t>(arcs.back())].head != g.depot) {
    return ::testing::AssertionFailure()
           << "ends at node " << g.arcs[static_cast<size_t>(arcs.back())].head
           << ", depot " << g.depot;
  }
  return ::testing::AssertionSuccess();
}

// The walk of a solution with a walk: closed at the depot, covering every
// observable target, cost == walk.cost == WalkCost, Table I counts.
void ExpectValidWalk(const CoverageGraph& g, const PostmanSolution& s) {
  ASSERT_TRUE(s.has_walk()) << s.FullReport();
  EXPECT_FALSE(s.walk.arcs.empty());
  EXPECT_TRUE(ClosedAtDepot(g, s.walk.arcs));
  EXPECT_TRUE(CoversAllObservable(g, s.walk))
      << UncoveredObservableTargets(g, s.walk).size() << " uncovered";
  EXPECT_TRUE(NearRel(s.cost, WalkCost(g, s.walk.arcs), kCountTol));
  EXPECT_TRUE(NearRel(s.walk.cost, s.cost, kCountTol));
  EXPECT_EQ(s.total_steps, static_cast<int64_t>(s.walk.arcs.size()));
  EXPECT_EQ(s.observable_targets, g.CountObservedTargets());
  EXPECT_EQ(s.covered_targets, s.observable_targets);
  if (s.mode == PostmanMode::kApproximate) {
    EXPECT_GE(s.subtours, 1);
    EXPECT_GE(s.total_steps, s.subtour_steps);
    EXPECT_TRUE(NearRel(s.subtour_cost + s.connecting_cost, s.cost, kCountTol));
    EXPECT_GE(s.connecting_cost, 0.0);
  } else {
    EXPECT_EQ(s.subtours, 1);
    EXPECT_EQ(s.subtour_steps, s.total_steps);
    EXPECT_TRUE(NearRel(s.subtour_cost, s.cost, kCountTol));
    EXPECT_EQ(s.connecting_cost, 0.0);
  }
}

bool StronglyConnected(const CoverageGraph& g) {
  for (const bool forward : {true, false}) {
    std::vector<uint8_t> seen(static_cast<size_t>(g.num_nodes()), 0);
    std::vector<int32_t> stack = {g.depot};
    seen[static_cast<size_t>(g.depot)] = 1;
    while (!stack.empty()) {
      const int32_t v = stack.back();
      stack.pop_back();
      for (const GraphArc& arc : g.arcs) {
        const int32_t s = forward ? arc.tail : arc.head;
        const int32_t t = forward ? arc.head : arc.tail;
        if (s == v && seen[static_cast<size_t>(t)] == 0) {
          seen[static_cast<size_t>(t)] = 1;
          stack.push_back(t);
        }
      }
    }
    if (std::find(seen.begin(), seen.end(), 0) != seen.end()) return false;
  }
  return true;
}

// The optimum of IP (1) over the depot's strongly connected component (the
// solver's IP (1)): the hand-checked value when the graph is strongly
// connected, otherwise CBC on the reduced graph.
double DepotComponentIpOneOptimum(const CatalogueInstance& c) {
  if (StronglyConnected(c.graph)) return c.ip1_optimum;
  const PostmanPresolveResult presolve = PresolvePostman(c.graph);
  const CoverageGraph reduced = ReducedPostmanGraph(c.graph, presolve, nullptr);
  const CbcReferenceResult r = SolvePostmanIpWithCbc(reduced);
  EXPECT_EQ(r.status, CbcReferenceStatus::kOptimal) << r.message;
  return r.objective;
}

PostmanSolverOptions OptionsFor(LpBackendKind lp) {
  PostmanSolverOptions options;
  options.lp = lp;
  // A guard: every test here finishes far below it.
  options.search.time_limit_seconds = 60.0;
  return options;
}

std::string BackendName(const ::testing::TestParamInfo<LpBackendKind>& info) {
  return LpBackendKindName(info.param);
}

// ---------------------------------------------------------------------------
// Catalogue.

class PostmanSolverCatalogue : public ::testing::TestWithParam<LpBackendKind> {
};

TEST_P(PostmanSolverCatalogue, ApproximateModeSolvesIpOneToItsOptimum) {
  for (const CatalogueInstance& c : PostmanCatalogue()) {
    SCOPED_TRACE(c.name);
    const PostmanSolution s =
        SolveApproximatePostman(c.graph, OptionsFor(GetParam()));
    ASSERT_EQ(s.status, PostmanStatus::kOptimal) << s.FullReport();
    EXPECT_EQ(s.mode, PostmanMode::kApproximate);
    EXPECT_EQ(s.lp, GetParam());
    EXPECT_TRUE(NearRel(s.ip1_objective, DepotComponentIpOneOptimum(c), kTol))
        << s.FullReport();
    // The IP (1) bound is proven and at most the connected optimum.
    EXPECT_TRUE(AtMostRel(s.bound, s.ip1_objective, kTol));
    EXPECT_TRUE(AtMostRel(s.bound, c.exact_optimum, kTol));
    // Joining subtours never makes the walk cheaper than the circulation.
    EXPECT_TRUE(AtMostRel(s.ip1_objective, s.cost, kTol));
    EXPECT_TRUE(NearRel(s.subtour_cost, s.ip1_objective, kTol));
    ExpectValidWalk(c.graph, s);
    // The approximate walk is a connected covering walk: never below the
    // exact optimum.
    EXPECT_TRUE(AtMostRel(c.exact_optimum, s.cost, kTol));
  }
}

TEST_P(PostmanSolverCatalogue, ApproximateModeSplitsIntoSubtoursBelowExact) {
  for (const CatalogueInstance& c : PostmanCatalogue()) {
    SCOPED_TRACE(c.name);
    const PostmanSolution s =
        SolveApproximatePostman(c.graph, OptionsFor(GetParam()));
    ASSERT_EQ(s.status, PostmanStatus::kOptimal) << s.FullReport();
    // An IP (1) optimum below the exact optimum is disconnected: a
    // connected covering circulation with a depot arc is a closed walk.
    if (c.ip1_optimum < c.exact_optimum - kTol) {
      EXPECT_GE(s.subtours, 2);
      EXPECT_GT(s.connecting_cost, 0.0);
      EXPECT_GT(s.total_steps, s.subtour_steps);
    }
  }
}

TEST_P(PostmanSolverCatalogue, ExactModeFindsEveryHandCheckedOptimum) {
  for (const CatalogueInstance& c : PostmanCatalogue()) {
    SCOPED_TRACE(c.name);
    const PostmanSolverOptions options = OptionsFor(GetParam());
    const PostmanSolution approx = SolveApproximatePostman(c.graph, options);
    ASSERT_TRUE(approx.has_walk()) << approx.FullReport();
    const PostmanSolution s = SolveExactPostman(c.graph, options, &approx);
    ASSERT_EQ(s.status, PostmanStatus::kOptimal) << s.FullReport();
    EXPECT_EQ(s.mode, PostmanMode::kExact);
    EXPECT_EQ(s.lp, GetParam());
    EXPECT_TRUE(NearRel(s.cost, c.exact_optimum, kTol)) << s.FullReport();
    // Bound within the requested gap, and proven.
    EXPECT_TRUE(AtMostRel(s.bound, s.cost, kTol));
    EXPECT_LE(s.cost - s.bound, options.search.relative_gap * s.cost +
                                    options.search.absolute_gap + 1e-9)
        << s.FullReport();
    EXPECT_TRUE(AtMostRel(s.bound, c.exact_optimum, kTol));
    EXPECT_LE(s.gap, options.search.relative_gap + 1e-9);
    EXPECT_TRUE(std::isnan(s.ip1_objective));
    ExpectValidWalk(c.graph, s);
    EXPECT_TRUE(AtMostRel(s.cost, approx.cost, kTol));
  }
}

TEST_P(PostmanSolverCatalogue, ExactModeWithoutApproximateIncumbentAgrees) {
  for (const CatalogueInstance& c : PostmanCatalogue()) {
    SCOPED_TRACE(c.name);
    PostmanSolverOptions options = OptionsFor(GetParam());
    options.use_approximate_incumbent = false;
    const PostmanSolution s = SolveExactPostman(c.graph, options);
    ASSERT_EQ(s.status, PostmanStatus::kOptimal) << s.FullReport();
    EXPECT_TRUE(NearRel(s.cost, c.exact_optimum, kTol)) << s.FullReport();
    ExpectValidWalk(c.graph, s);
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, PostmanSolverCatalogue,
                         ::testing::Values(LpBackendKind::kClp,
                                           LpBackendKind::kIpopt),
                         BackendName);

// ---------------------------------------------------------------------------
// Random instances against CBC. The references are computed once per seed
// and the solver results once per (backend, seed), shared by the tests of
// one process.

// At most 16 nodes: CBC's compact flow model stays below a second there
// (postman_catalogue_test.cc).
RandomInstanceOptions SmallRandomOptions() {
  RandomInstanceOptions options;
  options.max_nodes = 16;
  return options;
}

struct RandomReference {
  CoverageGraph graph;
  CbcReferenceResult ip1;
  CbcReferenceResult exact;
};

const RandomReference& ReferenceFor(uint64_t seed) {
  static std::map<uint64_t, RandomReference> cache;
  auto it = cache.find(seed);
  if (it == cache.end()) {
    RandomReference r;
    r.graph = RandomPostmanInstance(seed, SmallRandomOptions());
    r.ip1 = SolvePostmanIpWithCbc(r.graph);
    r.exact = SolveConnectedPostmanWithCbc(r.graph);
    it = cache.emplace(seed, std::move(r)).first;
  }
  return it->second;
}

struct SolvedPair {
  PostmanSolution approx;
  PostmanSolution exact;
};

const SolvedPair& SolvedFor(LpBackendKind lp, uint64_t seed) {
  static std::map<std::pair<LpBackendKind, uint64_t>, SolvedPair> cache;
  const auto key = std::make_pair(lp, seed);
  auto it = cache.find(key);
  if (it == cache.end()) {
    const CoverageGraph& g = ReferenceFor(seed).graph;
    const PostmanSolverOptions options = OptionsFor(lp);
    SolvedPair p;
    p.approx = SolveApproximatePostman(g, options);
    p.exact = SolveExactPostman(g, options, &p.approx);
    it = cache.emplace(key, std::move(p)).first;
  }
  return it->second;
}

class PostmanSolverRandom : public ::testing::TestWithParam<LpBackendKind> {};

// One test per backend (ctest runs every test in its own process, and the
// solves dominate the suite's time): IP (1) and exact optima equal CBC's,
// both walks are valid, and
//   approx.bound <= exact.bound <= exact.cost <= approx.cost.
TEST_P(PostmanSolverRandom, OptimaEqualCbcAndBoundsOrderOnFiftySeeds) {
  int32_t above_ip1 = 0;
  for (uint64_t seed = 1; seed <= kNumRandomSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const RandomReference& ref = ReferenceFor(seed);
    ASSERT_EQ(ref.ip1.status, CbcReferenceStatus::kOptimal) << ref.ip1.message;
    ASSERT_EQ(ref.exact.status, CbcReferenceStatus::kOptimal)
        << ref.exact.message;
    const SolvedPair& p = SolvedFor(GetParam(), seed);
    ASSERT_EQ(p.approx.status, PostmanStatus::kOptimal)
        << p.approx.FullReport();
    ASSERT_EQ(p.exact.status, PostmanStatus::kOptimal) << p.exact.FullReport();
    // Random instances are strongly connected: the solver's IP (1) over the
    // depot's component is IP (1) of the graph.
    EXPECT_TRUE(NearRel(p.approx.ip1_objective, ref.ip1.objective, kTol))
        << p.approx.FullReport();
    EXPECT_TRUE(NearRel(p.exact.cost, ref.exact.objective, kTol))
        << p.exact.FullReport();
    ExpectValidWalk(ref.graph, p.approx);
    ExpectValidWalk(ref.graph, p.exact);
    EXPECT_TRUE(AtMostRel(p.exact.cost, p.approx.cost, kTol));
    EXPECT_TRUE(AtMostRel(p.exact.bound, p.exact.cost, kTol));
    EXPECT_TRUE(AtMostRel(p.approx.bound, p.exact.cost, kTol));
    EXPECT_TRUE(AtMostRel(p.approx.ip1_objective, p.exact.cost, kTol));
    // The exact bound is at least the IP (1) bound it was given.
    EXPECT_TRUE(AtMostRel(p.approx.bound, p.exact.bound, kTol));
    if (ref.exact.objective > ref.ip1.objective + kTol) ++above_ip1;
  }
  // The seeds exercise the connectivity cuts: many optima lie above IP (1).
  EXPECT_GE(above_ip1, 10);
}

INSTANTIATE_TEST_SUITE_P(Backends, PostmanSolverRandom,
                         ::testing::Values(LpBackendKind::kClp,
                                           LpBackendKind::kIpopt),
                         BackendName);

TEST(PostmanSolverRandomBackends, ClpAndIpoptAgreeOnFiftySeeds) {
  for (uint64_t seed = 1; seed <= kNumRandomSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const SolvedPair& clp = SolvedFor(LpBackendKind::kClp, seed);
    const SolvedPair& ipopt = SolvedFor(LpBackendKind::kIpopt, seed);
    ASSERT_EQ(clp.approx.status, PostmanStatus::kOptimal);
    ASSERT_EQ(ipopt.approx.status, PostmanStatus::kOptimal);
    ASSERT_EQ(clp.exact.status, PostmanStatus::kOptimal);
    ASSERT_EQ(ipopt.exact.status, PostmanStatus::kOptimal);
    EXPECT_TRUE(
        NearRel(clp.approx.ip1_objective, ipopt.approx.ip1_objective, kTol));
    EXPECT_TRUE(NearRel(clp.exact.cost, ipopt.exact.cost, kTol));
  }
}

// ---------------------------------------------------------------------------
// Limits.

// A 22-node, 114-arc instance with 20 targets whose exact search branches
// (7 nodes with Clp and no incumbent, when written); CBC proves it in about
// a second.
CoverageGraph HarderInstance() {
  RandomInstanceOptions options;
  options.min_nodes = 22;
  options.max_nodes = 22;
  options.min_targets = 20;
  options.max_targets = 20;
  options.observe_probability = 0.04;
  return RandomPostmanInstance(4, options);
}

double HarderOptimum() {
  static const double optimum = [] {
    const CbcReferenceResult r = SolveConnectedPostmanWithCbc(HarderInstance());
    EXPECT_EQ(r.status, CbcReferenceStatus::kOptimal) << r.message;
    return r.objective;
  }();
  return optimum;
}

class PostmanSolverLimits : public ::testing::TestWithParam<LpBackendKind> {};

TEST_P(PostmanSolverLimits, NodeLimitOfOneStillGivesAClosedCoveringWalk) {
  const CoverageGraph g = HarderInstance();
  PostmanSolverOptions options = OptionsFor(GetParam());
  options.search.node_limit = 1;
  for (const PostmanSolution& s :
       {SolveApproximatePostman(g, options), SolveExactPostman(g, options)}) {
    SCOPED_TRACE(PostmanModeName(s.mode));
    ASSERT_TRUE(s.status == PostmanStatus::kFeasible ||
                s.status == PostmanStatus::kOptimal)
        << s.FullReport();
    if (s.status == PostmanStatus::kFeasible) {
      EXPECT_EQ(s.search.status, BranchAndCutStatus::kNodeLimit);
    }
    EXPECT_LE(s.search.nodes, 1);
    ExpectValidWalk(g, s);
    EXPECT_TRUE(AtMostRel(s.bound, HarderOptimum(), kTol)) << s.FullReport();
    EXPECT_TRUE(AtMostRel(HarderOptimum(), s.cost, kTol)) << s.FullReport();
  }
}

TEST_P(PostmanSolverLimits,
       TinyTimeLimitWithIncumbentGivesAClosedCoveringWalk) {
  const CoverageGraph g = HarderInstance();
  const PostmanSolution approx =
      SolveApproximatePostman(g, OptionsFor(GetParam()));
  ASSERT_TRUE(approx.has_walk()) << approx.FullReport();
  PostmanSolverOptions options = OptionsFor(GetParam());
  options.search.time_limit_seconds = 1e-4;
  const PostmanSolution s = SolveExactPostman(g, options, &approx);
  ASSERT_TRUE(s.status == PostmanStatus::kFeasible ||
              s.status == PostmanStatus::kOptimal)
      << s.FullReport();
  if (s.status == PostmanStatus::kFeasible) {
    // The LP backend's time limit is lowered to the search's, so the root
    // LP itself can stop: the node is dropped and the search ends as
    // kLpFailures (branch_and_cut.h) rather than kTimeLimit.
    EXPECT_TRUE(s.search.status == BranchAndCutStatus::kTimeLimit ||
                s.search.status == BranchAndCutStatus::kLpFailures)
        << BranchAndCutStatusName(s.search.status);
  }
  ExpectValidWalk(g, s);
  EXPECT_TRUE(AtMostRel(s.bound, HarderOptimum(), kTol)) << s.FullReport();
  EXPECT_TRUE(AtMostRel(s.cost, approx.cost, kTol));
  // The approximate walk's IP (1) bound is kept.
  EXPECT_TRUE(AtMostRel(approx.bound, s.bound, kTol));
}

TEST_P(PostmanSolverLimits, TinyTimeLimitAloneReturnsAWalkOrNoWalk) {
  const CoverageGraph g = HarderInstance();
  PostmanSolverOptions options = OptionsFor(GetParam());
  options.search.time_limit_seconds = 1e-4;
  for (const PostmanSolution& s :
       {SolveApproximatePostman(g, options), SolveExactPostman(g, options)}) {
    SCOPED_TRACE(PostmanModeName(s.mode));
    ASSERT_NE(s.status, PostmanStatus::kInfeasible) << s.FullReport();
    EXPECT_TRUE(AtMostRel(s.bound, HarderOptimum(), kTol)) << s.FullReport();
    if (s.has_walk()) {
      ExpectValidWalk(g, s);
    } else {
      EXPECT_EQ(s.status, PostmanStatus::kNoWalk);
      EXPECT_TRUE(s.walk.arcs.empty());
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, PostmanSolverLimits,
                         ::testing::Values(LpBackendKind::kClp,
                                           LpBackendKind::kIpopt),
                         BackendName);

// The limit tests' reference, with Clp only (Ipopt takes 12 s on it).
TEST(PostmanSolverHarderInstance, UnlimitedExactSolveMatchesCbc) {
  const CoverageGraph g = HarderInstance();
  const PostmanSolution s =
      SolveExactPostman(g, OptionsFor(LpBackendKind::kClp));
  ASSERT_EQ(s.status, PostmanStatus::kOptimal) << s.FullReport();
  EXPECT_TRUE(NearRel(s.cost, HarderOptimum(), kTol)) << s.FullReport();
  ExpectValidWalk(g, s);
}

// ---------------------------------------------------------------------------
// Bad input and degenerate instances. The time limit is a guard only.

class PostmanSolverInput : public ::testing::TestWithParam<LpBackendKind> {
 protected:
  PostmanSolverOptions Options() const {
    PostmanSolverOptions options = OptionsFor(GetParam());
    options.search.time_limit_seconds = 10.0;
    return options;
  }
};

TEST_P(PostmanSolverInput, EmptyGraphIsAnInputError) {
  const CoverageGraph g;  // no nodes
  const std::string approx =
      ErrorOf([&] { SolveApproximatePostman(g, Options()); });
  const std::string exact = ErrorOf([&] { SolveExactPostman(g, Options()); });
  EXPECT_TRUE(Contains(approx, "empty")) << approx;
  EXPECT_TRUE(Contains(exact, "empty")) << exact;
}

TEST_P(PostmanSolverInput, NegativeArcCostIsAnInputErrorNamingTheArc) {
  CoverageGraph g = MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0)}, 0, 1);
  Arc(g, 0, 1, {0});
  Arc(g, 1, 0);
  Arc(g, 1, 0);
  g.arcs[2].cost = -1.0;
  const std::string approx =
      ErrorOf([&] { SolveApproximatePostman(g, Options()); });
  const std::string exact = ErrorOf([&] { SolveExactPostman(g, Options()); });
  EXPECT_TRUE(Contains(approx, "arc 2")) << approx;
  EXPECT_TRUE(Contains(exact, "arc 2")) << exact;
}

TEST_P(PostmanSolverInput, NonFiniteArcCostIsAnInputErrorNamingTheArc) {
  CoverageGraph g = MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0)}, 0, 1);
  Arc(g, 0, 1, {0});
  Arc(g, 1, 0);
  g.arcs[1].cost = std::numeric_limits<double>::quiet_NaN();
  const std::string approx =
      ErrorOf([&] { SolveApproximatePostman(g, Options()); });
  EXPECT_TRUE(Contains(approx, "arc 1")) << approx;
}

TEST_P(PostmanSolverInput, DepotWithoutArcsIsInfeasibleNamingTheDepot) {
  // Depot 2 is isolated; nodes 0 and 1 form a digon.
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(5, 5, 0)}, 2, 0);
  Arc(g, 0, 1);
  Arc(g, 1, 0);
  for (const PostmanSolution& s : {SolveApproximatePostman(g, Options()),
                                   SolveExactPostman(g, Options())}) {
    SCOPED_TRACE(PostmanModeName(s.mode));
    EXPECT_EQ(s.status, PostmanStatus::kInfeasible) << s.FullReport();
    EXPECT_TRUE(Contains(s.message, "depot node 2")) << s.message;
    EXPECT_FALSE(s.has_walk());
    EXPECT_TRUE(s.walk.arcs.empty());
  }
}

TEST_P(PostmanSolverInput, TargetSeenOnlyOutsideTheDepotComponentIsInfeasible) {
  // Depot component {0, 1} (digon, 0->1 sees target 0); a one-way bridge
  // 1->2 into the digon 2 <-> 3 whose arc 2->3 alone sees target 7.
  CoverageGraph g = MakeGraph(
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0)}, 0, 8);
  Arc(g, 0, 1, {0});
  Arc(g, 1, 0);
  Arc(g, 1, 2);
  Arc(g, 2, 3, {7});
  Arc(g, 3, 2);
  for (const PostmanSolution& s : {SolveApproximatePostman(g, Options()),
                                   SolveExactPostman(g, Options())}) {
    SCOPED_TRACE(PostmanModeName(s.mode));
    EXPECT_EQ(s.status, PostmanStatus::kInfeasible) << s.FullReport();
    EXPECT_EQ(s.presolve.unreachable_targets, std::vector<int32_t>{7});
    EXPECT_TRUE(Contains(s.message, "7")) << s.message;
    EXPECT_FALSE(s.has_walk());
  }
}

TEST_P(PostmanSolverInput, NoTargetsGivesTheCheapestCycleThroughTheDepot) {
  // Depot 0: a triangle 0->1->2->0 (3 + 4 + 5 = 12), a digon 0 <-> 3
  // (2 * 0.5 = 1) and, away from the depot, a cheaper digon 4 <-> 5
  // (2 * 0.1) reached from node 1. The depot row alone asks for the
  // cheapest cycle through the depot: the digon 0-3-0.
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(3, 4, 0), Vec3(0, 0.5, 0),
                 Vec3(3, -1, 0), Vec3(3, -1.1, 0)},
                0, 0);
  Arc(g, 0, 1);
  Arc(g, 1, 2);
  Arc(g, 2, 0);
  const int32_t out = Arc(g, 0, 3);
  const int32_t back = Arc(g, 3, 0);
  Arc(g, 1, 4);
  Arc(g, 4, 1);
  Arc(g, 4, 5);
  Arc(g, 5, 4);
  const PostmanSolution approx = SolveApproximatePostman(g, Options());
  ASSERT_EQ(approx.status, PostmanStatus::kOptimal) << approx.FullReport();
  EXPECT_TRUE(NearRel(approx.ip1_objective, 1.0, kTol));
  EXPECT_TRUE(NearRel(approx.cost, 1.0, kTol));
  EXPECT_EQ(approx.walk.arcs, (std::vector<int32_t>{out, back}));
  ExpectValidWalk(g, approx);
  const PostmanSolution exact = SolveExactPostman(g, Options(), &approx);
  ASSERT_EQ(exact.status, PostmanStatus::kOptimal) << exact.FullReport();
  EXPECT_TRUE(NearRel(exact.cost, 1.0, kTol));
  EXPECT_EQ(exact.walk.arcs, (std::vector<int32_t>{out, back}));
  ExpectValidWalk(g, exact);
  EXPECT_EQ(exact.observable_targets, 0);
}

TEST_P(PostmanSolverInput, InvalidOptionsAreAnInputErrorNamingTheField) {
  const std::vector<CatalogueInstance> catalogue = PostmanCatalogue();
  const CoverageGraph& g = catalogue.front().graph;
  PostmanSolverOptions options = Options();
  options.search.relative_gap = 2.0;
  const std::string approx =
      ErrorOf([&] { SolveApproximatePostman(g, options); });
  const std::string exact = ErrorOf([&] { SolveExactPostman(g, options); });
  EXPECT_TRUE(Contains(approx, "relative_gap")) << approx;
  EXPECT_TRUE(Contains(exact, "relative_gap")) << exact;

  options = Options();
  options.search.node_limit = 0;
  const std::string nodes =
      ErrorOf([&] { SolveApproximatePostman(g, options); });
  EXPECT_TRUE(Contains(nodes, "node_limit")) << nodes;

  options = Options();
  options.connectivity.max_cuts_per_round = 0;
  const std::string cuts = ErrorOf([&] { SolveExactPostman(g, options); });
  EXPECT_TRUE(Contains(cuts, "max_cuts_per_round")) << cuts;

  options = Options();
  options.heuristic.rounding_threshold = 0.0;
  const std::string rounding =
      ErrorOf([&] { SolveApproximatePostman(g, options); });
  EXPECT_TRUE(Contains(rounding, "rounding_threshold")) << rounding;
}

TEST_P(PostmanSolverInput, PostmanOptionsIsValidNamesTheField) {
  PostmanSolverOptions options = Options();
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.search.relative_gap = 2.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_TRUE(Contains(error, "relative_gap")) << error;
}

INSTANTIATE_TEST_SUITE_P(Backends, PostmanSolverInput,
                         ::testing::Values(LpBackendKind::kClp,
                                           LpBackendKind::kIpopt),
                         BackendName);

}  // namespace
}  // namespace coverwalk
