// Reference MILP solves with CBC, for tests and cross-checks on small
// instances only (DESIGN.md "Solver notes"): CBC's standard driver
// (CbcMain0, then CbcMain1 with "-log 0 -solve -quit"), which runs its cut
// generators and heuristics, on an OsiClpSolverInterface loaded from an
// LpModel.
//
// The exact (connected) model is the compact single-commodity-flow MILP:
// IP (1) (postman_model.h) plus, with n = number of graph nodes and q0 the
// depot,
//   f_a >= 0            flow on arc a,             f_a <= n x_a
//   u_i in {0, 1}       node i != q0 is reached,   u_i <= x(in(i))
//   y_a in {0, 1}       arc a (observing something) counts as covering,
//                       y_a <= x_a, and y_a <= u_tail(a) when tail(a) != q0
//   f(in(i)) - f(out(i)) = u_i                     every node i != q0
//   sum_{a : k in O_a} y_a >= 1                    every observed target k
// Flow leaves q0 only on arcs with x_a >= 1, so every node with u_i = 1 is
// reachable from q0 in the support of x, and (the support being balanced)
// lies in q0's connected component; every covering arc (y_a = 1) therefore
// belongs to that component. Dropping the other components keeps a feasible
// walk at no higher cost, so the optimum equals the cheapest single closed
// walk through q0 that covers every observed target. Conversely such a walk
// with u_i = 1 on its nodes and one unit of flow per node along a tree of its
// arcs is feasible (at most n - 1 units on any arc). y is needed because
// "u_i <= x(in(i))" alone never forces u_i = 1.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "solvers/lp_model.h"
#include "solvers/postman_model.h"

namespace coverwalk {

enum class CbcReferenceStatus {
  kOptimal,     // proven optimal; solution integral and feasible (1e-6)
  kInfeasible,  // proven infeasible
  kTimeLimit,   // stopped by CbcReferenceOptions::time_limit_seconds
  kOther,       // anything else (unbounded, ...): see message
};
const char* CbcReferenceStatusName(CbcReferenceStatus status);

struct CbcReferenceOptions {
  // Wall-clock limit in seconds for CBC's search (the driver's "-timeMode
  // elapsed -sec <s>"; CBC checks it between nodes and cut passes, so it can
  // overrun by a little). > 0; infinity (the default) = no limit. A solve
  // that CBC ends as infeasible after the limit has passed is reported as
  // kTimeLimit: CBC 2.10 reports preprocessing cut short by the limit as
  // infeasibility.
  double time_limit_seconds = std::numeric_limits<double>::infinity();

  bool IsValid(std::string* error) const;
};

struct CbcReferenceResult {
  CbcReferenceStatus status = CbcReferenceStatus::kOther;
  std::string message;
  // c^T x of `solution` (integer columns rounded); 0 unless kOptimal.
  double objective = 0.0;
  double cbc_objective = 0.0;  // CBC's own objective value (kOptimal)
  // All columns, integer columns rounded; empty unless kOptimal.
  std::vector<double> solution;
  // CBC's best objective found and best possible (lower) bound, whatever
  // the status: +infinity without a solution, the bound -infinity when CBC
  // reports none. For kOptimal both equal the optimum up to CBC's gap.
  double best_objective = std::numeric_limits<double>::infinity();
  double best_bound = -std::numeric_limits<double>::infinity();
  // CBC's root LP objective before and after its cuts (of the model it
  // searched, after its preprocessing; NaN when it reports none), and the
  // branch-and-bound nodes it processed.
  double root_lp_bound = std::numeric_limits<double>::quiet_NaN();
  double root_bound = std::numeric_limits<double>::quiet_NaN();
  int64_t nodes = 0;
  double seconds = 0.0;  // wall clock of the CBC driver call
};

// Solves min c^T x over lp with columns j where integer[j] != 0 integer.
// Throws InputError when integer.size() != lp.num_cols() or the options are
// invalid, and std::runtime_error when CBC fails (a non-zero driver return,
// a model of the wrong size after loading, a missing solution).
CbcReferenceResult SolveMilpWithCbc(const LpModel& lp,
                                    const std::vector<uint8_t>& integer,
                                    const CbcReferenceOptions& options = {});

// The exact model above. Columns: x_a = a, f_a = flow_columns[a],
// u_i = usage_columns[i] (-1 for the depot), y_a = cover_columns[a] (-1 for
// arcs that observe nothing). The rows of `ip` keep their meaning and ids.
struct ConnectedPostmanModel {
  PostmanModel ip;
  std::vector<int32_t> flow_columns;
  std::vector<int32_t> usage_columns;
  std::vector<int32_t> cover_columns;
};
// Same errors as BuildPostmanModel.
ConnectedPostmanModel BuildConnectedPostmanModel(const CoverageGraph& graph);

// x_a of an optimal solution, rounded (size num_arcs; empty unless kOptimal).
std::vector<int32_t> ArcUse(const CoverageGraph& graph,
                            const CbcReferenceResult& result);

// IP (1) of `graph` solved by CBC.
CbcReferenceResult SolvePostmanIpWithCbc(
    const CoverageGraph& graph, const CbcReferenceOptions& options = {});
// The exact connected model solved by CBC; objective = optimal connected
// walk cost.
CbcReferenceResult SolveConnectedPostmanWithCbc(
    const CoverageGraph& graph, const CbcReferenceOptions& options = {});

}  // namespace coverwalk
