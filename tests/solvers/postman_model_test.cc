#include "solvers/postman_model.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <set>
#include <vector>

#include "core/coverage_graph.h"
#include "core/errors.h"
#include "solvers/cbc_reference.h"
#include "solvers/walk.h"
#include "tests/test_support.h"

namespace coverwalk {
namespace {

using test::Contains;
using test::Arc;
using test::ErrorOf;
using test::MakeGraph;

constexpr double kTol = 1e-6;

// A 3-4-5 triangle 0 (0,0) -> 1 (3,0) -> 2 (3,4) -> 0, cycle cost 12, with
// the reverse arcs too; target k is seen by both arcs of side k.
CoverageGraph Triangle() {
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(3, 4, 0)}, 0, 3);
  Arc(g, 0, 1, {0});
  Arc(g, 1, 2, {1});
  Arc(g, 2, 0, {2});
  Arc(g, 1, 0, {0});
  Arc(g, 2, 1, {1});
  Arc(g, 0, 2, {2});
  return g;
}

// Two 3-4-5 triangles 97 m apart, joined only by 1 <-> 3 (97 m each way).
// Triangle A (nodes 0-2, depot 0) sees targets 0-2, B (nodes 3-5) 3-5, each
// target by exactly one cycle arc. IP (1): 12 + 12 = 24 as two subtours;
// connected: 24 + 2 * 97 = 218.
CoverageGraph TwoFarTriangles() {
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(3, 4, 0), Vec3(100, 0, 0),
                 Vec3(103, 0, 0), Vec3(103, 4, 0)},
                0, 6);
  Arc(g, 0, 1, {0});
  Arc(g, 1, 2, {1});
  Arc(g, 2, 0, {2});
  Arc(g, 3, 4, {3});
  Arc(g, 4, 5, {4});
  Arc(g, 5, 3, {5});
  Arc(g, 1, 3);
  Arc(g, 3, 1);
  return g;
}

// Unit square 0 (0,0), 1 (1,0), 2 (1,1), 3 (0,1), both directions on every
// side (8 arcs of cost 1). Rural postman: required arcs 0->1 (target 0) and
// 3->2 (target 1). IP (1): 0->1->0 and 3->2->3, cost 4, two subtours. The
// square is bipartite, so closed walks have even length; no 4-arc closed
// walk through both required arcs is connected, so the connected optimum is
// 6 (e.g. 0->1->2->3->2->1->0).
CoverageGraph RuralSquare() {
  CoverageGraph g = MakeGraph(
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}, 0, 2);
  Arc(g, 0, 1, {0});
  Arc(g, 1, 0);
  Arc(g, 1, 2);
  Arc(g, 2, 1);
  Arc(g, 2, 3);
  Arc(g, 3, 2, {1});
  Arc(g, 3, 0);
  Arc(g, 0, 3);
  return g;
}

TEST(PostmanModelShape, HasOneBalanceRowPerNodeCoverageRowPerObservedTarget) {
  // 3 nodes, 5 targets; targets 1 and 4 are seen by no arc.
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, 0, 5);
  Arc(g, 0, 1, {0, 2});
  Arc(g, 1, 0, {0});
  Arc(g, 1, 2, {3});
  Arc(g, 2, 0);
  Arc(g, 0, 2, {2});
  const PostmanModel m = BuildPostmanModel(g);
  EXPECT_EQ(m.lp.num_cols(), 5);
  EXPECT_EQ(m.num_arc_columns, 5);
  EXPECT_EQ(m.integer, std::vector<uint8_t>(5, 1));
  EXPECT_EQ(m.balance_rows, (std::vector<int32_t>{0, 1, 2}));
  EXPECT_EQ(m.coverage_targets, (std::vector<int32_t>{0, 2, 3}));
  EXPECT_EQ(m.coverage_rows, (std::vector<int32_t>{3, 4, 5}));
  EXPECT_EQ(m.depot_row, 6);
  EXPECT_EQ(m.lp.num_rows(), 7);
  EXPECT_EQ(m.num_unobserved_targets, 2);
  // 2 balance entries per arc, coverage 2 + 2 + 1, depot 2.
  EXPECT_EQ(m.lp.num_nonzeros(), 10 + 5 + 2);
  for (const int32_t r : m.balance_rows) {
    EXPECT_EQ(m.lp.row_lo(r), 0.0);
    EXPECT_EQ(m.lp.row_hi(r), 0.0);
  }
  for (const int32_t r : m.coverage_rows) {
    EXPECT_EQ(m.lp.row_lo(r), 1.0);
    EXPECT_EQ(m.lp.row_hi(r), kLpInfinity);
  }
  EXPECT_EQ(m.lp.row_lo(m.depot_row), 1.0);
  for (int32_t a = 0; a < g.num_arcs(); ++a) {
    EXPECT_EQ(m.lp.cost(a), g.arcs[static_cast<size_t>(a)].cost);
    EXPECT_EQ(m.lp.col_lo(a), 0.0);
    EXPECT_EQ(m.lp.col_hi(a), kLpInfinity);
  }
  // Row activity of x = 1 everywhere: balance |out(i)| - |in(i)| = 0, 1, -1;
  // coverage = arcs seeing the target; depot = |out(0)| = 2.
  const std::vector<double> act = m.lp.RowActivity(std::vector<double>(5, 1.0));
  EXPECT_EQ(act, (std::vector<double>{0, 1, -1, 2, 2, 1, 2}));
}

