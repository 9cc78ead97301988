#include "solvers/postman_heuristics.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>
#include <tuple>
#include <utility>

#include "core/check.h"
#include "core/errors.h"
#include "solvers/shortest_paths.h"

namespace coverwalk {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Largest x_a accepted: no sensible relaxation travels an arc a million
// times, and use counts stay far from int32 overflow.
constexpr double kMaxX = 1e6;

size_t Index(int32_t i) { return static_cast<size_t>(i); }

using internal::ShortestPaths;

void CheckGraph(const CoverageGraph& graph, const std::string& where) {
  if (graph.depot < 0 || graph.depot >= graph.num_nodes()) {
    throw InputError(where + ": depot " + std::to_string(graph.depot) +
                     " is not a graph node (graph has " +
                     std::to_string(graph.num_nodes()) + " nodes)");
  }
  if (graph.observation_offsets.size() != graph.arcs.size() + 1) {
    throw InputError(where + ": graph has " +
                     std::to_string(graph.observation_offsets.size()) +
                     " observation offsets, expected num_arcs + 1 = " +
                     std::to_string(graph.arcs.size() + 1));
  }
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    const GraphArc& arc = graph.arcs[Index(a)];
    if (!std::isfinite(arc.cost) || arc.cost < 0.0) {
      std::ostringstream s;
      s << where << ": arc " << a << " has cost " << arc.cost
        << " (expected a finite cost >= 0)";
      throw InputError(s.str());
    }
    if (arc.tail < 0 || arc.tail >= graph.num_nodes() || arc.head < 0 ||
        arc.head >= graph.num_nodes()) {
      throw InputError(where + ": arc " + std::to_string(a) + " (" +
                       std::to_string(arc.tail) + " -> " +
                       std::to_string(arc.head) + ") has an end outside [0, " +
                       std::to_string(graph.num_nodes()) + ")");
    }
  }
}

void CheckOptions(const PostmanHeuristicOptions& options,
                  const std::string& where) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(where + ": " + error);
}

void CheckX(const CoverageGraph& graph, std::span<const double> x,
            double tolerance, const std::string& where) {
  if (x.size() != graph.arcs.size()) {
    throw InputError(where + ": x has " + std::to_string(x.size()) +
                     " entries, expected one per arc (" +
                     std::to_string(graph.arcs.size()) + ")");
  }
  for (size_t a = 0; a < x.size(); ++a) {
    if (!std::isfinite(x[a]) || x[a] < -tolerance || x[a] > kMaxX) {
      std::ostringstream s;
      s << where << ": x[" << a << "] = " << x[a]
        << "; expected a finite value in [-tolerance, " << kMaxX
        << "] (tolerance " << tolerance << ")";
      throw InputError(s.str());
    }
  }
}

double UseCost(const CoverageGraph& graph, const std::vector<int32_t>& use) {
  double cost = 0.0;
  for (size_t a = 0; a < use.size(); ++a) {
    cost += graph.arcs[a].cost * use[a];
  }
  return cost;
}

// Stage a.
std::vector<int32_t> Round(const CoverageGraph& graph,
                           std::span<const double> x,
                           const PostmanHeuristicOptions& options,
                           RoundingStages& stages) {
  std::vector<int32_t> use(graph.arcs.size(), 0);
  for (size_t a = 0; a < use.size(); ++a) {
    if (x[a] >= options.rounding_threshold - options.tolerance) {
      use[a] = std::max<int32_t>(1, static_cast<int32_t>(std::llround(x[a])));
      stages.rounded_arc_uses += use[a];
      stages.rounded_cost += graph.arcs[a].cost * use[a];
    }
  }
  return use;
}

