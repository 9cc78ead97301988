// Gomory-Hu cut trees (solvers/gomory_hu_tree.h) against brute force on
// small random graphs: minimum cuts by enumeration of every node subset, the
// cut-tree property for every pair, and every fundamental cut's capacity.
#include "solvers/gomory_hu_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/errors.h"
#include "tests/solvers/postman_catalogue.h"

namespace coverwalk {
namespace {

using test::PortableRandom;

double CutCapacity(const std::vector<UndirectedEdge>& edges,
                   const std::vector<uint8_t>& side) {
  double sum = 0.0;
  for (const UndirectedEdge& e : edges) {
    if (side[static_cast<size_t>(e.u)] != side[static_cast<size_t>(e.v)]) {
      sum += e.capacity;
    }
  }
  return sum;
}

// Minimum s-t cut by enumerating every subset containing s but not t.
double BruteMinCut(int32_t n, const std::vector<UndirectedEdge>& edges,
                   int32_t s, int32_t t) {
  double best = std::numeric_limits<double>::infinity();
  std::vector<uint8_t> side(static_cast<size_t>(n));
  for (uint32_t mask = 0; mask < (1u << n); ++mask) {
    if (!(mask >> s & 1u) || (mask >> t & 1u)) continue;
    for (int32_t i = 0; i < n; ++i) side[static_cast<size_t>(i)] = mask >> i & 1u;
    best = std::min(best, CutCapacity(edges, side));
  }
  return best;
}

std::vector<UndirectedEdge> RandomGraph(PortableRandom& rng, int32_t n) {
  std::vector<UndirectedEdge> edges;
  for (int32_t u = 0; u < n; ++u) {
    for (int32_t v = u + 1; v < n; ++v) {
      if (rng.Bernoulli(0.5)) {
        // Quarter-integral capacities, like LP points of postman models.
        edges.push_back({u, v, 0.25 * static_cast<double>(rng.Int(0, 8))});
      }
    }
  }
  if (n >= 2 && rng.Bernoulli(0.5)) edges.push_back({0, 1, 0.5});  // parallel
  return edges;
}

// The smallest weight on the tree path between s and t.
double PathMinimum(const GomoryHuTree& tree, int32_t s, int32_t t) {
  std::vector<int32_t> up_s, up_t;
  for (int32_t v = s; v >= 0; v = tree.parent[static_cast<size_t>(v)]) up_s.push_back(v);
  for (int32_t v = t; v >= 0; v = tree.parent[static_cast<size_t>(v)]) up_t.push_back(v);
  // Drop the common ancestors above the meeting point.
  while (up_s.size() > 1 && up_t.size() > 1 &&
         up_s[up_s.size() - 2] == up_t[up_t.size() - 2]) {
    up_s.pop_back();
    up_t.pop_back();
  }
  double best = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k + 1 < up_s.size(); ++k) {
    best = std::min(best, tree.weight[static_cast<size_t>(up_s[k])]);
  }
  for (size_t k = 0; k + 1 < up_t.size(); ++k) {
    best = std::min(best, tree.weight[static_cast<size_t>(up_t[k])]);
  }
  return best;
}

TEST(MinimumCut, EqualsTheEnumeratedMinimumOnRandomGraphs) {
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    PortableRandom rng(seed);
    const int32_t n = static_cast<int32_t>(rng.Int(2, 8));
    const std::vector<UndirectedEdge> edges = RandomGraph(rng, n);
    std::vector<uint8_t> side;
    const double value = MinimumCut(n, edges, 0, n - 1, &side);
    EXPECT_NEAR(value, BruteMinCut(n, edges, 0, n - 1), 1e-12) << seed;
    // The returned side is a minimum cut separating the two nodes.
    EXPECT_EQ(side[0], 1);
    EXPECT_EQ(side[static_cast<size_t>(n - 1)], 0);
    EXPECT_NEAR(CutCapacity(edges, side), value, 1e-12) << seed;
  }
}

TEST(GomoryHuTree, PathMinimaAreAllPairsMinimumCuts) {
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    PortableRandom rng(100 + seed);
    const int32_t n = static_cast<int32_t>(rng.Int(2, 8));
    const std::vector<UndirectedEdge> edges = RandomGraph(rng, n);
    const GomoryHuTree tree = BuildGomoryHuTree(n, edges);
    ASSERT_EQ(tree.num_nodes(), n);
    EXPECT_EQ(tree.parent[0], -1);
    EXPECT_EQ(static_cast<int32_t>(tree.TopologicalOrder().size()), n);
    for (int32_t s = 0; s < n; ++s) {
      for (int32_t t = s + 1; t < n; ++t) {
        EXPECT_NEAR(PathMinimum(tree, s, t), BruteMinCut(n, edges, s, t), 1e-12)
            << "seed " << seed << " pair " << s << "," << t;
      }
    }
  }
}

TEST(GomoryHuTree, EveryFundamentalCutHasTheEdgeWeightAsCapacity) {
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    PortableRandom rng(200 + seed);
    const int32_t n = static_cast<int32_t>(rng.Int(2, 9));
    const std::vector<UndirectedEdge> edges = RandomGraph(rng, n);
    const GomoryHuTree tree = BuildGomoryHuTree(n, edges);
    std::vector<uint8_t> side;
    for (int32_t v = 1; v < n; ++v) {
      tree.SubtreeOf(v, &side);
      EXPECT_EQ(side[static_cast<size_t>(v)], 1);
      EXPECT_EQ(side[0], 0);
      const int32_t p = tree.parent[static_cast<size_t>(v)];
      EXPECT_EQ(side[static_cast<size_t>(p)], 0);
      EXPECT_NEAR(CutCapacity(edges, side), tree.weight[static_cast<size_t>(v)],
                  1e-12)
          << "seed " << seed << " node " << v;
      EXPECT_NEAR(tree.weight[static_cast<size_t>(v)], BruteMinCut(n, edges, v, p),
                  1e-12);
    }
  }
}

TEST(GomoryHuTree, DisconnectedGraphsGetZeroWeightEdges) {
  // Two components {0, 1} and {2, 3}.
  const std::vector<UndirectedEdge> edges = {{0, 1, 2.0}, {2, 3, 1.5}};
  const GomoryHuTree tree = BuildGomoryHuTree(4, edges);
  EXPECT_NEAR(PathMinimum(tree, 0, 1), 2.0, 1e-12);
  EXPECT_NEAR(PathMinimum(tree, 2, 3), 1.5, 1e-12);
  EXPECT_NEAR(PathMinimum(tree, 0, 3), 0.0, 1e-12);
}

TEST(GomoryHuTree, RejectsBadEdges) {
  const std::vector<UndirectedEdge> out_of_range = {{0, 5, 1.0}};
  EXPECT_THROW(BuildGomoryHuTree(3, out_of_range), InputError);
  const std::vector<UndirectedEdge> negative = {{0, 1, -1.0}};
  EXPECT_THROW(BuildGomoryHuTree(3, negative), InputError);
  const std::vector<UndirectedEdge> nan = {
      {0, 1, std::numeric_limits<double>::quiet_NaN()}};
  EXPECT_THROW(BuildGomoryHuTree(3, nan), InputError);
  EXPECT_THROW(BuildGomoryHuTree(0, {}), InputError);
  EXPECT_THROW(MinimumCut(3, {}, 1, 1, nullptr), InputError);
}

}  // namespace
}  // namespace coverwalk
