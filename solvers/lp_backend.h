// LP backends: one interface over Clp (dual simplex, warm starts) and Ipopt
// (interior point), used by the branch-and-cut for its LP relaxations.
//
// The LP is the one of lp_model.h:
//
//   min c^T x   s.t.   row_lo <= A x <= row_hi,   col_lo <= x <= col_hi.
//
// Dual sign convention (both backends; it is Clp's for minimisation)
// ------------------------------------------------------------------
// Row duals y (size m) and reduced costs d (size n) satisfy
//
//   d = c - A^T y                                             (stationarity)
//
// and, at an optimum (x, y, d) within the backend's tolerances,
//
//   y_i > 0  only if row i is at its lower bound (a_i x = row_lo_i),
//   y_i < 0  only if row i is at its upper bound (a_i x = row_hi_i),
//   d_j > 0  only if x_j = col_lo_j,   d_j < 0  only if x_j = col_hi_j;
//
// equality rows and fixed columns may have either sign. y_i is the rate of
// change of the optimal objective with the active bound of row i (a shadow
// price), d_j that with the active bound of column j. For any y, with d
// computed from it, the dual objective
//
//   D(y) = sum_i y_i (y_i > 0 ? row_lo_i : row_hi_i)
//        + sum_j d_j (d_j > 0 ? col_lo_j : col_hi_j)
//
// is a lower bound on the LP optimum wherever no term multiplies a non-zero
// dual with an infinite bound; at an optimum D(y) = c^T x (zero gap). The
// branch-and-cut uses D(y) for safe pruning and d for reduced-cost fixing.
//
// Ipopt's multipliers are converted: Ipopt's Lagrangian is
// f + lambda^T g - z_L^T (x - x_L) + z_U^T (x - x_U), so y = -lambda, and the
// reported d is computed as c - A^T y (which equals z_L - z_U to Ipopt's
// tolerance), so stationarity holds to round-off for both backends.
//
// What the backends return
// ------------------------
// Clp returns a vertex (a basic solution). Ipopt returns a point in the
// relative interior of the optimal face: where the optimum is not unique x
// is not a vertex and is generally not the point Clp returns, and there is no
// basis. Ipopt's x is projected into the column bounds and values within
// `ipopt_bound_snap` (times max(1, |bound|)) of a bound are set to it, so
// zeros are exact zeros.
//
// Warm starts
// -----------
// Every backend keeps its state between Solve() calls; AddRows, RemoveRows
// and SetColumnBounds modify the loaded LP in place. Clp solves the first LP
// after Load with initialSolve (presolve) and every re-solve by dual simplex
// from the previous basis (added rows enter with their slack basic, so the
// old basis stays dual feasible and dual simplex only repairs the primal
// side). Ipopt optionally starts from the previous primal-dual point
// (`ipopt_warm_start`, on by default). SaveWarmStart / RestoreWarmStart keep
// and reinstate Clp's basis, so that a branch-and-bound node taken from the
// open list restarts from its parent's basis instead of the last node's.
//
// Errors
// ------
// Expected outcomes (infeasible, unbounded, limits, numerical trouble) are
// LpStatus values. Bad arguments (indices out of range, inverted bounds,
// non-finite values, invalid options, Solve before Load) throw
// coverwalk::InputError and leave the backend unchanged. If a backend library
// call fails in a way the backend cannot report as a status it throws
// std::runtime_error, and the backend must be re-Loaded.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "solvers/lp_model.h"

