// The project's own LP-based branch-and-cut for mixed-integer programs
//
//   min c^T x   s.t.   row_lo <= A x <= row_hi,   col_lo <= x <= col_hi,
//                      x_j integer for j with integer[j] != 0,
//
// with constraints that are only known implicitly (lazy constraints, e.g. the
// connectivity cuts of the exact postman model) supplied by a
// BranchAndCutCallbacks object. The LP relaxations are solved through an
// LpBackend (Clp or Ipopt, lp_backend.h).
//
// Search
// ------
// Best-bound node selection with depth-first dives: after a node is branched,
// the child in the preferred direction (nearest rounding; up for binaries
// listed as implication sources) is processed next, its sibling goes to the
// open list; a dive ends when a node is pruned or integral, and the next
// node is the open one with the lowest bound. Branching: among the fractional
// integer columns of the highest `branch_priority` class, the one with the
// best score, the product of the down and up bound gains: measured by
// strong branching for unreliable candidates (reliability branching),
// estimated by pseudocosts for the others (columns without history use the
// average pseudocost); ties by lowest column.
//
// Per node: apply the node's column bounds (as changes against the
// backend's current bounds, so Clp re-solves by dual simplex), solve, and
// run the cut loop. A dive child starts from its parent's final basis; a
// node taken from the open list has its parent's basis restored
// (LpBackend::RestoreWarmStart) when the LP has the same rows as then.
// The cut loop:
//   1. LP infeasible -> prune; bound >= incumbent - gap tolerance -> prune;
//   2. x integral (|x - round x| <= integrality_tolerance on every integer
//      column): callbacks->CheckIntegral either accepts it (with a feasible
//      solution of cost <= c^T x, which becomes the incumbent if better) or
//      returns violated lazy cuts (then the LP is re-solved);
//   3. x fractional: scan the cut pool for violated cuts; when it has none,
//      callbacks->SeparateFractional, then every separator of AddSeparator
//      (cut_separator.h; kRootOnly ones at the root only), each one's cuts
//      added to the LP before the next runs; stop on no cuts, on
//      `max_cut_rounds`,
//      or on tailing-off (bound gain below `tailing_off_relative_gain` over
//      `tailing_off_rounds` rounds);
//   4. primal heuristic (callbacks->Heuristic) at the root every
//      `heuristic_frequency` cut rounds and on its last LP, then on the
//      first LP of every `heuristic_frequency`-th node;
//   5. branch.
// Cuts are global (valid for every node; kRootOnly separators run at the
// root, where their cuts are global): once separated they stay in a pool; rows
// that stay slack for `cut_age_limit` consecutive LP solves are removed from
// the LP (not from the pool) and re-added when violated again.
//
// Bounds
// ------
// A node's bound is the LP's safe dual bound (SafeLpDualBound: D(y) of
// lp_backend.h with reduced costs below the dual tolerance treated as 0; for
// Clp this is the objective; for Ipopt, whose point is only near-optimal, it
// can be a little lower). When every column with a non-zero cost is integer
// and every such cost is integral, bounds are rounded up to integers
// (minus 1e-6). The global bound is the minimum over open nodes and the
// node in process, and at least `known_lower_bound`.
//
// Reduced-cost fixing: with an incumbent of cost U and a root LP bound L
// with reduced cost d_j > 0 on integer column j at its lower bound l_j,
// x_j <= l_j + floor((U - L) / d_j) for every better solution; the root
// bounds are tightened accordingly (and symmetrically for d_j < 0 at the
// upper bound) every time the incumbent improves.
//
// Implications (bound propagation): each (binary b, column c) pair states
// x_b <= x_c with x_b binary and x_c integer >= 0 (the usage variables of
// the exact postman model). Branching x_b = 1 also sets x_c >= 1, and
// branching x_c <= 0 also sets x_b = 0.
//
// Termination (status): the open list empties (kOptimal, or kInfeasible
// when no solution exists), the relative gap (U - L) / max(|U|, 1e-9) falls
// to `relative_gap` or U - L to `absolute_gap` (kGapReached, or kOptimal when
// the gap is within 1e-6 relative), or a limit: time (kTimeLimit), nodes
// (kNodeLimit). Nodes are pruned when their bound reaches U minus the gap
// tolerance; the reported bound L keeps the lowest such bound, so L is
// always proven. An LP that fails (numerical trouble, LP time or iteration
// limit) cannot bound its node: the node is dropped, its parent's bound
// stays in L, `lp_failures` counts it, and a search that dropped nodes ends
// as kLpFailures instead of kOptimal or kInfeasible. The LP backend's time
// limit is lowered to the search's if it is larger.
//
// Parts
// -----
// This file is the whole contract for callers. The search loop (ProcessNode,
// Solve, the limits, the log) is branch_and_cut.cc; the parts it is built
// from have headers of their own, each stating its part of the above:
//   node_queue.h           the node (bound changes, depth, pseudocost
//                          bookkeeping, parent basis) and the best-bound open
//                          list with its tie rule (lowest bound, then id);
//   cut_pool.h             the global cut pool: dedup, LP row <-> pool id,
//                          aging of slack rows, re-adding violated cuts;
//   branching.h            pseudocosts, candidates by branch_priority,
//                          strong-branching probes, reliability branching,
//                          children with their implied bounds;
//   reduced_cost_fixing.h  the root bounds an incumbent implies;
//   cut_separator.h        the separators of AddSeparator.
// The incumbent and the primal heuristic (SetIncumbent, the solutions of
// CheckIntegral and Heuristic, the heuristic schedule) stay in the search:
// every new incumbent moves the cutoff (the node in process may be pruned
// right after), writes a log line and triggers reduced-cost fixing, so a
// separate part would have to call back into the search for each of these.
// Reduced-cost fixing is split the other way: its maths is a function of
// the root LP and the incumbent (reduced_cost_fixing.h); the search applies
// the bounds it returns.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "solvers/cut_separator.h"
#include "solvers/lp_backend.h"
#include "solvers/lp_model.h"

