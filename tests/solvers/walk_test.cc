#include "solvers/walk.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "core/errors.h"
#include "tests/test_support.h"

namespace coverwalk {
namespace {

using test::Contains;
using test::Arc;
using test::ErrorOf;
using test::MakeGraph;

const double kSqrt2 = std::sqrt(2.0);

// How many times each arc occurs in `arcs`.
std::vector<int32_t> Counts(const CoverageGraph& g,
                            const std::vector<int32_t>& arcs) {
  std::vector<int32_t> counts(static_cast<size_t>(g.num_arcs()), 0);
  for (const int32_t a : arcs) ++counts[static_cast<size_t>(a)];
  return counts;
}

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

// Unit square 0 (0,0), 1 (1,0), 2 (1,1), 3 (0,1) with the cycle
// 0->1->2->3->0 (arcs 0..3, cost 1) and the diagonals 1->3, 3->1 (arcs 4, 5,
// cost sqrt 2).
CoverageGraph Square() {
  CoverageGraph g = MakeGraph(
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}, 0);
  Arc(g, 0, 1);
  Arc(g, 1, 2);
  Arc(g, 2, 3);
  Arc(g, 3, 0);
  Arc(g, 1, 3);
  Arc(g, 3, 1);
  return g;
}

TEST(Walk, HierholzerUsesEveryArcUseTimesAndReturnsToDepot) {
  const CoverageGraph g = Square();
  const std::vector<int32_t> use = {2, 2, 2, 2, 1, 1};
  const Walk walk = ExtractWalk(g, use);
  EXPECT_EQ(Counts(g, walk.arcs), use);
  EXPECT_TRUE(IsClosedAt(g, walk.arcs, 0));
  EXPECT_NEAR(walk.cost, 8.0 + 2.0 * kSqrt2, 1e-12);
}

TEST(Walk, HierholzerIsDeterministicLowestArcFirst) {
  const CoverageGraph g = Square();
  // From 1 the walk leaves by arc 1 (to 2) before arc 4 (to 3).
  const Walk walk = ExtractWalk(g, {1, 1, 1, 1, 1, 1});
  EXPECT_EQ(walk.arcs, (std::vector<int32_t>{0, 1, 2, 5, 4, 3}));
  EXPECT_EQ(ExtractWalk(g, {1, 1, 1, 1, 1, 1}).arcs, walk.arcs);
}

TEST(Walk, AllZeroUseGivesEmptyWalkAndNoSubtours) {
  const CoverageGraph g = Square();
  const Walk walk = ExtractWalk(g, std::vector<int32_t>(6, 0));
  EXPECT_TRUE(walk.arcs.empty());
  EXPECT_EQ(walk.cost, 0.0);
  EXPECT_TRUE(SplitSubtours(g, std::vector<int32_t>(6, 0)).empty());
}

TEST(Walk, FigureEightThroughDepotIsOneWalk) {
  // Two triangles sharing the depot 0.
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(-1, 0, 0),
                 Vec3(-1, 1, 0)},
                0);
  Arc(g, 0, 1);
  Arc(g, 1, 2);
  Arc(g, 2, 0);
  Arc(g, 0, 3);
  Arc(g, 3, 4);
  Arc(g, 4, 0);
  const std::vector<int32_t> use(6, 1);
  const Walk walk = ExtractWalk(g, use);
  EXPECT_EQ(walk.arcs.size(), 6u);
  EXPECT_EQ(Counts(g, walk.arcs), use);
  EXPECT_TRUE(IsClosedAt(g, walk.arcs, 0));
  EXPECT_NEAR(walk.cost, 2.0 * (2.0 + kSqrt2), 1e-12);

  const auto subtours = SplitSubtours(g, use);
  ASSERT_EQ(subtours.size(), 1u);
  EXPECT_EQ(subtours[0], walk.arcs);
}

