#include "solvers/ipopt_lp_backend.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace coverwalk {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt reads bounds <= -1e19 / >= 1e19 as absent (nlp_*_bound_inf).
constexpr Number kIpoptInfinity = 1e20;
constexpr Number kDivergingIterates = 1e12;

Number ToIpopt(double v) {
  if (v == kLpInfinity) return kIpoptInfinity;
  if (v == -kLpInfinity) return -kIpoptInfinity;
  return v;
}

// The LP as an NLP: f(x) = c^T x, g(x) = A x with g_l = row_lo,
// g_u = row_hi. Equality rows have g_l = g_u. The Jacobian is A (entries in
// the model's order) and the Hessian of the Lagrangian is zero.
class LpTnlp final : public Ipopt::TNLP {
 public:
  struct WarmStart {
    const std::vector<double>* x = nullptr;
    const std::vector<double>* z_lo = nullptr;
    const std::vector<double>* z_hi = nullptr;
    const std::vector<double>* lambda = nullptr;
  };

  LpTnlp(const LpModel& lp, WarmStart warm) : lp_(lp), warm_(warm) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = lp_.num_cols();
    m = lp_.num_rows();
    nnz_jac_g = static_cast<Index>(lp_.num_nonzeros());
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index j = 0; j < n; ++j) {
      x_l[j] = ToIpopt(lp_.col_lo(j));
      x_u[j] = ToIpopt(lp_.col_hi(j));
    }
    for (Index i = 0; i < m; ++i) {
      g_l[i] = ToIpopt(lp_.row_lo(i));
      g_u[i] = ToIpopt(lp_.row_hi(i));
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z,
                          Number* z_L, Number* z_U, Index m, bool init_lambda,
                          Number* lambda) override {
    const bool warm = warm_.x != nullptr;
    if (init_x) {
      for (Index j = 0; j < n; ++j) {
        // Ipopt pushes the point into the interior (bound_push or
        // warm_start_bound_push); clamping keeps it near the box.
        const double v = warm ? (*warm_.x)[j] : 0.0;
        x[j] = std::clamp(v, lp_.col_lo(j), lp_.col_hi(j));
      }
    }
    if (init_z) {
      if (!warm) return false;
      std::copy(warm_.z_lo->begin(), warm_.z_lo->end(), z_L);
      std::copy(warm_.z_hi->begin(), warm_.z_hi->end(), z_U);
    }
    if (init_lambda) {
      if (!warm) return false;
      std::copy(warm_.lambda->begin(), warm_.lambda->end(), lambda);
    }
    (void)m;
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    Number sum = 0.0;
    for (Index j = 0; j < n; ++j) sum += lp_.cost(j) * x[j];
    obj_value = sum;
    return true;
  }

  bool eval_grad_f(Index n, const Number*, bool, Number* grad_f) override {
    std::copy(lp_.costs().begin(), lp_.costs().begin() + n, grad_f);
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    std::fill(g, g + m, 0.0);
    const auto& rows = lp_.entry_rows();
    const auto& cols = lp_.entry_cols();
    const auto& vals = lp_.entry_values();
    for (size_t e = 0; e < rows.size(); ++e) g[rows[e]] += vals[e] * x[cols[e]];
    return true;
  }

  bool eval_jac_g(Index, const Number*, bool, Index, Index nele_jac,
                  Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      for (Index e = 0; e < nele_jac; ++e) {
        iRow[e] = lp_.entry_rows()[e];
        jCol[e] = lp_.entry_cols()[e];
      }
    } else {
      std::copy(lp_.entry_values().begin(),
                lp_.entry_values().begin() + nele_jac, values);
    }
    return true;
  }

  bool eval_h(Index, const Number*, bool, Number, Index, const Number*, bool,
              Index, Index*, Index*, Number*) override {
    return true;  // the Hessian of an LP's Lagrangian is zero (nnz 0)
  }

  // In the Mehrotra run: stop (User_Requested_Stop) when the rows stay
  // violated by more than `floor` after mu has reached its floor.
  void StopOnStagnation(double floor) { stagnation_floor_ = floor; }
  bool stopped_on_stagnation() const { return stopped_on_stagnation_; }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number obj_value,
                             Number inf_pr, Number, Number mu, Number, Number,
                             Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (stagnation_floor_ <= 0.0) return true;
    // The barrier parameter is at its floor but the rows are still violated:
    // the signature of an infeasible LP in Mehrotra mode, which otherwise
    // runs on at a fixed infeasibility until the iteration cap. An unbounded
    // LP also keeps some infeasibility while x runs off, but its objective
    // explodes; it is left to run into Diverging_Iterates.
    const bool stuck =
        mu <= 1e-9 && inf_pr > stagnation_floor_ &&
        std::abs(obj_value) <= 10.0 * std::max(1.0, std::abs(last_objective_));
    last_objective_ = obj_value;
    stuck_iterations_ = stuck ? stuck_iterations_ + 1 : 0;
    if (stuck_iterations_ >= 5) {
      stopped_on_stagnation_ = true;
      return false;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x,
                         const Number* z_L, const Number* z_U, Index m,
                         const Number*, const Number* lambda, Number,
                         const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    finalized_ = true;
    x_.assign(x, x + n);
    z_lo_.assign(z_L, z_L + n);
    z_hi_.assign(z_U, z_U + n);
    lambda_.assign(lambda, lambda + m);
  }

  bool finalized() const { return finalized_; }
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& z_lo() const { return z_lo_; }
  const std::vector<double>& z_hi() const { return z_hi_; }
  const std::vector<double>& lambda() const { return lambda_; }

 private:
  const LpModel& lp_;
  WarmStart warm_;
  bool finalized_ = false;
  double stagnation_floor_ = 0.0;  // 0 = never stop early
  bool stopped_on_stagnation_ = false;
  double last_objective_ = 0.0;
  int stuck_iterations_ = 0;
  std::vector<double> x_, z_lo_, z_hi_, lambda_;
};

