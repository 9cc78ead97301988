#include "solvers/walk.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <utility>

#include "core/check.h"
#include "core/errors.h"
#include "solvers/shortest_paths.h"

namespace coverwalk {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using OutArcs = internal::ArcAdjacency;

void CheckArcId(const CoverageGraph& graph, int32_t arc,
                const std::string& where) {
  if (arc < 0 || arc >= graph.num_arcs()) {
    throw InputError(where + ": arc id " + std::to_string(arc) +
                     " out of range [0, " + std::to_string(graph.num_arcs()) +
                     ")");
  }
}

void CheckUseShape(const CoverageGraph& graph,
                   const std::vector<int32_t>& use) {
  if (use.size() != graph.arcs.size()) {
    throw InputError("use vector has " + std::to_string(use.size()) +
                     " entries, expected one per arc (" +
                     std::to_string(graph.arcs.size()) + ")");
  }
  for (size_t a = 0; a < use.size(); ++a) {
    if (use[a] < 0) {
      throw InputError("use vector: arc " + std::to_string(a) +
                       " has negative use " + std::to_string(use[a]) +
                       " (expected >= 0)");
    }
  }
}

// Iterative Hierholzer from `start`, consuming `remaining`. Returns the
// circuit of every arc use reachable from `start` (all of them when the
// remaining uses are balanced and connected to `start`).
std::vector<int32_t> Hierholzer(const CoverageGraph& graph,
                                const OutArcs& out, int32_t start,
                                std::vector<int32_t>& remaining,
                                std::vector<int32_t>& cursor) {
  std::vector<int32_t> circuit;
  std::vector<int32_t> arc_stack;
  std::vector<int32_t> node_stack = {start};
  while (!node_stack.empty()) {
    const int32_t v = node_stack.back();
    int32_t& c = cursor[static_cast<size_t>(v)];
    while (c < out.end(v) &&
           remaining[static_cast<size_t>(out.arcs[static_cast<size_t>(c)])] ==
               0) {
      ++c;
    }
    if (c < out.end(v)) {
      const int32_t a = out.arcs[static_cast<size_t>(c)];
      --remaining[static_cast<size_t>(a)];
      arc_stack.push_back(a);
      node_stack.push_back(graph.arcs[static_cast<size_t>(a)].head);
    } else {
      node_stack.pop_back();
      if (!arc_stack.empty()) {
        circuit.push_back(arc_stack.back());
        arc_stack.pop_back();
      }
    }
  }
  std::reverse(circuit.begin(), circuit.end());
  return circuit;
}

std::vector<int32_t> InitialCursor(const OutArcs& out, int32_t num_nodes) {
  return std::vector<int32_t>(out.offsets.begin(),
                              out.offsets.begin() + num_nodes);
}

void CheckCosts(const CoverageGraph& graph) {
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    const double c = graph.arcs[static_cast<size_t>(a)].cost;
    if (!std::isfinite(c) || c < 0.0) {
      std::ostringstream s;
      s << "arc " << a << " has cost " << c
        << " (shortest paths need finite costs >= 0)";
      throw InputError(s.str());
    }
  }
}

void CheckClosedSubtour(const CoverageGraph& graph,
                        const std::vector<int32_t>& arcs, size_t index) {
  const std::string where = "subtour " + std::to_string(index);
  if (arcs.empty()) throw InputError(where + " is empty");
  for (const int32_t a : arcs) CheckArcId(graph, a, where);
  for (size_t i = 0; i < arcs.size(); ++i) {
    const int32_t a = arcs[i];
    const int32_t b = arcs[(i + 1) % arcs.size()];
    if (graph.arcs[static_cast<size_t>(a)].head !=
        graph.arcs[static_cast<size_t>(b)].tail) {
      throw InputError(where + " is not a closed walk: arc " +
                       std::to_string(a) + " ends at node " +
                       std::to_string(graph.arcs[static_cast<size_t>(a)].head) +
                       " but the next arc " + std::to_string(b) +
                       " starts at node " +
                       std::to_string(graph.arcs[static_cast<size_t>(b)].tail));
    }
  }
}

