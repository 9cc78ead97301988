// IP (1) of DESIGN.md "Path-finding" as an LpModel: the covering closed-walk
// relaxation without connectivity.
//
//   min  sum_a c_a x_a
//   s.t. sum_{a in out(i)} x_a - sum_{a in in(i)} x_a = 0   every graph node i
//        sum_{a : k in O_a} x_a >= 1                        every observed k
//        sum_{a in out(q0)} x_a >= 1                        the depot row
//        x_a >= 0 integer
//
// Column j is x_j for arc j (columns 0 .. num_arcs-1, no other columns).
// Rows are laid out as: balance rows 0 .. num_nodes-1 (row i for node i),
// then one coverage row per observed structure node in ascending target id,
// then the depot row. A self-loop (tail == head) has no balance entry.
// Structure nodes in [0, num_targets) that no arc observes (the graph's
// unobservable ones) get no row; they are counted in num_unobserved_targets.
#pragma once

#include <cstdint>
#include <vector>

#include "core/coverage_graph.h"
#include "solvers/lp_model.h"

namespace coverwalk {

struct PostmanModel {
  LpModel lp;
  // One entry per column of `lp`: 1 when the column is integer.
  std::vector<uint8_t> integer;
  int32_t num_arc_columns = 0;  // x_a is column a for a < num_arc_columns
  // balance_rows[i] = the row of node i (out - in = 0).
  std::vector<int32_t> balance_rows;
  // coverage_rows[r] = the row of target coverage_targets[r] (>= 1);
  // coverage_targets ascending.
  std::vector<int32_t> coverage_rows;
  std::vector<int32_t> coverage_targets;
  int32_t depot_row = -1;  // sum over out(depot) >= 1
  // Structure nodes in [0, num_targets) observed by no arc (no row).
  int32_t num_unobserved_targets = 0;
};

// Builds IP (1) for `graph`. Throws InputError for a graph without nodes, an
// arc with a negative (or non-finite) cost (the message names the arc), a
// depot without out-arcs (names the depot), or any other broken
// CoverageGraph invariant (CoverageGraph::Validate).
PostmanModel BuildPostmanModel(const CoverageGraph& graph);

// The input checks every postman solver shares: InputError (prefixed by
// `what`) for a graph without nodes, an arc with a negative or non-finite
// cost (naming the arc), or any broken CoverageGraph invariant.
void ValidatePostmanGraph(const CoverageGraph& graph, const char* what);

}  // namespace coverwalk