TEST(PostmanModelShape, SelfLoopHasNoBalanceEntry) {
  CoverageGraph g = MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0)}, 0, 1);
  Arc(g, 0, 1);
  Arc(g, 1, 0);
  Arc(g, 1, 1, {0});
  const PostmanModel m = BuildPostmanModel(g);
  EXPECT_EQ(m.lp.num_rows(), 2 + 1 + 1);
  EXPECT_EQ(m.lp.num_nonzeros(), 4 + 1 + 1);
}

TEST(PostmanModelErrors, RejectsEmptyGraph) {
  const CoverageGraph g;
  EXPECT_TRUE(Contains(ErrorOf([&] { BuildPostmanModel(g); }), "empty"));
}

TEST(PostmanModelErrors, RejectsNegativeCostNamingTheArc) {
  CoverageGraph g = Triangle();
  g.arcs[4].cost = -1.0;
  const std::string message = ErrorOf([&] { BuildPostmanModel(g); });
  EXPECT_TRUE(Contains(message, "arc 4")) << message;
  EXPECT_TRUE(Contains(message, "-1")) << message;
}

TEST(PostmanModelErrors, RejectsDepotWithoutOutArcsNamingIt) {
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, 2, 1);
  Arc(g, 0, 1, {0});
  Arc(g, 1, 0);
  Arc(g, 1, 2);
  const std::string message = ErrorOf([&] { BuildPostmanModel(g); });
  EXPECT_TRUE(Contains(message, "depot node 2")) << message;
  EXPECT_TRUE(Contains(message, "no out-arcs")) << message;
}

TEST(CbcReference, IpOneOnTriangleEqualsCycleCost) {
  const CoverageGraph g = Triangle();
  const CbcReferenceResult r = SolvePostmanIpWithCbc(g);
  ASSERT_EQ(r.status, CbcReferenceStatus::kOptimal) << r.message;
  EXPECT_NEAR(r.objective, 12.0, kTol);
  EXPECT_NEAR(r.cbc_objective, 12.0, kTol);
  const std::vector<int32_t> use = ArcUse(g, r);
  CheckBalanced(g, use);
  EXPECT_EQ(SplitSubtours(g, use).size(), 1u);
  const Walk walk = ExtractWalk(g, use);
  EXPECT_TRUE(CoversAllObservable(g, walk));
  EXPECT_NEAR(walk.cost, 12.0, kTol);
}

TEST(CbcReference, ConnectedOptimumOnTriangleEqualsCycleCost) {
  const CbcReferenceResult r = SolveConnectedPostmanWithCbc(Triangle());
  ASSERT_EQ(r.status, CbcReferenceStatus::kOptimal) << r.message;
  EXPECT_NEAR(r.objective, 12.0, kTol);
}