TEST(Walk, UnbalancedUseThrowsNamingTheNode) {
  const CoverageGraph g = Square();
  // Node 1 is entered once (arc 0) but left twice (arc 1 twice); node 2
  // the other way round. The first unbalanced node is reported.
  const std::vector<int32_t> use = {1, 2, 1, 1, 0, 0};
  const std::string split = ErrorOf([&] { SplitSubtours(g, use); });
  EXPECT_TRUE(Contains(split, "node 1")) << split;
  EXPECT_TRUE(Contains(split, "not balanced")) << split;
  const std::string extract = ErrorOf([&] { ExtractWalk(g, use); });
  EXPECT_TRUE(Contains(extract, "node 1")) << extract;

  // Only arc 5 (3 -> 1) in use: unbalanced at 1 and 3.
  const std::string single =
      ErrorOf([&] { ExtractWalk(g, {0, 0, 0, 0, 0, 1}); });
  EXPECT_TRUE(Contains(single, "node 1: in-use 1 != out-use 0")) << single;
}

TEST(Walk, BadUseVectorsThrow) {
  const CoverageGraph g = Square();
  EXPECT_TRUE(Contains(ErrorOf([&] { ExtractWalk(g, {1, 1}); }),
                       "expected one per arc (6)"));
  EXPECT_TRUE(Contains(
      ErrorOf([&] { SplitSubtours(g, {1, 1, 1, 1, -1, 0}); }),
      "arc 4 has negative use -1"));
}

TEST(Walk, ExtractWalkThrowsWhenUseIsNotConnectedToDepot) {
  CoverageGraph g = MakeGraph(
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(5, 0, 0), Vec3(6, 0, 0)}, 0);
  Arc(g, 0, 1);
  Arc(g, 1, 0);
  Arc(g, 2, 3);
  Arc(g, 3, 2);
  const std::string error = ErrorOf([&] { ExtractWalk(g, {1, 1, 1, 1}); });
  EXPECT_TRUE(Contains(error, "not connected through the depot")) << error;
  EXPECT_TRUE(Contains(error, "arc 2")) << error;
  // The depot outside the support is also not connected.
  EXPECT_TRUE(Contains(ErrorOf([&] { ExtractWalk(g, {0, 0, 1, 1}); }),
                       "not connected through the depot"));
}

TEST(Walk, TwoDisjointSubtoursSplitDepotFirst) {
  // Triangle A on nodes 0, 1, 2 (arcs 0..2), triangle B on nodes 3, 4, 5
  // (arcs 3..5); the depot is node 4, in B.
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(5, 0, 0),
                 Vec3(6, 0, 0), Vec3(5, 1, 0)},
                4);
  Arc(g, 0, 1);
  Arc(g, 1, 2);
  Arc(g, 2, 0);
  Arc(g, 3, 4);
  Arc(g, 4, 5);
  Arc(g, 5, 3);
  const auto subtours = SplitSubtours(g, {1, 1, 1, 1, 1, 1});
  ASSERT_EQ(subtours.size(), 2u);
  EXPECT_EQ(subtours[0], (std::vector<int32_t>{4, 5, 3}));  // from depot 4
  EXPECT_EQ(subtours[1], (std::vector<int32_t>{0, 1, 2}));

  // Depot outside the support: order of lowest arc id.
  g.depot = 2;
  const auto by_arc = SplitSubtours(g, {0, 0, 0, 1, 1, 1});
  ASSERT_EQ(by_arc.size(), 1u);
  EXPECT_EQ(by_arc[0], (std::vector<int32_t>{3, 4, 5}));
}

