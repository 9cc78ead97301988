#include "solvers/branch_and_cut.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/check.h"
#include "core/errors.h"
#include "core/interrupt.h"
#include "solvers/branching.h"
#include "solvers/cut_pool.h"
#include "solvers/node_queue.h"
#include "solvers/reduced_cost_fixing.h"

namespace coverwalk {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A closed search, or a gap at most this (relative), is reported optimal.
constexpr double kOptimalityGap = 1e-6;

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string FormatValue(double v) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

}  // namespace

std::string FormatGapPercent(double gap) {
  if (!std::isfinite(gap)) return "-";
  const double percent = 100.0 * std::max(0.0, gap);
  if (percent < 5e-4) return "0%";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g%%", percent);
  return buffer;
}

double SafeLpDualBound(const LpModel& model, const LpResult& result,
                       double dual_tolerance) {
  const double fallback =
      result.objective - 1e-6 * std::max(1.0, std::abs(result.objective));
  double bound = 0.0;
  for (int32_t i = 0; i < model.num_rows(); ++i) {
    const double y = result.row_duals[static_cast<size_t>(i)];
    if (std::abs(y) <= dual_tolerance) continue;
    const double b = y > 0 ? model.row_lo(i) : model.row_hi(i);
    if (!std::isfinite(b)) return fallback;
    bound += y * b;
  }
  for (int32_t j = 0; j < model.num_cols(); ++j) {
    const double d = result.reduced_costs[static_cast<size_t>(j)];
    if (std::abs(d) <= dual_tolerance) continue;
    const double b = d > 0 ? model.col_lo(j) : model.col_hi(j);
    if (!std::isfinite(b)) return fallback;
    bound += d * b;
  }
  if (!std::isfinite(bound)) return fallback;
  // D(y) never exceeds the primal objective of an optimal pair by more than
  // round-off; keep the smaller so a noisy dual cannot overstate the bound.
  return std::min(bound, result.objective);
}

bool BranchAndCutOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& what) {
    if (error != nullptr) *error = "BranchAndCutOptions: " + what;
    return false;
  };
  if (!(time_limit_seconds > 0.0)) {
    return fail("time_limit_seconds = " + FormatValue(time_limit_seconds) +
                " must be > 0 (infinity = no limit)");
  }
  if (node_limit < 1) {
    return fail("node_limit = " + std::to_string(node_limit) +
                " must be >= 1");
  }
  if (!(relative_gap >= 0.0 && relative_gap < 1.0)) {
    return fail("relative_gap = " + FormatValue(relative_gap) +
                " must be in [0, 1)");
  }
  if (!(absolute_gap >= 0.0) || !std::isfinite(absolute_gap)) {
    return fail("absolute_gap = " + FormatValue(absolute_gap) +
                " must be finite and >= 0");
  }
  if (!(integrality_tolerance > 0.0 && integrality_tolerance <= 0.1)) {
    return fail("integrality_tolerance = " +
                FormatValue(integrality_tolerance) + " must be in (0, 0.1]");
  }
  if (!(cut_violation_tolerance > 0.0 && cut_violation_tolerance <= 0.1)) {
    return fail("cut_violation_tolerance = " +
                FormatValue(cut_violation_tolerance) +
                " must be in (0, 0.1]");
  }
  if (max_cut_rounds_root < 0 || max_cut_rounds_node < 0) {
    return fail("max_cut_rounds_root and max_cut_rounds_node must be >= 0");
  }
  if (!(tailing_off_relative_gain >= 0.0) ||
      !std::isfinite(tailing_off_relative_gain)) {
    return fail("tailing_off_relative_gain = " +
                FormatValue(tailing_off_relative_gain) +
                " must be finite and >= 0");
  }
  if (tailing_off_rounds < 1) {
    return fail("tailing_off_rounds = " + std::to_string(tailing_off_rounds) +
                " must be >= 1");
  }
  if (cut_age_limit < 1) {
    return fail("cut_age_limit = " + std::to_string(cut_age_limit) +
                " must be >= 1");
  }
  if (strong_branching_candidates < 0 || strong_branching_reliability < 0) {
    return fail("strong_branching_candidates and "
                "strong_branching_reliability must be >= 0");
  }
  if (strong_branching_threads < 0 || strong_branching_iteration_limit < 0) {
    return fail(
        "strong_branching_threads and "
        "strong_branching_iteration_limit must be >= 0");
  }
  if (heuristic_frequency < 1) {
    return fail("heuristic_frequency = " +
                std::to_string(heuristic_frequency) + " must be >= 1");
  }
  if (std::isnan(known_lower_bound) || known_lower_bound == kInf) {
    return fail("known_lower_bound = " + FormatValue(known_lower_bound) +
                " must be a number < infinity");
  }
  if (verbosity < 0 || verbosity > 2) {
    return fail("verbosity = " + std::to_string(verbosity) +
                " must be in [0, 2]");
  }
  if (!(log_interval_seconds > 0.0)) {
    return fail("log_interval_seconds = " +
                FormatValue(log_interval_seconds) + " must be > 0");
  }
  return true;
}

