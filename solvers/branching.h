// Branching of the branch-and-cut (branch_and_cut.h): pseudocosts, the
// candidates, strong-branching probes, the reliability-branching choice of
// the column, and the two children with their implied bounds (HiGHS's
// HighsPseudocost and the branching part of HighsSearch, in small).
//
// Pseudocosts
// -----------
// An observation of column j in direction d (down: x_j <= floor v, up:
// x_j >= ceil v, from an LP point with x_j = v, f = v - floor v) is the
// bound gain per unit of distance moved: (child bound - parent bound) / f
// down, / (1 - f) up. Pseudocosts keep the mean per column and direction,
// and the mean of all observations, which stands in (1 before the first
// observation) for a column and direction that have none. A column is
// reliable when it has at least `reliability` observations in both
// directions.
//
// Column choice (reliability branching)
// -------------------------------------
// Candidates: the integer columns with f in (tol, 1 - tol) whose
// branch_priority is the highest among those. Each gets the pseudocost
// score
//
//   max(P_down f, 1e-6) * max(P_up (1 - f), 1e-6).
//
// Up to `strong_branching_candidates` unreliable candidates, best score
// first (ties: most fractional, min(f, 1 - f) largest, then lowest column),
// are strong-branched: both child LPs are solved from the node's basis
// (ProbeBound); each finite child bound is recorded as a pseudocost
// observation, and the score becomes
//
//   max(G_down, 1e-6) * max(G_up, 1e-6),   G = max(0, child - parent bound),
//
// an infeasible child counting as G = 1e6 max(1, |parent bound|). A
// candidate with a failed probe keeps its pseudocost score. The column with
// the highest score wins; ties go to the lowest column.
//
// Probes on Clp (ProbeLp::backend of kind kClp) are each solved on a backend
// of their own: a fresh LpBackend (MakeLpBackend, the node backend's options)
// loaded with the node's LP as the node backend holds it (rows, cuts and
// column bounds), the probed column's child bounds and `base`, so a probe's
// result is a function of the node's LP, the column and the direction
// alone, never of the probes before it. That lets `threads` probes run side
// by side (ParallelFor over the candidates, each writing its own slot; the
// pseudocosts and scores are then updated in candidate order), and the
// branching, hence the whole search, is the same with any thread count.
// The node backend itself is left as it was (its basis and bounds). With
// `probe_iteration_limit` > 0 a Clp probe stops after that many dual
// simplex pivots (as CBC and SCIP limit theirs); its objective then is
// that of a dual feasible basis, a lower bound on the child's LP, and is
// used as the child bound for the score and the pseudocost (never for
// pruning: probes only choose the column). The Ipopt backend keeps no
// basis to start a fresh backend from: its probes run one after the other
// on the node backend itself, warm-started from its last point, and
// `threads` and `probe_iteration_limit` do not apply.
//
// Children
// --------
// Branching x_j at value v makes a down child (x_j <= floor v) and an up
// child (x_j >= ceil v) with the parent's bound changes plus these. The
// implications x_b <= x_c (branch_and_cut.h, "Implications") add bounds:
// an up child of a binary b with ceil v >= 1 also sets x_c >= 1, a down
// child of c with floor v <= 0 also sets x_b <= 0. The preferred child (the
// one the search dives into) is the up child when f >= 0.5 or when the
// column implies others up, else the down child; it is created first.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <utility>
#include <vector>

#include "solvers/lp_backend.h"
#include "solvers/node_queue.h"

namespace coverwalk {

class Pseudocosts {
 public:
  explicit Pseudocosts(int32_t num_cols);

  // One observation: the bound gain per unit of distance moved (>= 0).
  void Record(int32_t col, bool up, double gain_per_unit);
  // The mean of every observation so far; 1 before the first.
  double Average() const;
  // The mean of col's observations in the direction; Average() if none.
  double Estimate(int32_t col, bool up) const;
  int32_t Observations(int32_t col, bool up) const;
  // At least `reliability` observations in both directions.
  bool Reliable(int32_t col, int32_t reliability) const;

