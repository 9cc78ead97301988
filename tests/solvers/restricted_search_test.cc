// Facts about the exact mode's restricted search (solvers/restricted_search.h):
// the subgraph it builds, the walks it returns, and that the exact mode
// proves the same optima with it on and off.
#include "solvers/restricted_search.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "core/coverage_graph.h"
#include "core/interrupt.h"
#include "solvers/cbc_reference.h"
#include "solvers/instance_generators.h"
#include "solvers/postman_solver.h"
#include "solvers/walk.h"
#include "tests/solvers/postman_catalogue.h"
#include "tests/test_support.h"

namespace coverwalk {
namespace {

using test::Contains;
using test::RandomInstanceOptions;
using test::RandomPostmanInstance;

RandomInstanceOptions Small() {
  RandomInstanceOptions options;
  options.max_nodes = 16;  // CBC's compact flow model stays fast
  return options;
}

// A closed walk at the depot with consecutive arcs meeting.
bool ClosedAtDepot(const CoverageGraph& g, const Walk& walk) {
  if (walk.arcs.empty()) return false;
  if (g.arcs[static_cast<size_t>(walk.arcs.front())].tail != g.depot) {
    return false;
  }
  for (size_t i = 0; i + 1 < walk.arcs.size(); ++i) {
    if (g.arcs[static_cast<size_t>(walk.arcs[i])].head !=
        g.arcs[static_cast<size_t>(walk.arcs[i + 1])].tail) {
      return false;
    }
  }
  return g.arcs[static_cast<size_t>(walk.arcs.back())].head == g.depot;
}

TEST(ArcSubgraph, KeepsExactlyTheFlaggedArcsWithTheirCostsAndObservations) {
  const CoverageGraph g = RandomPostmanInstance(3, Small());
  std::vector<uint8_t> keep(static_cast<size_t>(g.num_arcs()), 0);
  for (int32_t a = 0; a < g.num_arcs(); a += 2)
    keep[static_cast<size_t>(a)] = 1;
  std::vector<int32_t> arc_of;
  const CoverageGraph sub = ArcSubgraph(g, keep, &arc_of);
  EXPECT_EQ(sub.num_nodes(), g.num_nodes());
  EXPECT_EQ(sub.depot, g.depot);
  EXPECT_EQ(sub.num_targets, g.num_targets);
  ASSERT_EQ(sub.num_arcs(), (g.num_arcs() + 1) / 2);
  ASSERT_EQ(arc_of.size(), static_cast<size_t>(sub.num_arcs()));
  for (int32_t b = 0; b < sub.num_arcs(); ++b) {
    const int32_t a = arc_of[static_cast<size_t>(b)];
    EXPECT_EQ(a, 2 * b);
    EXPECT_EQ(sub.arcs[static_cast<size_t>(b)].tail,
              g.arcs[static_cast<size_t>(a)].tail);
    EXPECT_EQ(sub.arcs[static_cast<size_t>(b)].head,
              g.arcs[static_cast<size_t>(a)].head);
    EXPECT_EQ(sub.arcs[static_cast<size_t>(b)].cost,
              g.arcs[static_cast<size_t>(a)].cost);
    EXPECT_EQ(sub.arcs[static_cast<size_t>(b)].yaw,
              g.arcs[static_cast<size_t>(a)].yaw);
    const auto seen_sub = sub.Observations(b);
    const auto seen = g.Observations(a);
    EXPECT_EQ(std::vector<int32_t>(seen_sub.begin(), seen_sub.end()),
              std::vector<int32_t>(seen.begin(), seen.end()));
  }
  EXPECT_NO_THROW(sub.Validate("subgraph"));
}

TEST(SolveRestricted, WithEveryArcKeptFindsTheExactOptimum) {
  PostmanSolverOptions options;
  options.search.node_limit = 1000000;
  options.search.time_limit_seconds = 60.0;
  for (uint64_t seed : {1u, 2u, 4u, 7u, 9u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const CoverageGraph g = RandomPostmanInstance(seed, Small());
    const CbcReferenceResult ref = SolveConnectedPostmanWithCbc(g);
    ASSERT_EQ(ref.status, CbcReferenceStatus::kOptimal) << ref.message;
    const std::vector<uint8_t> all(static_cast<size_t>(g.num_arcs()), 1);
    const std::optional<Walk> walk = SolveRestricted(g, all, options);
    ASSERT_TRUE(walk.has_value());
    EXPECT_TRUE(ClosedAtDepot(g, *walk));
    EXPECT_TRUE(CoversAllObservable(g, *walk));
    EXPECT_NEAR(walk->cost, ref.objective, 1e-6 * ref.objective);
    EXPECT_NEAR(walk->cost, WalkCost(g, walk->arcs), 1e-9 * walk->cost);
  }
}

TEST(SolveRestricted, WalksOnRandomArcSubsetsAreCoveringWalksOfTheWholeGraph) {
  PostmanSolverOptions options;
  int found = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const CoverageGraph g = RandomPostmanInstance(seed, Small());
    const CbcReferenceResult ref = SolveConnectedPostmanWithCbc(g);
    ASSERT_EQ(ref.status, CbcReferenceStatus::kOptimal) << ref.message;
    std::mt19937_64 rng(seed);
    for (int trial = 0; trial < 4; ++trial) {
      std::vector<uint8_t> keep(static_cast<size_t>(g.num_arcs()));
      for (uint8_t& k : keep) k = (rng() % 20) < 17 ? 1 : 0;
      const std::optional<Walk> walk = SolveRestricted(g, keep, options);
      if (!walk) continue;
      ++found;
      EXPECT_TRUE(ClosedAtDepot(g, *walk));
      EXPECT_TRUE(CoversAllObservable(g, *walk));
      for (const int32_t a : walk->arcs) {
        EXPECT_EQ(keep[static_cast<size_t>(a)], 1) << "arc " << a;
      }
      // A restriction can only cost more than the whole graph's optimum.
      EXPECT_GE(walk->cost, ref.objective * (1.0 - 1e-9));
    }
  }
  EXPECT_GE(found, 15);  // the subsets often still admit a covering walk
}

TEST(SolveRestricted, GivesNothingWhenTheKeptArcsMissATarget) {
  const CoverageGraph g = RandomPostmanInstance(5, Small());
  // Drop every arc that observes the first observed target.
  const int32_t target = g.observation_ids.front();
  std::vector<uint8_t> keep(static_cast<size_t>(g.num_arcs()), 1);
  for (int32_t a = 0; a < g.num_arcs(); ++a) {
    for (const int32_t t : g.Observations(a)) {
      if (t == target) keep[static_cast<size_t>(a)] = 0;
    }
  }
  EXPECT_FALSE(SolveRestricted(g, keep, PostmanSolverOptions()).has_value());
}

TEST(RestrictedSearch, ExactModeProvesTheSameOptimaWithTheSearchOnAndOff) {
  int compared = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const CoverageGraph g = RandomPostmanInstance(seed, Small());
    PostmanSolverOptions on;
    PostmanSolverOptions off;
    off.restricted_search.max_runs = 0;
    const PostmanSolution with = SolveExactPostman(g, on);
    const PostmanSolution without = SolveExactPostman(g, off);
    ASSERT_EQ(with.status, PostmanStatus::kOptimal) << with.FullReport();
    ASSERT_EQ(without.status, PostmanStatus::kOptimal) << without.FullReport();
    EXPECT_NEAR(with.cost, without.cost, 1e-6 * without.cost);
    ++compared;
  }
  EXPECT_EQ(compared, 20);
}

TEST(RestrictedSearch, BackgroundRunsGiveTheSameSearchAsOneThread) {
  // With threads >= 2 each run goes on beside the search and its walk is
  // used at the same heuristic call as with one thread: same walk, bound
  // and search counters (node limits only, no time limit reached).
  int64_t runs = 0;
  for (const uint64_t seed : {1, 4, 2}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    GeometricInstanceOptions instance;
    instance.num_nodes = 30;
    instance.num_targets = 60;
    instance.neighbours = 6;
    instance.size_x = instance.size_y = 25.0;
    instance.size_z = 5.0;
    const CoverageGraph g =
        RandomGeometricCoverageInstance(seed, instance).graph;
    PostmanSolution results[2];
    for (int t = 0; t < 2; ++t) {
      PostmanSolverOptions options;
      options.search.node_limit = 20;
      options.cgl_cuts = false;  // (faster; the runs are what is tested)
      options.search.time_limit_seconds = 600.0;
      options.restricted_search.threads = t == 0 ? 1 : 2;
      results[t] = SolveExactPostman(g, options);
    }
    const PostmanSolution& one = results[0];
    const PostmanSolution& two = results[1];
    ASSERT_TRUE(one.has_walk()) << one.FullReport();
    EXPECT_EQ(one.walk.arcs, two.walk.arcs);
    EXPECT_EQ(one.cost, two.cost);
    EXPECT_EQ(one.bound, two.bound);
    EXPECT_EQ(one.search.nodes, two.search.nodes);
    EXPECT_EQ(one.search.lp_iterations, two.search.lp_iterations);
    EXPECT_EQ(one.search.heuristic_solutions, two.search.heuristic_solutions);
    EXPECT_EQ(one.restricted_runs, two.restricted_runs);
    runs += one.restricted_runs;
  }
  EXPECT_GT(runs, 3);  // not vacuous: the runs happened
}

TEST(RestrictedSearch,
     StopRequestDuringBackgroundRunsEndsTheSearchWithItsWalk) {
  // A stop request (SIGINT in the CLI) while restricted runs go on beside
  // the search: both stop at their next safe point, the search waits for
  // the run it started and keeps the best walk. An instance the exact mode
  // does not prove within seconds (one of 150 nodes and 600 targets was
  // proven in 2.9 s on an idle core, before the stop); the stop comes 3 s
  // into the solve, in the exact search or in its short IP (1) stage.
  GeometricInstanceOptions instance;
  instance.num_nodes = 400;
  instance.num_targets = 2000;
  instance.neighbours = 8;
  instance.size_x = instance.size_y = 100.0;
  instance.size_z = 15.0;
  const CoverageGraph g = RandomGeometricCoverageInstance(5, instance).graph;
  PostmanSolverOptions options;
  options.search.time_limit_seconds = 600.0;
  options.ip1_stage_node_limit = 1;  // on to the exact search at once
  options.restricted_search.threads = 2;
  ClearStopRequest();
  std::atomic<bool> solved{false};
  std::thread stopper([&] {
    const auto until =
        std::chrono::steady_clock::now() + std::chrono::seconds(3);
    while (!solved && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!solved) RequestStop();
  });
  const auto start = std::chrono::steady_clock::now();
  const PostmanSolution solution = SolveExactPostman(g, options);
  solved = true;
  stopper.join();
  const bool stopped = StopRequested();
  ClearStopRequest();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  ASSERT_TRUE(stopped) << "solved before the stop (instance too easy):\n"
                       << solution.FullReport();
  EXPECT_EQ(solution.search.status, BranchAndCutStatus::kInterrupted)
      << solution.FullReport();
  ASSERT_TRUE(solution.has_walk()) << solution.FullReport();
  EXPECT_TRUE(ClosedAtDepot(g, solution.walk));
  EXPECT_LE(solution.bound, solution.cost + 1e-9);
  // Not a timing measurement: a bound on how late "the next safe point"
  // may be (one LP or separation round, one restricted run's own stop).
  EXPECT_LT(seconds, 120.0) << solution.FullReport();
}

TEST(RestrictedSearchOptions, NamesTheFieldOfAnInvalidValue) {
  std::string error;
  EXPECT_TRUE(RestrictedSearchOptions().IsValid(&error)) << error;
  RestrictedSearchOptions options;
  options.max_runs = -1;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_TRUE(Contains(error, "max_runs")) << error;
  options = RestrictedSearchOptions();
  options.calls_between_runs = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_TRUE(Contains(error, "calls_between_runs")) << error;
  options = RestrictedSearchOptions();
  options.node_limit = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_TRUE(Contains(error, "node_limit")) << error;
  options = RestrictedSearchOptions();
  options.time_limit_seconds = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_TRUE(Contains(error, "time_limit_seconds")) << error;
  options = RestrictedSearchOptions();
  options.support_tolerance = 1.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_TRUE(Contains(error, "support_tolerance")) << error;
  // And through the solver's options.
  PostmanSolverOptions solver;
  solver.restricted_search.max_runs = -2;
  EXPECT_FALSE(solver.IsValid(&error));
  EXPECT_TRUE(Contains(error, "restricted_search.max_runs")) << error;
}

}  // namespace
}  // namespace coverwalk