TEST(CbcReference, IpOneSplitsFarTrianglesIntoTwoSubtours) {
  const CoverageGraph g = TwoFarTriangles();
  const CbcReferenceResult r = SolvePostmanIpWithCbc(g);
  ASSERT_EQ(r.status, CbcReferenceStatus::kOptimal) << r.message;
  EXPECT_NEAR(r.objective, 24.0, kTol);
  const std::vector<int32_t> use = ArcUse(g, r);
  EXPECT_EQ(use, (std::vector<int32_t>{1, 1, 1, 1, 1, 1, 0, 0}));
  EXPECT_EQ(SplitSubtours(g, use).size(), 2u);
}

TEST(CbcReference, ConnectedOptimumAddsTheConnectingArcsOfFarTriangles) {
  const CoverageGraph g = TwoFarTriangles();
  const CbcReferenceResult r = SolveConnectedPostmanWithCbc(g);
  ASSERT_EQ(r.status, CbcReferenceStatus::kOptimal) << r.message;
  EXPECT_NEAR(r.objective, 24.0 + 2.0 * 97.0, kTol);
  const std::vector<int32_t> use = ArcUse(g, r);
  EXPECT_EQ(use, (std::vector<int32_t>{1, 1, 1, 1, 1, 1, 1, 1}));
  const Walk walk = ExtractWalk(g, use);
  EXPECT_TRUE(CoversAllObservable(g, walk));
  EXPECT_NEAR(walk.cost, 218.0, kTol);
}

TEST(CbcReference, ConnectSubtoursOfIpOneIsNoCheaperThanConnectedOptimum) {
  const CoverageGraph g = TwoFarTriangles();
  const CbcReferenceResult ip = SolvePostmanIpWithCbc(g);
  const CbcReferenceResult exact = SolveConnectedPostmanWithCbc(g);
  ASSERT_EQ(ip.status, CbcReferenceStatus::kOptimal) << ip.message;
  ASSERT_EQ(exact.status, CbcReferenceStatus::kOptimal) << exact.message;
  const ConnectSubtoursResult joined =
      ConnectSubtours(g, SplitSubtours(g, ArcUse(g, ip)));
  ASSERT_EQ(joined.status, ConnectSubtoursStatus::kConnected) << joined.message;
  EXPECT_GE(joined.walk.cost, exact.objective - kTol);
  // Hand-checked: A from the depot (12), 0->1->3 (100), B (12), back by
  // 3->1->2->0 (106).
  EXPECT_NEAR(joined.walk.cost, 230.0, kTol);
  EXPECT_TRUE(CoversAllObservable(g, joined.walk));
}

TEST(CbcReference, IpOneOnRuralSquareUsesTwoDigons) {
  const CoverageGraph g = RuralSquare();
  const CbcReferenceResult r = SolvePostmanIpWithCbc(g);
  ASSERT_EQ(r.status, CbcReferenceStatus::kOptimal) << r.message;
  EXPECT_NEAR(r.objective, 4.0, kTol);
  const std::vector<int32_t> use = ArcUse(g, r);
  EXPECT_EQ(use, (std::vector<int32_t>{1, 1, 0, 0, 1, 1, 0, 0}));
  EXPECT_EQ(SplitSubtours(g, use).size(), 2u);
}

TEST(CbcReference, ConnectedOptimumOnRuralSquareIsSix) {
  const CoverageGraph g = RuralSquare();
  const CbcReferenceResult r = SolveConnectedPostmanWithCbc(g);
  ASSERT_EQ(r.status, CbcReferenceStatus::kOptimal) << r.message;
  EXPECT_NEAR(r.objective, 6.0, kTol);
}

TEST(CbcReference, ProvesInfeasibleWhenTargetUnreachableFromDepot) {
  // Node 2 has no way back: the arc 1->2 observing target 0 cannot be in a
  // closed walk, so IP (1) is infeasible.
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, 0, 1);
  Arc(g, 0, 1);
  Arc(g, 1, 0);
  Arc(g, 1, 2, {0});
  const CbcReferenceResult r = SolvePostmanIpWithCbc(g);
  EXPECT_EQ(r.status, CbcReferenceStatus::kInfeasible) << r.message;
}

TEST(CbcReference, RejectsIntegralityFlagsOfWrongSize) {
  const PostmanModel m = BuildPostmanModel(Triangle());
  EXPECT_TRUE(Contains(ErrorOf([&] {
                         SolveMilpWithCbc(m.lp, {1, 1});
                       }),
                       "2 integrality flags"));
}

