// Connectivity cuts of the exact postman model
// (solvers/connectivity_separator.h) on small hand-made graphs (two or three
// "islands" joined by bridges) and on random strongly connected instances. The
// central fact checked everywhere: every returned cut is violated by the point
// it was separated from and satisfied by every connected covering walk through
// the depot, in particular by the optimal one computed by CBC on the compact
// single-commodity-flow model (solvers/cbc_reference.h).
#include "solvers/connectivity_separator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/push_relabel_max_flow.hpp>

#include "core/coverage_graph.h"
#include "core/errors.h"
#include "solvers/branch_and_cut.h"
#include "solvers/cbc_reference.h"
#include "solvers/lp_backend.h"
#include "solvers/lp_model.h"
#include "solvers/postman_mip.h"
#include "solvers/postman_presolve.h"
#include "tests/solvers/postman_catalogue.h"
#include "tests/test_support.h"

namespace coverwalk {
namespace {

using test::Arc;
using test::MakeGraph;
using test::PortableRandom;

// The graph, its presolve, reduced graph and exact model; heap-allocated
// so the separator's references stay valid.
struct Built {
  CoverageGraph graph;
  PostmanPresolveResult presolve;
  CoverageGraph reduced;
  std::vector<int32_t> original_arc;
  PostmanMip mip;
};

std::unique_ptr<Built> Build(CoverageGraph graph) {
  auto b = std::make_unique<Built>();
  b->graph = std::move(graph);
  b->presolve = PresolvePostman(b->graph);
  EXPECT_EQ(b->presolve.status, PostmanPresolveStatus::kReduced)
      << b->presolve.message;
  b->reduced = ReducedPostmanGraph(b->graph, b->presolve, &b->original_arc);
  b->mip = BuildExactPostmanMip(b->reduced, b->presolve.rows, b->original_arc);
  return b;
}

// Arc uses on the reduced graph from uses on the original graph (arcs the
// presolve dropped must be unused).
std::vector<int32_t> ReducedUse(const Built& b,
                                const std::vector<int32_t>& original_use) {
  EXPECT_EQ(original_use.size(), b.graph.arcs.size());
  for (size_t a = 0; a < original_use.size(); ++a) {
    if (!b.presolve.arc_usable[a]) {
      EXPECT_EQ(original_use[a], 0) << "unusable arc " << a << " used";
    }
  }
  std::vector<int32_t> use(b.original_arc.size(), 0);
  for (size_t k = 0; k < b.original_arc.size(); ++k) {
    use[k] = original_use[static_cast<size_t>(b.original_arc[k])];
  }
  return use;
}

// The exact-model solution of a walk given by its original arc ids (an arc
// listed twice is used twice).
std::vector<double> WalkSolution(const Built& b,
                                 const std::vector<int32_t>& arcs) {
  std::vector<int32_t> use(b.graph.arcs.size(), 0);
  for (const int32_t a : arcs) ++use[static_cast<size_t>(a)];
  return SolutionOfArcUse(b.mip, ReducedUse(b, use));
}

// Column of original arc a in the exact model (x_a) and of its usage y_a.
int32_t XCol(const Built& b, int32_t original) {
  const auto it =
      std::find(b.original_arc.begin(), b.original_arc.end(), original);
  EXPECT_NE(it, b.original_arc.end());
  return static_cast<int32_t>(it - b.original_arc.begin());
}
int32_t YCol(const Built& b, int32_t original) {
  return b.mip.usage_column[static_cast<size_t>(XCol(b, original))];
}

// "" when x satisfies the rows, bounds and integrality of the exact model
// (without connectivity), else the first violation.
std::string ModelViolation(const PostmanMip& mip, std::span<const double> x) {
  const LpModel& lp = mip.problem.lp;
  if (static_cast<int32_t>(x.size()) != lp.num_cols()) return "wrong size";
  for (int32_t j = 0; j < lp.num_cols(); ++j) {
    if (x[j] < lp.col_lo(j) - 1e-9 || x[j] > lp.col_hi(j) + 1e-9) {
      return "column " + std::to_string(j) + " out of bounds";
    }
    if (mip.problem.integer[j] && std::abs(x[j] - std::round(x[j])) > 1e-9) {
      return "column " + std::to_string(j) + " fractional";
    }
  }
  const std::vector<double> ax = lp.RowActivity(x);
  for (int32_t i = 0; i < lp.num_rows(); ++i) {
    if (ax[i] < lp.row_lo(i) - 1e-9 || ax[i] > lp.row_hi(i) + 1e-9) {
      return "row " + std::to_string(i) + " violated";
    }
  }
  return "";
}

double Activity(const LpRow& row, std::span<const double> x) {
  double a = 0.0;
  for (const LpTerm& t : row.terms) a += t.value * x[t.index];
  return a;
}
// How far x is outside [lo, hi] of the row.
double Violation(const LpRow& row, std::span<const double> x) {
  const double a = Activity(row, x);
  return std::max({0.0, row.lo - a, a - row.hi});
}

std::string RowText(const LpRow& row) {
  std::ostringstream out;
  out << row.lo << " <=";
  for (const LpTerm& t : row.terms) out << " " << t.value << "*x" << t.index;
  out << " <= " << row.hi;
  return out.str();
}

// Every cut is violated by `point` (by more than the separator's tolerance,
// up to round-off) and satisfied by every solution in `valid` (connected
// covering walks).
void ExpectCutsSeparateAndAreValid(
    const std::vector<LpRow>& cuts, std::span<const double> point,
    const std::vector<std::vector<double>>& valid,
    double violation_tolerance = 1e-6) {
  for (const LpRow& cut : cuts) {
    EXPECT_GT(Violation(cut, point), violation_tolerance - 1e-12)
        << "not violated by the point: " << RowText(cut);
    for (size_t k = 0; k < valid.size(); ++k) {
      EXPECT_LE(Violation(cut, valid[k]), 1e-9)
          << "cuts off connected walk " << k << ": " << RowText(cut)
          << " activity " << Activity(cut, valid[k]);
    }
  }
}

// Two islands: the depot's {0, 1} and {2, 3}, joined by the bridge pair
// 1 -> 2, 2 -> 1 (4 m each). Target 0 is seen from 0 -> 1, target 1 only
// from 2 -> 3. Arc ids:
//   0: 0->1 {0}   1: 1->0   2: 1->2   3: 2->1   4: 2->3 {1}   5: 3->2
// The only connected covering walks cross the bridge; the cheapest is
// 0 1 2 3 2 1 0 (12 m).
CoverageGraph TwoIslands() {
  CoverageGraph g = MakeGraph(
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(5, 0, 0), Vec3(6, 0, 0)}, 0, 2);
  Arc(g, 0, 1, {0});
  Arc(g, 1, 0);
  Arc(g, 1, 2);
  Arc(g, 2, 1);
  Arc(g, 2, 3, {1});
  Arc(g, 3, 2);
  return g;
}
const std::vector<int32_t> kTwoIslandsWalk = {0, 2, 4, 5, 3, 1};
const std::vector<int32_t> kTwoIslandsCycles = {0, 1, 4, 5};

// TwoIslands plus a third island {4, 5} behind {2, 3}:
//   6: 3->4   7: 4->3   8: 4->5 {0}   9: 5->4
// Target 0 is seen from 0 -> 1 and from 4 -> 5.
CoverageGraph ThreeIslands() {
  CoverageGraph g = TwoIslands();
  g.AddNode(Configuration{});
  g.AddNode(Configuration{});
  g.nodes[4].position = Vec3(10, 0, 0);
  g.nodes[5].position = Vec3(11, 0, 0);
  Arc(g, 3, 4);
  Arc(g, 4, 3);
  Arc(g, 4, 5, {0});
  Arc(g, 5, 4);
  return g;
}

// Home island {0, 1} and two far islands {2, 3} and {4, 5}, each joined to
// node 1 by a bridge pair, each seeing target 1:
//   0: 0->1 {0}  1: 1->0  2: 1->2  3: 2->1  4: 2->3 {1}  5: 3->2
//   6: 1->4      7: 4->1  8: 4->5 {1}  9: 5->4
CoverageGraph TwoFarCoverers() {
  CoverageGraph g = MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(5, 0, 0),
                               Vec3(6, 0, 0), Vec3(1, 4, 0), Vec3(1, 5, 0)},
                              0, 2);
  Arc(g, 0, 1, {0});
  Arc(g, 1, 0);
  Arc(g, 1, 2);
  Arc(g, 2, 1);
  Arc(g, 2, 3, {1});
  Arc(g, 3, 2);
  Arc(g, 1, 4);
  Arc(g, 4, 1);
  Arc(g, 4, 5, {1});
  Arc(g, 5, 4);
  return g;
}

