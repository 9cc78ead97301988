// The two postman models of DESIGN.md "Path-finding" as branch-and-cut
// problems (branch_and_cut.h), built on a presolved graph
// (postman_presolve.h).
//
// The reduced graph keeps every node (same ids, same depot) and only the
// usable arcs, renumbered 0 .. m'-1 in their original order
// (original_arc[a'] = a). Column a' is x_a' (integer >= 0) in both models.
//
// Approximate model = IP (1) over the reduced graph:
//   balance row per node with usable arcs:  x(out(i)) - x(in(i)) = 0
//     except the depot's, which the others imply (the usable arcs form one
//     strongly connected component, so the remaining rows are independent)
//   one row per kept coverage row R:        sum_{a in R} x_a >= 1
//   depot row:                              x(out(q0)) >= 1
// With the presolve restricted to the depot's strongly connected component
// this is IP (1) of the graph when the graph is strongly connected (as
// roadmaps are), and otherwise a stronger relaxation of the exact problem
// whose subtours Algorithm 5 can always join.
//
// Exact model: the same columns and balance and depot rows, plus a usage
// column y_a in {0, 1} for every arc in some kept coverage row, with
//   y_a - x_a <= 0,                         coverage on y: sum_{a in R} y_a >= 1,
// and connectivity cuts added lazily (connectivity_separator.h):
//   x(delta+(S)) - y_a >= 0   for S not containing q0, tail(a) in S,
//   x(delta+(S)) + sum_{a in R, a touches no node of S} x_a >= 1
//                             (group cutset, for a coverage row R).
// Branching priority: y before x; implications y_a <= x_a.
#pragma once

#include <cstdint>
#include <vector>

#include "core/coverage_graph.h"
#include "solvers/branch_and_cut.h"
#include "solvers/postman_presolve.h"

namespace coverwalk {

struct PostmanMip {
  MixedIntegerProblem problem;
  int32_t num_arcs = 0;  // x_a is column a for a < num_arcs
  // Per reduced arc: its y column, or -1 (approximate model: all -1).
  std::vector<int32_t> usage_column;
  // Kept coverage rows of the presolve, as reduced arc ids (ascending).
  std::vector<std::vector<int32_t>> coverage_rows;
  bool exact = false;
};

// The reduced graph of `presolve` (computed for `graph`); original_arc
// (may be null) receives the original id of every reduced arc.
CoverageGraph ReducedPostmanGraph(const CoverageGraph& graph,
                                  const PostmanPresolveResult& presolve,
                                  std::vector<int32_t>* original_arc);

// `rows`: the kept coverage rows in ORIGINAL arc ids (presolve.rows);
// `original_arc` as returned by ReducedPostmanGraph. The reduced graph must
// have an arc leaving the depot (CW_CHECK).
PostmanMip BuildApproximatePostmanMip(
    const CoverageGraph& reduced, const std::vector<std::vector<int32_t>>& rows,
    const std::vector<int32_t>& original_arc);
PostmanMip BuildExactPostmanMip(const CoverageGraph& reduced,
                                const std::vector<std::vector<int32_t>>& rows,
                                const std::vector<int32_t>& original_arc);

// Arc uses (rounded x columns) of a model solution, size num_arcs.
std::vector<int32_t> ArcUseOfSolution(const PostmanMip& mip,
                                      const std::vector<double>& solution);
// A full solution vector for `use` (a balanced use vector covering every
// coverage row; for the exact model a closed walk through the depot):
// x = use, y_a = 1 where use_a >= 1 (exact model).
std::vector<double> SolutionOfArcUse(const PostmanMip& mip,
                                     const std::vector<int32_t>& use);

}  // namespace coverwalk
