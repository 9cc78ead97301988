#include "solvers/postman_heuristics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "core/errors.h"
#include "solvers/cbc_reference.h"
#include "solvers/walk.h"
#include "tests/test_support.h"

namespace coverwalk {
namespace {

using test::Arc;
using test::Contains;
using test::ErrorOf;
using test::MakeGraph;

constexpr double kTol = 1e-9;

// True when `arcs` is a closed walk from `node` (empty counts as closed).
bool IsClosedAt(const CoverageGraph& g, const std::vector<int32_t>& arcs,
                int32_t node) {
  if (arcs.empty()) return true;
  if (g.arcs[static_cast<size_t>(arcs.front())].tail != node) return false;
  for (size_t i = 0; i + 1 < arcs.size(); ++i) {
    if (g.arcs[static_cast<size_t>(arcs[i])].head !=
        g.arcs[static_cast<size_t>(arcs[i + 1])].tail) {
      return false;
    }
  }
  return g.arcs[static_cast<size_t>(arcs.back())].head == node;
}

// Targets observed by `arcs`, as a 0/1 vector over [0, num_targets).
std::vector<char> Covered(const CoverageGraph& g,
                          const std::vector<int32_t>& arcs) {
  std::vector<char> seen(static_cast<size_t>(g.num_targets), 0);
  for (const int32_t a : arcs) {
    for (const int32_t k : g.Observations(a)) seen[static_cast<size_t>(k)] = 1;
  }
  return seen;
}

// True when every target `before` covers is covered by `after`.
bool KeepsCoverage(const CoverageGraph& g, const std::vector<int32_t>& before,
                   const std::vector<int32_t>& after) {
  const std::vector<char> b = Covered(g, before);
  const std::vector<char> a = Covered(g, after);
  for (size_t k = 0; k < b.size(); ++k) {
    if (b[k] && !a[k]) return false;
  }
  return true;
}

Walk MakeWalk(const CoverageGraph& g, std::vector<int32_t> arcs) {
  Walk w;
  w.cost = WalkCost(g, arcs);
  w.arcs = std::move(arcs);
  return w;
}

PostmanHeuristicOptions NoImprovement() {
  PostmanHeuristicOptions options;
  options.improve_walk = false;
  return options;
}

// Unit square 0 (0,0), 1 (1,0), 2 (1,1), 3 (0,1): the cycle 0->1->2->3->0
// (arcs 0..3, cost 1, arc i observes target i) and the diagonals 1->3, 3->1
// (arcs 4, 5, cost sqrt 2, observing nothing).
CoverageGraph Square() {
  CoverageGraph g = MakeGraph(
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}, 0, 4);
  Arc(g, 0, 1, {0});
  Arc(g, 1, 2, {1});
  Arc(g, 2, 3, {2});
  Arc(g, 3, 0, {3});
  Arc(g, 1, 3);
  Arc(g, 3, 1);
  return g;
}

TEST(RoundToCoveringWalk, IntegralConnectedPointGivesItsOwnWalk) {
  const CoverageGraph g = Square();
  const std::vector<double> x = {1, 1, 1, 1, 0, 0};
  const PostmanHeuristicResult r = RoundToCoveringWalk(g, x, NoImprovement());
  ASSERT_EQ(r.status, PostmanHeuristicStatus::kFound) << r.message;
  EXPECT_EQ(r.walk.arcs, (std::vector<int32_t>{0, 1, 2, 3}));
  EXPECT_NEAR(r.cost, 4.0, kTol);
  EXPECT_EQ(r.covered_targets, 4);
  EXPECT_EQ(r.stages.rounded_arc_uses, 4);
  EXPECT_EQ(r.stages.repair_arcs, 0);
  EXPECT_EQ(r.stages.imbalanced_nodes, 0);
  EXPECT_EQ(r.stages.balancing_arc_uses, 0);
  EXPECT_EQ(r.subtours, 1);
  EXPECT_EQ(r.connecting_cost, 0.0);
  // The optimal walk cannot be improved.
  const PostmanHeuristicResult improved = RoundToCoveringWalk(g, x);
  EXPECT_EQ(improved.walk.arcs, r.walk.arcs);
}

TEST(RoundToCoveringWalk, IntegralPointWithARepeatedLapIsCutToOneLap) {
  const CoverageGraph g = Square();
  const std::vector<double> x = {2, 2, 2, 2, 0, 0};
  const PostmanHeuristicResult raw = RoundToCoveringWalk(g, x, NoImprovement());
  ASSERT_EQ(raw.status, PostmanHeuristicStatus::kFound) << raw.message;
  EXPECT_EQ(raw.stages.rounded_arc_uses, 8);  // round(2) uses each
  EXPECT_NEAR(raw.cost, 8.0, kTol);
  const PostmanHeuristicResult r = RoundToCoveringWalk(g, x);
  ASSERT_EQ(r.status, PostmanHeuristicStatus::kFound) << r.message;
  EXPECT_NEAR(r.cost, 4.0, kTol);
  EXPECT_EQ(r.walk.arcs.size(), 4u);
  EXPECT_NEAR(r.joined_cost, 8.0, kTol);
  EXPECT_EQ(r.improvement.removed_loops, 1);
  EXPECT_TRUE(CoversAllObservable(g, r.walk));
}

TEST(RoundToCoveringWalk, ThresholdDecidesWhichArcsSeedTheRounding) {
  const CoverageGraph g = Square();
  // 0.5 is at the default threshold; 0.49 is not.
  const std::vector<double> x = {0.5, 0.5, 0.5, 0.49, 0, 0};
  const PostmanHeuristicResult r = RoundToCoveringWalk(g, x, NoImprovement());
  ASSERT_EQ(r.status, PostmanHeuristicStatus::kFound) << r.message;
  EXPECT_EQ(r.stages.rounded_arc_uses, 3);  // max(1, round(0.5)) = 1 each
  EXPECT_EQ(r.stages.repair_arcs, 1);       // arc 3 is the only cover of 3
  EXPECT_EQ(r.walk.arcs, (std::vector<int32_t>{0, 1, 2, 3}));
  PostmanHeuristicOptions low = NoImprovement();
  low.rounding_threshold = 0.4;
  EXPECT_EQ(RoundToCoveringWalk(g, x, low).stages.repair_arcs, 0);
}

// Depot 0 and node 1; arc 0: 0->1 (cost 1, {0}), arc 1: 1->0 (1, {}),
// arc 2: 0->1 (3, {1, 2}), arc 3: 1->0 (2, {1}), arc 4: 1->0 (1.2, {2}).
CoverageGraph RepairCase() {
  CoverageGraph g = MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0)}, 0, 3);
  Arc(g, 0, 1, {0});
  Arc(g, 1, 0);
  Arc(g, 0, 1, {1, 2});
  Arc(g, 1, 0, {1});
  Arc(g, 1, 0, {2});
  g.arcs[2].cost = 3.0;
  g.arcs[3].cost = 2.0;
  g.arcs[4].cost = 1.2;
  return g;
}