// The exact optimum of `graph` by CBC, as a solution of b's exact model.
std::vector<double> CbcOptimum(const Built& b, double* cost = nullptr) {
  const CbcReferenceResult cbc = SolveConnectedPostmanWithCbc(b.graph);
  EXPECT_EQ(cbc.status, CbcReferenceStatus::kOptimal) << cbc.message;
  if (cbc.status != CbcReferenceStatus::kOptimal) return {};
  if (cost != nullptr) *cost = cbc.objective;
  std::vector<double> x =
      SolutionOfArcUse(b.mip, ReducedUse(b, ArcUse(b.graph, cbc)));
  EXPECT_EQ(ModelViolation(b.mip, x), "");
  EXPECT_NEAR(b.mip.problem.lp.Objective(x), cbc.objective, 1e-6);
  return x;
}

// --- Integral points
// -----------------------------------------------------------

TEST(ConnectivitySeparatorIntegral,
     TwoDisconnectedCyclesAreRejectedWithValidCuts) {
  auto b = Build(TwoIslands());
  ConnectivitySeparator separator(b->reduced, b->mip);
  const std::vector<double> point = WalkSolution(*b, kTwoIslandsCycles);
  ASSERT_EQ(ModelViolation(b->mip, point), "");  // an LP-feasible point
  std::vector<double> solution;
  std::vector<LpRow> cuts;
  EXPECT_FALSE(separator.SeparateIntegral(point, &solution, &cuts));
  ASSERT_FALSE(cuts.empty());
  double cost = 0;
  const std::vector<double> optimum = CbcOptimum(*b, &cost);
  EXPECT_DOUBLE_EQ(cost, 12.0);
  ExpectCutsSeparateAndAreValid(cuts, point,
                                {optimum, WalkSolution(*b, kTwoIslandsWalk)});
  // Both families for S = {2, 3}: x(2->1) >= y(2->3) and, row {2->3} lying
  // inside S, x(2->1) >= 1.
  EXPECT_EQ(separator.connectivity_stats().integral_calls, 1);
  EXPECT_GE(separator.connectivity_stats().usage_cuts, 1);
  EXPECT_GE(separator.connectivity_stats().group_cuts, 1);
  bool found_group = false, found_usage = false;
  for (const LpRow& cut : cuts) {
    if (cut.lo == 1.0 && cut.terms.size() == 1 &&
        cut.terms[0].index == XCol(*b, 3) && cut.terms[0].value == 1.0) {
      found_group = true;
    }
    if (cut.lo == 0.0 && cut.terms.size() == 2) {
      bool x21 = false, y23 = false;
      for (const LpTerm& t : cut.terms) {
        x21 |= t.index == XCol(*b, 3) && t.value == 1.0;
        y23 |= t.index == YCol(*b, 4) && t.value == -1.0;
      }
      found_usage |= x21 && y23;
    }
  }
  EXPECT_TRUE(found_group);
  EXPECT_TRUE(found_usage);
}

TEST(ConnectivitySeparatorIntegral, ConnectedCoveringWalkIsAcceptedAsItIs) {
  auto b = Build(TwoIslands());
  ConnectivitySeparator separator(b->reduced, b->mip);
  const std::vector<double> point = WalkSolution(*b, kTwoIslandsWalk);
  std::vector<double> solution;
  std::vector<LpRow> cuts;
  EXPECT_TRUE(separator.SeparateIntegral(point, &solution, &cuts));
  EXPECT_TRUE(cuts.empty());
  EXPECT_EQ(solution, point);
}

