// The Clp backend: dual simplex (ClpSimplex::dual) on one ClpSimplex object
// kept from Load to Load, so every re-solve after AddRows, RemoveRows or
// SetColumnBounds starts from the previous basis. The first solve after Load
// uses ClpSimplex::initialSolve unless LpBackendOptions::clp_initial_solve is
// off. Added rows enter with their
// slacks basic (the old basis extended stays dual feasible); changed bounds
// leave the basis dual feasible too, and dual simplex restores primal
// feasibility. Solutions are vertices. Status comes from
// ClpSimplex::problemStatus() and secondaryStatus(); infeasible and unbounded
// verdicts are confirmed by primal simplex on the unscaled LP (see the .cc).
// LpResult::iterations counts the pivots Clp reports for the call; after
// initialSolve that excludes the pivots made on the presolved LP (Clp resets
// the count in postsolve), so it is often 0.
#pragma once

#include <memory>

#include "solvers/lp_backend.h"

class ClpSimplex;

namespace coverwalk {

class ClpLpBackend final : public LpBackend {
 public:
  explicit ClpLpBackend(const LpBackendOptions& options = {});
  ~ClpLpBackend() override;

 protected:
  void DoLoad() override;
  void DoAddRows(std::span<const LpRow> rows) override;
  void DoRemoveRows(std::span<const int32_t> rows) override;
  void DoSetColumnBounds(std::span<const int32_t> cols) override;
  LpResult DoSolve() override;
  LpWarmStart DoSaveWarmStart() const override;
  void DoRestoreWarmStart(const LpWarmStart& start) override;

 private:
  // Makes non-basic column j's status consistent with its bounds (a column
  // cannot sit at an infinite bound).
  void FitColumnStatus(int32_t j);

  std::unique_ptr<ClpSimplex> clp_;
  bool has_basis_ = false;  // a Solve() ran since the last Load
};

}  // namespace coverwalk
