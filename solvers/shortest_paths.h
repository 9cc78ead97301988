// Shortest paths on a CoverageGraph by arc cost, shared by the walk layer
// (Algorithm 5's Dijkstra joins) and the primal heuristics (balancing,
// depot cycles, shortcuts). Internal to coverwalk::solvers.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "core/coverage_graph.h"

namespace coverwalk::internal {

// The arcs of every node in CSR form, each node's arcs in ascending id: by
// tail (forward: out-arcs) or by head (backward: in-arcs). Arc ends must be
// graph nodes (CW_CHECK).
struct ArcAdjacency {
  std::vector<int32_t> offsets;  // size num_nodes + 1
  std::vector<int32_t> arcs;

  ArcAdjacency(const CoverageGraph& graph, bool forward);
  int32_t begin(int32_t node) const {
    return offsets[static_cast<size_t>(node)];
  }
  int32_t end(int32_t node) const {
    return offsets[static_cast<size_t>(node) + 1];
  }
};

// Dijkstra (binary heap, lazy deletion; ties by node id, arcs relaxed in
// ascending id) with arrays reused across runs: only the nodes touched by
// the last run are reset. Forward: distances from the source along arcs;
// backward: distances to the source against them (pred_arc is then the
// first arc of the path to the source). Arc costs must be >= 0.
class ShortestPaths {
 public:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  ShortestPaths(const CoverageGraph& graph, bool forward);

  // Settles every node within `radius` (m) of `source` (all reachable nodes
  // for kInf); nodes beyond it may keep tentative or infinite distances.
  void Run(int32_t source, double radius = kInf);

  // Settled distance, or kInf when `node` was not settled.
  double Distance(int32_t node) const;

  // Forward: the arcs from the source to `node` in travel order. Backward:
  // the arcs from `node` to the source in travel order. `node` settled.
  std::vector<int32_t> Path(int32_t node) const;

 private:
  const CoverageGraph& graph_;
  bool forward_;
  ArcAdjacency adjacency_;
  std::vector<double> dist_;
  std::vector<int32_t> pred_arc_;
  std::vector<char> done_;
  std::vector<int32_t> touched_;
  int32_t source_ = -1;
};

}  // namespace coverwalk::internal