TEST(ConnectivitySeparatorIntegral,
     ExtraDisconnectedCycleIsDroppedAndCostsLess) {
  // The walk through islands 1 and 2 covers both targets; the far cycle
  // 4 5 4 sees target 0 again, which the walk already covers.
  auto b = Build(ThreeIslands());
  ConnectivitySeparator separator(b->reduced, b->mip);
  std::vector<int32_t> arcs = kTwoIslandsWalk;
  arcs.push_back(8);
  arcs.push_back(9);
  const std::vector<double> point = WalkSolution(*b, arcs);
  ASSERT_EQ(ModelViolation(b->mip, point), "");
  std::vector<double> solution;
  std::vector<LpRow> cuts;
  EXPECT_TRUE(separator.SeparateIntegral(point, &solution, &cuts));
  EXPECT_TRUE(cuts.empty());
  const std::vector<double> walk = WalkSolution(*b, kTwoIslandsWalk);
  EXPECT_EQ(solution, walk);
  EXPECT_EQ(ModelViolation(b->mip, solution), "");
  EXPECT_NEAR(b->mip.problem.lp.Objective(point) -
                  b->mip.problem.lp.Objective(solution),
              2.0, 1e-12);
}

TEST(ConnectivitySeparatorIntegral,
     WalkWithoutTheDepotIslandsTargetIsRejected) {
  // ThreeIslands: cycles 0 1 0 (sees target 0) and 2 3 2 (sees target 1)
  // plus 4 5 4: target 1 is seen only outside the depot's component.
  auto b = Build(ThreeIslands());
  ConnectivitySeparator separator(b->reduced, b->mip);
  const std::vector<double> point = WalkSolution(*b, {0, 1, 4, 5, 8, 9});
  std::vector<double> solution;
  std::vector<LpRow> cuts;
  EXPECT_FALSE(separator.SeparateIntegral(point, &solution, &cuts));
  ASSERT_FALSE(cuts.empty());
  ExpectCutsSeparateAndAreValid(
      cuts, point,
      {CbcOptimum(*b), WalkSolution(*b, kTwoIslandsWalk),
       WalkSolution(*b, {0, 2, 4, 6, 8, 9, 7, 5, 3, 1})});
}

// Header: "At least one cut is violated" for a rejected integral point.
// With usage_cuts off only group-cutset cuts are left; here target 1 is
// seen from two far islands, so per island S the row's part outside S
// (the other island's arc, x = 1) satisfies x(delta+(S)) + x(R \ T(S)) >= 1
// and no per-component cut is violated; the union of the far islands would
// give one. A rejected point without cuts aborts the branch-and-cut.
TEST(ConnectivitySeparatorIntegral, RejectedPointGetsACutWithUsageCutsOff) {
  auto b = Build(TwoFarCoverers());
  const std::vector<double> point = WalkSolution(*b, {0, 1, 4, 5, 8, 9});
  ASSERT_EQ(ModelViolation(b->mip, point), "");
  const std::vector<double> optimum = CbcOptimum(*b);
  for (const bool usage : {true, false}) {
    SCOPED_TRACE(usage ? "usage cuts on" : "usage cuts off");
    ConnectivitySeparatorOptions options;
    options.usage_cuts = usage;
    ConnectivitySeparator separator(b->reduced, b->mip, options);
    std::vector<double> solution;
    std::vector<LpRow> cuts;
    EXPECT_FALSE(separator.SeparateIntegral(point, &solution, &cuts));
    EXPECT_FALSE(cuts.empty()) << "rejected without a cut";
    ExpectCutsSeparateAndAreValid(cuts, point, {optimum});
  }
}

// --- Fractional points
// -----------------------------------------------------------

// TwoIslands with both cycles at 1 and the bridge pair at 0.8: balanced,
// weakly connected support (also above the 0.3 and 0.7 thresholds), y = 1
// on 0->1 and 2->3. The cut around {2, 3} has capacity x(2->1) = 0.8 <
// y(2->3) = 1: with greedy sets off, only a max-flow finds it.
std::vector<double> BridgePoint(const Built& b, double bridge = 0.8) {
  std::vector<double> x = WalkSolution(b, kTwoIslandsCycles);
  x[static_cast<size_t>(XCol(b, 2))] = bridge;
  x[static_cast<size_t>(XCol(b, 3))] = bridge;
  return x;
}

TEST(ConnectivitySeparatorFractional, WeakBridgeIsCutByMaxFlow) {
  auto b = Build(TwoIslands());
  const std::vector<double> point = BridgePoint(*b);
  const std::vector<double> optimum = CbcOptimum(*b);
  struct Variant {
    const char* name;
    bool usage, group;
  };
  for (const Variant v :
       {Variant{"both", true, true}, Variant{"usage only", true, false},
        Variant{"group only", false, true}}) {
    SCOPED_TRACE(v.name);
    ConnectivitySeparatorOptions options;
    options.usage_cuts = v.usage;
    options.group_cutset_cuts = v.group;
    options.greedy_set_size = 0;
    ConnectivitySeparator separator(b->reduced, b->mip, options);
    std::vector<LpRow> cuts;
    separator.SeparateFractional(point, &cuts);
    ASSERT_FALSE(cuts.empty());
    EXPECT_EQ(separator.connectivity_stats().fractional_calls, 1);
    EXPECT_GT(separator.connectivity_stats().max_flow_runs, 0);
    EXPECT_EQ(separator.connectivity_stats().usage_cuts > 0, v.usage);
    EXPECT_EQ(separator.connectivity_stats().group_cuts > 0, v.group);
    ExpectCutsSeparateAndAreValid(cuts, point,
                                  {optimum, WalkSolution(*b, kTwoIslandsWalk)});
    // The most violated cuts around {2, 3}: violation 1 - 0.8.
    double best = 0;
    for (const LpRow& cut : cuts) best = std::max(best, Violation(cut, point));
    EXPECT_NEAR(best, 0.2, 1e-9);
  }
}

TEST(ConnectivitySeparatorFractional, WeakBridgeIsCutWithDefaultOptions) {
  auto b = Build(TwoIslands());
  for (const double bridge : {0.1, 0.5, 0.8, 0.95}) {
    SCOPED_TRACE(bridge);
    const std::vector<double> point = BridgePoint(*b, bridge);
    ConnectivitySeparator separator(b->reduced, b->mip);
    std::vector<LpRow> cuts;
    separator.SeparateFractional(point, &cuts);
    ASSERT_FALSE(cuts.empty());
    ExpectCutsSeparateAndAreValid(
        cuts, point, {CbcOptimum(*b), WalkSolution(*b, kTwoIslandsWalk)});
    double best = 0;
    for (const LpRow& cut : cuts) best = std::max(best, Violation(cut, point));
    EXPECT_NEAR(best, 1.0 - bridge, 1e-9);
  }
}