 private:
  std::vector<double> sum_[2];  // [0] down, [1] up
  std::vector<int32_t> count_[2];
  double total_sum_ = 0.0;
  int64_t total_count_ = 0;
};

// The observation a processed node gives about the branching that made it:
// max(0, lp_bound - node.bound) / node.branched_fraction, where node.bound
// is still the parent's. Nothing for the root, for non-finite bounds, or a
// zero fraction.
void RecordNodeGain(const BranchAndBoundNode& node, double lp_bound,
                    Pseudocosts* pseudocosts);

// What a strong-branching probe solves on and how it reads the result.
struct ProbeLp {
  // The node's LP, loaded and solved; probes leave its bounds as found.
  LpBackend* backend = nullptr;
  // The lower bound an optimal result of the backend's LP proves (the
  // search's node bound: objective or safe dual bound, rounded when the
  // objective is integral).
  std::function<double(const LpResult&)> bound;
};

// LP solves of strong branching (all of them counted in the search's LP
// solves as well).
struct StrongBranchingStats {
  int64_t lps = 0;
  int64_t iterations = 0;
  double seconds = 0.0;  // summed over the probes (with threads: over them)
};

// The bound of the LP with column `col` restricted to its current bounds
// intersected with [lo, hi]: +infinity when that interval is empty (no
// solve) or the LP is infeasible, NaN when the LP fails (limits, numerical
// trouble), else lp.bound of the result. The solve starts from `base` when
// it is not empty; the column's bounds are restored afterwards.
double ProbeBound(const ProbeLp& lp, int32_t col, double lo, double hi,
                  const LpWarmStart& base, StrongBranchingStats* stats);

// The same probe on a backend of its own (see the top): a fresh backend of
// lp.backend's kind and options, with `iteration_limit` (> 0) pivots at
// most, loaded with lp.backend's LP; lp.backend is only read. A probe
// stopped by the iteration limit gives its last objective (a Clp dual
// bound) instead of NaN. Safe to call from several threads at once on the
// same `lp` while nothing changes lp.backend.
double ProbeBoundOnOwnBackend(const ProbeLp& lp, int32_t col, double lo,
                              double hi, const LpWarmStart& base,
                              int32_t iteration_limit,
                              StrongBranchingStats* stats);

struct ReliabilityBranchingOptions {
  // |x - round x| at or below this is integral. In (0, 0.1].
  double integrality_tolerance = 1e-6;
  // Unreliable candidates strong-branched per node (0 = pseudocosts only)
  // and the observations per direction that make a column reliable. >= 0.
  int32_t strong_branching_candidates = 8;
  int32_t strong_branching_reliability = 1;
  // Clp probes solved side by side (0 = AvailableCores()). >= 0. The
  // result does not depend on it (see the top).
  int32_t threads = 1;
  // Dual simplex pivots per Clp probe, 0 = the backend's own limit. >= 0.
  int32_t probe_iteration_limit = 0;
};

struct BranchCandidate {
  int32_t col = -1;
  double fraction = 0.0;  // f = x_col - floor(x_col), in (tol, 1 - tol)
  double score = 0.0;     // pseudocost score (see the top)
  bool reliable = false;
};

class ReliabilityBranching {
 public:
  // `integer` and `branch_priority` (both of size n) must outlive this.
  ReliabilityBranching(std::span<const uint8_t> integer,
                       std::span<const int32_t> branch_priority,
                       const ReliabilityBranchingOptions& options);

  Pseudocosts& pseudocosts() { return pseudocosts_; }
  const Pseudocosts& pseudocosts() const { return pseudocosts_; }

  // The candidates at LP point x in column order, with pseudocost scores.
  std::vector<BranchCandidate> Candidates(std::span<const double> x) const;
  // The branching column at LP point x of a node with bound `bound` and
  // basis `base` (see the top); -1 when x has no candidate. Strong
  // branching stops early when out_of_time() returns true.
  int32_t SelectColumn(std::span<const double> x, double bound,
                       const LpWarmStart& base, const ProbeLp& lp,
                       const std::function<bool()>& out_of_time,
                       StrongBranchingStats* stats);

 private:
  std::span<const uint8_t> integer_;
  std::span<const int32_t> branch_priority_;
  ReliabilityBranchingOptions options_;
  Pseudocosts pseudocosts_;
};

// The implications x_b <= x_c by column, for child creation.
class BranchImplications {
 public:
  // Pairs (b, c) of distinct columns in [0, num_cols); b binary, c integer
  // >= 0 (checked by the search).
  BranchImplications(int32_t num_cols,
                     std::span<const std::pair<int32_t, int32_t>> pairs);
  // Columns c with x_b <= x_c (x_b = 1 sets x_c >= 1).
  const std::vector<int32_t>& ImpliedByUp(int32_t b) const;
  // Binaries b with x_b <= x_c (x_c = 0 sets x_b = 0).
  const std::vector<int32_t>& ImpliedByDown(int32_t c) const;

 private:
  std::vector<std::vector<int32_t>> by_up_;
  std::vector<std::vector<int32_t>> by_down_;
};

struct NodeChildren {
  BranchAndBoundNode* preferred = nullptr;  // the dive goes on here
  BranchAndBoundNode* other = nullptr;
};

// The two children of `parent` for branching column `col` at fractional
// value `value` (see the top), created in `queue` (preferred first, so it
// has the lower id) with the parent's bound and depth + 1, not opened.
NodeChildren CreateChildren(const BranchAndBoundNode& parent, int32_t col,
                            double value,
                            const BranchImplications& implications,
                            NodeQueue* queue);

}  // namespace coverwalk
