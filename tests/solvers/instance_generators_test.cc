#include "solvers/instance_generators.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "core/errors.h"
#include "solvers/cbc_reference.h"
#include "solvers/coverage_instance.h"
#include "solvers/postman_solver.h"
#include "tests/test_support.h"

namespace coverwalk {
namespace {

using test::Contains;
using test::ErrorOf;

// The instance file text: every field the format holds, costs and
// coordinates bit-exact (17 digits).
std::string Text(const CoverageGraph& graph) {
  std::ostringstream out;
  WriteCoverageInstance(graph, out);
  return out.str();
}

uint64_t Fnv1a(const std::string& text) {
  uint64_t h = 14695981039346656037ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

// Every node reachable from node 0 along arcs, and node 0 from every node.
bool StronglyConnected(const CoverageGraph& g) {
  for (const bool forward : {true, false}) {
    std::vector<std::vector<int32_t>> next(static_cast<size_t>(g.num_nodes()));
    for (const GraphArc& a : g.arcs) {
      if (forward) {
        next[static_cast<size_t>(a.tail)].push_back(a.head);
      } else {
        next[static_cast<size_t>(a.head)].push_back(a.tail);
      }
    }
    std::vector<uint8_t> seen(static_cast<size_t>(g.num_nodes()), 0);
    std::vector<int32_t> stack = {0};
    seen[0] = 1;
    int32_t count = 1;
    while (!stack.empty()) {
      const int32_t u = stack.back();
      stack.pop_back();
      for (const int32_t v : next[static_cast<size_t>(u)]) {
        if (seen[static_cast<size_t>(v)] == 0) {
          seen[static_cast<size_t>(v)] = 1;
          ++count;
          stack.push_back(v);
        }
      }
    }
    if (count != g.num_nodes()) return false;
  }
  return true;
}

// rows[t] = the arcs that observe target t, ascending.
std::vector<std::vector<int32_t>> Rows(const CoverageGraph& g) {
  std::vector<std::vector<int32_t>> rows(static_cast<size_t>(g.num_targets));
  for (int32_t a = 0; a < g.num_arcs(); ++a) {
    for (const int32_t t : g.Observations(a)) {
      rows[static_cast<size_t>(t)].push_back(a);
    }
  }
  return rows;
}

double SegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 u = b - a;
  const double t = u.squaredNorm() > 0
                       ? std::clamp((p - a).dot(u) / u.squaredNorm(), 0.0, 1.0)
                       : 0.0;
  return (p - (a + t * u)).norm();
}

// A smaller geometric instance for the property tests (a few ms each).
GeometricInstanceOptions Small() {
  GeometricInstanceOptions o;
  o.num_nodes = 200;
  o.neighbours = 8;
  o.num_targets = 400;
  o.size_x = o.size_y = 60.0;
  o.size_z = 10.0;
  o.sensing_radius = 3.0;
  return o;
}

// --- geometric ---------------------------------------------------------------

TEST(GeometricInstance, SameSeedGivesTheIdenticalInstance) {
  const GeometricInstance a = RandomGeometricCoverageInstance(1);
  const GeometricInstance b = RandomGeometricCoverageInstance(1);
  EXPECT_EQ(Text(a.graph), Text(b.graph));
  EXPECT_EQ(a.target_points, b.target_points);
  ASSERT_NE(a.graph.FindMetadata("seed"), nullptr);
  EXPECT_EQ(*a.graph.FindMetadata("seed"), "1");
}

TEST(GeometricInstance, DifferentSeedsGiveDifferentInstances) {
  std::set<std::string> texts;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    texts.insert(Text(RandomGeometricCoverageInstance(seed, Small()).graph));
  }
  EXPECT_EQ(texts.size(), 5u);
}

// Golden values (recorded with GCC 12 on x86-64): the same bytes must come
// out on every IEEE-754 platform and compiler. A change of the generator
// that changes its output must update them, and say so in its commit.
TEST(GeometricInstance, SeedSevenGivesTheRecordedInstanceBytes) {
  GeometricInstanceOptions o = Small();
  o.num_nodes = 60;
  o.num_targets = 50;
  const std::string text = Text(RandomGeometricCoverageInstance(7, o).graph);
  EXPECT_EQ(Fnv1a(text), 8474421891687405150u) << text.substr(0, 400);
}

TEST(GeometricInstance, DefaultsGiveTheSizeOfThePaperScaleBridgeRoadmap) {
  for (const uint64_t seed : {1u, 2u}) {
    SCOPED_TRACE(seed);
    const CoverageGraph g = RandomGeometricCoverageInstance(seed).graph;
    EXPECT_EQ(g.num_nodes(), 1000);
    EXPECT_EQ(g.num_targets, 3000);
    EXPECT_GE(g.num_arcs(), 36000);
    EXPECT_LE(g.num_arcs(), 44000);
    const double mean_row =
        static_cast<double>(g.observation_ids.size()) / g.num_targets;
    EXPECT_GE(mean_row, 15.0);
    EXPECT_LE(mean_row, 40.0);
    EXPECT_EQ(g.depot, 0);
    EXPECT_EQ(g.CountObservedTargets(), g.num_targets);
    EXPECT_TRUE(StronglyConnected(g));
  }
}

TEST(GeometricInstance, EdgesAreBothArcsCostingTheEuclideanLength) {
  const CoverageGraph g = RandomGeometricCoverageInstance(3, Small()).graph;
  ASSERT_EQ(g.num_arcs() % 2, 0);
  for (int32_t e = 0; 2 * e < g.num_arcs(); ++e) {
    const GraphArc& ab = g.arcs[static_cast<size_t>(2 * e)];
    const GraphArc& ba = g.arcs[static_cast<size_t>(2 * e + 1)];
    EXPECT_EQ(ab.tail, ba.head);
    EXPECT_EQ(ab.head, ba.tail);
    EXPECT_NE(ab.tail, ab.head);
    EXPECT_EQ(ab.cost, ba.cost);
    const double length = (g.nodes[static_cast<size_t>(ab.head)].position -
                           g.nodes[static_cast<size_t>(ab.tail)].position)
                              .norm();
    EXPECT_NEAR(ab.cost, length, 1e-12 * length);
  }
}

TEST(GeometricInstance, EveryNodeHasAtLeastItsNeighbourCountOfEdges) {
  const GeometricInstanceOptions o = Small();
  const CoverageGraph g = RandomGeometricCoverageInstance(4, o).graph;
  std::vector<int32_t> degree(static_cast<size_t>(g.num_nodes()), 0);
  for (const GraphArc& a : g.arcs) ++degree[static_cast<size_t>(a.tail)];
  for (int32_t i = 0; i < g.num_nodes(); ++i) {
    EXPECT_GE(degree[static_cast<size_t>(i)], o.neighbours) << "node " << i;
  }
}

TEST(GeometricInstance, IsStronglyConnectedEvenWhenTheNeighbourGraphIsNot) {
  // One neighbour each: a nearest-neighbour forest, almost never one tree.
  GeometricInstanceOptions o = Small();
  o.neighbours = 1;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE(seed);
    const CoverageGraph g = RandomGeometricCoverageInstance(seed, o).graph;
    EXPECT_TRUE(StronglyConnected(g));
    // A forest plus the joining edges: a spanning tree has n - 1 edges.
    EXPECT_GE(g.num_arcs(), 2 * (g.num_nodes() - 1));
  }
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    EXPECT_TRUE(StronglyConnected(
        RandomGeometricCoverageInstance(seed, Small()).graph));
  }
}