TEST(RoundToCoveringWalk, RepairAddsArcsByCostPerNewTarget) {
  const CoverageGraph g = RepairCase();
  const std::vector<double> x = {0.9, 0.9, 0.3, 0.3, 0.3};
  const PostmanHeuristicResult r = RoundToCoveringWalk(g, x, NoImprovement());
  ASSERT_EQ(r.status, PostmanHeuristicStatus::kFound) << r.message;
  // Targets 1, 2 uncovered: ratios 3/2 (arc 2), 2/1 (arc 3), 1.2/1 (arc 4)
  // -> arc 4; then only target 1: 3/1 (arc 2), 2/1 (arc 3) -> arc 3.
  EXPECT_EQ(r.stages.repair_arcs, 2);
  EXPECT_NEAR(r.stages.repair_cost, 3.2, kTol);
  // Node 0 is entered 3 times and left once: two more uses of arc 0.
  EXPECT_EQ(r.stages.imbalanced_nodes, 2);
  EXPECT_EQ(r.stages.balancing_arc_uses, 2);
  EXPECT_NEAR(r.stages.balancing_cost, 2.0, kTol);
  EXPECT_NEAR(r.cost, 7.2, kTol);
  EXPECT_TRUE(CoversAllObservable(g, r.walk));
  EXPECT_EQ(r.covered_targets, 3);
  // Improvement drops the loop 0 -> 1 -> 0 by arc 1, which sees nothing new.
  const PostmanHeuristicResult better = RoundToCoveringWalk(g, x);
  EXPECT_NEAR(better.cost, 5.2, kTol);
  EXPECT_TRUE(CoversAllObservable(g, better.walk));
  EXPECT_TRUE(IsClosedAt(g, better.walk.arcs, 0));
}