// Depot triangle A: 0 (0,0), 1 (1,0), 2 (0,1); far triangle B: 3 (4,0),
// 4 (5,0), 5 (4,1); the only way over is 1 -> 6 (2,0) -> 3 and back 3 -> 0.
struct TwoTriangles {
  CoverageGraph g;
  std::vector<int32_t> a, b;
  int32_t a01 = -1, a16 = -1, a63 = -1, a30 = -1;
};
TwoTriangles MakeTwoTriangles() {
  TwoTriangles t;
  t.g = MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0),
                   Vec3(4, 0, 0), Vec3(5, 0, 0), Vec3(4, 1, 0),
                   Vec3(2, 0, 0)},
                  0, 6);
  t.a01 = Arc(t.g, 0, 1, {0});
  t.a = {t.a01, Arc(t.g, 1, 2, {1}), Arc(t.g, 2, 0)};
  // B listed from node 4 so that the rotation to node 3 is visible.
  const int32_t b34 = Arc(t.g, 3, 4, {2});
  const int32_t b45 = Arc(t.g, 4, 5, {3});
  const int32_t b53 = Arc(t.g, 5, 3);
  t.b = {b45, b53, b34};
  t.a16 = Arc(t.g, 1, 6);
  t.a63 = Arc(t.g, 6, 3);
  t.a30 = Arc(t.g, 3, 0);
  Arc(t.g, 5, 2, {5});  // observes target 5, in no subtour; unused below
  return t;
}

TEST(ConnectSubtours, JoinsTwoSubtoursByShortestPathWithKnownCostAndSteps) {
  const TwoTriangles t = MakeTwoTriangles();
  const ConnectSubtoursResult r = ConnectSubtours(t.g, {t.a, t.b});
  ASSERT_EQ(r.status, ConnectSubtoursStatus::kConnected) << r.message;
  const std::vector<int32_t> expected = {
      t.a[0], t.a[1], t.a[2],  // depot subtour
      t.a01,  t.a16,  t.a63,   // 0 -> 1 -> 6 -> 3, cost 1 + 1 + 2
      t.b[2], t.b[0], t.b[1],  // B rotated to start at node 3
      t.a30};                  // 3 -> 0, cost 4
  EXPECT_EQ(r.walk.arcs, expected);
  EXPECT_EQ(r.subtour_order, (std::vector<int32_t>{0, 1}));
  EXPECT_NEAR(r.subtour_cost, 2.0 * (2.0 + kSqrt2), 1e-12);
  EXPECT_NEAR(r.connecting_cost, 8.0, 1e-12);
  EXPECT_NEAR(r.walk.cost, 12.0 + 2.0 * kSqrt2, 1e-12);
  EXPECT_EQ(r.subtour_steps, 6);
  EXPECT_EQ(r.total_steps, 10);
  EXPECT_TRUE(IsClosedAt(t.g, r.walk.arcs, 0));
  EXPECT_FALSE(r.BriefReport().empty());
  EXPECT_TRUE(Contains(r.FullReport(), "connected"));
}

TEST(ConnectSubtours, StartsWithTheDepotSubtourWhereverItIsListed) {
  const TwoTriangles t = MakeTwoTriangles();
  const ConnectSubtoursResult r = ConnectSubtours(t.g, {t.b, t.a});
  ASSERT_EQ(r.status, ConnectSubtoursStatus::kConnected) << r.message;
  EXPECT_EQ(r.subtour_order, (std::vector<int32_t>{1, 0}));
  EXPECT_NEAR(r.walk.cost, 12.0 + 2.0 * kSqrt2, 1e-12);
}

TEST(ConnectSubtours, WithoutSubtoursIsTheEmptyWalk) {
  const TwoTriangles t = MakeTwoTriangles();
  const ConnectSubtoursResult r = ConnectSubtours(t.g, {});
  EXPECT_EQ(r.status, ConnectSubtoursStatus::kConnected);
  EXPECT_TRUE(r.walk.arcs.empty());
  EXPECT_EQ(r.total_steps, 0);
}