namespace coverwalk {

struct MixedIntegerProblem {
  LpModel lp;
  std::vector<uint8_t> integer;  // size n: 1 = integer column
  // Size n or empty (all 0): fractional columns of the highest class are
  // branched on first.
  std::vector<int32_t> branch_priority;
  // x_first <= x_second, first binary (see "Implications" above).
  std::vector<std::pair<int32_t, int32_t>> implications;
  // A short name used in log lines ("ip1", "exact").
  std::string name = "mip";
};

struct BranchAndCutOptions {
  double time_limit_seconds = 60.0;  // wall clock, > 0 (infinity = none)
  int64_t node_limit = std::numeric_limits<int64_t>::max();  // >= 1
  // Stop when (U - L) / max(|U|, 1e-9) <= relative_gap. In [0, 1).
  double relative_gap = 1e-6;
  // Stop when U - L <= absolute_gap. >= 0.
  double absolute_gap = 1e-6;
  // |x - round(x)| at or below this is integral. In (0, 0.1].
  double integrality_tolerance = 1e-6;
  // A cut is violated when its violation exceeds this. In (0, 0.1].
  double cut_violation_tolerance = 1e-6;
  // Cut rounds per node (root / other nodes). >= 0; 0 disables
  // fractional separation (lazy cuts at integral points are always added).
  int32_t max_cut_rounds_root = 100;
  int32_t max_cut_rounds_node = 10;
  // Tailing-off: stop separating when the bound rose by less than this
  // fraction (of max(1, |bound|)) over the last `tailing_off_rounds` rounds.
  double tailing_off_relative_gain = 1e-3;  // >= 0
  int32_t tailing_off_rounds = 10;          // >= 1
  // Consecutive slack LP solves after which a cut row leaves the LP. >= 1.
  int32_t cut_age_limit = 20;
  // Reliability branching: a candidate whose pseudocosts have fewer than
  // `strong_branching_reliability` observations in either direction is
  // unreliable; up to `strong_branching_candidates` unreliable ones (best
  // pseudocost score first) are strong-branched: both child LPs are
  // solved, their bound gains initialise the pseudocosts and give the
  // score. 0 candidates = pure pseudocost branching. Both >= 0.
  int32_t strong_branching_candidates = 8;
  int32_t strong_branching_reliability = 1;
  // Clp probes run side by side on this many threads (0 = all cores; the
  // search is the same for any count, branching.h), each stopped after
  // `strong_branching_iteration_limit` dual simplex pivots (0 = none).
  // Both >= 0. The limit of 100 (CBC and SCIP cap their probes too): on
  // the DTC stern at 0.25 m the exact mode's 120 s gap went from 1.12-1.14%
  // to 0.79-0.82% (two runs each), the ship stern's 60 s gaps moved little
  // (seeds 1-4 a little lower, seed 5 higher), the small instances of the
  // benchmarks took the same time (BENCHMARKS.md "Parallel strong
  // branching").
  int32_t strong_branching_threads = 1;
  int32_t strong_branching_iteration_limit = 100;
  // Run callbacks->Heuristic every this many nodes, and every this many
  // cut rounds at the root. >= 1.
  int32_t heuristic_frequency = 10;
  // Reduced-cost fixing at the root whenever the incumbent improves.
  bool reduced_cost_fixing = true;
  // A valid lower bound known from elsewhere (e.g. the IP (1) optimum for
  // the exact model); -infinity = none.
  double known_lower_bound = -std::numeric_limits<double>::infinity();
  // 0 silent; 1 a log line on stderr per incumbent improvement and every
  // `log_interval_seconds`, and a final line; 2 also a line per node.
  int32_t verbosity = 0;
  double log_interval_seconds = 5.0;  // > 0