// Why connectivity_separator.cc turns Boost's asserts off (the sanitize
// preset builds without NDEBUG, and the test above then reaches it):
// push_relabel_max_flow ends with BOOST_ASSERT(algo.is_flow()), and is_flow()
// compares sums of double capacities exactly. Flows of 0.1 and 0.2 into a
// 0.3 arc are a correct maximum flow that fails it by one rounding.
TEST(BoostPushRelabelMaxFlow, IsFlowRejectsACorrectFlowOfDoublesByRounding) {
  using Traits =
      boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
  using Graph = boost::adjacency_list<
      boost::vecS, boost::vecS, boost::directedS, boost::no_property,
      boost::property<
          boost::edge_capacity_t, double,
          boost::property<boost::edge_residual_capacity_t, double,
                          boost::property<boost::edge_reverse_t,
                                          Traits::edge_descriptor>>>>;
  Graph g(3);
  auto capacity = boost::get(boost::edge_capacity, g);
  auto residual = boost::get(boost::edge_residual_capacity, g);
  auto reverse = boost::get(boost::edge_reverse, g);
  auto add = [&](int u, int v, double c) {
    const auto e = boost::add_edge(u, v, g).first;
    const auto r = boost::add_edge(v, u, g).first;
    capacity[e] = c;
    capacity[r] = 0.0;
    reverse[e] = r;
    reverse[r] = e;
  };
  add(0, 1, 0.1);
  add(0, 1, 0.2);
  add(1, 2, 0.3);
  ASSERT_NE(0.1 + 0.2, 0.3);
  // What push_relabel_max_flow does, less its two asserts.
  const auto index = boost::get(boost::vertex_index, g);
  boost::detail::push_relabel<Graph, decltype(capacity), decltype(residual),
                              decltype(reverse), decltype(index), double>
      algo(g, capacity, residual, reverse, 0, 2, index);
  const double flow = algo.maximum_preflow();
  algo.convert_preflow_to_flow();
  EXPECT_NEAR(flow, 0.3, 1e-15);
  // Every residual capacity is within range and the arc into the sink is
  // saturated: a maximum flow up to rounding.
  for (auto [e, end] = boost::edges(g); e != end; ++e) {
    EXPECT_GE(residual[*e], -1e-15);
    EXPECT_LE(residual[*e], capacity[*e] + capacity[reverse[*e]] + 1e-15);
  }
  EXPECT_FALSE(algo.is_flow());
}

TEST(ConnectivitySeparatorFractional, NoGreedySetsAndNoMaxFlowFindNothingHere) {
  // At 0.8 the bridge is above every component threshold (support, 0.3,
  // 0.7): the support is one component, so components alone find no set.
  auto b = Build(TwoIslands());
  ConnectivitySeparatorOptions options;
  options.max_flow_runs_per_round = 0;
  options.greedy_set_size = 0;
  options.row_flow_cuts = false;
  ConnectivitySeparator separator(b->reduced, b->mip, options);
  std::vector<LpRow> cuts;
  separator.SeparateFractional(BridgePoint(*b), &cuts);
  EXPECT_TRUE(cuts.empty());
  EXPECT_EQ(separator.connectivity_stats().max_flow_runs, 0);
}

TEST(ConnectivitySeparatorFractional, DisconnectedSupportIsCutByItsComponents) {
  auto b = Build(TwoIslands());
  std::vector<double> point = WalkSolution(*b, kTwoIslandsCycles);
  for (double& v : point) v *= 0.5;
  ConnectivitySeparatorOptions options;
  options.greedy_set_size = 0;
  options.max_flow_runs_per_round = 0;
  ConnectivitySeparator separator(b->reduced, b->mip, options);
  std::vector<LpRow> cuts;
  separator.SeparateFractional(point, &cuts);
  ASSERT_FALSE(cuts.empty());
  EXPECT_EQ(separator.connectivity_stats().max_flow_runs, 0);
  ExpectCutsSeparateAndAreValid(cuts, point, {CbcOptimum(*b)});
  // Around the component {2, 3} (x(delta+) = 0): the group cut
  // x(2->1) >= 1 is violated by 1, the usage cut x(2->1) >= y(2->3) by 1/2.
  double best = 0;
  for (const LpRow& cut : cuts) best = std::max(best, Violation(cut, point));
  EXPECT_NEAR(best, 1.0, 1e-9);
}

TEST(ConnectivitySeparatorFractional,
     ConvexCombinationOfConnectedWalksIsNotCut) {
  // Every valid cut holds on the convex hull of the connected walks, so no
  // violated one exists.
  auto b = Build(ThreeIslands());
  const std::vector<double> w1 = WalkSolution(*b, kTwoIslandsWalk);
  const std::vector<double> w2 =
      WalkSolution(*b, {0, 2, 4, 6, 8, 9, 7, 5, 3, 1});
  for (const double lambda : {0.1, 0.5, 0.9}) {
    SCOPED_TRACE(lambda);
    std::vector<double> point(w1.size());
    for (size_t j = 0; j < w1.size(); ++j) {
      point[j] = lambda * w1[j] + (1 - lambda) * w2[j];
    }
    ConnectivitySeparator separator(b->reduced, b->mip);
    std::vector<LpRow> cuts;
    separator.SeparateFractional(point, &cuts);
    EXPECT_TRUE(cuts.empty()) << RowText(cuts.front());
  }
}

// --- Back cuts
// ----------------------------------------------------------------

// TwoIslands plus a spare node 4 beside {2, 3} that also reaches home:
//   6: 3->4   7: 4->3   8: 4->1   9: 1->4
// No arc at node 4 sees anything.
CoverageGraph IslandWithASpareNode() {
  CoverageGraph g = TwoIslands();
  g.AddNode(Configuration{});
  g.nodes[4].position = Vec3(6, 1, 0);
  Arc(g, 3, 4);
  Arc(g, 4, 3);
  Arc(g, 4, 1);
  Arc(g, 1, 4);
  return g;
}