const char* BranchAndCutStatusName(BranchAndCutStatus status) {
  switch (status) {
    case BranchAndCutStatus::kOptimal:
      return "optimal";
    case BranchAndCutStatus::kGapReached:
      return "gap reached";
    case BranchAndCutStatus::kTimeLimit:
      return "time limit";
    case BranchAndCutStatus::kNodeLimit:
      return "node limit";
    case BranchAndCutStatus::kInfeasible:
      return "infeasible";
    case BranchAndCutStatus::kLpFailures:
      return "LP failures";
    case BranchAndCutStatus::kInterrupted:
      return "interrupted";
  }
  return "unknown";
}

std::string BranchAndCutResult::BriefReport() const {
  std::ostringstream out;
  out.precision(8);
  out << BranchAndCutStatusName(status);
  if (has_solution) out << ", objective " << objective;
  out << ", bound " << FormatValue(bound);
  if (has_solution && std::isfinite(gap)) {
    out << ", gap " << FormatGapPercent(gap);
  }
  out.precision(4);
  out << ", " << nodes << " nodes, " << cuts_added << " cuts, " << lp_solves
      << " LPs, " << seconds << " s";
  return out.str();
}

std::string BranchAndCutResult::FullReport() const {
  std::ostringstream out;
  out.precision(6);
  out << "branch-and-cut: " << BriefReport() << "\n";
  if (!message.empty()) out << "  " << message << "\n";
  out << "  root LP bound " << FormatValue(root_lp_bound)
      << ", root bound after cuts " << FormatValue(root_bound) << "\n";
  out << "  nodes " << nodes << " (open " << open_nodes << ", max depth "
      << max_depth << "), LPs " << lp_solves << " (" << strong_branching_lps
      << " strong branching, " << lp_iterations << " iterations, "
      << lp_failures << " failures)\n";
  out << "  cuts: " << cut_rounds << " rounds, " << cuts_added
      << " separated, " << cuts_from_pool << " from the pool, "
      << cuts_removed << " aged out; " << lazy_rejections
      << " integral points rejected\n";
  out << "  heuristics: " << heuristic_calls << " calls, "
      << heuristic_solutions << " improving; " << incumbent_updates
      << " incumbent updates; " << columns_fixed
      << " bounds tightened by reduced costs\n";
  for (const SeparatorReport& sep : separators) {
    out << "  separator " << sep.name << ": " << sep.calls << " calls, "
        << sep.cuts_returned << " cuts returned, " << sep.cuts_added
        << " added, " << sep.seconds << " s\n";
  }
  out << "  time " << seconds << " s: LP " << lp_seconds << " s, separation "
      << separation_seconds << " s, heuristics " << heuristic_seconds
      << " s\n";
  return out.str();
}

BranchAndCutCallbacks::~BranchAndCutCallbacks() = default;

bool BranchAndCutCallbacks::CheckIntegral(std::span<const double> x,
                                          std::vector<double>* solution,
                                          std::vector<LpRow>* /*cuts*/) {
  solution->assign(x.begin(), x.end());
  return true;
}

void BranchAndCutCallbacks::SeparateFractional(std::span<const double>,
                                               std::vector<LpRow>*) {}

bool BranchAndCutCallbacks::Heuristic(std::span<const double>,
                                      std::vector<double>*) {
  return false;
}

// ---------------------------------------------------------------------------

class BranchAndCut::Impl {
 public:
  Impl(MixedIntegerProblem problem, LpBackend* backend,
       BranchAndCutCallbacks* callbacks, const BranchAndCutOptions& options);

  void SetIncumbent(std::span<const double> solution);
  void AddSeparator(CutSeparator* separator);
  BranchAndCutResult Solve();

 private:
  enum class NodeOutcome { kPruned, kBranched, kFailed };