// Stage b: lazy greedy set cover of the observable targets not yet covered.
void RepairCoverage(const CoverageGraph& graph, std::span<const double> x,
                    std::vector<int32_t>& use, RoundingStages& stages) {
  const size_t num_targets = Index(std::max(graph.num_targets, 0));
  std::vector<char> covered(num_targets, 0);
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    if (use[Index(a)] == 0) continue;
    for (const int32_t k : graph.Observations(a)) covered[Index(k)] = 1;
  }
  auto gain_of = [&](int32_t a) {
    int32_t gain = 0;
    for (const int32_t k : graph.Observations(a)) gain += !covered[Index(k)];
    return gain;
  };
  // Key (ratio, -x_a, arc): smallest first. Gains only shrink, so a stored
  // key is a lower bound of the arc's current key.
  using Key = std::tuple<double, double, int32_t>;
  std::priority_queue<Key, std::vector<Key>, std::greater<>> heap;
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    const int32_t gain = gain_of(a);
    if (gain > 0) {
      heap.emplace(graph.arcs[Index(a)].cost / gain, -x[Index(a)], a);
    }
  }
  while (!heap.empty()) {
    const auto [ratio, neg_x, a] = heap.top();
    heap.pop();
    const int32_t gain = gain_of(a);
    if (gain == 0) continue;
    const double current = graph.arcs[Index(a)].cost / gain;
    if (current != ratio) {
      heap.emplace(current, neg_x, a);
      continue;
    }
    ++use[Index(a)];
    ++stages.repair_arcs;
    stages.repair_cost += graph.arcs[Index(a)].cost;
    for (const int32_t k : graph.Observations(a)) covered[Index(k)] = 1;
  }
}

// Stage c: min-cost flow by successive shortest paths on the residual
// network of the graph's arcs (uncapacitated) plus a super source feeding
// the surplus nodes and a super sink draining the deficit nodes. Returns ""
// or the reason for failure.
std::string Balance(const CoverageGraph& graph, std::vector<int32_t>& use,
                    RoundingStages& stages) {
  const int32_t n = graph.num_nodes();
  std::vector<int64_t> excess(Index(n), 0);  // in - out
  for (size_t a = 0; a < use.size(); ++a) {
    excess[Index(graph.arcs[a].head)] += use[a];
    excess[Index(graph.arcs[a].tail)] -= use[a];
  }
  int64_t total = 0;
  for (int32_t i = 0; i < n; ++i) {
    if (excess[Index(i)] != 0) ++stages.imbalanced_nodes;
    if (excess[Index(i)] > 0) total += excess[Index(i)];
  }
  if (total == 0) return "";

  struct Edge {
    int32_t to;
    int64_t cap;
    double cost;
  };
  constexpr int64_t kUnbounded = int64_t{1} << 60;
  const int32_t source = n;
  const int32_t sink = n + 1;
  const int32_t num_vertices = n + 2;
  std::vector<Edge> edges;
  std::vector<int32_t> edge_tail;
  auto add_edge = [&](int32_t from, int32_t to, int64_t cap, double cost) {
    edges.push_back({to, cap, cost});
    edge_tail.push_back(from);
    edges.push_back({from, 0, -cost});
    edge_tail.push_back(to);
  };
  // Edge 2a is arc a, 2a + 1 its residual reverse.
  for (const GraphArc& arc : graph.arcs) {
    add_edge(arc.tail, arc.head, kUnbounded, arc.cost);
  }
  for (int32_t i = 0; i < n; ++i) {
    if (excess[Index(i)] > 0) add_edge(source, i, excess[Index(i)], 0.0);
    if (excess[Index(i)] < 0) add_edge(i, sink, -excess[Index(i)], 0.0);
  }
  // CSR of edges by tail, ascending edge id.
  std::vector<int32_t> offsets(Index(num_vertices) + 1, 0);
  for (const int32_t t : edge_tail) ++offsets[Index(t) + 1];
  for (size_t i = 1; i < offsets.size(); ++i) offsets[i] += offsets[i - 1];
  std::vector<int32_t> out(edges.size());
  {
    std::vector<int32_t> next(offsets.begin(), offsets.end() - 1);
    for (size_t e = 0; e < edges.size(); ++e) {
      out[Index(next[Index(edge_tail[e])]++)] = static_cast<int32_t>(e);
    }
  }

  // Potentials keep reduced costs >= 0 (all costs start >= 0). After a run
  // stopped at the sink, pi += min(dist, dist(sink)) keeps them so.
  std::vector<double> pi(Index(num_vertices), 0.0);
  std::vector<double> dist(Index(num_vertices));
  std::vector<int32_t> pred(Index(num_vertices));
  std::vector<char> done(Index(num_vertices));
  int64_t remaining = total;
  while (remaining > 0) {
    std::fill(dist.begin(), dist.end(), kInf);
    std::fill(pred.begin(), pred.end(), -1);
    std::fill(done.begin(), done.end(), 0);
    using Entry = std::pair<double, int32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
    dist[Index(source)] = 0.0;
    heap.emplace(0.0, source);
    while (!heap.empty()) {
      const auto [d, v] = heap.top();
      heap.pop();
      if (done[Index(v)]) continue;
      done[Index(v)] = 1;
      if (v == sink) break;
      for (int32_t i = offsets[Index(v)]; i < offsets[Index(v) + 1]; ++i) {
        const int32_t e = out[Index(i)];
        const Edge& edge = edges[Index(e)];
        if (edge.cap == 0) continue;
        const double reduced =
            std::max(0.0, edge.cost + pi[Index(v)] - pi[Index(edge.to)]);
        const double nd = d + reduced;
        if (nd < dist[Index(edge.to)]) {
          dist[Index(edge.to)] = nd;
          pred[Index(edge.to)] = e;
          heap.emplace(nd, edge.to);
        }
      }
    }
    if (!done[Index(sink)]) {
      for (int32_t i = offsets[Index(source)]; i < offsets[Index(source) + 1];
           ++i) {
        const Edge& edge = edges[Index(out[Index(i)])];
        if (edge.cap > 0) {
          return "balancing: node " + std::to_string(edge.to) + " is entered " +
                 std::to_string(edge.cap) +
                 " more time(s) than it is left, but no path from it reaches "
                 "a node that is left more often than entered (the graph is "
                 "not strongly connected)";
        }
      }
      CW_CHECK(false, "sink unreachable but no supply left");
    }
    const double dist_sink = dist[Index(sink)];
    for (size_t v = 0; v < pi.size(); ++v) {
      pi[v] += std::min(dist[v], dist_sink);
    }
    int64_t push = remaining;
    for (int32_t v = sink; v != source;) {
      const int32_t e = pred[Index(v)];
      push = std::min(push, edges[Index(e)].cap);
      v = edge_tail[Index(e)];
    }
    CW_CHECK(push > 0, "augmenting path without capacity");
    for (int32_t v = sink; v != source;) {
      const int32_t e = pred[Index(v)];
      edges[Index(e)].cap -= push;
      edges[Index(e ^ 1)].cap += push;
      v = edge_tail[Index(e)];
    }
    remaining -= push;
  }
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    const int64_t flow = edges[Index(2 * a + 1)].cap;
    if (flow == 0) continue;
    use[Index(a)] += static_cast<int32_t>(flow);
    stages.balancing_arc_uses += flow;
    stages.balancing_cost += graph.arcs[Index(a)].cost * flow;
  }
  return "";
}