TEST(RoundToCoveringWalk, RepairBreaksRatioTiesByLargerX) {
  // Two parallel arcs 0 -> 1 observing target 0 at the same cost.
  CoverageGraph g = MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0)}, 0, 1);
  Arc(g, 0, 1, {0});
  Arc(g, 0, 1, {0});
  Arc(g, 1, 0);
  const PostmanHeuristicResult higher =
      RoundToCoveringWalk(g, std::vector<double>{0.1, 0.3, 0.0});
  ASSERT_EQ(higher.status, PostmanHeuristicStatus::kFound) << higher.message;
  EXPECT_EQ(higher.walk.arcs, (std::vector<int32_t>{1, 2}));
  const PostmanHeuristicResult equal =
      RoundToCoveringWalk(g, std::vector<double>{0.2, 0.2, 0.0});
  EXPECT_EQ(equal.walk.arcs, (std::vector<int32_t>{0, 2}));  // lower id
}

TEST(RoundToCoveringWalk, BalancingAddsTheShortestReturnPath) {
  // Arc 0: 0 -> 1 ({0}); back directly by arc 1 (cost 5) or by 1 -> 2 -> 0
  // (arcs 2, 3, cost 1 each).
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)}, 0, 1);
  Arc(g, 0, 1, {0});
  Arc(g, 1, 0);
  Arc(g, 1, 2);
  Arc(g, 2, 0);
  g.arcs[1].cost = 5.0;
  g.arcs[2].cost = 1.0;
  g.arcs[3].cost = 1.0;
  const PostmanHeuristicResult r =
      RoundToCoveringWalk(g, std::vector<double>{1, 0, 0, 0}, NoImprovement());
  ASSERT_EQ(r.status, PostmanHeuristicStatus::kFound) << r.message;
  EXPECT_EQ(r.stages.balancing_arc_uses, 2);
  EXPECT_NEAR(r.stages.balancing_cost, 2.0, kTol);
  EXPECT_EQ(r.walk.arcs, (std::vector<int32_t>{0, 2, 3}));
}

TEST(RoundToCoveringWalk, BalancingIsAnOptimalTransportationNotGreedyPairs) {
  // Rounded arcs d1 -> s1 and d2 -> s2 (cost 10, observing targets 0, 1)
  // leave s1, s2 with one arrival too many and d1, d2 with one departure
  // too many. Direct arcs: s1->d1 1, s1->d2 2, s2->d1 2, s2->d2 10.
  // Nearest pair first (s1-d1, then s2-d2) costs 11; the optimum is 4.
  // Nodes: d1 = 0 (depot), s1 = 1, d2 = 2, s2 = 3.
  CoverageGraph g = MakeGraph(
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0)}, 0, 2);
  const int32_t r1 = Arc(g, 0, 1, {0});
  const int32_t r2 = Arc(g, 2, 3, {1});
  const int32_t s1d1 = Arc(g, 1, 0);
  const int32_t s1d2 = Arc(g, 1, 2);
  const int32_t s2d1 = Arc(g, 3, 0);
  const int32_t s2d2 = Arc(g, 3, 2);
  g.arcs[static_cast<size_t>(r1)].cost = 10.0;
  g.arcs[static_cast<size_t>(r2)].cost = 10.0;
  g.arcs[static_cast<size_t>(s1d1)].cost = 1.0;
  g.arcs[static_cast<size_t>(s1d2)].cost = 2.0;
  g.arcs[static_cast<size_t>(s2d1)].cost = 2.0;
  g.arcs[static_cast<size_t>(s2d2)].cost = 10.0;
  const PostmanHeuristicResult r = RoundToCoveringWalk(
      g, std::vector<double>{1, 1, 0, 0, 0, 0}, NoImprovement());
  ASSERT_EQ(r.status, PostmanHeuristicStatus::kFound) << r.message;
  EXPECT_EQ(r.stages.imbalanced_nodes, 4);
  EXPECT_NEAR(r.stages.balancing_cost, 4.0, kTol);
  EXPECT_EQ(r.subtours, 1);  // d1 -> s1 -> d2 -> s2 -> d1
  EXPECT_EQ(r.walk.arcs, (std::vector<int32_t>{r1, s1d2, r2, s2d1}));
  EXPECT_NEAR(r.cost, 24.0, kTol);
}

