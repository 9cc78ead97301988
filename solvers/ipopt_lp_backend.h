// The Ipopt backend: the LP as an Ipopt::TNLP with a constant Jacobian (A)
// and a zero Hessian, solved by Ipopt's interior-point method.
//
// One Solve() is up to two Ipopt runs:
//   1. Mehrotra's predictor-corrector (mehrotra_algorithm yes), at most
//      LpBackendOptions::ipopt_mehrotra_iterations: fast on LPs, but it has no
//      line search and no restoration phase, so it never proves an LP
//      infeasible (it runs to the iteration cap or diverges).
//   2. Only when run 1 ends otherwise than optimal, a time or iteration
//      limit, or an unbounded ray: Ipopt's default filter line search, cold,
//      with the remaining iteration and time budget. Its restoration phase
//      reports infeasible LPs as Infeasible_Problem_Detected.
// Before either, rows that the column bounds alone make infeasible (e.g. a
// covering row whose columns are all fixed at 0) are reported without a run.
// Every run sets perturb_always_cd (rank-deficient equality rows, such as
// circulation balance rows, would otherwise let the multipliers drift) and
// bound_relax_factor 0 (bounds honoured exactly); see the .cc for the rest.
//
// x is a point of the relative interior of the optimal face, not a vertex,
// and there is no basis. x is projected into the column bounds and values
// within LpBackendOptions::ipopt_bound_snap (times max(1, |bound|)) of a
// finite bound are snapped to it. Row duals are y = -lambda (Ipopt's
// constraint multipliers have the opposite sign to the convention of
// lp_backend.h), and reduced costs are computed as d = c - A^T y (they equal
// Ipopt's z_L - z_U to its tolerance).
//
// Status mapping (ApplicationReturnStatus of the last run -> LpStatus):
//   Solve_Succeeded, Solved_To_Acceptable_Level      -> kOptimal
//   Infeasible_Problem_Detected                      -> kInfeasible
//   Diverging_Iterates                               -> kUnbounded or
//                                                       kInfeasible (below)
//   Maximum_Iterations_Exceeded                      -> kIterationLimit
//   Maximum_CpuTime_Exceeded                         -> kTimeLimit
//   Invalid_Option, Invalid_Problem_Definition       -> std::runtime_error
//   anything else                                    -> kNumericalError
// Ipopt's infeasibility detection (restoration converging to a minimiser of
// the infeasibility) and its divergence test (a primal component beyond
// diverging_iterates_tol) are heuristics; Clp's statuses are certificates.
// Divergence is classified from the last iterate: when x itself ran off
// along a direction that keeps the rows satisfied and lowers the objective
// the LP is reported unbounded, otherwise (a row slack ran off) infeasible.
//
// With LpBackendOptions::ipopt_warm_start, run 1 of a re-solve after
// AddRows, RemoveRows or SetColumnBounds starts from the previous primal-dual
// point (new rows: multiplier 0), pushed
// LpBackendOptions::ipopt_warm_start_push away from the bounds.
#pragma once

#include <vector>

#include "solvers/lp_backend.h"

namespace coverwalk {

class IpoptLpBackend final : public LpBackend {
 public:
  explicit IpoptLpBackend(const LpBackendOptions& options = {});
  ~IpoptLpBackend() override;

 protected:
  void DoLoad() override;
  void DoAddRows(std::span<const LpRow> rows) override;
  void DoRemoveRows(std::span<const int32_t> rows) override;
  void DoSetColumnBounds(std::span<const int32_t> cols) override;
  LpResult DoSolve() override;

 private:
  void ClearWarmStart();

  // Ipopt's own iterate of the last optimal solve (Ipopt's signs), for warm
  // starts; empty when there is none.
  std::vector<double> warm_x_, warm_z_lo_, warm_z_hi_, warm_lambda_;
};

namespace internal {
// For Ipopt's Diverging_Iterates: true when x is large (size = max |x_j| >=
// 1e8), has a clearly negative objective (< -1e-6 size), and violates no row
// by more than max(1e-6 (1 + sum_j |a_ij x_j|), 1e-9 size): a point far along
// an improving ray.
bool LooksLikeUnboundedRay(const LpModel& lp, const std::vector<double>& x);
// The first row whose bounds no x within the column bounds can meet (by more
// than tolerance * max(1, |row bound|)), or -1.
int32_t RowInfeasibleInColumnBounds(const LpModel& lp, double tolerance);
}  // namespace internal

}  // namespace coverwalk