// Every option call is checked: Ipopt returns false for unknown names and
// out-of-range values.
class CheckedOptions {
 public:
  explicit CheckedOptions(Ipopt::SmartPtr<Ipopt::OptionsList> list)
      : list_(list) {}
  void Str(const std::string& name, const std::string& value) {
    Check(list_->SetStringValue(name, value), name, value);
  }
  void Num(const std::string& name, double value) {
    std::ostringstream text;
    text << value;
    Check(list_->SetNumericValue(name, value), name, text.str());
  }
  void Int(const std::string& name, int value) {
    Check(list_->SetIntegerValue(name, value), name, std::to_string(value));
  }

 private:
  static void Check(bool ok, const std::string& name,
                    const std::string& value) {
    if (!ok) {
      throw std::runtime_error("Ipopt rejected option " + name + " = " + value);
    }
  }
  Ipopt::SmartPtr<Ipopt::OptionsList> list_;
};

const char* IpoptStatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "unknown";
}

}  // namespace

namespace internal {

bool LooksLikeUnboundedRay(const LpModel& lp, const std::vector<double>& x) {
  double objective = 0.0, size = 0.0;
  for (int32_t j = 0; j < lp.num_cols(); ++j) {
    if (!std::isfinite(x[j])) return false;
    objective += lp.cost(j) * x[j];
    size = std::max(size, std::abs(x[j]));
  }
  if (size < 1e8 || objective > -1e-6 * size) return false;
  std::vector<double> ax(lp.num_rows(), 0.0), magnitude(lp.num_rows(), 0.0);
  for (size_t e = 0; e < lp.entry_rows().size(); ++e) {
    const double term = lp.entry_values()[e] * x[lp.entry_cols()[e]];
    ax[lp.entry_rows()[e]] += term;
    magnitude[lp.entry_rows()[e]] += std::abs(term);
  }
  for (int32_t i = 0; i < lp.num_rows(); ++i) {
    const double violation =
        std::max({0.0, lp.row_lo(i) - ax[i], ax[i] - lp.row_hi(i)});
    // Rows the ray does not touch may still be a little violated when Ipopt
    // stops (it diverges before it converges): compare with the ray's size.
    if (violation > std::max(1e-6 * (1.0 + magnitude[i]), 1e-9 * size)) {
      return false;
    }
  }
  return true;
}

int32_t RowInfeasibleInColumnBounds(const LpModel& lp, double tolerance) {
  const int32_t m = lp.num_rows();
  // Finite parts of the activity range and counts of infinite contributions.
  std::vector<double> lo(m, 0.0), hi(m, 0.0);
  std::vector<int32_t> lo_inf(m, 0), hi_inf(m, 0);
  for (size_t e = 0; e < lp.entry_rows().size(); ++e) {
    const int32_t i = lp.entry_rows()[e], j = lp.entry_cols()[e];
    const double a = lp.entry_values()[e];
    const double at_lo = a > 0 ? lp.col_lo(j) : lp.col_hi(j);
    const double at_hi = a > 0 ? lp.col_hi(j) : lp.col_lo(j);
    if (std::isfinite(at_lo))
      lo[i] += a * at_lo;
    else
      ++lo_inf[i];
    if (std::isfinite(at_hi))
      hi[i] += a * at_hi;
    else
      ++hi_inf[i];
  }
  for (int32_t i = 0; i < m; ++i) {
    const double rlo = lp.row_lo(i), rhi = lp.row_hi(i);
    if (hi_inf[i] == 0 && std::isfinite(rlo) &&
        hi[i] < rlo - tolerance * std::max(1.0, std::abs(rlo))) {
      return i;
    }
    if (lo_inf[i] == 0 && std::isfinite(rhi) &&
        lo[i] > rhi + tolerance * std::max(1.0, std::abs(rhi))) {
      return i;
    }
  }
  return -1;
}

}  // namespace internal