// Depot 0 at the origin on no subtour; two-cycles 1 <-> 2 near (x = 3, 4)
// and 3 <-> 4 far (x = 10, 11), spokes from and to the depot.
TEST(ConnectSubtours, VisitsTheNearestSubtourFirst) {
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(4, 0, 0), Vec3(10, 0, 0),
                 Vec3(11, 0, 0)},
                0);
  const std::vector<int32_t> near = {Arc(g, 1, 2), Arc(g, 2, 1)};
  const std::vector<int32_t> far = {Arc(g, 3, 4), Arc(g, 4, 3)};
  Arc(g, 0, 3);                          // 10
  const int32_t to_near = Arc(g, 0, 1);  // 3
  const int32_t near_far = Arc(g, 2, 3);  // 6
  const int32_t far_home = Arc(g, 3, 0);  // 10
  Arc(g, 1, 0);                          // 3
  const ConnectSubtoursResult r = ConnectSubtours(g, {far, near});
  ASSERT_EQ(r.status, ConnectSubtoursStatus::kConnected) << r.message;
  EXPECT_EQ(r.subtour_order, (std::vector<int32_t>{1, 0}));
  // 0 -> 1, near, then from 1: 1 -> 2 -> 3 (7) beats 1 -> 0 -> 3 (13).
  EXPECT_EQ(r.walk.arcs,
            (std::vector<int32_t>{to_near, near[0], near[1], near[0],
                                  near_far, far[0], far[1], far_home}));
  EXPECT_NEAR(r.connecting_cost, 3.0 + 1.0 + 6.0 + 10.0, 1e-12);
  EXPECT_NEAR(r.walk.cost, 24.0, 1e-12);
}

TEST(ConnectSubtours, BreaksDistanceTiesByLowestNodeId) {
  // Subtour P through node 5 at (0,2), subtour Q through node 3 at (2,0):
  // both at distance 2 from the depot; node 3 < 5 so Q goes first.
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(0, 0, 5), Vec3(0, 0, 6), Vec3(2, 0, 0),
                 Vec3(3, 0, 0), Vec3(0, 2, 0), Vec3(0, 3, 0)},
                0);
  const std::vector<int32_t> p = {Arc(g, 5, 6), Arc(g, 6, 5)};
  const std::vector<int32_t> q = {Arc(g, 3, 4), Arc(g, 4, 3)};
  Arc(g, 0, 5);
  Arc(g, 5, 0);
  Arc(g, 0, 3);
  Arc(g, 3, 0);
  const ConnectSubtoursResult r = ConnectSubtours(g, {p, q});
  ASSERT_EQ(r.status, ConnectSubtoursStatus::kConnected) << r.message;
  EXPECT_EQ(r.subtour_order, (std::vector<int32_t>{1, 0}));
  // Subtours 2 + 2; connecting 0 -> 3 (2), 3 -> 0 -> 5 (4), 5 -> 0 (2).
  EXPECT_NEAR(r.connecting_cost, 8.0, 1e-12);
  EXPECT_NEAR(r.walk.cost, 12.0, 1e-12);
}

TEST(ConnectSubtours, UnreachableSubtourGivesUnreachableStatus) {
  CoverageGraph g = MakeGraph(
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(5, 0, 0), Vec3(6, 0, 0)}, 0);
  const std::vector<int32_t> home = {Arc(g, 0, 1), Arc(g, 1, 0)};
  const std::vector<int32_t> island = {Arc(g, 2, 3), Arc(g, 3, 2)};
  const ConnectSubtoursResult r = ConnectSubtours(g, {home, island});
  EXPECT_EQ(r.status, ConnectSubtoursStatus::kUnreachable);
  EXPECT_TRUE(Contains(r.message, "unvisited subtours: 1")) << r.message;
  EXPECT_TRUE(r.walk.arcs.empty());
  EXPECT_STREQ(ConnectSubtoursStatusName(r.status), "unreachable");

  // Reachable, but no way back to the depot.
  Arc(g, 1, 2);
  const ConnectSubtoursResult one_way = ConnectSubtours(g, {home, island});
  EXPECT_EQ(one_way.status, ConnectSubtoursStatus::kUnreachable);
  EXPECT_TRUE(Contains(one_way.message, "depot (node 0) is not reachable"))
      << one_way.message;
}