TEST(RoundToCoveringWalk, DisconnectedRoundedSupportIsJoinedIntoOneWalk) {
  // Cycles 0 <-> 1 ({0}) and 2 <-> 3 ({1}), 1 <-> 2 (length 3) between.
  CoverageGraph g = MakeGraph(
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(4, 0, 0), Vec3(5, 0, 0)}, 0, 2);
  Arc(g, 0, 1, {0});
  Arc(g, 1, 0);
  Arc(g, 2, 3, {1});
  Arc(g, 3, 2);
  Arc(g, 1, 2);
  Arc(g, 2, 1);
  const std::vector<double> x = {1, 1, 1, 1, 0.2, 0.2};
  const PostmanHeuristicResult r = RoundToCoveringWalk(g, x);
  ASSERT_EQ(r.status, PostmanHeuristicStatus::kFound) << r.message;
  EXPECT_EQ(r.subtours, 2);
  // Algorithm 5 runs the depot's lap 0 -> 1 -> 0, goes 0 -> 1 -> 2 (cost
  // 4), runs 2 -> 3 -> 2 and returns 2 -> 1 -> 0 (cost 4).
  EXPECT_NEAR(r.connecting_cost, 8.0, kTol);
  EXPECT_NEAR(r.joined_cost, 12.0, kTol);
  EXPECT_TRUE(IsClosedAt(g, r.walk.arcs, 0));
  EXPECT_TRUE(CoversAllObservable(g, r.walk));
  // The first lap is redundant once the connecting path travels 0 -> 1.
  EXPECT_EQ(r.walk.arcs, (std::vector<int32_t>{0, 4, 2, 3, 5, 1}));
  EXPECT_NEAR(r.cost, 10.0, kTol);
  EXPECT_EQ(r.improvement.removed_loops, 1);
}

TEST(RoundToCoveringWalk, UnreachableRepairArcGivesFailedNamingTheNode) {
  // Target 0 is seen only on 1 -> 2, and node 2 has no way back.
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, 0, 1);
  Arc(g, 0, 1);
  Arc(g, 1, 0);
  Arc(g, 1, 2, {0});
  const std::vector<double> x = {1, 1, 0};
  const PostmanHeuristicResult r = RoundToCoveringWalk(g, x);
  EXPECT_EQ(r.status, PostmanHeuristicStatus::kFailed);
  EXPECT_TRUE(Contains(r.message, "node 2")) << r.message;
  EXPECT_TRUE(r.walk.arcs.empty());
  const PostmanCirculationResult c = RoundToCoveringCirculation(g, x);
  EXPECT_EQ(c.status, PostmanHeuristicStatus::kFailed);
  EXPECT_TRUE(c.use.empty());
}

TEST(RoundToCoveringWalk, UnreachableSubtourGivesFailed) {
  // The cycle 1 <-> 2 holds target 0 but cannot be reached from depot 0.
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, 0, 1);
  Arc(g, 1, 2, {0});
  Arc(g, 2, 1);
  const PostmanHeuristicResult r =
      RoundToCoveringWalk(g, std::vector<double>{1, 1});
  EXPECT_EQ(r.status, PostmanHeuristicStatus::kFailed);
  EXPECT_TRUE(Contains(r.message, "subtour joining")) << r.message;
}

TEST(RoundToCoveringWalk, NothingToObserveGivesTheEmptyWalk) {
  CoverageGraph g = MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0)}, 0, 2);
  Arc(g, 0, 1);
  Arc(g, 1, 0);
  const PostmanHeuristicResult r =
      RoundToCoveringWalk(g, std::vector<double>{0.2, 0.2});
  ASSERT_EQ(r.status, PostmanHeuristicStatus::kFound) << r.message;
  EXPECT_TRUE(r.walk.arcs.empty());
  EXPECT_EQ(r.cost, 0.0);
  // A rounded lap that sees nothing is removed by the improvement.
  EXPECT_TRUE(
      RoundToCoveringWalk(g, std::vector<double>{1, 1}).walk.arcs.empty());
}

