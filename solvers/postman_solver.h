// The postman solvers of DESIGN.md "Path-finding": from a CoverageGraph to
// a closed walk through the depot q0 that covers every observable target.
//
// Both modes presolve first (postman_presolve.h, restricted to q0's strongly
// connected component: a closed walk through q0 uses no other arc) and work
// on the reduced graph (postman_mip.h).
//
// Approximate mode (the paper's): IP (1) solved by the project's
// branch-and-cut (branch_and_cut.h) without connectivity cuts, with LP
// rounding into a covering circulation as primal heuristic; its optimal
// support split into subtours (SplitSubtours) and joined by Algorithm 5
// (ConnectSubtours, Dijkstra on the graph). `bound` is the IP (1) bound: a
// lower bound on the optimal connected walk, not on the approximate walk.
//
// Exact mode: the usage-variable model with lazy connectivity cuts
// (connectivity_separator.h), first incumbent = the approximate walk
// improved by ImproveWalk (if `use_approximate_incumbent`), LP rounding into
// covering walks (RoundToCoveringWalk) as primal heuristic, and the IP (1)
// bound as known lower bound. The result is a connected walk with its proven
// gap: cost - bound <= the requested gap when the status is kOptimal.
//
// Errors: an empty graph, a negative or non-finite arc cost and any other
// broken CoverageGraph invariant throw InputError (naming the arc or node);
// invalid options throw InputError naming the field. A depot without usable
// out-arcs, or targets that no closed walk through q0 can observe, give
// status kInfeasible with a message naming them.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "solvers/branch_and_cut.h"
#include "solvers/cgl_separator.h"
#include "solvers/connectivity_separator.h"
#include "solvers/lp_backend.h"
#include "solvers/parity_separator.h"
#include "solvers/postman_heuristics.h"
#include "solvers/postman_presolve.h"
#include "solvers/restricted_search.h"
#include "solvers/walk.h"

namespace coverwalk {

enum class PostmanMode { kApproximate, kExact };
const char* PostmanModeName(PostmanMode mode);  // "approx", "exact"

struct PostmanSolverOptions {
  LpBackendKind lp = LpBackendKind::kClp;  // solver.lp: ipopt | clp
  LpBackendOptions lp_options;
  // Search limits and tolerances (time limit, relative gap, nodes, log).
  // search.time_limit_seconds bounds each mode's wall time: the approximate
  // mode's whole solve, and the exact mode's whole solve including its
  // IP (1) stage when it runs one (see ip1_stage_fraction).
  BranchAndCutOptions search;
  // Exact mode without a given approximate solution: the IP (1) stage
  // (whose walk is the first incumbent and whose bound the first lower
  // bound) may use at most this fraction of search.time_limit_seconds; the
  // exact search gets what is left. In (0, 1].
  double ip1_stage_fraction = 0.1;
  // ... and at most this many branch-and-bound nodes (>= 1). With the back
  // cuts the exact root bound passes IP (1)'s optimum (ship stern: 758-875
  // against 706-714), so the stage's worth is its walk, which 100 nodes find
  // (the ship stern's IP (1) has its walk within 2% by node 49 and is proven
  // at about 230; Bridge-1000 with solver.ip1_cuts is proven in 24). 500
  // nodes left the ship stern's exact search 3-5 s fewer of 60 and larger
  // gaps; a 2% time share instead lost Bridge-1000's walk (BENCHMARKS.md
  // "Back cuts"). On rural postman instances, whose IP (1) takes 10^4+ nodes
  // without cuts, a longer stage would only eat the exact search's time.
  int64_t ip1_stage_node_limit = 100;
  // Parity (odd-cut) inequalities (parity_separator.h) in the exact model.
  bool parity_cuts = true;
  ParitySeparatorOptions parity;
  // COIN-OR Cgl's general-purpose cuts at the root (cgl_separator.h) in the
  // exact model.
  bool cgl_cuts = true;
  CglSeparatorOptions cgl;
  // The two families above also in IP (1) (the approximate mode and the
  // exact mode's IP (1) stage). Off by default: on the roadmap graphs of
  // Table I they lift IP (1)'s root bound (ship stern 697.1 -> 705.5) but
  // make its LPs 2-3x slower, so IP (1) took twice as long (BENCHMARKS.md
  // "Cuts"); on rural-postman-like instances they are what proves IP (1).
  bool ip1_cuts = false;
  // Merge identical and drop dominated coverage rows (the arc/node
  // reduction to q0's component always runs).
  bool presolve_rows = true;
  ConnectivitySeparatorOptions connectivity;
  PostmanHeuristicOptions heuristic;
  // Exact mode: start from the approximate walk (solved first) and use its
  // IP (1) bound.
  bool use_approximate_incumbent = true;
  // Exact mode: the exact model re-solved on the LP's support as a primal
  // heuristic (solvers/restricted_search.h).
  RestrictedSearchOptions restricted_search;