// The largest violation among `cuts` at `point`.
double MostViolated(const std::vector<LpRow>& cuts,
                    std::span<const double> point) {
  double best = 0;
  for (const LpRow& cut : cuts) best = std::max(best, Violation(cut, point));
  return best;
}

TEST(ConnectivitySeparatorBackCuts,
     ComponentBackCutStillHoldsWhenTheFarIslandReachesForASpareNode) {
  // The depot's loop 0 1 0 and the covering loop 2 3 2, apart: the cuts
  // around the component {2, 3} are met by the same loops plus the detour
  // 3 4 3 (a repair the next LP can make), the back cut around everything
  // outside {0, 1} is not.
  auto b = Build(IslandWithASpareNode());
  const std::vector<double> apart = WalkSolution(*b, kTwoIslandsCycles);
  const std::vector<double> detour = WalkSolution(*b, {0, 1, 4, 5, 6, 7});
  ASSERT_EQ(ModelViolation(b->mip, detour), "");
  const std::vector<double> optimum = CbcOptimum(*b);
  for (const bool back : {false, true}) {
    SCOPED_TRACE(back ? "back cuts" : "no back cuts");
    ConnectivitySeparatorOptions options;
    options.back_cuts = back;
    options.greedy_set_size = 0;
    options.max_flow_runs_per_round = 0;
    ConnectivitySeparator separator(b->reduced, b->mip, options);
    std::vector<LpRow> cuts;
    separator.SeparateFractional(apart, &cuts);
    ExpectCutsSeparateAndAreValid(cuts, apart, {optimum});
    EXPECT_NEAR(MostViolated(cuts, apart), 1.0, 1e-9);
    EXPECT_NEAR(MostViolated(cuts, detour), back ? 1.0 : 0.0, 1e-9);
  }
}

TEST(ConnectivitySeparatorBackCuts,
     MaxFlowBackCutStillHoldsWhenTheFarIslandReachesForASpareNode) {
  // One support component: the bridge 1 <-> 2 at 0.5 and the loops 0 1 0 and
  // 2 3 2 at 1. The minimum cut from 2 to the depot has {2, 3} on the source
  // side; its back cut is {2, 3, 4} (node 4 is not in the support). With the
  // detour 3 4 3 added, the cut of {2, 3} holds and the back cut is still
  // violated by 1/2.
  auto b = Build(IslandWithASpareNode());
  std::vector<double> bridged = WalkSolution(*b, kTwoIslandsCycles);
  bridged[static_cast<size_t>(XCol(*b, 2))] = 0.5;
  bridged[static_cast<size_t>(XCol(*b, 3))] = 0.5;
  std::vector<double> detour = bridged;
  detour[static_cast<size_t>(XCol(*b, 6))] = 1.0;
  detour[static_cast<size_t>(XCol(*b, 7))] = 1.0;
  const std::vector<double> optimum = CbcOptimum(*b);
  for (const bool back : {false, true}) {
    SCOPED_TRACE(back ? "back cuts" : "no back cuts");
    ConnectivitySeparatorOptions options;
    options.back_cuts = back;
    options.greedy_set_size = 0;
    ConnectivitySeparator separator(b->reduced, b->mip, options);
    std::vector<LpRow> cuts;
    separator.SeparateFractional(bridged, &cuts);
    EXPECT_GT(separator.connectivity_stats().max_flow_runs, 0);
    ExpectCutsSeparateAndAreValid(cuts, bridged, {optimum});
    EXPECT_NEAR(MostViolated(cuts, bridged), 0.5, 1e-9);
    EXPECT_NEAR(MostViolated(cuts, detour), back ? 0.5 : 0.0, 1e-9);
  }
}

TEST(ConnectivitySeparatorFractional, MaxCutsPerRoundIsRespected) {
  auto b = Build(TwoIslands());
  ConnectivitySeparatorOptions options;
  options.max_cuts_per_round = 1;
  ConnectivitySeparator separator(b->reduced, b->mip, options);
  std::vector<LpRow> cuts;
  separator.SeparateFractional(BridgePoint(*b), &cuts);
  EXPECT_GE(cuts.size(), 1u);
  // A set's cuts come together (one usage and one group cut here), the
  // limit stops further sets.
  EXPECT_LE(cuts.size(), 2u);
}

// --- Validity on random instances
// ------------------------------------------------

test::RandomInstanceOptions SmallInstances() {
  test::RandomInstanceOptions o;
  o.min_nodes = 6;
  o.max_nodes = 11;
  o.min_targets = 3;
  o.max_targets = 7;
  o.observe_probability = 0.08;
  return o;
}

constexpr uint64_t kSeeds[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};