  int32_t n() const { return problem_.lp.num_cols(); }
  double Cutoff() const;  // prune nodes whose bound is at or above this
  double RoundBound(double bound) const;
  // The bound an optimal LP result proves (rounded when the objective is
  // integral): Clp returns a vertex with exact objective; Ipopt a
  // near-optimal interior point, whose safe bound is the dual objective D(y).
  double LpBound(const LpResult& lp) const;
  // `x` with its integer columns rounded to integers.
  std::vector<double> RoundedOnIntegers(std::span<const double> x) const;
  // The search's time limit has passed.
  bool OutOfTime() const;
  bool LimitReached();
  void ApplyBounds(const BranchAndBoundNode& node, bool* feasible);
  NodeOutcome ProcessNode(BranchAndBoundNode* node, NodeChildren* children);
  bool IsIntegral(std::span<const double> x) const;
  // Checks `solution` against the original LP and integrality; returns an
  // empty string when feasible, else what is violated.
  std::string Infeasibility(std::span<const double> solution) const;
  void OfferSolution(std::span<const double> solution, bool from_heuristic);
  void RunHeuristic(std::span<const double> x);
  // callbacks->SeparateFractional and the separators on the LP point of a
  // node at `depth`; returns the number of rows added to the LP.
  int32_t SeparateFractional(const LpResult& lp, int32_t depth, int32_t round);
  // Open nodes that the incumbent does not prune.
  int64_t UnprunedOpenNodes() const;
  void ReducedCostFixing();
  // Branching column at an LP point of bound `bound` whose basis is
  // `base` (branching.h); strong-branching LPs are counted in result_.
  int32_t SelectBranchColumn(std::span<const double> x, double bound,
                             const LpWarmStart& base);
  double GlobalBound() const;
  void Log(bool force, const char* event);
  // True (and the bound remembered) when a node of this bound is pruned.
  bool PrunedByBound(double bound);

  MixedIntegerProblem problem_;
  LpBackend* backend_;
  BranchAndCutCallbacks* callbacks_;
  std::vector<CutSeparator*> separators_;
  std::vector<int64_t> separator_added_;  // new pool rows per separator
  BranchAndCutCallbacks default_callbacks_;
  BranchAndCutOptions options_;
  bool solved_ = false;

  std::vector<double> root_lo_, root_hi_;  // tightened by RC fixing
  std::vector<double> cur_lo_, cur_hi_;    // as loaded in the backend
  std::vector<int32_t> dirty_;  // columns whose current bounds != root
  std::vector<uint8_t> is_dirty_;
  bool integral_objective_ = false;

  // Built once the problem and the options are validated.
  std::optional<CutPool> cut_pool_;
  std::optional<ReliabilityBranching> branching_;
  std::optional<BranchImplications> implications_;

  // The root LP after its cuts, for reduced-cost fixing; set when the
  // root is branched.
  std::optional<RootLpSolution> root_lp_;

  NodeQueue queue_;
  double current_bound_ = kInf;  // bound of the node in process

  BranchAndCutResult result_;
  bool incomplete_ = false;  // nodes dropped without a bound
  bool time_up_ = false;     // an LP stopped at the search's time limit
  // Lowest bound of a node dropped after an LP failure, and of a node pruned
  // by the cutoff tolerance below the incumbent: both stay in the bound.
  double dropped_min_ = kInf;
  double cutoff_pruned_min_ = kInf;
  Clock::time_point start_;
  double last_log_ = -kInf;
};

BranchAndCut::Impl::Impl(MixedIntegerProblem problem, LpBackend* backend,
                         BranchAndCutCallbacks* callbacks,
                         const BranchAndCutOptions& options)
    : problem_(std::move(problem)),
      backend_(backend),
      callbacks_(callbacks != nullptr ? callbacks : &default_callbacks_),
      options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw InputError(error);
  if (backend_ == nullptr) throw InputError("BranchAndCut: no LP backend");
  const size_t cols = static_cast<size_t>(problem_.lp.num_cols());
  if (cols == 0) throw InputError("BranchAndCut: the problem has no columns");
  if (problem_.integer.size() != cols) {
    throw InputError("BranchAndCut: integer has " +
                     std::to_string(problem_.integer.size()) +
                     " entries for " + std::to_string(cols) + " columns");
  }
  if (problem_.branch_priority.empty()) {
    problem_.branch_priority.assign(cols, 0);
  }
  if (problem_.branch_priority.size() != cols) {
    throw InputError("BranchAndCut: branch_priority has " +
                     std::to_string(problem_.branch_priority.size()) +
                     " entries for " + std::to_string(cols) + " columns");
  }
  for (const auto& [b, c] : problem_.implications) {
    if (b < 0 || c < 0 || static_cast<size_t>(b) >= cols ||
        static_cast<size_t>(c) >= cols || b == c) {
      throw InputError("BranchAndCut: implication (" + std::to_string(b) +
                       ", " + std::to_string(c) + ") names a bad column");
    }
    if (!problem_.integer[b] || problem_.lp.col_lo(b) < 0.0 ||
        problem_.lp.col_hi(b) > 1.0 || !problem_.integer[c] ||
        problem_.lp.col_lo(c) < 0.0) {
      throw InputError("BranchAndCut: implication (" + std::to_string(b) +
                       ", " + std::to_string(c) +
                       ") needs a binary first and an integer >= 0 second "
                       "column");
    }
  }
  integral_objective_ = true;
  for (int32_t j = 0; j < problem_.lp.num_cols(); ++j) {
    const double c = problem_.lp.cost(j);
    if (c == 0.0) continue;
    if (!problem_.integer[j] || c != std::round(c)) {
      integral_objective_ = false;
      break;
    }
  }
  root_lo_ = problem_.lp.col_lo();
  root_hi_ = problem_.lp.col_hi();
  is_dirty_.assign(cols, 0);
  cut_pool_.emplace(
      problem_.lp.num_cols(), problem_.lp.num_rows(),
      CutPoolOptions{options_.cut_violation_tolerance, options_.cut_age_limit});
  branching_.emplace(
      problem_.integer, problem_.branch_priority,
      ReliabilityBranchingOptions{options_.integrality_tolerance,
                                  options_.strong_branching_candidates,
                                  options_.strong_branching_reliability,
                                  options_.strong_branching_threads,
                                  options_.strong_branching_iteration_limit});
  implications_.emplace(problem_.lp.num_cols(), problem_.implications);
}