namespace coverwalk {

enum class LpStatus {
  kOptimal,         // optimal within the tolerances; x, y, d are meaningful
  kInfeasible,      // the primal has no feasible point
  kUnbounded,       // an improving ray: the dual is infeasible (an LP whose
                    // primal and dual are both infeasible may get either
                    // kInfeasible or kUnbounded)
  kIterationLimit,  // stopped by the backend's iteration limit
  kTimeLimit,       // stopped by LpBackendOptions::time_limit_seconds
  kNumericalError,  // the backend gave up (singular bases, step failures...)
};
const char* LpStatusName(LpStatus status);  // "optimal", "infeasible", ...

enum class LpBackendKind { kIpopt, kClp };
const char* LpBackendKindName(LpBackendKind kind);  // "ipopt", "clp"
// "ipopt" or "clp" (exactly; as in the YAML configs). Throws InputError
// naming the value and the accepted names otherwise.
LpBackendKind ParseLpBackendKind(std::string_view name);

struct LpBackendOptions {
  // CPU seconds per Solve() call, > 0; infinity = no limit. (Clp:
  // setMaximumSeconds; Ipopt 3.11: max_cpu_time, it has no wall-clock limit.)
  double time_limit_seconds = std::numeric_limits<double>::infinity();
  // Clp: simplex pivots per Solve() call, >= 1.
  int32_t simplex_iteration_limit = 1000000;
  // Clp: the first Solve() after Load (no basis yet) uses
  // ClpSimplex::initialSolve (presolve, crash, Clp's choice of simplex
  // variant; measured 8x faster than dual simplex from the slack basis on a
  // paper-scale IP (1) relaxation); false = dual simplex from the slack basis.
  // Re-solves always run dual simplex from the previous basis.
  bool clp_initial_solve = true;
  // Ipopt: interior-point iterations per Solve() call over both passes (see
  // ipopt_lp_backend.h), >= 1. Ipopt's own default.
  int32_t ipopt_iteration_limit = 3000;
  // Ipopt: iterations of the first (Mehrotra) pass before falling back to
  // the line-search pass, >= 1. LPs that converge take 4-30 (measured on
  // the test catalogue and the paper-scale LP, third_party_notes/ipopt.md);
  // infeasible LPs never converge in it.
  int32_t ipopt_mehrotra_iterations = 200;
  // Absolute violation of a row or column bound accepted as feasible
  // (Clp: primal tolerance; Ipopt: constr_viol_tol). In (0, 1e-2].
  double primal_tolerance = 1e-7;
  // Absolute violation of a reduced-cost sign accepted as optimal
  // (Clp: dual tolerance; Ipopt: dual_inf_tol). In (0, 1e-2].
  double dual_tolerance = 1e-7;
  // Ipopt's `tol`: the scaled KKT error (primal, dual and complementarity)
  // at which Ipopt stops. In (0, 1e-2].
  double ipopt_tol = 1e-8;
  // Ipopt: primal values within ipopt_bound_snap * max(1, |bound|) of a
  // column bound are set to the bound. In [0, 1e-4].
  double ipopt_bound_snap = 1e-9;
  // Ipopt: after AddRows, RemoveRows or SetColumnBounds, start from the
  // previous primal-dual point (warm_start_init_point) instead of Ipopt's
  // default initial point. On: inside the branch-and-cut (tubes IP (1),
  // 1120 columns) it cut the time per LP from about 120 to 70 ms; on a
  // single paper-scale LP after cuts it saved iterations but no time
  // (third_party_notes/ipopt.md).
  bool ipopt_warm_start = true;
  // Ipopt warm start: how far the previous point is pushed from the bounds
  // (warm_start_bound_push, _frac, slack and multiplier pushes). In
  // (0, 0.5].
  double ipopt_warm_start_push = 0.1;
  // 0 = silent; 1 = one line per Solve() on stderr; 2 = also the backend's
  // own log (Clp log level 1, Ipopt print_level 5) on stdout. In [0, 2].
  int32_t verbosity = 0;

  bool IsValid(std::string* error) const;
};

struct LpResult {
  LpBackendKind backend = LpBackendKind::kClp;
  LpStatus status = LpStatus::kNumericalError;
  std::string message;  // what the backend said, in words
  // c^T x for kOptimal; +inf for kInfeasible, -inf for kUnbounded; for the
  // other statuses c^T x at the backend's last iterate (no bound implied).
  double objective = std::numeric_limits<double>::quiet_NaN();
  // Sizes n, m, m, n for every status. Meaningful for kOptimal; otherwise
  // the backend's last iterate (NaN where it has none). Sign convention of
  // row_duals and reduced_costs: see the top of this file.
  std::vector<double> x;
  std::vector<double> row_activity;   // A x
  std::vector<double> row_duals;      // y
  std::vector<double> reduced_costs;  // d = c - A^T y
  int64_t iterations = 0;  // simplex pivots (Clp) / IPM iterations (Ipopt)
  double seconds = 0.0;    // wall-clock time of the Solve() call