TEST(ConnectSubtours, RejectsSubtoursThatAreNotClosedWalks) {
  const TwoTriangles t = MakeTwoTriangles();
  EXPECT_TRUE(Contains(
      ErrorOf([&] { ConnectSubtours(t.g, {t.a, {t.a[0], t.a[1]}}); }),
      "subtour 1 is not a closed walk"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ConnectSubtours(t.g, {{}}); }),
                       "subtour 0 is empty"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ConnectSubtours(t.g, {{99}}); }),
                       "arc id 99 out of range"));
}

TEST(ConnectSubtours, ConnectedWalkCoversTheUnionOfSubtourTargets) {
  const TwoTriangles t = MakeTwoTriangles();
  const ConnectSubtoursResult r = ConnectSubtours(t.g, {t.a, t.b});
  ASSERT_EQ(r.status, ConnectSubtoursStatus::kConnected);
  std::set<int32_t> union_targets;
  for (const auto* tour : {&t.a, &t.b}) {
    for (const int32_t a : *tour) {
      for (const int32_t k : t.g.Observations(a)) union_targets.insert(k);
    }
  }
  EXPECT_EQ(union_targets, (std::set<int32_t>{0, 1, 2, 3}));
  // Connecting arcs observe nothing new here, so the counts agree.
  EXPECT_EQ(CountCoveredTargets(t.g, r.walk), 4);
  // Target 5 is observable (arc 5 -> 2) but not observed; target 4 by no
  // arc at all.
  EXPECT_EQ(UncoveredObservableTargets(t.g, r.walk),
            (std::vector<int32_t>{5}));
  EXPECT_FALSE(CoversAllObservable(t.g, r.walk));

  Walk with_extra = r.walk;
  with_extra.arcs.push_back(t.g.num_arcs() - 1);
  EXPECT_EQ(CountCoveredTargets(t.g, with_extra), 5);
  EXPECT_TRUE(CoversAllObservable(t.g, with_extra));
}

// Random strongly connected graph: a Hamiltonian ring plus random chords.
CoverageGraph RandomStronglyConnected(std::mt19937_64& rng, int num_nodes,
                                      int num_chords) {
  std::uniform_real_distribution<double> coord(-10.0, 10.0);
  std::vector<Vec3> positions;
  for (int i = 0; i < num_nodes; ++i) {
    positions.emplace_back(coord(rng), coord(rng), coord(rng));
  }
  std::uniform_int_distribution<int32_t> node(0, num_nodes - 1);
  CoverageGraph g = MakeGraph(positions, node(rng));
  for (int32_t i = 0; i < num_nodes; ++i) Arc(g, i, (i + 1) % num_nodes);
  for (int c = 0; c < num_chords; ++c) {
    const int32_t tail = node(rng);
    int32_t head = node(rng);
    if (head == tail) head = (head + 1) % num_nodes;
    Arc(g, tail, head);
  }
  return g;
}

// Sum of random simple cycles: a random walk until it closes a cycle.
std::vector<int32_t> RandomBalancedUse(const CoverageGraph& g,
                                       std::mt19937_64& rng, int num_cycles) {
  std::vector<std::vector<int32_t>> out(static_cast<size_t>(g.num_nodes()));
  for (int32_t a = 0; a < g.num_arcs(); ++a) {
    out[static_cast<size_t>(g.arcs[static_cast<size_t>(a)].tail)].push_back(a);
  }
  std::vector<int32_t> use(static_cast<size_t>(g.num_arcs()), 0);
  std::uniform_int_distribution<int32_t> node(0, g.num_nodes() - 1);
  for (int c = 0; c < num_cycles; ++c) {
    std::vector<int32_t> path_nodes = {node(rng)};
    std::vector<int32_t> path_arcs;
    while (true) {
      const auto& choices = out[static_cast<size_t>(path_nodes.back())];
      const int32_t a = choices[std::uniform_int_distribution<size_t>(
          0, choices.size() - 1)(rng)];
      const int32_t head = g.arcs[static_cast<size_t>(a)].head;
      const auto seen =
          std::find(path_nodes.begin(), path_nodes.end(), head);
      path_arcs.push_back(a);
      if (seen != path_nodes.end()) {
        const size_t from = static_cast<size_t>(seen - path_nodes.begin());
        for (size_t i = from; i < path_arcs.size(); ++i) {
          ++use[static_cast<size_t>(path_arcs[i])];
        }
        break;
      }
      path_nodes.push_back(head);
    }
  }
  return use;
}