TEST(GeometricInstance, ArcsObserveOnlyTargetsWithinTheRadiusSaveOneFallback) {
  const GeometricInstanceOptions o = Small();
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    const GeometricInstance inst = RandomGeometricCoverageInstance(seed, o);
    const CoverageGraph& g = inst.graph;
    ASSERT_EQ(inst.target_points.size(), static_cast<size_t>(g.num_targets));
    const std::vector<std::vector<int32_t>> rows = Rows(g);
    for (int32_t t = 0; t < g.num_targets; ++t) {
      const Vec3& p = inst.target_points[static_cast<size_t>(t)];
      const std::vector<int32_t>& row = rows[static_cast<size_t>(t)];
      ASSERT_FALSE(row.empty()) << "target " << t;
      const auto distance = [&](int32_t a) {
        const GraphArc& arc = g.arcs[static_cast<size_t>(a)];
        return SegmentDistance(p,
                               g.nodes[static_cast<size_t>(arc.tail)].position,
                               g.nodes[static_cast<size_t>(arc.head)].position);
      };
      double nearest = std::numeric_limits<double>::infinity();
      for (int32_t a = 0; a < g.num_arcs(); ++a)
        nearest = std::min(nearest, distance(a));
      if (nearest > o.sensing_radius) {
        // Nothing in range: exactly one arc, of the nearest edge.
        ASSERT_EQ(row.size(), 1u) << "target " << t;
        EXPECT_NEAR(distance(row[0]), nearest, 1e-9) << "target " << t;
      } else {
        for (const int32_t a : row) {
          EXPECT_LE(distance(a), o.sensing_radius * (1 + 1e-12))
              << "target " << t << " arc " << a;
        }
      }
    }
  }
}