  bool IsValid(std::string* error) const;
};

// What one separator did in a search (cut_separator.h).
struct SeparatorReport {
  std::string name;
  int64_t calls = 0;
  int64_t cuts_returned = 0;  // rows the separator returned
  int64_t cuts_added = 0;     // new pool entries among them (violated, new)
  double seconds = 0.0;
};

enum class BranchAndCutStatus {
  kOptimal,     // the incumbent is optimal (gap within 1e-6 relative)
  kGapReached,  // stopped at relative_gap / absolute_gap
  kTimeLimit,
  kNodeLimit,
  kInfeasible,  // proven: no solution
  kLpFailures,  // search ended but some nodes could not be bounded
  kInterrupted,  // a stop request (core/interrupt.h): best solution so far
};
const char* BranchAndCutStatusName(BranchAndCutStatus status);

struct BranchAndCutResult {
  BranchAndCutStatus status = BranchAndCutStatus::kInfeasible;
  std::string message;
  bool has_solution = false;
  std::vector<double> solution;  // size n when has_solution
  double objective = std::numeric_limits<double>::infinity();  // U
  double bound = -std::numeric_limits<double>::infinity();     // L
  double gap = std::numeric_limits<double>::infinity();  // relative
  double root_bound = -std::numeric_limits<double>::infinity();  // after cuts
  double root_lp_bound = -std::numeric_limits<double>::infinity();  // before

