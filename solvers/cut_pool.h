// The global cut pool of the branch-and-cut (branch_and_cut.h): every cut
// separated during the search, whether or not it is in the LP now (HiGHS's
// HighsCutPool, SCIP's global cut pool, in small).
//
// Cuts are global (valid at every node), so a cut once separated is kept for
// the whole search. The LP holds a subset of the pool: the LpBackend's rows
// 0 .. base_rows - 1 are the problem's, rows base_rows, base_rows + 1, ...
// are pool cuts, in the order they entered the LP. The pool keeps that
// mapping (LP row <-> pool id) and is the only one to add or remove rows
// past base_rows; the backend passed to every call must be the same one.
//
//   - AddCuts: new rows enter the pool and the LP. A row is identified by
//     its exact coefficients and bounds (after LpModel's normalisation:
//     terms sorted by column, zeros dropped), found by hash then compared
//     exactly, so the pool never holds the same row twice and the LP never
//     holds a pool cut twice.
//   - Aging: after every optimal LP solve, a cut row that is slack (activity
//     more than 1e-6 * max(1, |activity|) from both of its bounds, and dual
//     at most 1e-9 in absolute value) gets one older, a tight one goes back
//     to age 0; a row that reaches `age_limit` leaves the LP, not the pool.
//   - AddViolatedPoolCuts: pool cuts outside the LP that the LP point
//     violates go back in.
// "Violated": the point is more than `violation_tolerance` outside the row's
// [lo, hi].
#pragma once

#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "solvers/lp_backend.h"
#include "solvers/lp_model.h"

namespace coverwalk {

struct CutPoolOptions {
  // A row is violated by x when x is more than this outside [lo, hi]
  // (absolute, in the row's units). > 0.
  double violation_tolerance = 1e-6;
  // Consecutive slack LP solves after which a cut row leaves the LP. >= 1.
  int32_t age_limit = 20;
};

struct CutPoolStats {
  int64_t added = 0;      // new pool entries
  int64_t from_pool = 0;  // pool cuts put back into the LP
  int64_t removed = 0;    // cut rows aged out of the LP
};

class CutPool {
 public:
  // The LP has `num_cols` columns and `base_rows` rows that are not cuts.
  CutPool(int32_t num_cols, int32_t base_rows, const CutPoolOptions& options);
  CutPool(const CutPool&) = delete;
  CutPool& operator=(const CutPool&) = delete;

  // Each of `cuts` is validated as LpModel::AddRow does (InputError naming
  // "BranchAndCut: cut" otherwise); cuts that x does not violate and cuts
  // already in the LP are dropped; the others (new ones entering the pool,
  // counted as `added`; known ones counted as `from_pool`) are appended to
  // the backend's LP in the order given. Clears `cuts`. Returns the number
  // of rows appended.
  int32_t AddCuts(std::vector<LpRow>* cuts, std::span<const double> x,
                  LpBackend* backend);
  // Appends the pool cuts outside the LP that x violates, in pool order;
  // returns how many.
  int32_t AddViolatedPoolCuts(std::span<const double> x, LpBackend* backend);
  // Ages the cut rows by `lp`, the optimal result of the backend's current
  // LP, and removes those that reach the age limit (see the top).
  void AgeLpRows(const LpResult& lp, LpBackend* backend);

  // Pool entries, ids 0 .. size() - 1 in the order they were added.
  int32_t size() const { return static_cast<int32_t>(pool_.size()); }
  const LpRow& cut(int32_t id) const;  // normalised as LpModel stores it
  bool in_lp(int32_t id) const;
  // Cut rows in the LP: LP rows base_rows .. base_rows + num_lp_rows() - 1.
  int32_t num_lp_rows() const { return static_cast<int32_t>(lp_cut_.size()); }
  // The pool id of LP row `row` (base_rows <= row < base_rows +
  // num_lp_rows()) and its age (consecutive slack solves so far).
  int32_t CutOfLpRow(int32_t row) const;
  int32_t AgeOfLpRow(int32_t row) const;
  const CutPoolStats& stats() const { return stats_; }

 private:
  struct Entry {
    LpRow row;
    bool in_lp = false;
  };
  // Appends pool cut `id` to the LP bookkeeping (not to the backend).
  void EnterLp(int32_t id);

  int32_t num_cols_;
  int32_t base_rows_;
  CutPoolOptions options_;
  std::vector<Entry> pool_;
  std::unordered_multimap<uint64_t, int32_t> index_;  // row hash -> id
  std::vector<int32_t> lp_cut_;  // LP row - base_rows -> pool id
  std::vector<int32_t> lp_age_;  // LP row - base_rows -> age
  CutPoolStats stats_;
};

}  // namespace coverwalk