double BranchAndCut::Impl::Cutoff() const {
  if (!result_.has_solution) return kInf;
  const double u = result_.objective;
  const double tol = std::max(
      {options_.absolute_gap, options_.relative_gap * std::abs(u), 1e-9});
  return u - tol;
}

bool BranchAndCut::Impl::PrunedByBound(double bound) {
  if (bound < Cutoff()) return false;
  if (bound < result_.objective) {
    cutoff_pruned_min_ = std::min(cutoff_pruned_min_, bound);
  }
  return true;
}

double BranchAndCut::Impl::LpBound(const LpResult& lp) const {
  return RoundBound(
      backend_->kind() == LpBackendKind::kClp
          ? lp.objective
          : SafeLpDualBound(backend_->model(), lp,
                            10.0 * backend_->options().dual_tolerance));
}

std::vector<double> BranchAndCut::Impl::RoundedOnIntegers(
    std::span<const double> x) const {
  std::vector<double> rounded(x.begin(), x.end());
  for (int32_t j = 0; j < n(); ++j) {
    if (problem_.integer[j]) rounded[j] = std::round(rounded[j]);
  }
  return rounded;
}

double BranchAndCut::Impl::RoundBound(double bound) const {
  if (!integral_objective_ || !std::isfinite(bound)) return bound;
  return std::ceil(bound - 1e-6);
}

bool BranchAndCut::Impl::IsIntegral(std::span<const double> x) const {
  for (int32_t j = 0; j < n(); ++j) {
    if (!problem_.integer[j]) continue;
    if (std::abs(x[j] - std::round(x[j])) > options_.integrality_tolerance) {
      return false;
    }
  }
  return true;
}

std::string BranchAndCut::Impl::Infeasibility(
    std::span<const double> solution) const {
  constexpr double kTol = 1e-6;
  const LpModel& lp = problem_.lp;
  if (static_cast<int32_t>(solution.size()) != n()) {
    return "the solution has " + std::to_string(solution.size()) +
           " entries for " + std::to_string(n()) + " columns";
  }
  for (int32_t j = 0; j < n(); ++j) {
    const double v = solution[j];
    const double scale = std::max(1.0, std::abs(v));
    if (!std::isfinite(v) || v < lp.col_lo(j) - kTol * scale ||
        v > lp.col_hi(j) + kTol * scale) {
      return "column " + std::to_string(j) + " = " + FormatValue(v) +
             " is outside [" + FormatValue(lp.col_lo(j)) + ", " +
             FormatValue(lp.col_hi(j)) + "]";
    }
    if (problem_.integer[j] && std::abs(v - std::round(v)) > kTol) {
      return "integer column " + std::to_string(j) + " = " + FormatValue(v);
    }
  }
  const std::vector<double> activity = lp.RowActivity(solution);
  for (int32_t i = 0; i < lp.num_rows(); ++i) {
    const double a = activity[static_cast<size_t>(i)];
    const double scale = std::max(1.0, std::abs(a));
    if (a < lp.row_lo(i) - kTol * scale || a > lp.row_hi(i) + kTol * scale) {
      return "row " + std::to_string(i) + " activity " + FormatValue(a) +
             " is outside [" + FormatValue(lp.row_lo(i)) + ", " +
             FormatValue(lp.row_hi(i)) + "]";
    }
  }
  return "";
}

void BranchAndCut::Impl::AddSeparator(CutSeparator* separator) {
  CW_CHECK(!solved_, "BranchAndCut::AddSeparator after Solve");
  if (separator == nullptr) throw InputError("BranchAndCut: null separator");
  separators_.push_back(separator);
  separator_added_.push_back(0);
}

void BranchAndCut::Impl::SetIncumbent(std::span<const double> solution) {
  const std::string why = Infeasibility(solution);
  if (!why.empty()) {
    throw InputError("BranchAndCut::SetIncumbent: infeasible solution: " +
                     why);
  }
  std::vector<double> rounded = RoundedOnIntegers(solution);
  const double objective = problem_.lp.Objective(rounded);
  if (!result_.has_solution || objective < result_.objective) {
    result_.has_solution = true;
    result_.solution = std::move(rounded);
    result_.objective = objective;
  }
}