IpoptLpBackend::IpoptLpBackend(const LpBackendOptions& options)
    : LpBackend(LpBackendKind::kIpopt, options) {}

IpoptLpBackend::~IpoptLpBackend() = default;

void IpoptLpBackend::DoLoad() { ClearWarmStart(); }

void IpoptLpBackend::ClearWarmStart() {
  warm_x_.clear();
  warm_z_lo_.clear();
  warm_z_hi_.clear();
  warm_lambda_.clear();
}

void IpoptLpBackend::DoAddRows(std::span<const LpRow> rows) {
  if (!warm_lambda_.empty()) warm_lambda_.resize(num_rows(), 0.0);
  (void)rows;
}

void IpoptLpBackend::DoRemoveRows(std::span<const int32_t> rows) {
  if (warm_lambda_.empty()) return;
  std::vector<double> kept;
  kept.reserve(num_rows());
  size_t k = 0;
  for (int32_t i = 0; i < static_cast<int32_t>(warm_lambda_.size()); ++i) {
    if (k < rows.size() && rows[k] == i) {
      ++k;
      continue;
    }
    kept.push_back(warm_lambda_[i]);
  }
  warm_lambda_ = std::move(kept);
}

void IpoptLpBackend::DoSetColumnBounds(std::span<const int32_t>) {
  // The warm-start point is clamped into the new bounds and pushed inside by
  // Ipopt at the next Solve().
}

