#include "solvers/gomory_hu_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/check.h"
#include "core/errors.h"

namespace coverwalk {

namespace {

// Dinic's maximum flow on an undirected graph: each edge {u, v} of capacity
// c is a pair of opposite residual arcs of capacity c each (flow one way
// frees capacity the other way).
class UndirectedMaxFlow {
 public:
  UndirectedMaxFlow(int32_t n, std::span<const UndirectedEdge> edges)
      : n_(n), first_(static_cast<size_t>(n) + 1, 0) {
    std::vector<int32_t> degree(static_cast<size_t>(n), 0);
    for (const UndirectedEdge& e : edges) {
      if (e.u == e.v || e.capacity <= 0.0) continue;
      ++degree[static_cast<size_t>(e.u)];
      ++degree[static_cast<size_t>(e.v)];
    }
    for (int32_t i = 0; i < n; ++i) {
      first_[static_cast<size_t>(i) + 1] =
          first_[static_cast<size_t>(i)] + degree[static_cast<size_t>(i)];
    }
    const size_t arcs = static_cast<size_t>(first_.back());
    head_.resize(arcs);
    capacity_.resize(arcs);
    reverse_.resize(arcs);
    std::vector<int32_t> fill(first_.begin(), first_.end() - 1);
    for (const UndirectedEdge& e : edges) {
      if (e.u == e.v || e.capacity <= 0.0) continue;
      const int32_t a = fill[static_cast<size_t>(e.u)]++;
      const int32_t b = fill[static_cast<size_t>(e.v)]++;
      head_[static_cast<size_t>(a)] = e.v;
      head_[static_cast<size_t>(b)] = e.u;
      capacity_[static_cast<size_t>(a)] = e.capacity;
      capacity_[static_cast<size_t>(b)] = e.capacity;
      reverse_[static_cast<size_t>(a)] = b;
      reverse_[static_cast<size_t>(b)] = a;
    }
    residual_.resize(arcs);
    level_.resize(static_cast<size_t>(n));
    next_.resize(static_cast<size_t>(n));
  }

  // Max flow from s to t; afterwards Reachable() marks s's side of a
  // minimum cut.
  double Run(int32_t s, int32_t t) {
    residual_ = capacity_;
    double flow = 0.0;
    while (Levels(s, t)) {
      for (int32_t i = 0; i < n_; ++i) {
        next_[static_cast<size_t>(i)] = first_[static_cast<size_t>(i)];
      }
      while (true) {
        const double pushed =
            Augment(s, t, std::numeric_limits<double>::infinity());
        if (pushed <= 0.0) break;
        flow += pushed;
      }
    }
    return flow;
  }

  void Reachable(int32_t s, std::vector<uint8_t>* side) const {
    side->assign(static_cast<size_t>(n_), 0);
    std::vector<int32_t> stack = {s};
    (*side)[static_cast<size_t>(s)] = 1;
    while (!stack.empty()) {
      const int32_t u = stack.back();
      stack.pop_back();
      for (int32_t a = first_[static_cast<size_t>(u)];
           a < first_[static_cast<size_t>(u) + 1]; ++a) {
        const int32_t v = head_[static_cast<size_t>(a)];
        if (residual_[static_cast<size_t>(a)] > kEps &&
            !(*side)[static_cast<size_t>(v)]) {
          (*side)[static_cast<size_t>(v)] = 1;
          stack.push_back(v);
        }
      }
    }
  }

 private:
  // Residual capacities at or below this count as saturated (capacities
  // are LP values of order 1; this keeps round-off from creating paths).
  static constexpr double kEps = 1e-12;

  bool Levels(int32_t s, int32_t t) {
    std::fill(level_.begin(), level_.end(), -1);
    std::vector<int32_t> queue = {s};
    level_[static_cast<size_t>(s)] = 0;
    for (size_t q = 0; q < queue.size(); ++q) {
      const int32_t u = queue[q];
      for (int32_t a = first_[static_cast<size_t>(u)];
           a < first_[static_cast<size_t>(u) + 1]; ++a) {
        const int32_t v = head_[static_cast<size_t>(a)];
        if (residual_[static_cast<size_t>(a)] > kEps &&
            level_[static_cast<size_t>(v)] < 0) {
          level_[static_cast<size_t>(v)] = level_[static_cast<size_t>(u)] + 1;
          queue.push_back(v);
        }
      }
    }
    return level_[static_cast<size_t>(t)] >= 0;
  }

  double Augment(int32_t u, int32_t t, double limit) {
    if (u == t) return limit;
    for (int32_t& a = next_[static_cast<size_t>(u)];
         a < first_[static_cast<size_t>(u) + 1]; ++a) {
      const int32_t v = head_[static_cast<size_t>(a)];
      const double r = residual_[static_cast<size_t>(a)];
      if (r <= kEps ||
          level_[static_cast<size_t>(v)] != level_[static_cast<size_t>(u)] + 1) {
        continue;
      }
      const double pushed = Augment(v, t, std::min(limit, r));
      if (pushed > 0.0) {
        residual_[static_cast<size_t>(a)] -= pushed;
        residual_[static_cast<size_t>(reverse_[static_cast<size_t>(a)])] +=
            pushed;
        return pushed;
      }
    }
    return 0.0;
  }