void BranchAndCut::Impl::OfferSolution(std::span<const double> solution,
                                       bool from_heuristic) {
  const std::string why = Infeasibility(solution);
  CW_CHECK(why.empty(),
           ("BranchAndCut: a callback returned an infeasible solution: " + why)
               .c_str());
  std::vector<double> rounded = RoundedOnIntegers(solution);
  const double objective = problem_.lp.Objective(rounded);
  if (result_.has_solution &&
      objective >= result_.objective - 1e-9 * std::max(1.0, objective)) {
    return;
  }
  result_.has_solution = true;
  result_.solution = std::move(rounded);
  result_.objective = objective;
  ++result_.incumbent_updates;
  if (from_heuristic) ++result_.heuristic_solutions;
  Log(true, from_heuristic ? "heuristic" : "integral");
  ReducedCostFixing();
}

void BranchAndCut::Impl::RunHeuristic(std::span<const double> x) {
  const auto start = Clock::now();
  std::vector<double> solution;
  ++result_.heuristic_calls;
  const bool found = callbacks_->Heuristic(x, &solution);
  result_.heuristic_seconds += SecondsSince(start);
  if (found) OfferSolution(solution, true);
}

void BranchAndCut::Impl::ReducedCostFixing() {
  if (!options_.reduced_cost_fixing || !root_lp_ || !result_.has_solution) {
    return;
  }
  std::vector<int32_t> cols;
  std::vector<double> lo, hi;
  for (const ColumnTightening& t :
       ReducedCostTightenings(*root_lp_, result_.objective, problem_.integer,
                              root_lo_, root_hi_)) {
    const int32_t j = t.col;
    root_lo_[j] = t.lo;
    root_hi_[j] = t.hi;
    ++result_.columns_fixed;
    // A column the current node's branching changed gets its new root
    // bounds from the next ApplyBounds (node changes meet root bounds).
    if (!is_dirty_[j]) {
      cols.push_back(j);
      lo.push_back(t.lo);
      hi.push_back(t.hi);
      cur_lo_[j] = t.lo;
      cur_hi_[j] = t.hi;
    }
  }
  if (!cols.empty()) backend_->SetColumnBounds(cols, lo, hi);
}

void BranchAndCut::Impl::ApplyBounds(const BranchAndBoundNode& node,
                                     bool* feasible) {
  *feasible = true;
  std::vector<int32_t> cols;
  std::vector<double> lo, hi;
  auto set = [&](int32_t j, double l, double h) {
    if (l > h) {
      *feasible = false;
      h = l;  // keep the backend's bounds valid; the node is pruned anyway
    }
    if (cur_lo_[j] != l || cur_hi_[j] != h) {
      cols.push_back(j);
      lo.push_back(l);
      hi.push_back(h);
      cur_lo_[j] = l;
      cur_hi_[j] = h;
    }
  };
  // Reset columns the node does not change.
  std::vector<int32_t> still_dirty;
  size_t k = 0;
  std::vector<int32_t> sorted_dirty = dirty_;
  std::sort(sorted_dirty.begin(), sorted_dirty.end());
  for (const int32_t j : sorted_dirty) {
    while (k < node.changes.size() && node.changes[k].col < j) ++k;
    if (k < node.changes.size() && node.changes[k].col == j) continue;
    set(j, root_lo_[j], root_hi_[j]);
    is_dirty_[j] = 0;
  }
  dirty_.clear();
  for (const BoundChange& c : node.changes) {
    set(c.col, std::max(root_lo_[c.col], c.lo),
        std::min(root_hi_[c.col], c.hi));
    is_dirty_[c.col] = 1;
    dirty_.push_back(c.col);
  }
  if (!cols.empty()) backend_->SetColumnBounds(cols, lo, hi);
}

int32_t BranchAndCut::Impl::SeparateFractional(const LpResult& lp,
                                               int32_t depth, int32_t round) {
  std::vector<LpRow> cuts;
  callbacks_->SeparateFractional(lp.x, &cuts);
  int32_t added = cut_pool_->AddCuts(&cuts, lp.x, backend_);
  SeparationContext context;
  context.x = lp.x;
  context.lp_result = &lp;
  context.backend = backend_;
  context.integer = problem_.integer;
  context.depth = depth;
  context.round = round;
  for (size_t k = 0; k < separators_.size(); ++k) {
    CutSeparator* separator = separators_[k];
    if (separator->scope() == CutScope::kRootOnly && depth > 0) continue;
    if (OutOfTime()) break;
    context.lp = &backend_->model();
    cuts.clear();
    separator->Separate(context, &cuts);
    const int64_t before = cut_pool_->stats().added;
    added += cut_pool_->AddCuts(&cuts, lp.x, backend_);
    separator_added_[k] += cut_pool_->stats().added - before;
  }
  return added;
}