namespace {

struct Pass {
  Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
  int iterations = 0;
  double cpu_seconds = 0.0;
  Ipopt::SmartPtr<LpTnlp> tnlp;
};

// One Ipopt run on `lp`. `mehrotra` selects Mehrotra's predictor-corrector
// (fast on LPs, but without the line search and restoration phase that
// detect infeasibility); otherwise Ipopt's default filter line search.
Pass RunIpopt(const LpModel& lp, const LpBackendOptions& opt, bool mehrotra,
              int max_iter, double cpu_seconds, LpTnlp::WarmStart warm) {
  // A fresh application per run: options are applied from scratch, and
  // Initialize("") skips reading an ipopt.opt file from the working
  // directory.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app =
      new Ipopt::IpoptApplication(/*create_console_out=*/opt.verbosity >= 2);
  CheckedOptions set(app->Options());
  set.Str("sb", "yes");  // no banner
  set.Int("print_level", opt.verbosity >= 2 ? 5 : 0);
  // The LP structure: A is the constant Jacobian, the Hessian is zero.
  set.Str("jac_c_constant", "yes");
  set.Str("jac_d_constant", "yes");
  set.Str("hessian_constant", "yes");
  // Always regularise the constraint block of the KKT matrix: balance rows
  // of circulations are rank deficient (they sum to zero), and without it
  // the multipliers drift along the null space (to 1e15 on the catalogue's
  // circulation_integral), wrecking c - A^T y.
  set.Str("perturb_always_cd", "yes");
  // Honour the bounds exactly (Ipopt's default relaxes them by 1e-8, which
  // leaves values 1e-8 outside rows and bounds); near-bound values are then
  // ~1e-10 and snapped.
  set.Num("bound_relax_factor", 0.0);
  // Fixed columns stay variables with a tiny box, so branching on many
  // columns never leaves fewer free variables than equality rows.
  set.Str("fixed_variable_treatment", "relax_bounds");
  set.Num("tol", opt.ipopt_tol);
  set.Num("constr_viol_tol", opt.primal_tolerance);
  set.Num("dual_inf_tol", opt.dual_tolerance);
  set.Int("max_iter", max_iter);
  if (std::isfinite(cpu_seconds)) set.Num("max_cpu_time", cpu_seconds);
  if (mehrotra) set.Str("mehrotra_algorithm", "yes");
  // Iterates this large mean a ray (LooksLikeUnboundedRay) or a diverging
  // slack; Ipopt's default 1e20 lets the line-search run creep towards it
  // for thousands of iterations on unbounded LPs.
  set.Num("diverging_iterates_tol", kDivergingIterates);
  if (warm.x != nullptr) {
    // Ipopt's warm start keeps the previous x, z and lambda but moves them
    // this far (absolute and relative) from the bounds. Measured: pushes of
    // 1e-9 take 10x the iterations of a cold start after added cuts, 1e-1
    // about 30% fewer than cold (third_party_notes/ipopt.md).
    const double push = opt.ipopt_warm_start_push;
    set.Str("warm_start_init_point", "yes");
    set.Num("warm_start_bound_push", push);
    set.Num("warm_start_bound_frac", push);
    set.Num("warm_start_slack_bound_push", push);
    set.Num("warm_start_slack_bound_frac", push);
    set.Num("warm_start_mult_bound_push", push);
  }
  const Ipopt::ApplicationReturnStatus init = app->Initialize("");
  if (init != Ipopt::Solve_Succeeded) {
    throw std::runtime_error(std::string("Ipopt Initialize failed: ") +
                             IpoptStatusName(init));
  }
  Pass pass;
  pass.tnlp = new LpTnlp(lp, warm);
  if (mehrotra) {
    pass.tnlp->StopOnStagnation(std::max(1e-4, 1e3 * opt.primal_tolerance));
  }
  pass.status = app->OptimizeTNLP(
      Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(pass.tnlp)));
  if (pass.status == Ipopt::Invalid_Option ||
      pass.status == Ipopt::Invalid_Problem_Definition) {
    throw std::runtime_error(std::string("Ipopt OptimizeTNLP: ") +
                             IpoptStatusName(pass.status));
  }
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  if (Ipopt::IsValid(stats)) {
    pass.iterations = stats->IterationCount();
    pass.cpu_seconds = stats->TotalCpuTime();
  }
  return pass;
}

}  // namespace

