// Primal heuristics for the postman problem (DESIGN.md "Path-finding"): turn
// a fractional LP point x of IP (1) (or of the branch-and-cut's relaxations,
// x_a >= 0 per arc) into a feasible integral solution, and shorten closed
// walks without losing coverage.
//
// RoundToCoveringWalk runs, in order:
//   a. rounding:  use_a = max(1, round(x_a)) for x_a >= rounding_threshold
//                 (within `tolerance`), 0 otherwise;
//   b. coverage repair (greedy set cover): while an observable target is
//      uncovered, add one use of the arc with the smallest
//        c_a / (number of uncovered targets that a observes),
//      ties by larger x_a (smaller 1 - x_a), then lower arc id. Lazy greedy
//      (gains only shrink), so it picks exactly what the eager rule picks;
//   c. flow balancing, exact: with e_i = in-use(i) - out-use(i), nodes with
//      e_i > 0 must be left e_i more times and nodes with e_i < 0 entered
//      -e_i more times. The cheapest integral set of added arc uses that
//      balances every node is a min-cost flow on the graph's arcs
//      (uncapacitated, cost c_a) from the surplus to the deficit nodes,
//      which equals the transportation problem over shortest-path distances.
//      Solved by successive shortest paths (Dijkstra with potentials from a
//      super source; ties by node id), so it is optimal and deterministic;
//   d. subtour joining: SplitSubtours, then ConnectSubtours (Algorithm 5,
//      walk.h), giving one closed walk through the depot;
//   e. ImproveWalk (optional).
// The stages only add arc uses until e., so the walk covers every target
// observed by some arc of the graph. The only expected failure is
// unreachability (a graph that is not strongly connected): status kFailed.
//
// RoundToCoveringCirculation runs a.-c. and, if the depot is not left yet,
// adds the cheapest closed cycle through the depot (min over out-arcs a of
// the depot of c_a + dist(head(a), depot)). Its `use` is a feasible point of
// IP (1): integral, balanced, covering, with out-use(depot) >= 1 (when the
// depot has a cycle at all). It may have several subtours.
//
// ImproveWalk (see its comment) removes redundant closed sub-walks and
// replaces segments by shorter paths when coverage stays complete.
//
// Complexity (n nodes, m arcs, W = walk length, L = max_segment_length,
// o = observations per arc, F = total imbalance after b.):
//   a.  O(m);
//   b.  O(sum of observation set sizes * log m) (lazy greedy heap);
//   c.  O(augmentations * (n + m) log n), augmentations <= F + number of
//       cancelled arc flows, typically about the number of surplus nodes;
//   d.  ConnectSubtours: one Dijkstra per subtour, O(subtours (n + m) log n);
//   e.  per pass O(W * (scan length) * o) for the loop scan, where a scan
//       from position i stops at the first arc that holds the last cover of
//       a target (so usually short; at most W), plus W bounded Dijkstras
//       (radius = cost of the next L arcs) and O(W * L * o) for shortcuts.
//       At most max_passes passes. For W ~ 1000 a pass is well below a
//       second on paper-scale graphs.
//
// Errors: x of the wrong size, non-finite, below -tolerance or above 1e6,
// a depot that is not a node, negative or non-finite arc costs, invalid
// options and (ImproveWalk) a walk that is not closed at the depot throw
// coverwalk::InputError. The other CoverageGraph invariants (sorted,
// in-range observation sets) are assumed (CoverageGraph::Validate): these
// run inside the branch-and-cut's loop, so they do not re-validate the
// graph. Everything is deterministic (ties by ids).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "solvers/walk.h"

namespace coverwalk {

struct ImproveWalkOptions {
  // Improvement passes, >= 0 (0 returns the walk unchanged). Each pass
  // collects candidates on the current walk and applies non-overlapping
  // ones; the loop stops early when a pass changes nothing.
  int max_passes = 50;
  // Longest segment (in arcs) that may be replaced by a shortest path
  // between its end nodes, >= 0; 0 disables shortcuts (loop removal is not
  // bounded by this).
  int max_segment_length = 32;

  bool IsValid(std::string* error) const;
};

struct PostmanHeuristicOptions {
  // Arcs with x_a >= rounding_threshold (minus `tolerance`) seed the
  // rounding with max(1, round(x_a)) uses; in (0, 1].
  double rounding_threshold = 0.5;
  // Slack for comparisons with x (unitless), in [0, 0.5): x_a in
  // [-tolerance, 0) is read as 0 (LP solvers leave ~1e-9 near-zeros).
  double tolerance = 1e-6;
  // Run ImproveWalk on the joined walk (RoundToCoveringWalk only).
  bool improve_walk = true;
  ImproveWalkOptions improvement;

