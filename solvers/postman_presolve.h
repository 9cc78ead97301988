// Presolve for the postman models of DESIGN.md "Path-finding": a reduction of
// a CoverageGraph that keeps the optimum of the exact (connected) problem and
// of IP (1), for the branch-and-cut and the reference solvers to build their
// models from.
//
// 1. Usable arcs. x is a circulation, so an arc a = u -> v can carry flow only
//    if it lies on a directed cycle, i.e. u and v are in the same strongly
//    connected component (SCC); a closed walk through the depot q0 moreover
//    uses only arcs inside q0's SCC. With restrict_to_depot_component (the
//    default) the usable arcs are those with tail and head in q0's SCC; else
//    those with tail and head in one SCC (any). Usable nodes are the ends of
//    usable arcs, plus q0 (always usable).
//      - Exact problem: both choices keep the optimum.
//      - IP (1): only the second keeps the optimum. With the first, IP (1)
//        over the usable arcs forbids subtours in other SCCs, so its optimum
//        can rise (it stays <= the exact optimum): a valid, stronger
//        relaxation of the exact problem, not IP (1) of the graph.
// 2. Coverage rows. For target k observed by at least one usable arc, row
//    A_k = { usable a : k in O_a } (sum_{a in A_k} x_a >= 1, or with usage
//    variables sum y_a >= 1). A target observed only by unusable arcs is
//    unreachable: no closed walk (resp. no circulation) observes it, the
//    problem is infeasible (status kInfeasible, unreachable_targets lists
//    them). A target observed by no arc at all is unobservable (counted; no
//    row, as in BuildPostmanModel).
// 3. Identical rows (A_k = A_l) are merged: one row stands for all of them.
// 4. Dominated rows: if A_l is a strict superset of a kept row A_k, every
//    solution covering k covers l, so row l is implied and dropped. Rows are
//    processed by ascending size and tested only against kept rows; since
//    strict inclusion is transitive, a row that contains any other row
//    contains a kept one, so chains A c B c C keep only A.
// Both reductions only drop implied coverage rows, so they are valid for
// IP (1), for its LP relaxation, and for the exact problem in either form
// (group-cutset cuts over A_k of a kept row stay valid; cuts for a dropped
// target are implied by its implying row's).
//
// Complexity (n nodes, m arcs, T targets, Z = sum_a |O_a| observations, rows
// of length L after merging, freq(a) = number of distinct rows containing
// arc a):
//   SCC (iterative Tarjan)            O(n + m) time and memory, no recursion;
//   building rows                     O(Z + T);
//   merging identical rows (sort)     O(T log T) comparisons of O(L) each;
//   dominance                         every kept row S is indexed under its
//     rarest arc r(S) (min freq, ties by lowest id); row R scans the index
//     lists of its arcs, so S is a candidate for at most freq(r(S)) rows R:
//       candidate pairs <= sum_S min_{a in S} freq(a),
//     each filtered by size and a 64-bit arc signature in O(1), then checked
//     in O(|S|) against a marker array of R. max_dominance_work caps the sum
//     of candidate pairs and arc comparisons (checked before each row, so
//     one row may overshoot it); once it is hit the remaining rows are kept
//     unchecked (always safe) and dominance_work_limit_hit is set.
// The output depends only on the graph and the options (no hashing of
// pointers, no threads): rows are ordered by their smallest target id.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/coverage_graph.h"

namespace coverwalk {

struct PostmanPresolveOptions {
  // true: usable arcs are those inside the depot's SCC (exact problem);
  // false: those inside any SCC (keeps IP (1)'s optimum; see the header).
  bool restrict_to_depot_component = true;
  // Merge targets whose rows have the same arc set into one row.
  bool merge_identical_rows = true;
  // Drop rows whose arc set strictly contains a kept row's arc set.
  bool drop_dominated_rows = true;
  // Cap on the dominance work: candidate row pairs plus arc comparisons
  // (dimensionless count; about 3e8 per second measured here). 0 = no cap.
  // Must be >= 0. Real roadmaps need far less (a 102k-arc, 6k-target
  // ship-stern roadmap: 5.3e4).
  int64_t max_dominance_work = 1'000'000'000;

  bool IsValid(std::string* error) const;
};

enum class PostmanPresolveStatus {
  kReduced,     // no infeasibility found; rows and masks give the reduction
  kInfeasible,  // unreachable targets, or no usable arc leaves the depot
};
const char* PostmanPresolveStatusName(PostmanPresolveStatus status);

struct PostmanPresolveResult {
  PostmanPresolveStatus status = PostmanPresolveStatus::kReduced;
  std::string message;  // names the unreachable targets when infeasible

  // Per arc / node of the graph: 1 when usable (see the header).
  std::vector<uint8_t> arc_usable;
  std::vector<uint8_t> node_usable;
  int32_t num_usable_arcs = 0;
  int32_t num_usable_nodes = 0;
  // Usable arcs leaving the depot (the IP (1) depot row); 0 makes the
  // problem infeasible.
  int32_t num_usable_depot_out_arcs = 0;
  // Strongly connected components of the whole graph.
  int32_t num_components = 0;

  // Kept coverage rows: rows[r] = arc ids (ascending), sum x_a >= 1 over
  // them; row_targets[r] = the targets whose row is exactly rows[r]
  // (ascending, non-empty). Rows are ordered by row_targets[r][0].
  std::vector<std::vector<int32_t>> rows;
  std::vector<std::vector<int32_t>> row_targets;
  // Per target: the row that covers it (its own, merged row), or for a
  // dominated target the kept row that implies it; -1 for unreachable and
  // unobservable targets. Covering every kept row covers every target with
  // row_of_target >= 0.
  std::vector<int32_t> row_of_target;
  // Targets observed by some arc of the graph but by no usable arc,
  // ascending.
  std::vector<int32_t> unreachable_targets;

  int32_t num_observable_targets = 0;    // observed by a usable arc
  int32_t num_unobservable_targets = 0;  // observed by no arc at all
  // Targets folded into another target's identical row (distinct row sets
  // = num_observable_targets - num_merged_rows).
  int32_t num_merged_rows = 0;
  // Distinct row sets dropped as strict supersets of a kept row.
  int32_t num_dominated_rows = 0;
  int64_t dominance_work = 0;  // candidate pairs + arc comparisons done
  bool dominance_work_limit_hit = false;
  double seconds = 0.0;  // wall time

  std::string BriefReport() const;  // one line
  std::string FullReport() const;
};

// Throws InputError for invalid options (the message says which field) and
// for a graph that fails CoverageGraph::Validate.
PostmanPresolveResult PresolvePostman(
    const CoverageGraph& graph, const PostmanPresolveOptions& options = {});

namespace internal {
// Strongly connected components by an iterative Tarjan: component[i] for
// every node, ids 0 .. count-1 (in Tarjan's completion order: reverse
// topological order of the condensation). O(n + m), no recursion.
struct Components {
  std::vector<int32_t> component;
  int32_t count = 0;
};
Components StronglyConnectedComponents(const CoverageGraph& graph);
}  // namespace internal

}  // namespace coverwalk
