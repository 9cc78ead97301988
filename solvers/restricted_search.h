// A primal heuristic of the exact mode in the spirit of RINS: the exact model
// solved again, with small limits, on the subgraph of the arcs that the
// current LP solution uses (x_a > tolerance) or that the best walk known
// uses. The LP support covers every coverage row, so the subgraph can cover
// every target; a walk found there is a closed walk of the whole graph.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "solvers/walk.h"

namespace coverwalk {

struct PostmanSolverOptions;

struct RestrictedSearchOptions {
  // Runs per exact solve; 0 turns the heuristic off. Only with the Clp
  // backend (with Ipopt the runs would cost more than they find).
  int32_t max_runs = 30;
  // Heuristic calls of the branch-and-cut between two runs (>= 1); the
  // first call runs.
  int32_t calls_between_runs = 2;
  // Limits of each run's branch-and-cut (nodes >= 1, seconds > 0). The node
  // limit keeps runs deterministic; the time limit is a backstop.
  int64_t node_limit = 400;
  double time_limit_seconds = 10.0;
  // All runs of one exact search together may take at most this fraction
  // of the search's time limit (the rest is the tree's, which is what lifts
  // the bound). In (0, 1].
  double max_time_fraction = 1.0;
  // x_a above this keeps arc a (in [0, 1)).
  double support_tolerance = 1e-6;
  // >= 2 (or 0 on a machine with 2+ cores): each run goes on in the
  // background while the search continues; its walk is used at the next
  // heuristic call, as with one thread, so answers do not depend on it.
  // >= 0.
  int32_t threads = 1;

  bool IsValid(std::string* error) const;
};

// The exact model on ArcSubgraph(graph, keep) (core/coverage_graph.h) under
// `options` (its limits; its own restricted search is switched off). Returns
// the walk in `graph`'s arc ids when the run found one that covers every target
// some arc of `graph` observes; nullopt otherwise.
std::optional<Walk> SolveRestricted(const CoverageGraph& graph,
                                    const std::vector<uint8_t>& keep,
                                    const PostmanSolverOptions& options);

}  // namespace coverwalk