TEST(ConnectivitySeparatorRandom, CutsNeverCutOffTheOptimalWalk) {
  int64_t total_cuts = 0, total_max_flow = 0;
  for (const uint64_t seed : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    auto b = Build(test::RandomPostmanInstance(seed, SmallInstances()));
    if (b->presolve.status != PostmanPresolveStatus::kReduced) continue;
    double optimum_cost = 0;
    const std::vector<double> optimum = CbcOptimum(*b, &optimum_cost);
    ASSERT_FALSE(optimum.empty());
    const CbcReferenceResult ip1 = SolvePostmanIpWithCbc(b->graph);
    ASSERT_EQ(ip1.status, CbcReferenceStatus::kOptimal) << ip1.message;
    const std::vector<double> relaxed =
        SolutionOfArcUse(b->mip, ReducedUse(*b, ArcUse(b->graph, ip1)));
    ASSERT_EQ(ModelViolation(b->mip, relaxed), "");

    for (int variant = 0; variant < 3; ++variant) {
      ConnectivitySeparatorOptions options;
      options.usage_cuts = variant != 2;
      options.group_cutset_cuts = variant != 1;
      SCOPED_TRACE("variant " + std::to_string(variant));
      ConnectivitySeparator separator(b->reduced, b->mip, options);

      // The optimum is accepted as it is.
      std::vector<double> solution;
      std::vector<LpRow> cuts;
      EXPECT_TRUE(separator.SeparateIntegral(optimum, &solution, &cuts));
      EXPECT_NEAR(b->mip.problem.lp.Objective(solution), optimum_cost, 1e-6);

      // The IP (1) optimum: accepted as a walk no cheaper than the optimum,
      // or rejected with valid cuts.
      solution.clear();
      cuts.clear();
      if (separator.SeparateIntegral(relaxed, &solution, &cuts)) {
        EXPECT_EQ(ModelViolation(b->mip, solution), "");
        EXPECT_GE(b->mip.problem.lp.Objective(solution), optimum_cost - 1e-6);
      } else {
        if (variant != 2) {
          EXPECT_FALSE(cuts.empty());
        }
        ExpectCutsSeparateAndAreValid(cuts, relaxed, {optimum});
        total_cuts += static_cast<int64_t>(cuts.size());
      }

      // Random fractional points around the two: convex combinations,
      // scaled down, with noise (x >= 0, 0 <= y <= 1).
      PortableRandom rng(seed * 100 + static_cast<uint64_t>(variant));
      const int32_t m = b->mip.num_arcs;
      for (int trial = 0; trial < 25; ++trial) {
        const double lambda = rng.Uniform();
        const double scale = 0.3 + 0.7 * rng.Uniform();
        std::vector<double> point(optimum.size());
        for (size_t j = 0; j < point.size(); ++j) {
          double v = scale * (lambda * optimum[j] + (1 - lambda) * relaxed[j]);
          if (rng.Bernoulli(0.3)) v += 0.5 * rng.Uniform();
          if (rng.Bernoulli(0.1)) v = 0.0;
          point[j] = static_cast<int32_t>(j) < m ? v : std::min(v, 1.0);
        }
        cuts.clear();
        separator.SeparateFractional(point, &cuts);
        ExpectCutsSeparateAndAreValid(cuts, point, {optimum});
        total_cuts += static_cast<int64_t>(cuts.size());
        if (::testing::Test::HasFailure()) return;
      }
      total_max_flow += separator.connectivity_stats().max_flow_runs;
    }
  }
  // Not vacuous: cuts were found, some by max-flow.
  EXPECT_GT(total_cuts, 50);
  EXPECT_GT(total_max_flow, 0);
}

// The largest violation of the row flows' relaxations over every set S of
// the depot's support component without the depot, by enumeration:
// 1 - x(delta+(S)) - x(arcs of R with support whose tail (or head) is not in
// S), over the rows R with a support arc whose tail is in the component.
double BruteForceRowFlowViolation(const Built& b, std::span<const double> x,
                                  double support_tolerance) {
  const CoverageGraph& g = b.reduced;
  const int32_t n = g.num_nodes();
  // The depot's weak component of the support.
  std::vector<int32_t> comp(static_cast<size_t>(n));
  for (int32_t i = 0; i < n; ++i) comp[static_cast<size_t>(i)] = i;
  auto root = [&](int32_t i) {
    while (comp[static_cast<size_t>(i)] != i) i = comp[static_cast<size_t>(i)];
    return i;
  };
  for (int32_t a = 0; a < g.num_arcs(); ++a) {
    if (x[a] <= support_tolerance) continue;
    const GraphArc& arc = g.arcs[static_cast<size_t>(a)];
    comp[static_cast<size_t>(root(arc.tail))] = root(arc.head);
  }
  std::vector<int32_t> members;
  for (int32_t i = 0; i < n; ++i) {
    if (i != g.depot && root(i) == root(g.depot)) members.push_back(i);
  }
  EXPECT_LE(members.size(), 16u);
  double best = 0.0;
  std::vector<uint8_t> in(static_cast<size_t>(n));
  for (uint32_t mask = 1; mask < (1u << members.size()); ++mask) {
    std::fill(in.begin(), in.end(), 0);
    for (size_t k = 0; k < members.size(); ++k) {
      if (mask & (1u << k)) in[static_cast<size_t>(members[k])] = 1;
    }
    double out = 0.0;
    for (int32_t a = 0; a < g.num_arcs(); ++a) {
      const GraphArc& arc = g.arcs[static_cast<size_t>(a)];
      if (x[a] > support_tolerance && in[static_cast<size_t>(arc.tail)] &&
          !in[static_cast<size_t>(arc.head)]) {
        out += x[a];
      }
    }
    for (const std::vector<int32_t>& row : b.mip.coverage_rows) {
      bool in_component = false;
      double tails_out = 0.0, heads_out = 0.0;
      for (const int32_t a : row) {
        if (x[a] <= support_tolerance) continue;
        const GraphArc& arc = g.arcs[static_cast<size_t>(a)];
        in_component |= arc.tail == g.depot || root(arc.tail) == root(g.depot);
        if (!in[static_cast<size_t>(arc.tail)]) tails_out += x[a];
        if (!in[static_cast<size_t>(arc.head)]) heads_out += x[a];
      }
      if (!in_component) continue;
      best = std::max(best, 1.0 - out - std::min(tails_out, heads_out));
    }
  }
  return best;
}

// Random fractional points of the small instances (x >= 0, 0 <= y <= 1,
// coverage rows satisfied): scaled IP (1) optima with noise and zeros.
std::vector<std::vector<double>> NoisyPoints(const Built& b, uint64_t seed,
                                             int count) {
  const CbcReferenceResult ip1 = SolvePostmanIpWithCbc(b.graph);
  EXPECT_EQ(ip1.status, CbcReferenceStatus::kOptimal) << ip1.message;
  const std::vector<double> relaxed =
      SolutionOfArcUse(b.mip, ReducedUse(b, ArcUse(b.graph, ip1)));
  PortableRandom rng(seed);
  std::vector<std::vector<double>> points;
  for (int trial = 0; trial < count; ++trial) {
    const double scale = 0.2 + 0.6 * rng.Uniform();
    std::vector<double> point(relaxed.size());
    for (size_t j = 0; j < point.size(); ++j) {
      double v = scale * relaxed[j];
      if (rng.Bernoulli(0.4)) v += 0.4 * rng.Uniform();
      if (rng.Bernoulli(0.1)) v = 0.0;
      point[j] =
          static_cast<int32_t>(j) < b.mip.num_arcs ? v : std::min(v, 1.0);
    }
    // Coverage rows hold, as at every LP point the separator is given
    // (otherwise the empty set is the "violated" one).
    for (const std::vector<int32_t>& row : b.mip.coverage_rows) {
      double sum = 0.0;
      for (const int32_t a : row) sum += point[static_cast<size_t>(a)];
      if (sum < 1.0) {
        point[static_cast<size_t>(row[static_cast<size_t>(
            rng.Int(0, static_cast<int64_t>(row.size()) - 1))])] += 1.0 - sum;
      }
    }
    points.push_back(std::move(point));
  }
  return points;
}