  int64_t nodes = 0;        // nodes processed
  int64_t open_nodes = 0;   // left open at the end
  int64_t max_depth = 0;
  int64_t lp_solves = 0;
  int64_t lp_iterations = 0;
  int64_t lp_failures = 0;
  int64_t strong_branching_lps = 0;  // included in lp_solves
  int64_t warm_starts = 0;  // nodes started from their parent's LP basis
  int64_t cut_rounds = 0;
  int64_t cuts_added = 0;     // separated (new pool entries)
  int64_t cuts_from_pool = 0;  // re-added from the pool
  int64_t cuts_removed = 0;    // aged out of the LP
  int64_t lazy_rejections = 0;  // integral points rejected by CheckIntegral
  int64_t heuristic_calls = 0;
  int64_t heuristic_solutions = 0;  // improving solutions from Heuristic
  int64_t incumbent_updates = 0;
  int64_t columns_fixed = 0;  // bound tightenings by reduced-cost fixing

  double seconds = 0.0;
  double lp_seconds = 0.0;
  double separation_seconds = 0.0;  // callbacks and separators
  double heuristic_seconds = 0.0;
  // One entry per separator added with AddSeparator, in order.
  std::vector<SeparatorReport> separators;

  bool optimal() const { return status == BranchAndCutStatus::kOptimal; }
  std::string BriefReport() const;
  std::string FullReport() const;
};

// What the problem knows beyond its LP. Every method has a default that
// does nothing (a plain MIP).
class BranchAndCutCallbacks {
 public:
  virtual ~BranchAndCutCallbacks();
  // x is integral on the integer columns and satisfies the LP rows. Either
  // return true and fill `solution` (size n, feasible, c^T solution <= c^T x;
  // x itself is a valid answer when it is feasible) or return false and
  // append cuts violated by x to `cuts` (at least one: a rejected point
  // without cuts is a programmer error and aborts).
  virtual bool CheckIntegral(std::span<const double> x,
                             std::vector<double>* solution,
                             std::vector<LpRow>* cuts);
  // Appends cuts violated by the fractional LP point x (valid globally).
  // Runs before the separators of BranchAndCut::AddSeparator.
  virtual void SeparateFractional(std::span<const double> x,
                                  std::vector<LpRow>* cuts);
  // May fill `solution` (size n) with a feasible solution from the LP point
  // x; returns true if it did. It must satisfy the LP rows, the integrality
  // of the integer columns and the lazy constraints.
  virtual bool Heuristic(std::span<const double> x,
                         std::vector<double>* solution);
};

class BranchAndCut {
 public:
  // Throws InputError for invalid options or a problem whose vectors do not
  // match its LP.
  BranchAndCut(MixedIntegerProblem problem, LpBackend* backend,
               BranchAndCutCallbacks* callbacks,
               const BranchAndCutOptions& options);
  ~BranchAndCut();
  BranchAndCut(const BranchAndCut&) = delete;
  BranchAndCut& operator=(const BranchAndCut&) = delete;

  // A known feasible solution (size n) as the first incumbent. Checked
  // against the rows, bounds and integrality (tolerance 1e-6): throws
  // InputError naming the first violated row or column otherwise.
  void SetIncumbent(std::span<const double> solution);
  // A cut separator run on fractional LP points after
  // callbacks->SeparateFractional, in the order added (kRootOnly ones at
  // the root only). Not owned; it must outlive Solve().
  void AddSeparator(CutSeparator* separator);
  // Runs the search (once).
  BranchAndCutResult Solve();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// A relative gap as a percentage for logs and reports: 3 significant
// digits ("9.58%", "16.7%", "0.0123%"), "0%" below 0.0005% (what 3 decimals
// of a percent would show as zero, e.g. round-off of 1e-14), "-" when the
// gap is not finite.
std::string FormatGapPercent(double gap);

// The safe lower bound of an optimal LpResult: D(y) (lp_backend.h) where
// reduced costs with |d_j| <= dual_tolerance count as 0. When a reduced cost
// above the tolerance meets an infinite bound, D(y) is -infinity and this
// returns result.objective - 1e-6 * max(1, |objective|) instead (a
// near-optimal point of a bounded LP).
double SafeLpDualBound(const LpModel& model, const LpResult& result,
                       double dual_tolerance);

}  // namespace coverwalk
