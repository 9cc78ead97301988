#include "solvers/clp_lp_backend.h"

#include <ClpSimplex.hpp>
#include <CoinFinite.hpp>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace coverwalk {
namespace {

// Clp's infinity is COIN_DBL_MAX.
double ToClp(double v) {
  if (v == kLpInfinity) return COIN_DBL_MAX;
  if (v == -kLpInfinity) return -COIN_DBL_MAX;
  return v;
}

std::vector<double> ToClp(const std::vector<double>& v) {
  std::vector<double> out(v.size());
  for (size_t k = 0; k < v.size(); ++k) out[k] = ToClp(v[k]);
  return out;
}

void ThrowIfSizesDiffer(const ClpSimplex& clp, const LpModel& model,
                        const char* after) {
  if (clp.getNumCols() != model.num_cols() ||
      clp.getNumRows() != model.num_rows()) {
    std::ostringstream out;
    out << "Clp: after " << after << " the model has " << clp.getNumRows()
        << " rows and " << clp.getNumCols() << " columns, expected "
        << model.num_rows() << " and " << model.num_cols();
    throw std::runtime_error(out.str());
  }
}

std::vector<double> Copy(const double* values, int count) {
  if (values == nullptr) {
    return std::vector<double>(static_cast<size_t>(count),
                               std::numeric_limits<double>::quiet_NaN());
  }
  return std::vector<double>(values, values + count);
}

}  // namespace

ClpLpBackend::ClpLpBackend(const LpBackendOptions& options)
    : LpBackend(LpBackendKind::kClp, options) {}

ClpLpBackend::~ClpLpBackend() = default;

void ClpLpBackend::DoLoad() {
  const LpModel& lp = model();
  const LpSparseMatrix csc = lp.ColumnMajor();
  if (csc.start.back() >
      static_cast<int64_t>(std::numeric_limits<CoinBigIndex>::max())) {
    throw std::runtime_error("Clp: too many non-zeros for CoinBigIndex");
  }
  const std::vector<CoinBigIndex> start(csc.start.begin(), csc.start.end());
  const std::vector<double> col_lo = ToClp(lp.col_lo());
  const std::vector<double> col_hi = ToClp(lp.col_hi());
  const std::vector<double> row_lo = ToClp(lp.row_lo());
  const std::vector<double> row_hi = ToClp(lp.row_hi());
  clp_ = std::make_unique<ClpSimplex>();
  clp_->setLogLevel(0);
  clp_->setOptimizationDirection(1.0);  // minimise
  has_basis_ = false;
  clp_->loadProblem(lp.num_cols(), lp.num_rows(), start.data(),
                    csc.index.data(), csc.value.data(), col_lo.data(),
                    col_hi.data(), lp.costs().data(), row_lo.data(),
                    row_hi.data());
  ThrowIfSizesDiffer(*clp_, lp, "loadProblem");
}

void ClpLpBackend::DoAddRows(std::span<const LpRow> rows) {
  const int old_rows = clp_->getNumRows();
  std::vector<double> lo, hi, elements;
  std::vector<CoinBigIndex> starts{0};
  std::vector<int> columns;
  for (const LpRow& row : rows) {
    lo.push_back(ToClp(row.lo));
    hi.push_back(ToClp(row.hi));
    for (const LpTerm& t : row.terms) {
      columns.push_back(t.index);
      elements.push_back(t.value);
    }
    starts.push_back(static_cast<CoinBigIndex>(columns.size()));
  }
  clp_->addRows(static_cast<int>(rows.size()), lo.data(), hi.data(),
                starts.data(), columns.data(), elements.data());
  ThrowIfSizesDiffer(*clp_, model(), "addRows");
  // The old basis plus the new slacks is a basis of the bigger LP, and it is
  // still dual feasible: dual simplex only has to repair the violated rows.
  for (int i = old_rows; i < clp_->getNumRows(); ++i) {
    clp_->setRowStatus(i, ClpSimplex::basic);
  }
}

void ClpLpBackend::DoRemoveRows(std::span<const int32_t> rows) {
  clp_->deleteRows(static_cast<int>(rows.size()), rows.data());
  ThrowIfSizesDiffer(*clp_, model(), "deleteRows");
}

void ClpLpBackend::DoSetColumnBounds(std::span<const int32_t> cols) {
  const LpModel& lp = model();
  for (int32_t j : cols) {
    clp_->setColumnBounds(j, ToClp(lp.col_lo(j)), ToClp(lp.col_hi(j)));
    FitColumnStatus(j);
  }
}

LpWarmStart ClpLpBackend::DoSaveWarmStart() const {
  LpWarmStart start;
  if (!has_basis_ || clp_->statusArray() == nullptr) return start;
  const size_t size =
      static_cast<size_t>(clp_->numberColumns() + clp_->numberRows());
  start.data.assign(clp_->statusArray(), clp_->statusArray() + size);
  return start;
}