TEST(ConnectedPostmanModelShape, AddsFlowUsageAndCoverColumns) {
  const CoverageGraph g = TwoFarTriangles();
  const ConnectedPostmanModel m = BuildConnectedPostmanModel(g);
  // x and f per arc, u per non-depot node, y per arc observing something.
  EXPECT_EQ(m.ip.lp.num_cols(), 8 + 8 + 5 + 6);
  EXPECT_EQ(m.usage_columns[0], -1);
  EXPECT_EQ(m.cover_columns[6], -1);
  EXPECT_EQ(m.cover_columns[7], -1);
  int32_t integer = 0;
  for (const uint8_t flag : m.ip.integer) integer += flag;
  EXPECT_EQ(integer, 8 + 5 + 6);  // f is continuous
  for (const int32_t f : m.flow_columns) {
    EXPECT_EQ(m.ip.integer[static_cast<size_t>(f)], 0);
  }
  // IP (1)'s rows keep their ids: 6 balance, 6 coverage, depot.
  EXPECT_EQ(m.ip.depot_row, 12);
}

// Random small graphs (fixed seeds): IP (1) <= exact <= ConnectSubtours of
// IP (1)'s subtours, and the exact solution's depot component alone covers
// every observed target at the optimal cost.
TEST(CbcReference, ExactOptimumLiesBetweenIpOneAndConnectSubtours) {
  int32_t feasible = 0;
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> coord(0.0, 10.0);
    std::vector<Vec3> positions;
    for (int32_t i = 0; i < 6; ++i) {
      positions.push_back(Vec3(coord(rng), coord(rng), 0.0));
    }
    CoverageGraph g = MakeGraph(positions, 0, 5);
    std::bernoulli_distribution has_arc(0.45), observes(0.25);
    for (int32_t t = 0; t < 6; ++t) {
      for (int32_t h = 0; h < 6; ++h) {
        if (t == h || !has_arc(rng)) continue;
        std::vector<int32_t> observed;
        for (int32_t k = 0; k < 5; ++k) {
          if (observes(rng)) observed.push_back(k);
        }
        Arc(g, t, h, observed);
      }
    }
    bool depot_has_out = false;
    for (const GraphArc& arc : g.arcs) depot_has_out |= arc.tail == 0;
    if (!depot_has_out) continue;
    SCOPED_TRACE("seed " + std::to_string(seed));
    const CbcReferenceResult ip = SolvePostmanIpWithCbc(g);
    const CbcReferenceResult exact = SolveConnectedPostmanWithCbc(g);
    if (ip.status == CbcReferenceStatus::kInfeasible) {
      EXPECT_EQ(exact.status, CbcReferenceStatus::kInfeasible);
      continue;
    }
    ASSERT_EQ(ip.status, CbcReferenceStatus::kOptimal) << ip.message;
    EXPECT_EQ(exact.status, CbcReferenceStatus::kOptimal) << exact.message;
    const ConnectSubtoursResult joined =
        ConnectSubtours(g, SplitSubtours(g, ArcUse(g, ip)));
    if (joined.status != ConnectSubtoursStatus::kConnected) continue;
    ++feasible;
    EXPECT_TRUE(CoversAllObservable(g, joined.walk));
    EXPECT_LE(ip.objective, exact.objective + kTol);
    EXPECT_LE(exact.objective, joined.walk.cost + kTol);
    const std::vector<std::vector<int32_t>> parts =
        SplitSubtours(g, ArcUse(g, exact));
    ASSERT_FALSE(parts.empty());
    Walk walk;
    walk.arcs = parts.front();  // the depot's component comes first
    walk.cost = WalkCost(g, walk.arcs);
    ASSERT_FALSE(walk.arcs.empty());
    EXPECT_EQ(g.arcs[static_cast<size_t>(walk.arcs.front())].tail, 0);
    EXPECT_TRUE(CoversAllObservable(g, walk));
    EXPECT_NEAR(walk.cost, exact.objective, kTol);
  }
  EXPECT_GE(feasible, 3);  // the seeds exercise the comparison
}

}  // namespace
}  // namespace coverwalk