  // Sets the thread count of every parallel part (0 = all cores): Cgl's
  // generators, the connectivity separator, the background restricted
  // search and the strong-branching probes. Results do not depend on it.
  void SetThreads(int32_t threads);

  bool IsValid(std::string* error) const;
};

enum class PostmanStatus {
  kOptimal,     // the mode's model is solved within the gap tolerance
  kFeasible,    // a walk, but limits stopped the proof (see search.status)
  kInfeasible,  // no closed walk through q0 covers every observable target
  kNoWalk,      // limits stopped the search before any walk was found
};
const char* PostmanStatusName(PostmanStatus status);

struct PostmanSolution {
  PostmanMode mode = PostmanMode::kApproximate;
  PostmanStatus status = PostmanStatus::kNoWalk;
  std::string message;
  LpBackendKind lp = LpBackendKind::kClp;

  Walk walk;  // arcs of the ORIGINAL graph, closed at q0
  double cost = std::numeric_limits<double>::quiet_NaN();  // m, walk.cost
  // A proven lower bound on the cheapest connected covering walk (both
  // modes); gap = (cost - bound) / cost.
  double bound = -std::numeric_limits<double>::infinity();
  double gap = std::numeric_limits<double>::infinity();
  // Approximate mode: the IP (1) optimum (objective of the circulation
  // before joining); NaN in exact mode.
  double ip1_objective = std::numeric_limits<double>::quiet_NaN();

  // Table I counts. Exact mode: one subtour, no connecting arcs.
  int32_t subtours = 0;
  int64_t subtour_steps = 0;  // arcs travelled inside the subtours
  int64_t total_steps = 0;    // arcs of the whole walk
  double subtour_cost = 0.0;     // m
  double connecting_cost = 0.0;  // m
  int32_t observable_targets = 0;  // observed by some arc of the graph
  int32_t covered_targets = 0;     // observed by the walk (cached sets)
  // One entry per walk arc: 1 on a connecting path of Algorithm 5 (approx
  // mode), 0 inside a subtour; all 0 in exact mode (one subtour).
  std::vector<uint8_t> connecting;

  PostmanPresolveResult presolve;
  BranchAndCutResult search;
  ConnectivitySeparatorStats separation;  // exact mode
  // Exact mode: restricted-search runs and their seconds (in the
  // background with restricted_search.threads >= 2).
  int64_t restricted_runs = 0;
  double restricted_seconds = 0.0;
  CglSeparatorStats cgl;                  // when cgl_cuts
  double presolve_seconds = 0.0;
  double seconds = 0.0;  // whole solve, including the approximate
                         // incumbent of exact mode
  // Exact mode: seconds of its own IP (1) stage (0 when the approximate
  // solution was given) and of the exact branch-and-cut.
  double ip1_stage_seconds = 0.0;
  double search_seconds = 0.0;

  bool has_walk() const {
    return status == PostmanStatus::kOptimal ||
           status == PostmanStatus::kFeasible;
  }
  std::string BriefReport() const;
  std::string FullReport() const;
};

PostmanSolution SolveApproximatePostman(const CoverageGraph& graph,
                                        const PostmanSolverOptions& options);
// `approximate` (may be null) is a solution of SolveApproximatePostman on
// the same graph, reused as incumbent and bound instead of solving it again;
// without it (and with use_approximate_incumbent) the IP (1) stage runs
// first, capped at ip1_stage_fraction of the time limit, and the whole call
// keeps to search.time_limit_seconds (plus the time of one last LP or
// heuristic call).
PostmanSolution SolveExactPostman(const CoverageGraph& graph,
                                  const PostmanSolverOptions& options,
                                  const PostmanSolution* approximate = nullptr);

}  // namespace coverwalk