TEST(ConnectivitySeparatorRandom,
     RowFlowsFindTheMostViolatedSetOfTheirRelaxation) {
  // Separation exactness of the row flows against enumeration of every S:
  // the best group-cutset cut returned is violated at least as much as the
  // best relaxation value (the cut of the same S counts arcs touching S,
  // a superset of those with their tail or head in S).
  int checked = 0, found_only_by_rows = 0;
  for (const uint64_t seed : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    auto b = Build(test::RandomPostmanInstance(seed, SmallInstances()));
    if (b->presolve.status != PostmanPresolveStatus::kReduced) continue;
    double optimum_cost = 0;
    const std::vector<double> optimum = CbcOptimum(*b, &optimum_cost);
    for (const std::vector<double>& point : NoisyPoints(*b, seed, 20)) {
      ConnectivitySeparatorOptions options;
      options.usage_cuts = false;
      options.greedy_set_size = 0;
      options.max_flow_runs_per_round = 0;
      options.row_flow_cuts = true;
      ConnectivitySeparator with_rows(b->reduced, b->mip, options);
      options.row_flow_cuts = false;
      ConnectivitySeparator without_rows(b->reduced, b->mip, options);
      std::vector<LpRow> cuts, cuts_without;
      with_rows.SeparateFractional(point, &cuts);
      without_rows.SeparateFractional(point, &cuts_without);
      ExpectCutsSeparateAndAreValid(cuts, point, {optimum});
      const double expected =
          BruteForceRowFlowViolation(*b, point, options.support_tolerance);
      if (expected <= options.violation_tolerance) continue;
      ++checked;
      double best = 0.0, best_without = 0.0;
      for (const LpRow& cut : cuts)
        best = std::max(best, Violation(cut, point));
      for (const LpRow& cut : cuts_without) {
        best_without = std::max(best_without, Violation(cut, point));
      }
      EXPECT_GE(best, expected - 1e-9);
      if (best_without < expected - 1e-6) ++found_only_by_rows;
      if (::testing::Test::HasFailure()) return;
    }
  }
  // Not vacuous: violated points were checked, and on some of them the
  // components alone miss the most violated set.
  EXPECT_GT(checked, 20);
  EXPECT_GT(found_only_by_rows, 0);
}

TEST(ConnectivitySeparatorRandom, RowFlowCutsDoNotDependOnTheThreadCount) {
  int64_t total = 0;
  for (const uint64_t seed : kSeeds) {
    auto b = Build(test::RandomPostmanInstance(seed, SmallInstances()));
    if (b->presolve.status != PostmanPresolveStatus::kReduced) continue;
    for (const std::vector<double>& point : NoisyPoints(*b, seed + 50, 5)) {
      std::vector<std::string> texts[2];
      for (int t = 0; t < 2; ++t) {
        ConnectivitySeparatorOptions options;
        options.row_flow_cuts = true;
        options.threads = t == 0 ? 1 : 3;
        ConnectivitySeparator separator(b->reduced, b->mip, options);
        std::vector<LpRow> cuts;
        separator.SeparateFractional(point, &cuts);
        for (const LpRow& cut : cuts) texts[t].push_back(RowText(cut));
      }
      EXPECT_EQ(texts[0], texts[1]) << "seed " << seed;
      total += static_cast<int64_t>(texts[0].size());
    }
  }
  EXPECT_GT(total, 0);
}

TEST(ConnectivitySeparatorRandom, ConvexCombinationsOfConnectedWalksGetNoCuts) {
  for (const uint64_t seed : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    auto b = Build(test::RandomPostmanInstance(seed, SmallInstances()));
    const CbcReferenceResult cbc = SolveConnectedPostmanWithCbc(b->graph);
    ASSERT_EQ(cbc.status, CbcReferenceStatus::kOptimal);
    std::vector<int32_t> use = ArcUse(b->graph, cbc);
    // A second connected walk: the optimum plus a detour u -> v -> u over
    // an edge at a node u of the walk (arcs 2e and 2e + 1 of the generator
    // are the two directions of edge e).
    std::vector<int32_t> detour = use;
    for (int32_t e = 0; 2 * e + 1 < b->graph.num_arcs(); ++e) {
      const int32_t u = b->graph.arcs[static_cast<size_t>(2 * e)].tail;
      bool on_walk = false;
      for (int32_t a = 0; a < b->graph.num_arcs(); ++a) {
        on_walk |= use[static_cast<size_t>(a)] > 0 &&
                   b->graph.arcs[static_cast<size_t>(a)].tail == u;
      }
      if (on_walk && use[static_cast<size_t>(2 * e)] == 0) {
        ++detour[static_cast<size_t>(2 * e)];
        ++detour[static_cast<size_t>(2 * e + 1)];
        break;
      }
    }
    const std::vector<double> w1 =
        SolutionOfArcUse(b->mip, ReducedUse(*b, use));
    const std::vector<double> w2 =
        SolutionOfArcUse(b->mip, ReducedUse(*b, detour));
    ConnectivitySeparator separator(b->reduced, b->mip);
    for (const double lambda : {0.2, 0.5, 0.8}) {
      std::vector<double> point(w1.size());
      for (size_t j = 0; j < w1.size(); ++j) {
        point[j] = lambda * w1[j] + (1 - lambda) * w2[j];
      }
      std::vector<LpRow> cuts;
      separator.SeparateFractional(point, &cuts);
      EXPECT_TRUE(cuts.empty()) << RowText(cuts.front());
      std::vector<double> solution;
      EXPECT_TRUE(separator.SeparateIntegral(w2, &solution, &cuts));
    }
  }
}

// --- In the branch-and-cut
// ---------------------------------------------------------

class SeparatorCallbacks : public BranchAndCutCallbacks {
 public:
  explicit SeparatorCallbacks(ConnectivitySeparator* separator)
      : separator_(separator) {}
  bool CheckIntegral(std::span<const double> x, std::vector<double>* solution,
                     std::vector<LpRow>* cuts) override {
    return separator_->SeparateIntegral(x, solution, cuts);
  }
  void SeparateFractional(std::span<const double> x,
                          std::vector<LpRow>* cuts) override {
    separator_->SeparateFractional(x, cuts);
  }