int32_t CountCoveredByUse(const CoverageGraph& graph,
                          const std::vector<int32_t>& use) {
  std::vector<char> seen(Index(std::max(graph.num_targets, 0)), 0);
  int32_t count = 0;
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    if (use[Index(a)] == 0) continue;
    for (const int32_t k : graph.Observations(a)) {
      if (!seen[Index(k)]) {
        seen[Index(k)] = 1;
        ++count;
      }
    }
  }
  return count;
}

// Stages a.-c.; returns "" or the reason for failure.
std::string RoundRepairBalance(const CoverageGraph& graph,
                               std::span<const double> x,
                               const PostmanHeuristicOptions& options,
                               std::vector<int32_t>& use,
                               RoundingStages& stages) {
  use = Round(graph, x, options, stages);
  RepairCoverage(graph, x, use, stages);
  return Balance(graph, use, stages);
}

void CheckClosedAtDepot(const CoverageGraph& graph, const Walk& walk) {
  const std::string where = "ImproveWalk";
  for (size_t i = 0; i < walk.arcs.size(); ++i) {
    const int32_t a = walk.arcs[i];
    if (a < 0 || a >= graph.num_arcs()) {
      throw InputError(where + ": walk arc " + std::to_string(i) + " has id " +
                       std::to_string(a) + " outside [0, " +
                       std::to_string(graph.num_arcs()) + ")");
    }
  }
  if (walk.arcs.empty()) return;
  const int32_t first_tail = graph.arcs[Index(walk.arcs.front())].tail;
  if (first_tail != graph.depot) {
    throw InputError(where + ": walk starts at node " +
                     std::to_string(first_tail) + ", not at the depot " +
                     std::to_string(graph.depot));
  }
  for (size_t i = 0; i < walk.arcs.size(); ++i) {
    const int32_t head = graph.arcs[Index(walk.arcs[i])].head;
    const int32_t next = i + 1 < walk.arcs.size()
                             ? graph.arcs[Index(walk.arcs[i + 1])].tail
                             : graph.depot;
    if (head != next) {
      throw InputError(where + ": walk is not closed at the depot: arc " +
                       std::to_string(walk.arcs[i]) + " (position " +
                       std::to_string(i) + ") ends at node " +
                       std::to_string(head) + " but the walk goes on " +
                       (i + 1 < walk.arcs.size() ? "from" : "to the depot") +
                       " node " + std::to_string(next));
    }
  }
}