void AppendRotated(const std::vector<int32_t>& arcs, int32_t first,
                   std::vector<int32_t>& walk) {
  walk.insert(walk.end(), arcs.begin() + first, arcs.end());
  walk.insert(walk.end(), arcs.begin(), arcs.begin() + first);
}

std::vector<char> ObservedBy(const CoverageGraph& graph,
                             const std::vector<int32_t>& arcs) {
  std::vector<char> seen(static_cast<size_t>(std::max(graph.num_targets, 0)),
                         0);
  for (const int32_t a : arcs) {
    CheckArcId(graph, a, "walk");
    for (const int32_t k : graph.Observations(a)) {
      seen[static_cast<size_t>(k)] = 1;
    }
  }
  return seen;
}

}  // namespace

double WalkCost(const CoverageGraph& graph, const std::vector<int32_t>& arcs) {
  double cost = 0.0;
  for (const int32_t a : arcs) {
    CheckArcId(graph, a, "walk");
    cost += graph.arcs[static_cast<size_t>(a)].cost;
  }
  return cost;
}

void CheckBalanced(const CoverageGraph& graph,
                   const std::vector<int32_t>& use) {
  CheckUseShape(graph, use);
  const size_t n = static_cast<size_t>(graph.num_nodes());
  std::vector<int64_t> in(n, 0), out(n, 0);
  for (size_t a = 0; a < use.size(); ++a) {
    out[static_cast<size_t>(graph.arcs[a].tail)] += use[a];
    in[static_cast<size_t>(graph.arcs[a].head)] += use[a];
  }
  for (size_t i = 0; i < n; ++i) {
    if (in[i] != out[i]) {
      throw InputError("use vector is not balanced at node " +
                       std::to_string(i) + ": in-use " +
                       std::to_string(in[i]) + " != out-use " +
                       std::to_string(out[i]));
    }
  }
}

std::vector<std::vector<int32_t>> SplitSubtours(
    const CoverageGraph& graph, const std::vector<int32_t>& use) {
  CheckBalanced(graph, use);
  const OutArcs out(graph, /*forward=*/true);
  std::vector<int32_t> remaining = use;
  std::vector<int32_t> cursor = InitialCursor(out, graph.num_nodes());
  std::vector<std::vector<int32_t>> subtours;
  // Under balance, every arc use reachable from a start node is on its
  // circuit, so a component is consumed by the Hierholzer run that first
  // touches it.
  if (graph.depot >= 0 && graph.depot < graph.num_nodes()) {
    std::vector<int32_t> tour =
        Hierholzer(graph, out, graph.depot, remaining, cursor);
    if (!tour.empty()) subtours.push_back(std::move(tour));
  }
  for (size_t a = 0; a < remaining.size(); ++a) {
    if (remaining[a] == 0) continue;
    std::vector<int32_t> tour =
        Hierholzer(graph, out, graph.arcs[a].tail, remaining, cursor);
    CW_CHECK(!tour.empty(), "Hierholzer consumed nothing from an arc in use");
    subtours.push_back(std::move(tour));
  }
  return subtours;
}

Walk MapWalkArcs(const Walk& walk, const std::vector<int32_t>& arc_of) {
  Walk out;
  out.cost = walk.cost;
  out.arcs.reserve(walk.arcs.size());
  for (const int32_t a : walk.arcs) {
    out.arcs.push_back(arc_of[static_cast<size_t>(a)]);
  }
  return out;
}