TEST(RoundToCoveringWalk, BadInputThrowsNamingTheValue) {
  const CoverageGraph g = Square();
  EXPECT_TRUE(Contains(ErrorOf([&] {
                         RoundToCoveringWalk(g, std::vector<double>{1, 1});
                       }),
                       "expected one per arc (6)"));
  EXPECT_TRUE(Contains(
      ErrorOf([&] {
        RoundToCoveringWalk(g, std::vector<double>{1, 1, -0.5, 1, 0, 0});
      }),
      "x[2] = -0.5"));
  EXPECT_TRUE(Contains(
      ErrorOf([&] {
        RoundToCoveringCirculation(g, std::vector<double>{1, 1, NAN, 1, 0, 0});
      }),
      "x[2]"));
  // Near-zero negatives from an LP solver are read as 0.
  EXPECT_EQ(
      RoundToCoveringWalk(g, std::vector<double>{1, 1, 1, 1, -1e-9, 0}).status,
      PostmanHeuristicStatus::kFound);
  PostmanHeuristicOptions options;
  options.rounding_threshold = 0.0;
  EXPECT_TRUE(Contains(ErrorOf([&] {
                         RoundToCoveringWalk(g, std::vector<double>(6, 1.0),
                                             options);
                       }),
                       "rounding_threshold = 0"));
  CoverageGraph negative = Square();
  negative.arcs[4].cost = -1.0;
  EXPECT_TRUE(Contains(ErrorOf([&] {
                         RoundToCoveringWalk(negative,
                                             std::vector<double>(6, 1.0));
                       }),
                       "arc 4 has cost -1"));
}

TEST(PostmanHeuristicOptions, InvalidFieldsAreNamed) {
  std::string error;
  EXPECT_TRUE(PostmanHeuristicOptions{}.IsValid(&error)) << error;
  PostmanHeuristicOptions o;
  o.rounding_threshold = 1.5;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_TRUE(Contains(error, "rounding_threshold = 1.5")) << error;
  o = PostmanHeuristicOptions{};
  o.tolerance = -1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_TRUE(Contains(error, "tolerance = -1")) << error;
  o = PostmanHeuristicOptions{};
  o.improvement.max_segment_length = -2;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_TRUE(Contains(error,
                       "improvement: ImproveWalkOptions."
                       "max_segment_length = -2"))
      << error;
  ImproveWalkOptions w;
  w.max_passes = -1;
  EXPECT_FALSE(w.IsValid(&error));
  EXPECT_TRUE(Contains(error, "max_passes = -1")) << error;
}

TEST(RoundToCoveringCirculation, GivesABalancedCoveringPointOfIpOne) {
  const CoverageGraph g = RepairCase();
  const PostmanCirculationResult c = RoundToCoveringCirculation(
      g, std::vector<double>{0.9, 0.9, 0.3, 0.3, 0.3});
  ASSERT_EQ(c.status, PostmanHeuristicStatus::kFound) << c.message;
  EXPECT_EQ(c.use, (std::vector<int32_t>{3, 1, 0, 1, 1}));
  EXPECT_NO_THROW(CheckBalanced(g, c.use));
  EXPECT_NEAR(c.cost, 7.2, kTol);
  EXPECT_EQ(c.covered_targets, 3);
  EXPECT_EQ(c.depot_cycle_arc_uses, 0);
}

TEST(RoundToCoveringCirculation, AddsTheCheapestDepotCycleWhenDepotIsUnused) {
  // Depot 0 with 0 <-> 1 (cost 1 each) and 0 <-> 2 (cost 3 each, by
  // position); targets only on the cycle 3 <-> 4, reachable from 1.
  CoverageGraph g = MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(-3, 0, 0),
                               Vec3(5, 0, 0), Vec3(6, 0, 0)},
                              0, 1);
  Arc(g, 0, 2);
  Arc(g, 2, 0);
  Arc(g, 0, 1);
  Arc(g, 1, 0);
  Arc(g, 3, 4, {0});
  Arc(g, 4, 3);
  Arc(g, 1, 3);
  Arc(g, 3, 1);
  const std::vector<double> x = {0, 0, 0, 0, 1, 1, 0, 0};
  const PostmanCirculationResult c = RoundToCoveringCirculation(g, x);
  ASSERT_EQ(c.status, PostmanHeuristicStatus::kFound) << c.message;
  EXPECT_EQ(c.use, (std::vector<int32_t>{0, 0, 1, 1, 1, 1, 0, 0}));
  EXPECT_EQ(c.depot_cycle_arc_uses, 2);
  EXPECT_NEAR(c.depot_cycle_cost, 2.0, kTol);
  EXPECT_NEAR(c.cost, 4.0, kTol);
  // The walk version joins the subtours instead (0->1->3->4->3->1->0).
  const PostmanHeuristicResult r = RoundToCoveringWalk(g, x);
  ASSERT_EQ(r.status, PostmanHeuristicStatus::kFound) << r.message;
  EXPECT_EQ(r.walk.arcs, (std::vector<int32_t>{2, 6, 4, 5, 7, 3}));
  EXPECT_NEAR(r.cost, 12.0, kTol);
}