TEST(GeometricInstance, AboutTheObserveProbabilityOfArcsInRangeObserve) {
  GeometricInstanceOptions o = Small();
  o.observe_probability = 0.3;
  const GeometricInstance inst = RandomGeometricCoverageInstance(5, o);
  const CoverageGraph& g = inst.graph;
  const std::vector<std::vector<int32_t>> rows = Rows(g);
  int64_t in_range = 0;
  int64_t observing = 0;
  std::set<std::vector<int32_t>> distinct;
  for (int32_t t = 0; t < g.num_targets; ++t) {
    const Vec3& p = inst.target_points[static_cast<size_t>(t)];
    int64_t here = 0;
    for (int32_t a = 0; a < g.num_arcs(); ++a) {
      const GraphArc& arc = g.arcs[static_cast<size_t>(a)];
      if (SegmentDistance(p, g.nodes[static_cast<size_t>(arc.tail)].position,
                          g.nodes[static_cast<size_t>(arc.head)].position) <=
          o.sensing_radius) {
        ++here;
      }
    }
    // Targets with at least 10 arcs in range: the fallback arc is rare.
    if (here >= 10) {
      in_range += here;
      observing += static_cast<int64_t>(rows[static_cast<size_t>(t)].size());
    }
    distinct.insert(rows[static_cast<size_t>(t)]);
  }
  ASSERT_GT(in_range, 2000);
  const double fraction = static_cast<double>(observing) / in_range;
  // Binomial: sd = sqrt(0.3 * 0.7 / n) < 0.011 for n > 2000 (rows are
  // correlated through shared arcs, hence the wide band).
  EXPECT_NEAR(fraction, 0.3, 0.05);
  // Random subsets make the rows differ.
  EXPECT_GE(distinct.size(), static_cast<size_t>(0.9 * g.num_targets));
}

TEST(GeometricInstance, RoundTripsThroughTheInstanceFormat) {
  const CoverageGraph g = RandomGeometricCoverageInstance(6, Small()).graph;
  std::istringstream in(Text(g));
  const CoverageGraph back = ParseCoverageInstance(in, "generated");
  EXPECT_EQ(Text(back), Text(g));
  ASSERT_EQ(back.num_arcs(), g.num_arcs());
  for (int32_t a = 0; a < g.num_arcs(); ++a) {
    EXPECT_EQ(back.arcs[static_cast<size_t>(a)].cost,
              g.arcs[static_cast<size_t>(a)].cost);
  }
  EXPECT_EQ(back.observation_ids, g.observation_ids);
}

TEST(GeometricInstance, InvalidOptionsAreAnErrorNamingTheField) {
  GeometricInstanceOptions o;
  o.neighbours = 1000;  // = num_nodes
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_TRUE(Contains(error, "neighbours = 1000")) << error;
  EXPECT_TRUE(Contains(ErrorOf([&] { RandomGeometricCoverageInstance(1, o); }),
                       "GeometricInstanceOptions: neighbours"));
  o = {};
  o.sensing_radius = -1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_TRUE(Contains(error, "sensing_radius = -1")) << error;
  o = {};
  o.observe_probability = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_TRUE(Contains(error, "observe_probability = 0")) << error;
  o = {};
  o.size_z = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_TRUE(Contains(error, "size_z = nan")) << error;
  EXPECT_TRUE(GeometricInstanceOptions{}.IsValid(&error));
}