// One replacement of walk positions [i, j) by `path`.
struct Candidate {
  int32_t i = 0;
  int32_t j = 0;
  double saving = -1.0;  // m
  std::vector<int32_t> path;
};

// Per-target counters with the list of targets touched since the last
// Clear (each once, in first-touch order), for resets in O(touched).
class TargetCounter {
 public:
  explicit TargetCounter(size_t num_targets)
      : count_(num_targets, 0), listed_(num_targets, 0) {}
  // Adds `delta` to target k's count; returns the new count.
  int32_t Add(int32_t k, int32_t delta) {
    if (!listed_[Index(k)]) {
      listed_[Index(k)] = 1;
      touched_.push_back(k);
    }
    return count_[Index(k)] += delta;
  }
  int32_t Get(int32_t k) const { return count_[Index(k)]; }
  const std::vector<int32_t>& touched() const { return touched_; }
  void Clear() {
    for (const int32_t k : touched_) {
      count_[Index(k)] = 0;
      listed_[Index(k)] = 0;
    }
    touched_.clear();
  }

 private:
  std::vector<int32_t> count_;
  std::vector<char> listed_;
  std::vector<int32_t> touched_;
};

}  // namespace

bool ImproveWalkOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (max_passes < 0) {
    out << "ImproveWalkOptions.max_passes = " << max_passes
        << "; expected a count >= 0";
  } else if (max_segment_length < 0) {
    out << "ImproveWalkOptions.max_segment_length = " << max_segment_length
        << " arcs; expected >= 0 (0 disables shortcuts)";
  }
  if (error != nullptr) *error = out.str();
  return out.str().empty();
}

bool PostmanHeuristicOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (!std::isfinite(rounding_threshold) || rounding_threshold <= 0.0 ||
      rounding_threshold > 1.0) {
    out << "PostmanHeuristicOptions.rounding_threshold = " << rounding_threshold
        << "; expected a value in (0, 1]";
  } else if (!std::isfinite(tolerance) || tolerance < 0.0 || tolerance >= 0.5) {
    out << "PostmanHeuristicOptions.tolerance = " << tolerance
        << "; expected a value in [0, 0.5)";
  } else if (tolerance >= rounding_threshold) {
    out << "PostmanHeuristicOptions.tolerance = " << tolerance
        << " is not below rounding_threshold = " << rounding_threshold;
  } else {
    std::string nested;
    if (!improvement.IsValid(&nested)) {
      out << "PostmanHeuristicOptions.improvement: " << nested;
    }
  }
  if (error != nullptr) *error = out.str();
  return out.str().empty();
}