Walk ExtractWalk(const CoverageGraph& graph, const std::vector<int32_t>& use) {
  CheckBalanced(graph, use);
  if (graph.depot < 0 || graph.depot >= graph.num_nodes()) {
    throw InputError("depot " + std::to_string(graph.depot) +
                     " is not a graph node");
  }
  const OutArcs out(graph, /*forward=*/true);
  std::vector<int32_t> remaining = use;
  std::vector<int32_t> cursor = InitialCursor(out, graph.num_nodes());
  Walk walk;
  walk.arcs = Hierholzer(graph, out, graph.depot, remaining, cursor);
  for (size_t a = 0; a < remaining.size(); ++a) {
    if (remaining[a] != 0) {
      throw InputError("use vector is not connected through the depot (node " +
                       std::to_string(graph.depot) + "): arc " +
                       std::to_string(a) + " (node " +
                       std::to_string(graph.arcs[a].tail) + " -> " +
                       std::to_string(graph.arcs[a].head) +
                       ") is in use but not reachable from the depot");
    }
  }
  walk.cost = WalkCost(graph, walk.arcs);
  return walk;
}

const char* ConnectSubtoursStatusName(ConnectSubtoursStatus status) {
  switch (status) {
    case ConnectSubtoursStatus::kConnected:
      return "connected";
    case ConnectSubtoursStatus::kUnreachable:
      return "unreachable";
  }
  return "unknown";
}

std::string ConnectSubtoursResult::BriefReport() const {
  std::ostringstream s;
  s << "connect_subtours: " << ConnectSubtoursStatusName(status)
    << ", cost " << walk.cost << " (subtours " << subtour_cost
    << ", connecting " << connecting_cost << "), steps " << total_steps
    << " (subtours " << subtour_steps << ")";
  return s.str();
}

std::string ConnectSubtoursResult::FullReport() const {
  std::ostringstream s;
  s << "CONNECT_SUBTOURS\n"
    << "  status:           " << ConnectSubtoursStatusName(status) << "\n"
    << "  message:          " << message << "\n"
    << "  subtours run:     " << subtour_order.size() << "\n"
    << "  walk cost:        " << walk.cost << " m\n"
    << "  subtour cost:     " << subtour_cost << " m\n"
    << "  connecting cost:  " << connecting_cost << " m\n"
    << "  steps (subtours): " << subtour_steps << "\n"
    << "  steps (path):     " << total_steps << "\n";
  return s.str();
}