void ClpLpBackend::DoRestoreWarmStart(const LpWarmStart& start) {
  clp_->copyinStatus(start.data.data());
  for (int32_t j = 0; j < model().num_cols(); ++j) FitColumnStatus(j);
  has_basis_ = true;  // the next Solve() is a dual simplex from this basis
}

void ClpLpBackend::FitColumnStatus(int32_t j) {
  const LpModel& lp = model();
  const double lo = lp.col_lo(j), hi = lp.col_hi(j);
  const ClpSimplex::Status status = clp_->getColumnStatus(j);
  if (status == ClpSimplex::basic || status == ClpSimplex::superBasic) return;
  const bool lo_finite = std::isfinite(lo), hi_finite = std::isfinite(hi);
  ClpSimplex::Status fixed = status;
  if (lo == hi) {
    fixed = ClpSimplex::isFixed;
  } else if (status == ClpSimplex::atUpperBound && !hi_finite) {
    fixed = lo_finite ? ClpSimplex::atLowerBound : ClpSimplex::isFree;
  } else if ((status == ClpSimplex::atLowerBound ||
              status == ClpSimplex::isFixed) &&
             !lo_finite) {
    fixed = hi_finite ? ClpSimplex::atUpperBound : ClpSimplex::isFree;
  } else if (status == ClpSimplex::isFixed) {
    fixed = ClpSimplex::atLowerBound;
  } else if (status == ClpSimplex::isFree && (lo_finite || hi_finite)) {
    fixed = lo_finite ? ClpSimplex::atLowerBound : ClpSimplex::atUpperBound;
  }
  clp_->setColumnStatus(j, fixed);
}

LpResult ClpLpBackend::DoSolve() {
  const LpBackendOptions& opt = options();
  clp_->setMaximumIterations(opt.simplex_iteration_limit);
  // Clp: a negative maximum means no limit; the clock starts when set.
  clp_->setMaximumSeconds(
      std::isfinite(opt.time_limit_seconds) ? opt.time_limit_seconds : -1.0);
  clp_->setPrimalTolerance(opt.primal_tolerance);
  clp_->setDualTolerance(opt.dual_tolerance);
  clp_->setLogLevel(opt.verbosity >= 2 ? 1 : 0);

  const bool cold = !has_basis_;
  has_basis_ = true;
  const int returned =
      cold && opt.clp_initial_solve ? clp_->initialSolve() : clp_->dual();
  int status = clp_->problemStatus();
  int primal_returned = -1;
  int64_t iterations = clp_->numberIterations();  // per call, not cumulative
  if (status == 1 || status == 2) {
    // Confirm infeasible/unbounded with primal simplex on the unscaled LP,
    // from the final basis. Clp 1.17.6 with any scaling but 0 and 5 reports
    // a feasible, unbounded LP (random_feasible_seed13 with its odd rows
    // removed: several empty columns) as primal infeasible, in dual, primal
    // and initialSolve alike.
    const int scaling = clp_->scalingFlag();
    clp_->scaling(0);
    primal_returned = clp_->primal();
    status = clp_->problemStatus();
    iterations += clp_->numberIterations();
    clp_->scaling(scaling);
  }
  const int secondary = clp_->secondaryStatus();

  const LpModel& lp = model();
  const int n = lp.num_cols(), m = lp.num_rows();
  LpResult r;
  r.iterations = iterations;
  r.x = Copy(clp_->primalColumnSolution(), n);
  r.row_activity = Copy(clp_->primalRowSolution(), m);
  r.row_duals = Copy(clp_->dualRowSolution(), m);
  r.reduced_costs = Copy(clp_->dualColumnSolution(), n);
  r.objective = clp_->objectiveValue();

  std::ostringstream msg;
  msg << "Clp " << (cold && opt.clp_initial_solve ? "initialSolve()" : "dual()")
      << " returned " << returned;
  if (primal_returned != -1) {
    msg << ", unscaled primal() returned " << primal_returned;
  }
  msg << "; problemStatus " << status << ", secondaryStatus " << secondary;
  switch (status) {
    case 0:
      r.status = LpStatus::kOptimal;
      if (secondary >= 2 && secondary <= 4) {
        msg << " (optimal for the scaled LP; the unscaled LP has small "
               "infeasibilities)";
      }
      break;
    case 1:
      r.status = LpStatus::kInfeasible;
      r.objective = kLpInfinity;
      msg << " (primal infeasible)";
      break;
    case 2:
      r.status = LpStatus::kUnbounded;
      r.objective = -kLpInfinity;
      msg << " (dual infeasible: unbounded)";
      break;
    case 3:
      r.status =
          secondary == 9 ? LpStatus::kTimeLimit : LpStatus::kIterationLimit;
      msg << (secondary == 9 ? " (stopped on time)"
                             : " (stopped on iterations)");
      break;
    default:
      r.status = LpStatus::kNumericalError;
      msg << " (stopped on errors)";
      break;
  }
  r.message = msg.str();
  return r;
}

}  // namespace coverwalk