const char* PostmanHeuristicStatusName(PostmanHeuristicStatus status) {
  switch (status) {
    case PostmanHeuristicStatus::kFound:
      return "found";
    case PostmanHeuristicStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

namespace {

void WriteStages(std::ostream& s, const RoundingStages& st) {
  s << "  rounded:          " << st.rounded_arc_uses << " arc uses, "
    << st.rounded_cost << " m\n"
    << "  repair:           " << st.repair_arcs << " arcs, " << st.repair_cost
    << " m\n"
    << "  imbalanced nodes: " << st.imbalanced_nodes << "\n"
    << "  balancing:        " << st.balancing_arc_uses << " arc uses, "
    << st.balancing_cost << " m\n";
}

}  // namespace

std::string PostmanCirculationResult::BriefReport() const {
  std::ostringstream s;
  s << "round_to_covering_circulation: " << PostmanHeuristicStatusName(status)
    << ", cost " << cost << " (rounded " << stages.rounded_cost << ", repair "
    << stages.repair_cost << ", balancing " << stages.balancing_cost
    << ", depot cycle " << depot_cycle_cost << "), covered " << covered_targets;
  return s.str();
}

std::string PostmanCirculationResult::FullReport() const {
  std::ostringstream s;
  s << "ROUND_TO_COVERING_CIRCULATION\n"
    << "  status:           " << PostmanHeuristicStatusName(status) << "\n"
    << "  message:          " << message << "\n"
    << "  cost:             " << cost << " m\n"
    << "  covered targets:  " << covered_targets << "\n";
  WriteStages(s, stages);
  s << "  depot cycle:      " << depot_cycle_arc_uses << " arcs, "
    << depot_cycle_cost << " m\n";
  return s.str();
}

std::string PostmanHeuristicResult::BriefReport() const {
  std::ostringstream s;
  s << "round_to_covering_walk: " << PostmanHeuristicStatusName(status)
    << ", cost " << cost << " (joined " << joined_cost << ", connecting "
    << connecting_cost << ", improved by "
    << improvement.cost_before - improvement.cost_after << "), "
    << walk.arcs.size() << " steps, covered " << covered_targets;
  return s.str();
}

std::string PostmanHeuristicResult::FullReport() const {
  std::ostringstream s;
  s << "ROUND_TO_COVERING_WALK\n"
    << "  status:           " << PostmanHeuristicStatusName(status) << "\n"
    << "  message:          " << message << "\n"
    << "  cost:             " << cost << " m\n"
    << "  steps:            " << walk.arcs.size() << "\n"
    << "  covered targets:  " << covered_targets << "\n";
  WriteStages(s, stages);
  s << "  subtours:         " << subtours << "\n"
    << "  connecting:       " << connecting_cost << " m\n"
    << "  joined cost:      " << joined_cost << " m\n"
    << "  improvement:      " << improvement.passes << " passes, "
    << improvement.removed_loops << " loops removed, " << improvement.shortcuts
    << " shortcuts, " << improvement.removed_arcs << " arcs fewer, "
    << improvement.cost_before << " -> " << improvement.cost_after << " m\n";
  return s.str();
}

PostmanCirculationResult RoundToCoveringCirculation(
    const CoverageGraph& graph, std::span<const double> x,
    const PostmanHeuristicOptions& options) {
  const std::string where = "RoundToCoveringCirculation";
  CheckOptions(options, where);
  CheckGraph(graph, where);
  CheckX(graph, x, options.tolerance, where);

  PostmanCirculationResult result;
  std::vector<int32_t> use;
  const std::string failure =
      RoundRepairBalance(graph, x, options, use, result.stages);
  if (!failure.empty()) {
    result.message = failure;
    return result;
  }
  int64_t depot_out = 0;
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    if (graph.arcs[Index(a)].tail == graph.depot) depot_out += use[Index(a)];
  }
  if (depot_out == 0) {
    // Cheapest cycle through the depot: an out-arc, then back by a shortest
    // path (distances to the depot by a backward Dijkstra).
    ShortestPaths to_depot(graph, /*forward=*/false);
    to_depot.Run(graph.depot, kInf);
    int32_t best_arc = -1;
    double best = kInf;
    for (int32_t a = 0; a < graph.num_arcs(); ++a) {
      const GraphArc& arc = graph.arcs[Index(a)];
      if (arc.tail != graph.depot) continue;
      const double cycle = arc.cost + to_depot.Distance(arc.head);
      if (cycle < best) {
        best = cycle;
        best_arc = a;
      }
    }
    if (best_arc < 0) {
      result.message = "the depot (node " + std::to_string(graph.depot) +
                       ") lies on no closed cycle (no out-arc from which it "
                       "can be reached again)";
      return result;
    }
    std::vector<int32_t> cycle = {best_arc};
    const std::vector<int32_t> back =
        to_depot.Path(graph.arcs[Index(best_arc)].head);
    cycle.insert(cycle.end(), back.begin(), back.end());
    for (const int32_t a : cycle) {
      ++use[Index(a)];
      ++result.depot_cycle_arc_uses;
      result.depot_cycle_cost += graph.arcs[Index(a)].cost;
    }
  }
  result.status = PostmanHeuristicStatus::kFound;
  result.cost = UseCost(graph, use);
  result.covered_targets = CountCoveredByUse(graph, use);
  result.use = std::move(use);
  std::ostringstream s;
  s << "balanced covering circulation of cost " << result.cost;
  result.message = s.str();
  return result;
}

PostmanHeuristicResult RoundToCoveringWalk(
    const CoverageGraph& graph, std::span<const double> x,
    const PostmanHeuristicOptions& options) {
  const std::string where = "RoundToCoveringWalk";
  CheckOptions(options, where);
  CheckGraph(graph, where);
  CheckX(graph, x, options.tolerance, where);

  PostmanHeuristicResult result;
  std::vector<int32_t> use;
  const std::string failure =
      RoundRepairBalance(graph, x, options, use, result.stages);
  if (!failure.empty()) {
    result.message = failure;
    return result;
  }
  const std::vector<std::vector<int32_t>> subtours = SplitSubtours(graph, use);
  result.subtours = static_cast<int32_t>(subtours.size());
  ConnectSubtoursResult joined = ConnectSubtours(graph, subtours);
  if (joined.status != ConnectSubtoursStatus::kConnected) {
    result.message = "subtour joining: " + joined.message;
    return result;
  }
  result.connecting_cost = joined.connecting_cost;
  result.joined_cost = joined.walk.cost;
  Walk walk = std::move(joined.walk);
  if (options.improve_walk) {
    walk = ImproveWalk(graph, walk, options.improvement, &result.improvement);
  } else {
    result.improvement.cost_before = walk.cost;
    result.improvement.cost_after = walk.cost;
  }
  result.status = PostmanHeuristicStatus::kFound;
  result.walk = std::move(walk);
  result.cost = result.walk.cost;
  result.covered_targets = CountCoveredTargets(graph, result.walk);
  std::ostringstream s;
  s << "closed covering walk of " << result.walk.arcs.size() << " arcs, cost "
    << result.cost;
  result.message = s.str();
  return result;
}

Walk ImproveWalk(const CoverageGraph& graph, const Walk& walk,
                 const ImproveWalkOptions& options, ImproveWalkStats* stats) {
  const std::string where = "ImproveWalk";
  {
    std::string error;
    if (!options.IsValid(&error)) throw InputError(where + ": " + error);
  }
  CheckGraph(graph, where);
  CheckClosedAtDepot(graph, walk);

  ImproveWalkStats local;
  ImproveWalkStats& st = stats != nullptr ? *stats : local;
  st = ImproveWalkStats{};
  const double input_cost = WalkCost(graph, walk.arcs);
  st.cost_before = input_cost;

  const size_t num_targets = Index(std::max(graph.num_targets, 0));
  const int32_t max_len = options.max_segment_length;
  ShortestPaths paths(graph, /*forward=*/true);
  TargetCounter walk_count(num_targets);        // cnt(k) on the current walk
  TargetCounter segment(num_targets);           // cnt_segment(k)
  TargetCounter delta(num_targets);             // for re-checks when applying
  std::vector<int32_t> stamp(num_targets, -1);  // targets observed by a path
  int32_t stamp_id = 0;

  std::vector<int32_t> arcs = walk.arcs;
  for (int32_t pass = 0; pass < options.max_passes && !arcs.empty(); ++pass) {
    ++st.passes;
    const int32_t w = static_cast<int32_t>(arcs.size());
    std::vector<int32_t> node(Index(w) + 1);
    std::vector<double> prefix(Index(w) + 1, 0.0);
    for (int32_t p = 0; p < w; ++p) {
      const GraphArc& arc = graph.arcs[Index(arcs[Index(p)])];
      node[Index(p)] = arc.tail;
      prefix[Index(p) + 1] = prefix[Index(p)] + arc.cost;
    }
    node[Index(w)] = graph.depot;
    walk_count.Clear();
    for (const int32_t a : arcs) {
      for (const int32_t k : graph.Observations(a)) walk_count.Add(k, 1);
    }

    std::vector<Candidate> candidates;
    std::vector<int32_t> critical;  // targets with cnt_segment = cnt
    for (int32_t i = 0; i < w; ++i) {
      Candidate best;
      const int32_t shortcut_end = i + std::min(w - i, max_len);
      if (max_len > 0) {
        paths.Run(node[Index(i)],
                  prefix[Index(shortcut_end)] - prefix[Index(i)]);
      }
      segment.Clear();
      critical.clear();
      for (int32_t j = i + 1; j <= w; ++j) {
        for (const int32_t k : graph.Observations(arcs[Index(j) - 1])) {
          if (segment.Add(k, 1) == walk_count.Get(k)) critical.push_back(k);
        }
        const double segment_cost = prefix[Index(j)] - prefix[Index(i)];
        if (node[Index(j)] == node[Index(i)]) {
          if (critical.empty() && segment_cost >= best.saving) {
            best.i = i;
            best.j = j;
            best.saving = segment_cost;
            best.path.clear();
          }
        } else if (j <= shortcut_end) {
          const double d = paths.Distance(node[Index(j)]);
          const double eps = 1e-9 * std::max(1.0, segment_cost);
          if (d < segment_cost - eps && segment_cost - d > best.saving) {
            std::vector<int32_t> path = paths.Path(node[Index(j)]);
            const double saving = segment_cost - WalkCost(graph, path);
            if (saving > eps && saving > best.saving) {
              ++stamp_id;
              for (const int32_t a : path) {
                for (const int32_t k : graph.Observations(a)) {
                  stamp[Index(k)] = stamp_id;
                }
              }
              bool keeps = true;
              for (const int32_t k : critical) {
                if (stamp[Index(k)] != stamp_id) {
                  keeps = false;
                  break;
                }
              }
              if (keeps) {
                best.i = i;
                best.j = j;
                best.saving = saving;
                best.path = std::move(path);
              }
            }
          }
        }
        // Critical targets never become uncritical as j grows: past the
        // shortcut range a non-empty set ends the scan.
        if (!critical.empty() && j >= shortcut_end) break;
      }
      if (best.saving >= 0.0) candidates.push_back(std::move(best));
    }
    if (candidates.empty()) break;
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) {
                       if (a.saving != b.saving) return a.saving > b.saving;
                       return a.i < b.i;
                     });

    // Apply non-overlapping candidates that still keep coverage.
    std::vector<char> replaced(Index(w), 0);
    std::vector<int32_t> replacement_at(Index(w), -1);  // candidate index
    int32_t applied = 0;
    for (size_t c = 0; c < candidates.size(); ++c) {
      const Candidate& cand = candidates[c];
      bool overlaps = false;
      for (int32_t p = cand.i; p < cand.j && !overlaps; ++p) {
        overlaps = replaced[Index(p)] != 0;
      }
      if (overlaps) continue;
      delta.Clear();
      for (int32_t p = cand.i; p < cand.j; ++p) {
        for (const int32_t k : graph.Observations(arcs[Index(p)])) {
          delta.Add(k, -1);
        }
      }
      for (const int32_t a : cand.path) {
        for (const int32_t k : graph.Observations(a)) delta.Add(k, 1);
      }
      bool keeps = true;
      for (const int32_t k : delta.touched()) {
        if (walk_count.Get(k) > 0 && walk_count.Get(k) + delta.Get(k) < 1) {
          keeps = false;
          break;
        }
      }
      if (!keeps) continue;
      for (const int32_t k : delta.touched()) {
        if (delta.Get(k) != 0) walk_count.Add(k, delta.Get(k));
      }
      for (int32_t p = cand.i; p < cand.j; ++p) replaced[Index(p)] = 1;
      replacement_at[Index(cand.i)] = static_cast<int32_t>(c);
      ++applied;
      if (cand.path.empty()) {
        ++st.removed_loops;
      } else {
        ++st.shortcuts;
      }
    }
    if (applied == 0) break;
    std::vector<int32_t> next;
    next.reserve(arcs.size());
    for (int32_t p = 0; p < w;) {
      const int32_t c = replacement_at[Index(p)];
      if (c >= 0) {
        const Candidate& cand = candidates[Index(c)];
        next.insert(next.end(), cand.path.begin(), cand.path.end());
        p = cand.j;
      } else {
        next.push_back(arcs[Index(p)]);
        ++p;
      }
    }
    arcs = std::move(next);
  }

  Walk improved;
  improved.cost = WalkCost(graph, arcs);
  improved.arcs = std::move(arcs);
  if (improved.cost > input_cost) {
    // Round-off only (every step saves >= 0): keep the input.
    improved.arcs = walk.arcs;
    improved.cost = input_cost;
  }
  st.removed_arcs = static_cast<int64_t>(walk.arcs.size()) -
                    static_cast<int64_t>(improved.arcs.size());
  st.cost_after = improved.cost;
  return improved;
}

}  // namespace coverwalk