LpResult IpoptLpBackend::DoSolve() {
  const LpBackendOptions& opt = options();
  const LpModel& lp = model();
  const int32_t n = lp.num_cols(), m = lp.num_rows();
  if (lp.num_nonzeros() > std::numeric_limits<Index>::max()) {
    throw std::runtime_error("Ipopt: too many non-zeros for Ipopt::Index");
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  LpResult r;
  r.x.assign(n, nan);
  r.reduced_costs.assign(n, nan);
  r.row_activity.assign(m, nan);
  r.row_duals.assign(m, nan);

  // Rows the column bounds alone make infeasible (all arcs of a covering row
  // fixed to 0 by branching): no Ipopt run needed.
  const int32_t bad_row =
      internal::RowInfeasibleInColumnBounds(lp, opt.primal_tolerance);
  if (bad_row >= 0) {
    r.status = LpStatus::kInfeasible;
    r.objective = kLpInfinity;
    r.message = "row " + std::to_string(bad_row) +
                " cannot be satisfied within the column bounds (no Ipopt run)";
    ClearWarmStart();
    return r;
  }

  const bool warm = opt.ipopt_warm_start && !warm_x_.empty() &&
                    static_cast<int32_t>(warm_x_.size()) == n &&
                    static_cast<int32_t>(warm_lambda_.size()) == m;
  LpTnlp::WarmStart warm_point;
  if (warm) warm_point = {&warm_x_, &warm_z_lo_, &warm_z_hi_, &warm_lambda_};

  // Pass 1: Mehrotra, at most ipopt_mehrotra_iterations.
  const int first_cap =
      std::min(opt.ipopt_iteration_limit, opt.ipopt_mehrotra_iterations);
  Pass pass = RunIpopt(lp, opt, /*mehrotra=*/true, first_cap,
                       opt.time_limit_seconds, warm_point);
  std::ostringstream msg;
  msg << "Ipopt Mehrotra pass" << (warm ? " (warm start)" : "") << ": "
      << IpoptStatusName(pass.status) << " after " << pass.iterations
      << " iterations";
  if (pass.tnlp->stopped_on_stagnation()) {
    msg << " (stopped: primal infeasibility stagnated)";
  }
  r.iterations = pass.iterations;
  const bool ray = pass.status == Ipopt::Diverging_Iterates &&
                   pass.tnlp->finalized() &&
                   internal::LooksLikeUnboundedRay(lp, pass.tnlp->x());
  const bool settled = pass.status == Ipopt::Solve_Succeeded ||
                       pass.status == Ipopt::Solved_To_Acceptable_Level ||
                       ray || pass.status == Ipopt::Maximum_CpuTime_Exceeded ||
                       (pass.status == Ipopt::Maximum_Iterations_Exceeded &&
                        first_cap >= opt.ipopt_iteration_limit);
  if (!settled) {
    // Pass 2: Ipopt's filter line search with its restoration phase, which
    // tells infeasible LPs (Infeasible_Problem_Detected) from unbounded ones.
    const double seconds = opt.time_limit_seconds - pass.cpu_seconds;
    if (seconds <= 0.0) {
      pass.status = Ipopt::Maximum_CpuTime_Exceeded;
    } else {
      pass = RunIpopt(lp, opt, /*mehrotra=*/false,
                      opt.ipopt_iteration_limit - r.iterations, seconds, {});
      r.iterations += pass.iterations;
      msg << "; line-search pass: " << IpoptStatusName(pass.status) << " after "
          << pass.iterations << " iterations";
    }
  }
  const bool finalized = Ipopt::IsValid(pass.tnlp) && pass.tnlp->finalized();

  switch (pass.status) {
    case Ipopt::Solve_Succeeded:
      r.status = LpStatus::kOptimal;
      break;
    case Ipopt::Solved_To_Acceptable_Level:
      r.status = LpStatus::kOptimal;
      msg << " (only the acceptable_tol level was reached)";
      break;
    case Ipopt::Infeasible_Problem_Detected:
      r.status = LpStatus::kInfeasible;
      break;
    case Ipopt::Diverging_Iterates: {
      // Ipopt stops when a primal component (x or a row slack) passes
      // diverging_iterates_tol. A diverging x that keeps A x within the row
      // bounds with a falling objective is a ray: unbounded. Otherwise a
      // slack ran off: the rows cannot be met.
      const bool unbounded =
          finalized && internal::LooksLikeUnboundedRay(lp, pass.tnlp->x());
      r.status = unbounded ? LpStatus::kUnbounded : LpStatus::kInfeasible;
      msg << (unbounded ? " (the last iterate is a feasible improving ray)"
                        : " (the rows are violated at the last iterate)");
      break;
    }
    case Ipopt::Maximum_Iterations_Exceeded:
      r.status = LpStatus::kIterationLimit;
      break;
    case Ipopt::Maximum_CpuTime_Exceeded:
      r.status = LpStatus::kTimeLimit;
      break;
    default:
      r.status = LpStatus::kNumericalError;
      break;
  }
  r.message = msg.str();

  if (finalized) {
    r.x = pass.tnlp->x();
    for (int32_t j = 0; j < n; ++j) {
      const double lo = lp.col_lo(j), hi = lp.col_hi(j);
      double& v = r.x[j];
      v = std::clamp(v, lo, hi);
      if (std::isfinite(lo) &&
          v - lo <= opt.ipopt_bound_snap * std::max(1.0, std::abs(lo))) {
        v = lo;
      }
      if (std::isfinite(hi) &&
          hi - v <= opt.ipopt_bound_snap * std::max(1.0, std::abs(hi))) {
        v = hi;
      }
    }
    r.row_activity = lp.RowActivity(r.x);
    for (int32_t i = 0; i < m; ++i) r.row_duals[i] = -pass.tnlp->lambda()[i];
    r.reduced_costs = lp.ReducedCosts(r.row_duals);
  }
  if (r.status == LpStatus::kOptimal && finalized) {
    // Ipopt can report success at a point that is not an LP optimum (e.g.
    // it treats an LP with as many equality rows as columns as a square
    // system and ignores the objective): check the signs of the reduced
    // costs against the bounds they would need.
    for (int32_t j = 0; j < n; ++j) {
      const double d = r.reduced_costs[j];
      const double tol = std::max(1e-5, 100.0 * opt.dual_tolerance) *
                         std::max(1.0, std::abs(lp.cost(j)));
      const bool bad = (d < -tol && !std::isfinite(lp.col_hi(j))) ||
                       (d > tol && !std::isfinite(lp.col_lo(j)));
      if (bad) {
        r.status = LpStatus::kNumericalError;
        msg << "; rejected: column " << j << " has reduced cost " << d
            << " against an infinite bound (the dual is infeasible, the point "
               "is not an optimum)";
        r.message = msg.str();
        break;
      }
    }
  }
  switch (r.status) {
    case LpStatus::kInfeasible:
      r.objective = kLpInfinity;
      break;
    case LpStatus::kUnbounded:
      r.objective = -kLpInfinity;
      break;
    default:
      r.objective = finalized ? lp.Objective(r.x) : nan;
  }

  if (r.status == LpStatus::kOptimal && finalized) {
    warm_x_ = pass.tnlp->x();
    warm_z_lo_ = pass.tnlp->z_lo();
    warm_z_hi_ = pass.tnlp->z_hi();
    warm_lambda_ = pass.tnlp->lambda();
  } else {
    ClearWarmStart();  // no usable warm-start point
  }
  return r;
}

}  // namespace coverwalk