int64_t BranchAndCut::Impl::UnprunedOpenNodes() const {
  return queue_.CountBelow(Cutoff());
}

int32_t BranchAndCut::Impl::SelectBranchColumn(std::span<const double> x,
                                               double bound,
                                               const LpWarmStart& base) {
  const ProbeLp probe_lp{backend_,
                         [this](const LpResult& lp) { return LpBound(lp); }};
  StrongBranchingStats stats;
  const int32_t col = branching_->SelectColumn(
      x, bound, base, probe_lp, [this] { return OutOfTime(); }, &stats);
  result_.lp_solves += stats.lps;
  result_.strong_branching_lps += stats.lps;
  result_.lp_iterations += stats.iterations;
  result_.lp_seconds += stats.seconds;
  return col;
}

double BranchAndCut::Impl::GlobalBound() const {
  double bound = std::min({current_bound_, dropped_min_, cutoff_pruned_min_});
  bound = std::min(bound, queue_.BestBound());
  bound = std::max(bound, options_.known_lower_bound);
  // A known lower bound above a solution would be a caller's error; never
  // report a bound above the incumbent.
  if (result_.has_solution) bound = std::min(bound, result_.objective);
  return bound;
}

void BranchAndCut::Impl::Log(bool force, const char* event) {
  if (options_.verbosity < 1) return;
  const double t = SecondsSince(start_);
  if (!force && t - last_log_ < options_.log_interval_seconds) return;
  last_log_ = t;
  const double bound = GlobalBound();
  std::fprintf(stderr,
               "[%s] %-10s nodes %lld open %lld incumbent %s bound %s",
               problem_.name.c_str(), event,
               static_cast<long long>(result_.nodes),
               static_cast<long long>(UnprunedOpenNodes()),
               result_.has_solution ? FormatValue(result_.objective).c_str()
                                    : "-",
               std::isfinite(bound) ? FormatValue(bound).c_str() : "-");
  if (result_.has_solution && std::isfinite(bound)) {
    std::fprintf(stderr, " gap %s",
                 FormatGapPercent(std::max(0.0, result_.objective - bound) /
                                  std::max(std::abs(result_.objective), 1e-9))
                     .c_str());
  }
  std::fprintf(stderr, " cuts %lld lps %lld time %.2f s\n",
               static_cast<long long>(cut_pool_->stats().added),
               static_cast<long long>(result_.lp_solves), t);
}

// A stop request counts as the end of the time (and is told apart below).
bool BranchAndCut::Impl::OutOfTime() const {
  return StopRequested() ||
         SecondsSince(start_) >= options_.time_limit_seconds;
}

bool BranchAndCut::Impl::LimitReached() {
  if (time_up_ || OutOfTime()) {
    result_.status = StopRequested() ? BranchAndCutStatus::kInterrupted
                                     : BranchAndCutStatus::kTimeLimit;
    return true;
  }
  if (result_.nodes >= options_.node_limit) {
    result_.status = BranchAndCutStatus::kNodeLimit;
    return true;
  }
  if (result_.has_solution) {
    const double u = result_.objective;
    const double l = GlobalBound();
    if (u - l <= options_.absolute_gap ||
        (u - l) / std::max(std::abs(u), 1e-9) <= options_.relative_gap) {
      result_.status = (u - l) <= kOptimalityGap * std::max(1.0, std::abs(u))
                           ? BranchAndCutStatus::kOptimal
                           : BranchAndCutStatus::kGapReached;
      return true;
    }
  }
  return false;
}