ConnectSubtoursResult ConnectSubtours(
    const CoverageGraph& graph,
    const std::vector<std::vector<int32_t>>& subtours) {
  if (graph.depot < 0 || graph.depot >= graph.num_nodes()) {
    throw InputError("depot " + std::to_string(graph.depot) +
                     " is not a graph node");
  }
  for (size_t i = 0; i < subtours.size(); ++i) {
    CheckClosedSubtour(graph, subtours[i], i);
  }
  CheckCosts(graph);

  internal::ShortestPaths paths(graph, /*forward=*/true);
  // Node -> subtours passing it, each with the position of its first arc
  // leaving the node (for the rotation).
  const size_t n = static_cast<size_t>(graph.num_nodes());
  std::vector<std::vector<std::pair<int32_t, int32_t>>> at_node(n);
  for (size_t i = 0; i < subtours.size(); ++i) {
    for (size_t p = 0; p < subtours[i].size(); ++p) {
      const int32_t v =
          graph.arcs[static_cast<size_t>(subtours[i][p])].tail;
      auto& entries = at_node[static_cast<size_t>(v)];
      if (entries.empty() ||
          entries.back().first != static_cast<int32_t>(i)) {
        entries.emplace_back(static_cast<int32_t>(i), static_cast<int32_t>(p));
      }
    }
  }

  ConnectSubtoursResult result;
  std::vector<char> visited(subtours.size(), 0);
  std::vector<int32_t> arcs;
  auto run_subtour = [&](int32_t index, int32_t first) {
    const std::vector<int32_t>& tour = subtours[static_cast<size_t>(index)];
    AppendRotated(tour, first, arcs);
    result.connecting.resize(arcs.size(), 0);
    visited[static_cast<size_t>(index)] = 1;
    result.subtour_order.push_back(index);
    result.subtour_steps += static_cast<int64_t>(tour.size());
    result.subtour_cost += WalkCost(graph, tour);
  };
  auto travel = [&](const std::vector<int32_t>& path) {
    arcs.insert(arcs.end(), path.begin(), path.end());
    result.connecting.resize(arcs.size(), 1);
    result.connecting_cost += WalkCost(graph, path);
  };
  auto fail = [&](const std::string& message) {
    result.status = ConnectSubtoursStatus::kUnreachable;
    result.message = message;
    result.walk = Walk{};
    result.connecting.clear();
    return result;
  };

  int32_t position = graph.depot;
  const auto& at_depot = at_node[static_cast<size_t>(graph.depot)];
  if (!at_depot.empty()) {
    run_subtour(at_depot.front().first, at_depot.front().second);
  }
  while (result.subtour_order.size() < subtours.size()) {
    paths.Run(position);
    // Nearest node of an unvisited subtour; ties by node id, then subtour.
    int32_t best_node = -1;
    int32_t best_subtour = -1;
    int32_t best_first = -1;
    for (size_t v = 0; v < n; ++v) {
      const double d = paths.Distance(static_cast<int32_t>(v));
      if (d == kInf) continue;
      if (best_node >= 0 && !(d < paths.Distance(best_node))) {
        continue;
      }
      for (const auto& [index, first] : at_node[v]) {
        if (visited[static_cast<size_t>(index)]) continue;
        best_node = static_cast<int32_t>(v);
        best_subtour = index;
        best_first = first;
        break;
      }
    }
    if (best_node < 0) {
      std::string unreached;
      for (size_t i = 0; i < subtours.size(); ++i) {
        if (!visited[i]) {
          unreached += (unreached.empty() ? "" : ", ") + std::to_string(i);
        }
      }
      return fail("no unvisited subtour is reachable from node " +
                  std::to_string(position) + " (unvisited subtours: " +
                  unreached + ")");
    }
    travel(paths.Path(best_node));
    position = best_node;
    run_subtour(best_subtour, best_first);
  }
  if (position != graph.depot) {
    paths.Run(position);
    if (paths.Distance(graph.depot) == kInf) {
      return fail("the depot (node " + std::to_string(graph.depot) +
                  ") is not reachable from node " + std::to_string(position));
    }
    travel(paths.Path(graph.depot));
  }
  result.total_steps = static_cast<int64_t>(arcs.size());
  result.walk.cost = WalkCost(graph, arcs);
  result.walk.arcs = std::move(arcs);
  std::ostringstream s;
  s << "joined " << subtours.size() << " subtours, connecting cost "
    << result.connecting_cost;
  result.message = s.str();
  return result;
}

int32_t CountCoveredTargets(const CoverageGraph& graph, const Walk& walk) {
  const std::vector<char> seen = ObservedBy(graph, walk.arcs);
  return static_cast<int32_t>(std::count(seen.begin(), seen.end(), 1));
}

std::vector<int32_t> UncoveredObservableTargets(const CoverageGraph& graph,
                                                const Walk& walk) {
  std::vector<int32_t> all(static_cast<size_t>(graph.num_arcs()));
  std::iota(all.begin(), all.end(), 0);
  const std::vector<char> observable = ObservedBy(graph, all);
  const std::vector<char> seen = ObservedBy(graph, walk.arcs);
  std::vector<int32_t> missing;
  for (size_t k = 0; k < seen.size(); ++k) {
    if (observable[k] && !seen[k]) missing.push_back(static_cast<int32_t>(k));
  }
  return missing;
}

bool CoversAllObservable(const CoverageGraph& graph, const Walk& walk) {
  return UncoveredObservableTargets(graph, walk).empty();
}

}  // namespace coverwalk
