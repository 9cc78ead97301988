#include "tests/solvers/postman_catalogue.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "solvers/cbc_reference.h"
#include "solvers/walk.h"

namespace coverwalk {
namespace {

using test::CatalogueInstance;
using test::PostmanCatalogue;
using test::RandomInstanceOptions;
using test::RandomPostmanInstance;

constexpr double kTol = 1e-6;
constexpr uint64_t kNumRandomSeeds = 50;

// Nodes reachable from `from` along arcs (forward) or against them.
std::vector<uint8_t> Reachable(const CoverageGraph& g, int32_t from,
                               bool forward) {
  std::vector<uint8_t> seen(static_cast<size_t>(g.num_nodes()), 0);
  std::vector<int32_t> stack = {from};
  seen[static_cast<size_t>(from)] = 1;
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
  return seen;
}

bool StronglyConnected(const CoverageGraph& g) {
  for (const bool forward : {true, false}) {
    for (const uint8_t s : Reachable(g, g.depot, forward)) {
      if (s == 0) return false;
    }
  }
  return true;
}

bool SameGraph(const CoverageGraph& a, const CoverageGraph& b) {
  if (a.num_nodes() != b.num_nodes() || a.num_arcs() != b.num_arcs() ||
      a.depot != b.depot || a.num_targets != b.num_targets ||
      a.observation_offsets != b.observation_offsets ||
      a.observation_ids != b.observation_ids) {
    return false;
  }
  for (int32_t i = 0; i < a.num_nodes(); ++i) {
    const size_t u = static_cast<size_t>(i);
    if (a.nodes[u].position != b.nodes[u].position ||
        a.nodes[u].pitch != b.nodes[u].pitch) {
      return false;
    }
  }
  for (int32_t e = 0; e < a.num_arcs(); ++e) {
    const GraphArc& x = a.arcs[static_cast<size_t>(e)];
    const GraphArc& y = b.arcs[static_cast<size_t>(e)];
    if (x.tail != y.tail || x.head != y.head || x.cost != y.cost ||
        x.yaw != y.yaw) {
      return false;
    }
  }
  return true;
}

TEST(PostmanCatalogue, HasTwelveValidUniquelyNamedInstancesWithReasons) {
  const std::vector<CatalogueInstance> catalogue = PostmanCatalogue();
  EXPECT_GE(catalogue.size(), 12u);
  std::set<std::string> names;
  for (const CatalogueInstance& c : catalogue) {
    SCOPED_TRACE(c.name);
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate name";
    EXPECT_NO_THROW(c.graph.Validate(c.name));
    EXPECT_FALSE(c.why.empty());
    EXPECT_LE(c.ip1_optimum, c.exact_optimum);
  }
}

TEST(PostmanCatalogue, CbcReproducesEveryHandCheckedIpOneOptimum) {
  for (const CatalogueInstance& c : PostmanCatalogue()) {
    SCOPED_TRACE(c.name);
    const CbcReferenceResult r = SolvePostmanIpWithCbc(c.graph);
    ASSERT_EQ(r.status, CbcReferenceStatus::kOptimal) << r.message;
    EXPECT_NEAR(r.objective, c.ip1_optimum, kTol);
    // Every optimum of IP (1) below the exact optimum is disconnected: a
    // connected covering circulation with a depot arc is a closed walk.
    const size_t subtours = SplitSubtours(c.graph, ArcUse(c.graph, r)).size();
    if (c.ip1_optimum < c.exact_optimum - kTol) {
      EXPECT_GE(subtours, 2u);
    } else {
      EXPECT_GE(subtours, 1u);
    }
  }
}

TEST(PostmanCatalogue, CbcReproducesEveryHandCheckedExactOptimum) {
  for (const CatalogueInstance& c : PostmanCatalogue()) {
    SCOPED_TRACE(c.name);
    const CbcReferenceResult r = SolveConnectedPostmanWithCbc(c.graph);
    ASSERT_EQ(r.status, CbcReferenceStatus::kOptimal) << r.message;
    EXPECT_NEAR(r.objective, c.exact_optimum, kTol);
    // The depot's component alone is an optimal covering walk.
    const std::vector<std::vector<int32_t>> parts =
        SplitSubtours(c.graph, ArcUse(c.graph, r));
    ASSERT_FALSE(parts.empty());
    Walk walk;
    walk.arcs = parts.front();
    walk.cost = WalkCost(c.graph, walk.arcs);
    ASSERT_FALSE(walk.arcs.empty());
    EXPECT_EQ(c.graph.arcs[static_cast<size_t>(walk.arcs.front())].tail,
              c.graph.depot);
    EXPECT_TRUE(CoversAllObservable(c.graph, walk));
    EXPECT_NEAR(walk.cost, c.exact_optimum, kTol);
  }
}

TEST(RandomPostmanInstance, IsStronglyConnectedEuclideanAndFullyObserved) {
  const RandomInstanceOptions options;
  for (uint64_t seed = 1; seed <= kNumRandomSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const CoverageGraph g = RandomPostmanInstance(seed, options);
    ASSERT_NO_THROW(g.Validate("random instance"));
    EXPECT_GE(g.num_nodes(), options.min_nodes);
    EXPECT_LE(g.num_nodes(), options.max_nodes);
    EXPECT_GE(g.num_targets, options.min_targets);
    EXPECT_LE(g.num_targets, options.max_targets);
    EXPECT_TRUE(StronglyConnected(g));
    EXPECT_EQ(g.CountObservedTargets(), g.num_targets);
    EXPECT_EQ(g.num_arcs() % 2, 0);
    for (int32_t a = 0; a < g.num_arcs(); ++a) {
      const GraphArc& arc = g.arcs[static_cast<size_t>(a)];
      const double length = (g.nodes[static_cast<size_t>(arc.head)].position -
                             g.nodes[static_cast<size_t>(arc.tail)].position)
                                .norm();
      EXPECT_DOUBLE_EQ(arc.cost, length);
      if (a % 2 == 1) {  // arcs come in reverse pairs
        const GraphArc& twin = g.arcs[static_cast<size_t>(a - 1)];
        EXPECT_EQ(arc.tail, twin.head);
        EXPECT_EQ(arc.head, twin.tail);
      }
    }
  }
}

TEST(RandomPostmanInstance, IsDeterministicPerSeedAndVariesAcrossSeeds) {
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    EXPECT_TRUE(
        SameGraph(RandomPostmanInstance(seed), RandomPostmanInstance(seed)))
        << "seed " << seed;
    EXPECT_FALSE(
        SameGraph(RandomPostmanInstance(seed), RandomPostmanInstance(seed + 1)))
        << "seed " << seed;
  }
}

TEST(PortableRandom, DrawsStayInTheirRanges) {
  test::PortableRandom rng(7);
  std::set<int64_t> ints;
  for (int32_t i = 0; i < 2000; ++i) {
    const double u = rng.Uniform();
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
    const int64_t v = rng.Int(-2, 3);
    EXPECT_GE(v, -2);
    EXPECT_LE(v, 3);
    ints.insert(v);
  }
  EXPECT_EQ(ints.size(), 6u);  // every value drawn
}

// At most 16 nodes: CBC on the compact flow model takes up to 0.6 s there
// (2.4 s for all 50 seeds, measured), but up to 8 s on some 20-25 node
// instances (e.g. seed 46 of the default options: 22 nodes, 100 arcs).
TEST(RandomPostmanInstance, ExactOptimumIsAtLeastIpOneOnFiftySeeds) {
  RandomInstanceOptions options;
  options.max_nodes = 16;
  int32_t strictly_above = 0;
  for (uint64_t seed = 1; seed <= kNumRandomSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const CoverageGraph g = RandomPostmanInstance(seed, options);
    const CbcReferenceResult ip = SolvePostmanIpWithCbc(g);
    const CbcReferenceResult exact = SolveConnectedPostmanWithCbc(g);
    ASSERT_EQ(ip.status, CbcReferenceStatus::kOptimal) << ip.message;
    ASSERT_EQ(exact.status, CbcReferenceStatus::kOptimal) << exact.message;
    EXPECT_GE(exact.objective, ip.objective - kTol);
    if (exact.objective > ip.objective + kTol) ++strictly_above;
  }
  // The seeds exercise subtours: some exact optima lie strictly above.
  EXPECT_GE(strictly_above, 10);  // 35 of 50 when written
}

}  // namespace
}  // namespace coverwalk