BranchAndCut::Impl::NodeOutcome BranchAndCut::Impl::ProcessNode(
    BranchAndBoundNode* node, NodeChildren* children) {
  *children = {};
  ++result_.nodes;
  result_.max_depth = std::max<int64_t>(result_.max_depth, node->depth);
  const bool root = node->depth == 0 && result_.nodes == 1;
  bool feasible = true;
  ApplyBounds(*node, &feasible);
  if (!feasible) return NodeOutcome::kPruned;

  const int32_t max_rounds =
      root ? options_.max_cut_rounds_root : options_.max_cut_rounds_node;
  int32_t rounds = 0;
  std::vector<double> bound_history;
  std::vector<LpRow> cuts;
  std::vector<double> solution;
  LpResult lp;
  double bound = node->bound;
  bool first_solve = true;
  while (true) {
    if (OutOfTime()) {
      // Leave the node open with what is known.
      node->bound = std::max(node->bound, bound);
      return NodeOutcome::kFailed;
    }
    lp = backend_->Solve();
    ++result_.lp_solves;
    result_.lp_iterations += lp.iterations;
    result_.lp_seconds += lp.seconds;
    if (lp.status == LpStatus::kInfeasible) return NodeOutcome::kPruned;
    if (lp.status == LpStatus::kTimeLimit) {
      // The LP's limit is the search's: the search is out of time. Leave the
      // node open with what is known.
      time_up_ = true;
      node->bound = std::max(node->bound, bound);
      return NodeOutcome::kFailed;
    }
    if (!lp.optimal()) {
      ++result_.lp_failures;
      incomplete_ = true;
      dropped_min_ = std::min(dropped_min_, std::max(node->bound, bound));
      if (options_.verbosity >= 1) {
        std::fprintf(stderr, "[%s] LP failure at node %lld: %s\n",
                     problem_.name.c_str(),
                     static_cast<long long>(node->id),
                     lp.BriefReport().c_str());
      }
      return NodeOutcome::kPruned;
    }
    cut_pool_->AgeLpRows(lp, backend_);
    const double lp_bound = LpBound(lp);
    bound = std::max(node->bound, lp_bound);
    if (first_solve) {
      RecordNodeGain(*node, lp_bound, &branching_->pseudocosts());
      if (root) result_.root_lp_bound = lp_bound;
      first_solve = false;
    }
    current_bound_ = bound;
    // The root's bound after its latest cut round (also when the root is
    // pruned by the incumbent or closes integral).
    if (root) result_.root_bound = bound;
    if (PrunedByBound(bound)) return NodeOutcome::kPruned;

    if (IsIntegral(lp.x)) {
      const std::vector<double> x = RoundedOnIntegers(lp.x);
      const auto sep_start = Clock::now();
      cuts.clear();
      solution.clear();
      const bool accepted = callbacks_->CheckIntegral(x, &solution, &cuts);
      result_.separation_seconds += SecondsSince(sep_start);
      if (accepted) {
        OfferSolution(solution, false);
        if (root) {
          result_.root_bound = bound;
        }
        return NodeOutcome::kPruned;
      }
      ++result_.lazy_rejections;
      ++result_.cut_rounds;
      // Cuts must cut off the LP point (the integral x is within tolerance
      // of it). The new cuts first, then the pool's.
      int32_t added = cut_pool_->AddCuts(&cuts, lp.x, backend_);
      added += cut_pool_->AddViolatedPoolCuts(lp.x, backend_);
      CW_CHECK(added > 0,
               "BranchAndCut: CheckIntegral rejected an integral point "
               "without a violated cut");
      continue;
    }

    // Heuristic: at the root every heuristic_frequency cut rounds, at
    // other nodes on the first LP of every heuristic_frequency-th node.
    const bool run_heuristic =
        root ? rounds % options_.heuristic_frequency == 0
             : rounds == 0 &&
                   result_.nodes % options_.heuristic_frequency == 0;
    if (run_heuristic) {
      RunHeuristic(lp.x);
      if (PrunedByBound(bound)) return NodeOutcome::kPruned;
    }
    bound_history.push_back(bound_history.empty()
                                ? bound
                                : std::max(bound, bound_history.back()));
    const size_t h = bound_history.size();
    const bool tailing =
        h > static_cast<size_t>(options_.tailing_off_rounds) &&
        bound_history[h - 1] -
                bound_history[h - 1 - options_.tailing_off_rounds] <
            options_.tailing_off_relative_gain *
                std::max(1.0, std::abs(bound));
    if (rounds >= max_rounds || tailing) break;
    const auto sep_start = Clock::now();
    int32_t added = cut_pool_->AddViolatedPoolCuts(lp.x, backend_);
    if (added == 0) added = SeparateFractional(lp, node->depth, rounds);
    result_.separation_seconds += SecondsSince(sep_start);
    if (added == 0) break;
    ++rounds;
    ++result_.cut_rounds;
    Log(false, "cuts");
  }
  if (root) {
    if (rounds % options_.heuristic_frequency != 0) {
      RunHeuristic(lp.x);
      if (PrunedByBound(bound)) return NodeOutcome::kPruned;
    }
    result_.root_bound = bound;
    root_lp_ = RootLpSolution{bound, lp.x, lp.reduced_costs};
    ReducedCostFixing();
  }
  node->bound = bound;

  // Saved before strong branching moves the basis.
  const auto warm = std::make_shared<const LpWarmStart>(backend_->SaveWarmStart());
  const int32_t col = SelectBranchColumn(lp.x, bound, *warm);
  if (!warm->empty()) backend_->RestoreWarmStart(*warm);
  CW_CHECK(col >= 0, "BranchAndCut: fractional point without a branch column");
  *children = CreateChildren(*node, col, lp.x[col], *implications_, &queue_);
  if (!warm->empty()) children->other->warm = warm;
  return NodeOutcome::kBranched;
}