  int32_t n_;
  std::vector<int32_t> first_, head_, reverse_;
  std::vector<double> capacity_, residual_;
  std::vector<int32_t> level_, next_;
};

void ValidateGraph(const char* what, int32_t n,
                   std::span<const UndirectedEdge> edges) {
  if (n < 1) {
    throw InputError(std::string(what) + ": num_nodes = " + std::to_string(n) +
                     " must be >= 1");
  }
  for (size_t k = 0; k < edges.size(); ++k) {
    const UndirectedEdge& e = edges[k];
    if (e.u < 0 || e.u >= n || e.v < 0 || e.v >= n) {
      throw InputError(std::string(what) + ": edge " + std::to_string(k) +
                       " (" + std::to_string(e.u) + ", " +
                       std::to_string(e.v) + ") has an end outside [0, " +
                       std::to_string(n) + ")");
    }
    if (!std::isfinite(e.capacity) || e.capacity < 0.0) {
      throw InputError(std::string(what) + ": edge " + std::to_string(k) +
                       " has capacity " + std::to_string(e.capacity) +
                       "; capacities must be finite and >= 0");
    }
  }
}

}  // namespace

void GomoryHuTree::SubtreeOf(int32_t v, std::vector<uint8_t>* in_subtree) const {
  const int32_t n = num_nodes();
  CW_CHECK(v >= 0 && v < n, "GomoryHuTree::SubtreeOf: node out of range");
  // u is in v's subtree iff v lies on u's path to the root; resolve each
  // node once (0 unknown, 1 inside, 2 outside).
  std::vector<uint8_t> state(static_cast<size_t>(n), 0);
  state[0] = 2;  // the root is outside every subtree but its own
  state[static_cast<size_t>(v)] = 1;
  std::vector<int32_t> path;
  for (int32_t u = 0; u < n; ++u) {
    int32_t w = u;
    path.clear();
    while (state[static_cast<size_t>(w)] == 0) {
      path.push_back(w);
      w = parent[static_cast<size_t>(w)];
    }
    const uint8_t s = state[static_cast<size_t>(w)];
    for (const int32_t p : path) state[static_cast<size_t>(p)] = s;
  }
  in_subtree->assign(static_cast<size_t>(n), 0);
  for (int32_t u = 0; u < n; ++u) {
    (*in_subtree)[static_cast<size_t>(u)] =
        state[static_cast<size_t>(u)] == 1 ? 1 : 0;
  }
}

std::vector<int32_t> GomoryHuTree::TopologicalOrder() const {
  const int32_t n = num_nodes();
  std::vector<std::vector<int32_t>> children(static_cast<size_t>(n));
  for (int32_t v = 1; v < n; ++v) {
    children[static_cast<size_t>(parent[static_cast<size_t>(v)])].push_back(v);
  }
  std::vector<int32_t> order = {0};
  for (size_t k = 0; k < order.size(); ++k) {
    for (const int32_t c : children[static_cast<size_t>(order[k])]) {
      order.push_back(c);
    }
  }
  CW_CHECK(static_cast<int32_t>(order.size()) == n,
           "GomoryHuTree: parent pointers do not form a tree");
  return order;
}

double MinimumCut(int32_t num_nodes, std::span<const UndirectedEdge> edges,
                  int32_t s, int32_t t, std::vector<uint8_t>* source_side) {
  ValidateGraph("MinimumCut", num_nodes, edges);
  if (s < 0 || s >= num_nodes || t < 0 || t >= num_nodes || s == t) {
    throw InputError("MinimumCut: s = " + std::to_string(s) + ", t = " +
                     std::to_string(t) + " must be distinct nodes");
  }
  UndirectedMaxFlow flow(num_nodes, edges);
  const double value = flow.Run(s, t);
  if (source_side != nullptr) flow.Reachable(s, source_side);
  return value;
}

GomoryHuTree BuildGomoryHuTree(int32_t num_nodes,
                               std::span<const UndirectedEdge> edges) {
  ValidateGraph("BuildGomoryHuTree", num_nodes, edges);
  GomoryHuTree tree;
  tree.parent.assign(static_cast<size_t>(num_nodes), 0);
  tree.parent[0] = -1;
  tree.weight.assign(static_cast<size_t>(num_nodes), 0.0);
  UndirectedMaxFlow flow(num_nodes, edges);
  std::vector<uint8_t> side;
  std::vector<int32_t>& p = tree.parent;
  std::vector<double>& w = tree.weight;
  // Gusfield's cut-tree algorithm (node 0 plays his node 1).
  for (int32_t s = 1; s < num_nodes; ++s) {
    const int32_t t = p[static_cast<size_t>(s)];
    const double value = flow.Run(s, t);
    flow.Reachable(s, &side);
    w[static_cast<size_t>(s)] = value;
    for (int32_t i = 0; i < num_nodes; ++i) {
      if (i != s && side[static_cast<size_t>(i)] &&
          p[static_cast<size_t>(i)] == t) {
        p[static_cast<size_t>(i)] = s;
      }
    }
    const int32_t pt = p[static_cast<size_t>(t)];
    if (pt >= 0 && side[static_cast<size_t>(pt)]) {
      p[static_cast<size_t>(s)] = pt;
      p[static_cast<size_t>(t)] = s;
      w[static_cast<size_t>(s)] = w[static_cast<size_t>(t)];
      w[static_cast<size_t>(t)] = value;
    }
  }
  return tree;
}

}  // namespace coverwalk