// Depot 0, nodes 1 (1, 0), 2 (0, 2): 0 <-> 1 (arcs 0, 1, cost 1) and
// 0 <-> 2 (arcs 2, 3, cost 2); arc 2 observes targets 0 and 1; arc 0
// observes `loop_sees`.
CoverageGraph TwoLoops(std::vector<int32_t> loop_sees) {
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 2, 0)}, 0, 3);
  Arc(g, 0, 1, std::move(loop_sees));
  Arc(g, 1, 0);
  Arc(g, 0, 2, {0, 1});
  Arc(g, 2, 0);
  return g;
}

TEST(ImproveWalk, RemovesALoopWhoseTargetsAreSeenElsewhere) {
  const CoverageGraph g = TwoLoops({1});
  ImproveWalkStats stats;
  const Walk w = ImproveWalk(g, MakeWalk(g, {0, 1, 2, 3}), {}, &stats);
  EXPECT_EQ(w.arcs, (std::vector<int32_t>{2, 3}));
  EXPECT_NEAR(w.cost, 4.0, kTol);
  EXPECT_EQ(stats.removed_loops, 1);
  EXPECT_EQ(stats.removed_arcs, 2);
  EXPECT_NEAR(stats.cost_before, 6.0, kTol);
  EXPECT_NEAR(stats.cost_after, 4.0, kTol);
}

TEST(ImproveWalk, KeepsALoopThatIsTheOnlyCoverOfATarget) {
  const CoverageGraph g = TwoLoops({2});
  const Walk w = ImproveWalk(g, MakeWalk(g, {0, 1, 2, 3}));
  EXPECT_EQ(w.arcs, (std::vector<int32_t>{0, 1, 2, 3}));
  EXPECT_NEAR(w.cost, 6.0, kTol);
}

TEST(ImproveWalk, RemovesTheDearerOfTwoMutuallyRedundantLoops) {
  // Both loops see only target 0: one must stay, the dearer (0 <-> 2, cost
  // 4) goes.
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 2, 0)}, 0, 1);
  Arc(g, 0, 1, {0});
  Arc(g, 1, 0);
  Arc(g, 0, 2, {0});
  Arc(g, 2, 0);
  EXPECT_EQ(ImproveWalk(g, MakeWalk(g, {0, 1, 2, 3})).arcs,
            (std::vector<int32_t>{0, 1}));
  EXPECT_EQ(ImproveWalk(g, MakeWalk(g, {2, 3, 0, 1})).arcs,
            (std::vector<int32_t>{0, 1}));
}

TEST(ImproveWalk, ReplacesADetourByTheShortestPathWhenCoverageStays) {
  // 0 -> 1 -> 2 (arcs 0, 1, seeing nothing) against 0 -> 2 (arc 2, length
  // sqrt 2); back by 2 -> 0 (arc 3, sees target 0).
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)}, 0, 2);
  Arc(g, 0, 1);
  Arc(g, 1, 2);
  Arc(g, 0, 2);
  Arc(g, 2, 0, {0});
  ImproveWalkStats stats;
  const Walk w = ImproveWalk(g, MakeWalk(g, {0, 1, 3}), {}, &stats);
  EXPECT_EQ(w.arcs, (std::vector<int32_t>{2, 3}));
  EXPECT_EQ(stats.shortcuts, 1);
  ImproveWalkOptions no_shortcuts;
  no_shortcuts.max_segment_length = 0;
  EXPECT_EQ(ImproveWalk(g, MakeWalk(g, {0, 1, 3}), no_shortcuts).arcs,
            (std::vector<int32_t>{0, 1, 3}));

  // When 1 -> 2 is the only cover of target 1, the detour stays.
  CoverageGraph needed =
      MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)}, 0, 2);
  Arc(needed, 0, 1);
  Arc(needed, 1, 2, {1});
  Arc(needed, 0, 2);
  Arc(needed, 2, 0, {0});
  EXPECT_EQ(ImproveWalk(needed, MakeWalk(needed, {0, 1, 3})).arcs,
            (std::vector<int32_t>{0, 1, 3}));
}