TEST(ConnectSubtours, RandomBalancedUseGivesClosedWalkWithConsistentCost) {
  int seeds_with_several_subtours = 0;
  for (const uint64_t seed : {1u, 2u, 3u, 5u, 8u, 13u, 21u, 34u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    const CoverageGraph g = RandomStronglyConnected(rng, 25, 30);
    const std::vector<int32_t> use = RandomBalancedUse(g, rng, 6);

    const auto subtours = SplitSubtours(g, use);
    ASSERT_FALSE(subtours.empty());
    if (subtours.size() > 1) ++seeds_with_several_subtours;
    std::vector<int32_t> all;
    double subtour_cost = 0.0;
    for (const auto& tour : subtours) {
      ASSERT_TRUE(IsClosedAt(g, tour, g.arcs[static_cast<size_t>(tour[0])].tail));
      all.insert(all.end(), tour.begin(), tour.end());
      subtour_cost += WalkCost(g, tour);
    }
    EXPECT_EQ(Counts(g, all), use);

    const ConnectSubtoursResult r = ConnectSubtours(g, subtours);
    ASSERT_EQ(r.status, ConnectSubtoursStatus::kConnected) << r.message;
    EXPECT_TRUE(IsClosedAt(g, r.walk.arcs, g.depot));
    const std::vector<int32_t> counts = Counts(g, r.walk.arcs);
    for (size_t a = 0; a < use.size(); ++a) EXPECT_GE(counts[a], use[a]);
    EXPECT_NEAR(r.subtour_cost, subtour_cost, 1e-9 * (1.0 + subtour_cost));
    EXPECT_NEAR(r.walk.cost, r.subtour_cost + r.connecting_cost,
                1e-9 * (1.0 + r.walk.cost));
    EXPECT_NEAR(r.walk.cost, WalkCost(g, r.walk.arcs),
                1e-9 * (1.0 + r.walk.cost));
    int64_t use_total = 0;
    for (const int32_t u : use) use_total += u;
    EXPECT_EQ(r.subtour_steps, use_total);
    EXPECT_EQ(r.total_steps, static_cast<int64_t>(r.walk.arcs.size()));
    // The connecting flags mark exactly the shortest-path arcs: their count
    // and cost are the walk's minus the subtours'.
    ASSERT_EQ(r.connecting.size(), r.walk.arcs.size());
    int64_t connecting_steps = 0;
    double connecting_cost = 0.0;
    for (size_t k = 0; k < r.walk.arcs.size(); ++k) {
      if (!r.connecting[k]) continue;
      ++connecting_steps;
      connecting_cost += g.arcs[static_cast<size_t>(r.walk.arcs[k])].cost;
    }
    EXPECT_EQ(connecting_steps, r.total_steps - r.subtour_steps);
    EXPECT_NEAR(connecting_cost, r.connecting_cost,
                1e-9 * (1.0 + r.connecting_cost));
    EXPECT_EQ(r.subtour_order.size(), subtours.size());
  }
  // The seeds exercise the joining, not only single subtours.
  EXPECT_GE(seeds_with_several_subtours, 4);
}

}  // namespace
}  // namespace coverwalk