  bool IsValid(std::string* error) const;
};

enum class PostmanHeuristicStatus {
  kFound,   // a feasible solution (walk or circulation)
  kFailed,  // no solution: some node cannot be reached (see message)
};
const char* PostmanHeuristicStatusName(PostmanHeuristicStatus status);

// What each stage added (arc uses and their cost, m).
struct RoundingStages {
  int64_t rounded_arc_uses = 0;  // a.
  double rounded_cost = 0.0;
  int32_t repair_arcs = 0;  // b. (one use each)
  double repair_cost = 0.0;
  int32_t imbalanced_nodes = 0;    // c. nodes with in-use != out-use
                                   // after b.
  int64_t balancing_arc_uses = 0;  // c.
  double balancing_cost = 0.0;
};

struct ImproveWalkStats {
  int32_t passes = 0;         // passes run (the last may change nothing)
  int32_t removed_loops = 0;  // closed sub-walks dropped
  int32_t shortcuts = 0;      // segments replaced by a shorter path
  int64_t removed_arcs = 0;   // arcs before - arcs after
  double cost_before = 0.0;   // m
  double cost_after = 0.0;    // m
};

struct PostmanCirculationResult {
  PostmanHeuristicStatus status = PostmanHeuristicStatus::kFailed;
  std::string message;
  // Integral, balanced arc-use vector (one entry per arc); empty unless
  // kFound.
  std::vector<int32_t> use;
  double cost = 0.0;            // m, sum_a c_a use_a
  int32_t covered_targets = 0;  // targets observed by an arc in use
  RoundingStages stages;
  int64_t depot_cycle_arc_uses = 0;  // arcs of the added depot cycle
  double depot_cycle_cost = 0.0;     // m

  std::string BriefReport() const;  // one line
  std::string FullReport() const;
};

struct PostmanHeuristicResult {
  PostmanHeuristicStatus status = PostmanHeuristicStatus::kFailed;
  std::string message;
  Walk walk;  // closed at the depot; empty unless kFound (or nothing to see)
  double cost = 0.0;            // m, = walk.cost = WalkCost(walk.arcs)
  int32_t covered_targets = 0;  // CountCoveredTargets(graph, walk)
  RoundingStages stages;
  int32_t subtours = 0;          // d. subtours of the balanced use vector
  double connecting_cost = 0.0;  // d. m, ConnectSubtours' connecting arcs
  double joined_cost = 0.0;      // m, walk cost after d., before e.
  ImproveWalkStats improvement;  // e. (zeros when not run)

  std::string BriefReport() const;  // one line
  std::string FullReport() const;
};

// Stages a.-e. above. `x` has one entry per arc.
PostmanHeuristicResult RoundToCoveringWalk(
    const CoverageGraph& graph, std::span<const double> x,
    const PostmanHeuristicOptions& options = {});

// Stages a.-c. plus the depot cycle: a feasible integral point of IP (1).
PostmanCirculationResult RoundToCoveringCirculation(
    const CoverageGraph& graph, std::span<const double> x,
    const PostmanHeuristicOptions& options = {});

// Shortens a closed walk at the depot while keeping every target it covers
// covered (it may cover more; it never covers less) and never raising the
// cost (if round-off ever made the result dearer, the input is returned).
//
// With v_0 .. v_W the walk's node sequence (v_0 = v_W = depot) and cnt(k)
// the number of walk arcs observing target k, a segment a_i .. a_{j-1}
// (i < j) may be replaced by a path P from v_i to v_j when, for every k it
// observes, cnt(k) - cnt_segment(k) + cnt_P(k) >= 1:
//   - loops: v_i = v_j and P empty (removing a closed sub-walk). From every
//     i, the longest removable loop is a candidate (it is the dearest, costs
//     being >= 0); no length bound;
//   - shortcuts: j - i <= max_segment_length, P the shortest path (Dijkstra,
//     ties by node id) from v_i to v_j, strictly cheaper than the segment.
// A pass takes the best candidate per start i (largest saving), sorts them
// by saving (descending, ties by lower i), applies them in that order while
// skipping candidates that overlap an applied one or no longer keep
// coverage against the updated counts, and rebuilds the walk. Passes repeat
// until one applies nothing (or max_passes). `stats` may be null.
Walk ImproveWalk(const CoverageGraph& graph, const Walk& walk,
                 const ImproveWalkOptions& options = {},
                 ImproveWalkStats* stats = nullptr);

}  // namespace coverwalk