 private:
  ConnectivitySeparator* separator_;
};

class SeparatorInBranchAndCutTest
    : public ::testing::TestWithParam<LpBackendKind> {};

TEST_P(SeparatorInBranchAndCutTest, ExactOptimumEqualsCbcConnectedOptimum) {
  const bool ipopt = GetParam() == LpBackendKind::kIpopt;
  int64_t connectivity_cuts = 0;
  for (const uint64_t seed : kSeeds) {
    if (ipopt && seed > 3) break;  // Ipopt LPs are slower: three seeds
    SCOPED_TRACE("seed " + std::to_string(seed));
    auto b = Build(test::RandomPostmanInstance(seed, SmallInstances()));
    const CbcReferenceResult cbc = SolveConnectedPostmanWithCbc(b->graph);
    ASSERT_EQ(cbc.status, CbcReferenceStatus::kOptimal);
    ConnectivitySeparator separator(b->reduced, b->mip);
    SeparatorCallbacks callbacks(&separator);
    std::unique_ptr<LpBackend> backend = MakeLpBackend(GetParam());
    BranchAndCutOptions options;
    options.time_limit_seconds = 30;
    BranchAndCut bc(b->mip.problem, backend.get(), &callbacks, options);
    const BranchAndCutResult r = bc.Solve();
    ASSERT_TRUE(r.optimal()) << r.FullReport();
    EXPECT_NEAR(r.objective, cbc.objective, 1e-6 * std::max(1.0, cbc.objective))
        << r.BriefReport();
    EXPECT_EQ(ModelViolation(b->mip, r.solution), "");
    std::vector<double> again;
    std::vector<LpRow> cuts;
    EXPECT_TRUE(separator.SeparateIntegral(r.solution, &again, &cuts));
    connectivity_cuts += r.cuts_added;
  }
  // Not vacuous: connectivity mattered on some instances.
  EXPECT_GT(connectivity_cuts, 0);
}

TEST_P(SeparatorInBranchAndCutTest, PostmanCatalogueExactOptimaAreReached) {
  for (test::CatalogueInstance& c : test::PostmanCatalogue()) {
    SCOPED_TRACE(c.name);
    auto b = Build(std::move(c.graph));
    ConnectivitySeparator separator(b->reduced, b->mip);
    SeparatorCallbacks callbacks(&separator);
    std::unique_ptr<LpBackend> backend = MakeLpBackend(GetParam());
    BranchAndCutOptions options;
    options.time_limit_seconds = 30;
    BranchAndCut bc(b->mip.problem, backend.get(), &callbacks, options);
    const BranchAndCutResult r = bc.Solve();
    ASSERT_TRUE(r.optimal()) << r.FullReport();
    EXPECT_NEAR(r.objective, c.exact_optimum,
                1e-6 * std::max(1.0, c.exact_optimum))
        << r.BriefReport();
    EXPECT_EQ(ModelViolation(b->mip, r.solution), "");
  }
}

INSTANTIATE_TEST_SUITE_P(
    Backends, SeparatorInBranchAndCutTest,
    ::testing::Values(LpBackendKind::kClp, LpBackendKind::kIpopt),
    [](const ::testing::TestParamInfo<LpBackendKind>& info) {
      return std::string(LpBackendKindName(info.param));
    });

// --- Options
// -----------------------------------------------------------------------

TEST(ConnectivitySeparatorOptions, DefaultsAreValid) {
  EXPECT_TRUE(ConnectivitySeparatorOptions{}.IsValid(nullptr));
  ConnectivitySeparatorOptions o;
  o.usage_cuts = false;  // group cuts alone are allowed
  EXPECT_TRUE(o.IsValid(nullptr));
  o = {};
  o.group_cutset_cuts = false;
  o.max_group_cuts_per_set = 0;
  o.max_flow_runs_per_round = 0;
  o.greedy_set_size = 0;
  EXPECT_TRUE(o.IsValid(nullptr));
}

TEST(ConnectivitySeparatorOptions, EachInvalidFieldIsRejectedByName) {
  struct Case {
    const char* field;
    ConnectivitySeparatorOptions options;
  };
  std::vector<Case> cases;
  auto add = [&](const char* field, auto set) {
    ConnectivitySeparatorOptions o;
    set(o);
    cases.push_back({field, o});
  };
  add("usage_cuts", [](auto& o) {
    o.usage_cuts = false;
    o.group_cutset_cuts = false;
  });
  add("max_group_cuts_per_set", [](auto& o) { o.max_group_cuts_per_set = -1; });
  add("max_group_cuts_per_set", [](auto& o) {
    o.usage_cuts = false;
    o.max_group_cuts_per_set = 0;
  });
  add("max_cuts_per_round", [](auto& o) { o.max_cuts_per_round = 0; });
  add("support_tolerance", [](auto& o) { o.support_tolerance = 0; });
  add("support_tolerance", [](auto& o) { o.support_tolerance = 0.5; });
  add("support_tolerance", [](auto& o) { o.support_tolerance = std::nan(""); });
  add("violation_tolerance", [](auto& o) { o.violation_tolerance = 0; });
  add("violation_tolerance", [](auto& o) { o.violation_tolerance = 0.2; });
  add("greedy_set_size", [](auto& o) { o.greedy_set_size = -1; });
  add("max_row_flow_cuts_per_round",
      [](auto& o) { o.max_row_flow_cuts_per_round = -1; });
  add("threads", [](auto& o) { o.threads = -1; });
  add("max_flow_runs_per_round",
      [](auto& o) { o.max_flow_runs_per_round = -1; });
  auto b = Build(TwoIslands());
  for (const Case& c : cases) {
    SCOPED_TRACE(c.field);
    std::string error;
    EXPECT_FALSE(c.options.IsValid(&error));
    EXPECT_TRUE(test::Contains(error, c.field)) << error;
    EXPECT_FALSE(c.options.IsValid(nullptr));
    const std::string thrown = test::ErrorOf(
        [&] { ConnectivitySeparator s(b->reduced, b->mip, c.options); });
    EXPECT_TRUE(test::Contains(thrown, c.field)) << thrown;
  }
}

}  // namespace
}  // namespace coverwalk