  bool optimal() const { return status == LpStatus::kOptimal; }
  // "clp: optimal, objective 12.5, 7 iterations, 0.0012 s".
  std::string BriefReport() const;
  // Several lines: the brief report, the size, the message.
  std::string FullReport() const;
};

// A backend's restart point for a later Solve() of an LP of the same size:
// Clp's basis (one status byte per column, then per row). Opaque to callers;
// empty for backends that keep none (Ipopt restarts from its last point on
// its own, see ipopt_warm_start).
struct LpWarmStart {
  LpBackendKind kind = LpBackendKind::kClp;
  int32_t num_cols = 0;
  int32_t num_rows = 0;
  std::vector<uint8_t> data;
  bool empty() const { return data.empty(); }
};

// Cumulative counters over the backend's life (Load does not reset them).
struct LpBackendStats {
  int64_t loads = 0;
  int64_t solves = 0;
  int64_t optimal_solves = 0;
  int64_t iterations = 0;      // summed LpResult::iterations
  double solve_seconds = 0.0;  // summed LpResult::seconds
  int64_t rows_added = 0;
  int64_t rows_removed = 0;
  int64_t bound_changes = 0;  // columns whose bounds were set
};

// The interface. Public methods are non-virtual: they validate, keep the
// backend's copy of the LP (model()), time and count, and call the protected
// Do* virtuals that talk to the library. Not thread-safe; one backend per
// thread.
class LpBackend {
 public:
  virtual ~LpBackend();
  LpBackend(const LpBackend&) = delete;
  LpBackend& operator=(const LpBackend&) = delete;

  // Replaces the loaded LP (and any warm-start state) by `model`, which must
  // have at least one column.
  void Load(const LpModel& model);
  // Appends rows (validated as LpModel::AddRow); returns the id of the first
  // new row (the old num_rows()).
  int32_t AddRows(std::span<const LpRow> rows);
  // Deletes rows (distinct ids, any order); the others keep their order and
  // are renumbered, as LpModel::RemoveRows.
  void RemoveRows(std::span<const int32_t> rows);
  void SetColumnBounds(int32_t col, double lo, double hi);
  // Batch form: cols, lo and hi have equal sizes and cols are distinct.
  void SetColumnBounds(std::span<const int32_t> cols,
                       std::span<const double> lo, std::span<const double> hi);
  // Solves the loaded LP. Throws InputError if nothing is loaded. The
  // returned x lies within the column bounds (the library's point, clipped).
  LpResult Solve();

  // The current restart point (empty before the first Solve() or for a
  // backend without one).
  LpWarmStart SaveWarmStart() const;
  // Makes the next Solve() start from `start` (e.g. a branch-and-bound
  // node's parent basis). Returns false and changes nothing when `start` is
  // empty, from another kind of backend, or of another LP size.
  bool RestoreWarmStart(const LpWarmStart& start);

  // Options apply from the next Solve(); throws InputError if invalid.
  void SetOptions(const LpBackendOptions& options);
  const LpBackendOptions& options() const { return options_; }

  bool loaded() const { return loaded_; }
  // The LP as currently loaded (after added/removed rows, changed bounds).
  const LpModel& model() const { return model_; }
  int32_t num_rows() const { return model_.num_rows(); }
  int32_t num_cols() const { return model_.num_cols(); }
  const LpBackendStats& stats() const { return stats_; }
  LpBackendKind kind() const { return kind_; }
  const char* name() const { return LpBackendKindName(kind_); }

 protected:
  // Throws InputError if `options` is invalid.
  LpBackend(LpBackendKind kind, const LpBackendOptions& options);

  // Each Do* runs after model() has been updated to the new LP, with
  // arguments already validated.
  virtual void DoLoad() = 0;
  // Rows model().num_rows() - rows.size() .. num_rows() - 1 are new; `rows`
  // are their sorted, zero-free copies.
  virtual void DoAddRows(std::span<const LpRow> rows) = 0;
  // `rows`: the removed ids in the old numbering, sorted, distinct.
  virtual void DoRemoveRows(std::span<const int32_t> rows) = 0;
  // The columns whose bounds changed (new values in model()).
  virtual void DoSetColumnBounds(std::span<const int32_t> cols) = 0;
  // Fills everything but `backend` and `seconds`; vectors sized n, m, m, n.
  virtual LpResult DoSolve() = 0;
  // Defaults: no restart point.
  virtual LpWarmStart DoSaveWarmStart() const { return {}; }
  // `start` matches kind and size.
  virtual void DoRestoreWarmStart(const LpWarmStart& start) { (void)start; }

 private:
  template <typename F>
  void Guarded(F&& change);

  LpBackendKind kind_;
  LpBackendOptions options_;
  LpModel model_;
  bool loaded_ = false;
  LpBackendStats stats_;
};

// Throws InputError if `options` is invalid.
std::unique_ptr<LpBackend> MakeLpBackend(LpBackendKind kind,
                                         const LpBackendOptions& options = {});

}  // namespace coverwalk