// --- rural postman -----------------------------------------------------------

TEST(RppInstance, SameSeedGivesTheIdenticalInstance) {
  const RppInstance a = RandomUndirectedRppInstance(3);
  const RppInstance b = RandomUndirectedRppInstance(3);
  EXPECT_EQ(Text(a.graph), Text(b.graph));
  EXPECT_EQ(a.edge_ends, b.edge_ends);
  EXPECT_EQ(a.required_edges, b.required_edges);
}

TEST(RppInstance, DifferentSeedsGiveDifferentInstances) {
  std::set<std::string> texts;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    texts.insert(Text(RandomUndirectedRppInstance(seed).graph));
  }
  EXPECT_EQ(texts.size(), 10u);
}

TEST(RppInstance, SeedSevenGivesTheRecordedInstanceBytes) {
  RppInstanceOptions o;
  o.min_nodes = o.max_nodes = 20;
  EXPECT_EQ(Fnv1a(Text(RandomUndirectedRppInstance(7, o).graph)),
            5025296925727055333u);
  o.costs = RppCostKind::kEuclidean;
  EXPECT_EQ(Fnv1a(Text(RandomUndirectedRppInstance(7, o).graph)),
            13232047148332332281u);
}

TEST(RppInstance, SizesAndRequiredFractionAreInTheirRanges) {
  const RppInstanceOptions o;
  std::set<int32_t> node_counts;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE(seed);
    const RppInstance inst = RandomUndirectedRppInstance(seed);
    const CoverageGraph& g = inst.graph;
    EXPECT_GE(g.num_nodes(), o.min_nodes);
    EXPECT_LE(g.num_nodes(), o.max_nodes);
    node_counts.insert(g.num_nodes());
    const auto edges = static_cast<double>(inst.edge_ends.size());
    EXPECT_EQ(g.num_arcs(), 2 * static_cast<int32_t>(inst.edge_ends.size()));
    // A connected graph: at least a spanning tree.
    EXPECT_GE(edges, g.num_nodes() - 1);
    const double required = static_cast<double>(inst.required_edges.size());
    EXPECT_GE(required, o.min_required_fraction * edges - 0.5);
    EXPECT_LE(required, o.max_required_fraction * edges + 0.5);
    EXPECT_EQ(g.num_targets, static_cast<int32_t>(inst.required_edges.size()));
    EXPECT_TRUE(StronglyConnected(g));
  }
  EXPECT_GE(node_counts.size(), 15u) << "node counts are drawn";
}

TEST(RppInstance, EachRequiredEdgesTwoArcsAreExactlyItsTargetRow) {
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(seed);
    const RppInstance inst = RandomUndirectedRppInstance(seed);
    const CoverageGraph& g = inst.graph;
    ASSERT_TRUE(
        std::is_sorted(inst.required_edges.begin(), inst.required_edges.end()));
    const std::vector<std::vector<int32_t>> rows = Rows(g);
    for (int32_t t = 0; t < g.num_targets; ++t) {
      const int32_t e = inst.required_edges[static_cast<size_t>(t)];
      EXPECT_EQ(rows[static_cast<size_t>(t)],
                (std::vector<int32_t>{2 * e, 2 * e + 1}))
          << "target " << t;
    }
    std::set<int32_t> required(inst.required_edges.begin(),
                               inst.required_edges.end());
    bool depot_on_required = false;
    for (int32_t e = 0; e < static_cast<int32_t>(inst.edge_ends.size()); ++e) {
      const auto [a, b] = inst.edge_ends[static_cast<size_t>(e)];
      EXPECT_LT(a, b);
      const GraphArc& ab = g.arcs[static_cast<size_t>(2 * e)];
      const GraphArc& ba = g.arcs[static_cast<size_t>(2 * e + 1)];
      EXPECT_EQ(ab.tail, a);
      EXPECT_EQ(ab.head, b);
      EXPECT_EQ(ba.tail, b);
      EXPECT_EQ(ba.head, a);
      EXPECT_EQ(ab.cost, ba.cost);
      if (required.count(e) == 0) {
        EXPECT_TRUE(g.Observations(2 * e).empty());
        EXPECT_TRUE(g.Observations(2 * e + 1).empty());
      } else if (a == g.depot || b == g.depot) {
        depot_on_required = true;
      }
    }
    EXPECT_TRUE(depot_on_required) << "depot " << g.depot;
  }
}