TEST(ImproveWalk, CutsTenLapsOfALongCycleToOne) {
  // A 100-gon, arc i (node i -> i + 1) sees target i; ten laps = 1000 arcs.
  const int32_t n = 100;
  std::vector<Vec3> positions;
  for (int32_t i = 0; i < n; ++i) {
    const double t = 2.0 * M_PI * i / n;
    positions.push_back(Vec3(10 * std::cos(t), 10 * std::sin(t), 0));
  }
  CoverageGraph g = MakeGraph(positions, 0, n);
  for (int32_t i = 0; i < n; ++i) Arc(g, i, (i + 1) % n, {i});
  std::vector<int32_t> laps;
  for (int32_t lap = 0; lap < 10; ++lap) {
    for (int32_t i = 0; i < n; ++i) laps.push_back(i);
  }
  const Walk input = MakeWalk(g, laps);
  const Walk w = ImproveWalk(g, input);
  ASSERT_EQ(w.arcs.size(), static_cast<size_t>(n));
  EXPECT_TRUE(IsClosedAt(g, w.arcs, 0));
  EXPECT_NEAR(w.cost, input.cost / 10.0, 1e-9 * input.cost);
  EXPECT_TRUE(CoversAllObservable(g, w));
}

TEST(ImproveWalk, WalkThatSeesNothingShrinksToEmpty) {
  const CoverageGraph g = Square();
  CoverageGraph blind = g;
  blind.observation_ids.clear();
  std::fill(blind.observation_offsets.begin(), blind.observation_offsets.end(),
            0);
  const Walk w = ImproveWalk(blind, MakeWalk(blind, {0, 1, 2, 3}));
  EXPECT_TRUE(w.arcs.empty());
  EXPECT_EQ(w.cost, 0.0);
  EXPECT_TRUE(ImproveWalk(g, Walk{}).arcs.empty());
}

TEST(ImproveWalk, ZeroPassesReturnTheWalkUnchanged) {
  const CoverageGraph g = TwoLoops({1});
  ImproveWalkOptions options;
  options.max_passes = 0;
  EXPECT_EQ(ImproveWalk(g, MakeWalk(g, {0, 1, 2, 3}), options).arcs,
            (std::vector<int32_t>{0, 1, 2, 3}));
}

TEST(ImproveWalk, OpenOrForeignWalksThrow) {
  const CoverageGraph g = Square();
  EXPECT_TRUE(Contains(ErrorOf([&] {
                         ImproveWalk(g, MakeWalk(g, {1, 2}));
                       }),
                       "not at the depot"));
  EXPECT_TRUE(Contains(ErrorOf([&] {
                         ImproveWalk(g, MakeWalk(g, {0, 1}));
                       }),
                       "not closed at the depot"));
  Walk bad;
  bad.arcs = {0, 17};
  EXPECT_TRUE(Contains(ErrorOf([&] { ImproveWalk(g, bad); }), "id 17"));
}

// A random strongly connected graph: nodes in a 10 m square, the cycle
// 0 -> 1 -> ... -> n-1 -> 0 plus random arcs, each arc observing each target
// with probability `p_observe` (some targets may be unobservable).
CoverageGraph RandomGraph(uint32_t seed, int32_t n, int32_t targets,
                          double p_arc, double p_observe) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(0.0, 10.0);
  std::vector<Vec3> positions;
  for (int32_t i = 0; i < n; ++i) {
    positions.push_back(Vec3(coord(rng), coord(rng), 0.0));
  }
  CoverageGraph g = MakeGraph(positions, 0, targets);
  std::bernoulli_distribution has_arc(p_arc), observes(p_observe);
  auto observed = [&] {
    std::vector<int32_t> set;
    for (int32_t k = 0; k < targets; ++k) {
      if (observes(rng)) set.push_back(k);
    }
    return set;
  };
  for (int32_t i = 0; i < n; ++i) Arc(g, i, (i + 1) % n, observed());
  for (int32_t t = 0; t < n; ++t) {
    for (int32_t h = 0; h < n; ++h) {
      if (t != h && has_arc(rng)) Arc(g, t, h, observed());
    }
  }
  return g;
}

std::vector<double> RandomX(const CoverageGraph& g, std::mt19937& rng) {
  std::uniform_real_distribution<double> value(0.0, 1.0);
  std::bernoulli_distribution zero(0.4);
  std::vector<double> x(static_cast<size_t>(g.num_arcs()));
  for (double& v : x) v = zero(rng) ? 0.0 : value(rng);
  return x;
}

void ExpectFeasibleWalk(const CoverageGraph& g,
                        const PostmanHeuristicResult& r) {
  ASSERT_EQ(r.status, PostmanHeuristicStatus::kFound) << r.message;
  EXPECT_TRUE(CoversAllObservable(g, r.walk));
  EXPECT_TRUE(IsClosedAt(g, r.walk.arcs, g.depot));
  EXPECT_EQ(r.cost, WalkCost(g, r.walk.arcs));
  EXPECT_EQ(r.walk.cost, r.cost);
  EXPECT_EQ(r.covered_targets, g.CountObservedTargets());
  EXPECT_LE(r.cost, r.joined_cost + kTol);
}

