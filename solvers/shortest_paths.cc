#include "solvers/shortest_paths.h"

#include <algorithm>
#include <functional>
#include <queue>
#include <utility>

#include "core/check.h"

namespace coverwalk::internal {

ArcAdjacency::ArcAdjacency(const CoverageGraph& graph, bool forward)
    : offsets(static_cast<size_t>(graph.num_nodes()) + 1, 0),
      arcs(static_cast<size_t>(graph.num_arcs())) {
  for (const GraphArc& arc : graph.arcs) {
    const int32_t v = forward ? arc.tail : arc.head;
    CW_CHECK(v >= 0 && v < graph.num_nodes(), "arc end out of range");
    ++offsets[static_cast<size_t>(v) + 1];
  }
  for (size_t i = 1; i < offsets.size(); ++i) offsets[i] += offsets[i - 1];
  std::vector<int32_t> next(offsets.begin(), offsets.end() - 1);
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    const GraphArc& arc = graph.arcs[static_cast<size_t>(a)];
    const size_t v = static_cast<size_t>(forward ? arc.tail : arc.head);
    arcs[static_cast<size_t>(next[v]++)] = a;
  }
}

ShortestPaths::ShortestPaths(const CoverageGraph& graph, bool forward)
    : graph_(graph),
      forward_(forward),
      adjacency_(graph, forward),
      dist_(static_cast<size_t>(graph.num_nodes()), kInf),
      pred_arc_(static_cast<size_t>(graph.num_nodes()), -1),
      done_(static_cast<size_t>(graph.num_nodes()), 0) {}

void ShortestPaths::Run(int32_t source, double radius) {
  for (const int32_t v : touched_) {
    dist_[static_cast<size_t>(v)] = kInf;
    pred_arc_[static_cast<size_t>(v)] = -1;
    done_[static_cast<size_t>(v)] = 0;
  }
  touched_.clear();
  source_ = source;
  using Entry = std::pair<double, int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  dist_[static_cast<size_t>(source)] = 0.0;
  touched_.push_back(source);
  heap.emplace(0.0, source);
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    if (d > radius) break;
    heap.pop();
    if (done_[static_cast<size_t>(v)]) continue;
    done_[static_cast<size_t>(v)] = 1;
    for (int32_t i = adjacency_.begin(v); i < adjacency_.end(v); ++i) {
      const int32_t a = adjacency_.arcs[static_cast<size_t>(i)];
      const GraphArc& arc = graph_.arcs[static_cast<size_t>(a)];
      const int32_t w = forward_ ? arc.head : arc.tail;
      const double nd = d + arc.cost;
      if (nd < dist_[static_cast<size_t>(w)]) {
        if (dist_[static_cast<size_t>(w)] == kInf) touched_.push_back(w);
        dist_[static_cast<size_t>(w)] = nd;
        pred_arc_[static_cast<size_t>(w)] = a;
        heap.emplace(nd, w);
      }
    }
  }
}

double ShortestPaths::Distance(int32_t node) const {
  return done_[static_cast<size_t>(node)] ? dist_[static_cast<size_t>(node)]
                                          : kInf;
}

std::vector<int32_t> ShortestPaths::Path(int32_t node) const {
  std::vector<int32_t> path;
  for (int32_t v = node; v != source_;) {
    const int32_t a = pred_arc_[static_cast<size_t>(v)];
    CW_CHECK(a >= 0, "shortest path to an unreached node");
    path.push_back(a);
    const GraphArc& arc = graph_.arcs[static_cast<size_t>(a)];
    v = forward_ ? arc.tail : arc.head;
  }
  if (forward_) std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace coverwalk::internal