TEST(RppInstance, RoundedCostsAreTheNearestIntegerAtLeastOne) {
  const RppInstance inst = RandomUndirectedRppInstance(2);
  const CoverageGraph& g = inst.graph;
  EXPECT_EQ(*g.FindMetadata("coords"), "given");
  for (const GraphArc& a : g.arcs) {
    const double d = (g.nodes[static_cast<size_t>(a.head)].position -
                      g.nodes[static_cast<size_t>(a.tail)].position)
                         .norm();
    EXPECT_EQ(a.cost, std::max(1.0, std::round(d)));
  }
}

TEST(RppInstance, UniformIntegerCostsHaveNoLayout) {
  RppInstanceOptions o;
  o.costs = RppCostKind::kUniformInteger;
  o.max_integer_cost = 9;
  const CoverageGraph g = RandomUndirectedRppInstance(2, o).graph;
  EXPECT_EQ(*g.FindMetadata("coords"), "absent");
  std::set<double> costs;
  for (const GraphArc& a : g.arcs) costs.insert(a.cost);
  EXPECT_EQ(costs, (std::set<double>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
  for (const Configuration& q : g.nodes) {
    EXPECT_EQ(q.position, Vec3::Zero());
  }
  EXPECT_FALSE(Contains(Text(g), "coords"));
}

TEST(RppInstance, InvalidOptionsAreAnErrorNamingTheField) {
  RppInstanceOptions o;
  o.min_nodes = 200;  // > max_nodes
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_TRUE(Contains(error, "min_nodes = 200, max_nodes = 150")) << error;
  EXPECT_TRUE(Contains(ErrorOf([&] { RandomUndirectedRppInstance(1, o); }),
                       "RppInstanceOptions: min_nodes"));
  o = {};
  o.max_required_fraction = 1.5;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_TRUE(Contains(error, "max_required_fraction = 1.5")) << error;
  o = {};
  o.neighbours = 50;  // = min_nodes
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_TRUE(Contains(error, "neighbours = 50")) << error;
  EXPECT_TRUE(RppInstanceOptions{}.IsValid(&error));
}

// The exact solver and CBC's compact single-commodity-flow model agree on
// small generated instances (12-16 nodes; one test per seed, each about a
// second, most of it CBC's).
class SmallRppInstance : public testing::TestWithParam<uint64_t> {};

TEST_P(SmallRppInstance, ExactSolverEqualsTheCbcReferenceOptimum) {
  RppInstanceOptions o;
  o.min_nodes = 12;
  o.max_nodes = 16;
  const CoverageGraph g = RandomUndirectedRppInstance(GetParam(), o).graph;
  const CbcReferenceResult cbc = SolveConnectedPostmanWithCbc(g);
  ASSERT_EQ(cbc.status, CbcReferenceStatus::kOptimal) << cbc.message;
  PostmanSolverOptions options;
  options.search.time_limit_seconds = 30.0;
  const PostmanSolution exact = SolveExactPostman(g, options);
  ASSERT_EQ(exact.status, PostmanStatus::kOptimal) << exact.FullReport();
  EXPECT_NEAR(exact.cost, cbc.objective, 1e-6 * cbc.objective)
      << exact.FullReport();
  EXPECT_EQ(exact.covered_targets, g.num_targets);
  // Integer costs: the optimum is an integer.
  EXPECT_EQ(cbc.objective, std::round(cbc.objective));
}

INSTANTIATE_TEST_SUITE_P(Seeds, SmallRppInstance,
                         testing::Values(1u, 2u, 3u, 4u, 5u));

}  // namespace
}  // namespace coverwalk