TEST(PostmanHeuristicsProperty, SmallRandomInstancesAreFeasibleAndAboveCbc) {
  for (uint32_t seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const CoverageGraph g = RandomGraph(seed, 7, 6, 0.3, 0.2);
    const CbcReferenceResult exact = SolveConnectedPostmanWithCbc(g);
    const CbcReferenceResult ip = SolvePostmanIpWithCbc(g);
    ASSERT_EQ(exact.status, CbcReferenceStatus::kOptimal) << exact.message;
    ASSERT_EQ(ip.status, CbcReferenceStatus::kOptimal) << ip.message;
    std::mt19937 rng(1000 + seed);
    for (int trial = 0; trial < 4; ++trial) {
      const std::vector<double> x = RandomX(g, rng);
      const PostmanHeuristicResult r = RoundToCoveringWalk(g, x);
      ExpectFeasibleWalk(g, r);
      EXPECT_LE(exact.objective, r.cost + 1e-6);
      const PostmanCirculationResult c = RoundToCoveringCirculation(g, x);
      ASSERT_EQ(c.status, PostmanHeuristicStatus::kFound) << c.message;
      EXPECT_NO_THROW(CheckBalanced(g, c.use));
      EXPECT_EQ(c.covered_targets, g.CountObservedTargets());
      EXPECT_LE(ip.objective, c.cost + 1e-6);
      int32_t depot_out = 0;
      for (int32_t a = 0; a < g.num_arcs(); ++a) {
        if (g.arcs[static_cast<size_t>(a)].tail == g.depot) {
          depot_out += c.use[static_cast<size_t>(a)];
        }
      }
      EXPECT_GE(depot_out, 1);
    }
    // The optimal IP (1) point itself rounds to a walk no cheaper than the
    // connected optimum.
    const std::vector<int32_t> ip_use = ArcUse(g, ip);
    const std::vector<double> optimum(ip_use.begin(), ip_use.end());
    const PostmanHeuristicResult from_ip = RoundToCoveringWalk(g, optimum);
    ExpectFeasibleWalk(g, from_ip);
    EXPECT_LE(exact.objective, from_ip.cost + 1e-6);
    // The connected optimum rounds to a walk of the optimal cost.
    std::vector<int32_t> exact_use = ArcUse(g, exact);
    const PostmanHeuristicResult from_exact = RoundToCoveringWalk(
        g, std::vector<double>(exact_use.begin(), exact_use.end()));
    ExpectFeasibleWalk(g, from_exact);
    EXPECT_NEAR(from_exact.cost, exact.objective, 1e-6);
  }
}

TEST(PostmanHeuristicsProperty, LargerRandomInstancesKeepEveryInvariant) {
  for (uint32_t seed = 21; seed <= 26; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const CoverageGraph g = RandomGraph(seed, 40, 60, 0.08, 0.03);
    std::mt19937 rng(seed);
    for (int trial = 0; trial < 3; ++trial) {
      const std::vector<double> x = RandomX(g, rng);
      const PostmanHeuristicResult raw =
          RoundToCoveringWalk(g, x, NoImprovement());
      ExpectFeasibleWalk(g, raw);
      const PostmanHeuristicResult r = RoundToCoveringWalk(g, x);
      ExpectFeasibleWalk(g, r);
      EXPECT_NEAR(r.joined_cost, raw.cost, kTol);
      EXPECT_LE(r.cost, raw.cost);
      // Deterministic: the same input gives the same walk.
      EXPECT_EQ(RoundToCoveringWalk(g, x).walk.arcs, r.walk.arcs);

      // ImproveWalk on its own: never dearer, keeps coverage and closure,
      // and a second application finds nothing more with loops only.
      ImproveWalkStats stats;
      const Walk w = ImproveWalk(g, raw.walk, {}, &stats);
      EXPECT_LE(w.cost, raw.walk.cost);
      EXPECT_EQ(w.cost, WalkCost(g, w.arcs));
      EXPECT_TRUE(IsClosedAt(g, w.arcs, g.depot));
      EXPECT_TRUE(KeepsCoverage(g, raw.walk.arcs, w.arcs));
      EXPECT_NEAR(stats.cost_before - stats.cost_after, raw.walk.cost - w.cost,
                  kTol);
    }
  }
}

}  // namespace
}  // namespace coverwalk