BranchAndCutResult BranchAndCut::Impl::Solve() {
  CW_CHECK(!solved_, "BranchAndCut::Solve called twice");
  solved_ = true;
  start_ = Clock::now();
  backend_->Load(problem_.lp);
  if (backend_->options().time_limit_seconds > options_.time_limit_seconds) {
    LpBackendOptions lp_options = backend_->options();
    lp_options.time_limit_seconds = options_.time_limit_seconds;
    backend_->SetOptions(lp_options);
  }
  cur_lo_ = root_lo_;
  cur_hi_ = root_hi_;

  queue_.Push(queue_.NewNode());
  // The root's bound is -inf until its LP is solved: the start line shows
  // no bound (or the known one), never the incumbent's.
  if (result_.has_solution) Log(true, "start");
  result_.status = BranchAndCutStatus::kOptimal;
  bool stopped = false;
  BranchAndBoundNode* next = nullptr;
  NodeChildren children;
  while (next != nullptr || !queue_.empty()) {
    if (LimitReached()) {
      stopped = true;
      if (next != nullptr) queue_.Push(next);
      break;
    }
    BranchAndBoundNode* node = next;
    next = nullptr;
    if (node == nullptr) {
      node = queue_.PopBest();
      // A jump in the tree: start from the parent's basis when the LP still
      // has the rows it had then (cuts may have come and gone).
      if (node->warm != nullptr) {
        if (backend_->RestoreWarmStart(*node->warm)) ++result_.warm_starts;
        node->warm.reset();
      }
    }
    if (PrunedByBound(node->bound)) {
      current_bound_ = kInf;
      continue;
    }
    current_bound_ = node->bound;
    const NodeOutcome outcome = ProcessNode(node, &children);
    if (options_.verbosity >= 2) {
      std::fprintf(stderr, "[%s] node %lld depth %d bound %s: %s\n",
                   problem_.name.c_str(), static_cast<long long>(node->id),
                   node->depth, FormatValue(node->bound).c_str(),
                   outcome == NodeOutcome::kPruned     ? "pruned"
                   : outcome == NodeOutcome::kBranched ? "branched"
                                                       : "stopped");
    }
    if (outcome == NodeOutcome::kFailed) {
      // Time ran out inside the node: keep it open for the final bound.
      queue_.Push(node);
      current_bound_ = kInf;
      continue;
    }
    if (outcome == NodeOutcome::kBranched) {
      next = children.preferred;
      queue_.Push(children.other);
      current_bound_ = next->bound;
    } else {
      current_bound_ = kInf;
    }
    Log(false, "progress");
  }
  current_bound_ = kInf;
  result_.open_nodes = UnprunedOpenNodes();
  result_.cuts_added = cut_pool_->stats().added;
  result_.cuts_from_pool = cut_pool_->stats().from_pool;
  result_.cuts_removed = cut_pool_->stats().removed;
  for (size_t k = 0; k < separators_.size(); ++k) {
    const CutSeparatorStats& st = separators_[k]->stats();
    result_.separators.push_back({separators_[k]->name(), st.calls, st.cuts,
                                  separator_added_[k], st.seconds});
  }
  if (!stopped) {
    if (incomplete_) {
      result_.status = BranchAndCutStatus::kLpFailures;
    } else if (!result_.has_solution) {
      result_.status = BranchAndCutStatus::kInfeasible;
    } else {
      // Nodes pruned within a user's gap keep their bounds in L: the
      // search closed, but the incumbent is only proven within that gap.
      const double u = result_.objective;
      result_.status =
          u - GlobalBound() <= kOptimalityGap * std::max(1.0, std::abs(u))
              ? BranchAndCutStatus::kOptimal
              : BranchAndCutStatus::kGapReached;
    }
  }
  result_.bound = result_.status == BranchAndCutStatus::kInfeasible
                      ? kInf
                      : GlobalBound();
  if (result_.has_solution) {
    result_.gap = std::max(0.0, result_.objective - result_.bound) /
                  std::max(std::abs(result_.objective), 1e-9);
  }
  result_.seconds = SecondsSince(start_);
  std::ostringstream message;
  message << problem_.name << ": " << BranchAndCutStatusName(result_.status);
  if (result_.lp_failures > 0) {
    message << " (" << result_.lp_failures
            << " LP failures: nodes dropped, bound not proven)";
  }
  result_.message = message.str();
  Log(true, "done");
  return result_;
}

BranchAndCut::BranchAndCut(MixedIntegerProblem problem, LpBackend* backend,
                           BranchAndCutCallbacks* callbacks,
                           const BranchAndCutOptions& options)
    : impl_(std::make_unique<Impl>(std::move(problem), backend, callbacks,
                                   options)) {}

BranchAndCut::~BranchAndCut() = default;

void BranchAndCut::SetIncumbent(std::span<const double> solution) {
  impl_->SetIncumbent(solution);
}

void BranchAndCut::AddSeparator(CutSeparator* separator) {
  impl_->AddSeparator(separator);
}

BranchAndCutResult BranchAndCut::Solve() { return impl_->Solve(); }

}  // namespace coverwalk
