// Gomory-Hu cut trees of undirected graphs with non-negative capacities, by
// Gusfield's method (D. Gusfield, "Very simple methods for all pairs network
// flow analysis", SIAM J. Comput. 19, 1990): n - 1 maximum flows on the
// original graph, no contractions.
//
// The tree has the graph's nodes; node 0 is its root and every other node v
// has a parent p(v) and a weight w(v). Removing the tree edge (v, p(v))
// splits the nodes into the subtree of v and the rest: that split is a
// minimum v-p(v) cut of the graph, of capacity w(v), and for every pair s, t
// the minimum s-t cut capacity is the smallest weight on the tree path
// between them (the cut-tree property). Padberg and Rao (1982) use it to
// find minimum T-odd cuts: one of the tree's fundamental cuts is a minimum
// cut among those that split T into an odd and an even part.
//
// Maximum flows: Dinic's algorithm on the symmetric residual graph.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace coverwalk {

struct UndirectedEdge {
  int32_t u = 0;
  int32_t v = 0;
  double capacity = 0.0;  // >= 0, finite
};

struct GomoryHuTree {
  // parent[0] = -1; parent[v] in [0, n) for v > 0.
  std::vector<int32_t> parent;
  // weight[v] = capacity of the cut (subtree of v, rest); weight[0] = 0.
  std::vector<double> weight;

  int32_t num_nodes() const { return static_cast<int32_t>(parent.size()); }
  // in_subtree[u] = 1 for the nodes of v's subtree (v's side of its tree
  // edge), 0 otherwise. O(n) per call after the first.
  void SubtreeOf(int32_t v, std::vector<uint8_t>* in_subtree) const;
  // The nodes in an order where every parent precedes its children.
  std::vector<int32_t> TopologicalOrder() const;
};

// Throws InputError for an edge with an end outside [0, num_nodes), a
// negative or non-finite capacity, or num_nodes < 1. Self-loops are ignored;
// parallel edges add up.
GomoryHuTree BuildGomoryHuTree(int32_t num_nodes,
                               std::span<const UndirectedEdge> edges);

// The capacity of a maximum s-t flow (= minimum cut); `source_side` (may be
// null) receives 1 for the nodes on s's side of a minimum cut (those
// reachable from s in the residual graph). Same input checks.
double MinimumCut(int32_t num_nodes, std::span<const UndirectedEdge> edges,
                  int32_t s, int32_t t, std::vector<uint8_t>* source_side);

}  // namespace coverwalk
