#include "solvers/branching.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "core/check.h"
#include "core/parallel_for.h"

namespace coverwalk {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

Pseudocosts::Pseudocosts(int32_t num_cols) {
  for (int d = 0; d < 2; ++d) {
    sum_[d].assign(static_cast<size_t>(num_cols), 0.0);
    count_[d].assign(static_cast<size_t>(num_cols), 0);
  }
}

void Pseudocosts::Record(int32_t col, bool up, double gain_per_unit) {
  const int d = up ? 1 : 0;
  sum_[d][col] += gain_per_unit;
  ++count_[d][col];
  total_sum_ += gain_per_unit;
  ++total_count_;
}

double Pseudocosts::Average() const {
  return total_count_ > 0 ? total_sum_ / total_count_ : 1.0;
}

double Pseudocosts::Estimate(int32_t col, bool up) const {
  const int d = up ? 1 : 0;
  return count_[d][col] > 0 ? sum_[d][col] / count_[d][col] : Average();
}

int32_t Pseudocosts::Observations(int32_t col, bool up) const {
  return count_[up ? 1 : 0][col];
}

bool Pseudocosts::Reliable(int32_t col, int32_t reliability) const {
  return std::min(count_[0][col], count_[1][col]) >= reliability;
}

void RecordNodeGain(const BranchAndBoundNode& node, double lp_bound,
                    Pseudocosts* pseudocosts) {
  if (node.branched_col < 0 || !std::isfinite(lp_bound) ||
      !std::isfinite(node.bound) || node.branched_fraction <= 0.0) {
    return;
  }
  pseudocosts->Record(
      node.branched_col, node.branched_up,
      std::max(0.0, lp_bound - node.bound) / node.branched_fraction);
}

namespace {

// A probe's result as its child bound (ProbeBound, ProbeBoundOnOwnBackend),
// counted in `stats`. `capped`: the solve had the probe's own iteration
// limit, so a stop there gives the last (dual) objective, not NaN.
double ReadProbe(const ProbeLp& lp, const LpResult& result, bool capped,
                 StrongBranchingStats* stats) {
  ++stats->lps;
  stats->iterations += result.iterations;
  stats->seconds += result.seconds;
  if (result.status == LpStatus::kInfeasible) return kInf;
  if (capped && result.status == LpStatus::kIterationLimit &&
      std::isfinite(result.objective)) {
    return result.objective;
  }
  if (!result.optimal()) return std::numeric_limits<double>::quiet_NaN();
  return lp.bound(result);
}

}  // namespace

double ProbeBound(const ProbeLp& lp, int32_t col, double lo, double hi,
                  const LpWarmStart& base, StrongBranchingStats* stats) {
  LpBackend* backend = lp.backend;
  const double old_lo = backend->model().col_lo(col);
  const double old_hi = backend->model().col_hi(col);
  const double new_lo = std::max(lo, old_lo), new_hi = std::min(hi, old_hi);
  if (new_lo > new_hi) return kInf;  // the child's bounds are empty
  if (!base.empty()) backend->RestoreWarmStart(base);
  backend->SetColumnBounds(col, new_lo, new_hi);
  const LpResult result = backend->Solve();
  backend->SetColumnBounds(col, old_lo, old_hi);
  // Read with the column's bounds restored, as the search reads its own
  // LPs (for Ipopt's dual bound this is the looser, still valid, reading).
  return ReadProbe(lp, result, /*capped=*/false, stats);
}

double ProbeBoundOnOwnBackend(const ProbeLp& lp, int32_t col, double lo,
                              double hi, const LpWarmStart& base,
                              int32_t iteration_limit,
                              StrongBranchingStats* stats) {
  const LpBackend& node = *lp.backend;
  const double new_lo = std::max(lo, node.model().col_lo(col));
  const double new_hi = std::min(hi, node.model().col_hi(col));
  if (new_lo > new_hi) return kInf;  // the child's bounds are empty
  LpBackendOptions options = node.options();
  if (iteration_limit > 0) {
    options.simplex_iteration_limit =
        std::min(options.simplex_iteration_limit, iteration_limit);
  }
  const std::unique_ptr<LpBackend> probe = MakeLpBackend(node.kind(), options);
  probe->Load(node.model());
  probe->SetColumnBounds(col, new_lo, new_hi);
  if (!base.empty()) probe->RestoreWarmStart(base);
  return ReadProbe(lp, probe->Solve(), /*capped=*/iteration_limit > 0, stats);
}

ReliabilityBranching::ReliabilityBranching(
    std::span<const uint8_t> integer, std::span<const int32_t> branch_priority,
    const ReliabilityBranchingOptions& options)
    : integer_(integer),
      branch_priority_(branch_priority),
      options_(options),
      pseudocosts_(static_cast<int32_t>(integer.size())) {
  CW_CHECK(branch_priority.size() == integer.size(),
           "ReliabilityBranching: integer and branch_priority differ in size");
}

std::vector<BranchCandidate> ReliabilityBranching::Candidates(
    std::span<const double> x) const {
  std::vector<BranchCandidate> candidates;
  int32_t best_class = std::numeric_limits<int32_t>::min();
  const int32_t n = static_cast<int32_t>(integer_.size());
  for (int32_t j = 0; j < n; ++j) {
    if (!integer_[j]) continue;
    const double f = x[j] - std::floor(x[j]);
    if (f <= options_.integrality_tolerance ||
        f >= 1.0 - options_.integrality_tolerance) {
      continue;
    }
    const int32_t cls = branch_priority_[j];
    if (cls < best_class) continue;
    if (cls > best_class) {
      candidates.clear();
      best_class = cls;
    }
    const double score =
        std::max(pseudocosts_.Estimate(j, false) * f, 1e-6) *
        std::max(pseudocosts_.Estimate(j, true) * (1.0 - f), 1e-6);
    const bool reliable =
        pseudocosts_.Reliable(j, options_.strong_branching_reliability);
    candidates.push_back({j, f, score, reliable});
  }
  return candidates;
}

int32_t ReliabilityBranching::SelectColumn(
    std::span<const double> x, double bound, const LpWarmStart& base,
    const ProbeLp& lp, const std::function<bool()>& out_of_time,
    StrongBranchingStats* stats) {
  std::vector<BranchCandidate> candidates = Candidates(x);
  if (candidates.empty()) return -1;
  std::vector<size_t> unreliable;
  for (size_t k = 0; k < candidates.size(); ++k) {
    if (!candidates[k].reliable) unreliable.push_back(k);
  }
  std::sort(unreliable.begin(), unreliable.end(), [&](size_t p, size_t q) {
    const BranchCandidate& a = candidates[p];
    const BranchCandidate& b = candidates[q];
    if (a.score != b.score) return a.score > b.score;
    const double fa = std::min(a.fraction, 1.0 - a.fraction);
    const double fb = std::min(b.fraction, 1.0 - b.fraction);
    if (fa != fb) return fa > fb;
    return a.col < b.col;
  });
  const size_t probes =
      std::min(unreliable.size(),
               static_cast<size_t>(options_.strong_branching_candidates));
  // probe_bounds[p] = {down, up} child bounds of candidate unreliable[p];
  // a probe not run (out of time) stays NaN, as a failed one.
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::pair<double, double>> probe_bounds(probes, {kNaN, kNaN});
  if (lp.backend->kind() == LpBackendKind::kClp) {
    std::vector<StrongBranchingStats> probe_stats(probes);
    ParallelFor(static_cast<int>(probes), options_.threads, [&](int p) {
      if (out_of_time()) return;
      const int32_t col = candidates[unreliable[p]].col;
      const double v = x[col];
      StrongBranchingStats* st = &probe_stats[p];
      const int32_t limit = options_.probe_iteration_limit;
      probe_bounds[p] = {
          ProbeBoundOnOwnBackend(lp, col, -kInf, std::floor(v), base, limit,
                                 st),
          ProbeBoundOnOwnBackend(lp, col, std::ceil(v), kInf, base, limit, st)};
    });
    for (const StrongBranchingStats& st : probe_stats) {
      stats->lps += st.lps;
      stats->iterations += st.iterations;
      stats->seconds += st.seconds;
    }
  } else {
    for (size_t p = 0; p < probes; ++p) {
      if (out_of_time()) break;
      const int32_t col = candidates[unreliable[p]].col;
      const double v = x[col];
      probe_bounds[p] = {ProbeBound(lp, col, -kInf, std::floor(v), base, stats),
                         ProbeBound(lp, col, std::ceil(v), kInf, base, stats)};
    }
  }
  // The gain of an infeasible child: far above any real one.
  const double big = 1e6 * std::max(1.0, std::abs(bound));
  for (size_t p = 0; p < probes; ++p) {
    BranchCandidate& c = candidates[unreliable[p]];
    const auto [down, up] = probe_bounds[p];
    if (std::isnan(down) || std::isnan(up)) continue;
    const double gain_down =
        std::isfinite(down) ? std::max(0.0, down - bound) : big;
    const double gain_up = std::isfinite(up) ? std::max(0.0, up - bound) : big;
    if (std::isfinite(down)) {
      pseudocosts_.Record(c.col, false, gain_down / c.fraction);
    }
    if (std::isfinite(up)) {
      pseudocosts_.Record(c.col, true, gain_up / (1.0 - c.fraction));
    }
    c.score = std::max(gain_down, 1e-6) * std::max(gain_up, 1e-6);
  }
  int32_t best = -1;
  double best_score = -1.0;
  for (const BranchCandidate& c : candidates) {
    if (c.score > best_score) {
      best = c.col;
      best_score = c.score;
    }
  }
  return best;
}

BranchImplications::BranchImplications(
    int32_t num_cols, std::span<const std::pair<int32_t, int32_t>> pairs)
    : by_up_(static_cast<size_t>(num_cols)),
      by_down_(static_cast<size_t>(num_cols)) {
  for (const auto& [b, c] : pairs) {
    CW_CHECK(b >= 0 && c >= 0 && b < num_cols && c < num_cols && b != c,
             "BranchImplications: bad column");
    by_up_[static_cast<size_t>(b)].push_back(c);
    by_down_[static_cast<size_t>(c)].push_back(b);
  }
}

const std::vector<int32_t>& BranchImplications::ImpliedByUp(int32_t b) const {
  return by_up_[static_cast<size_t>(b)];
}

const std::vector<int32_t>& BranchImplications::ImpliedByDown(int32_t c) const {
  return by_down_[static_cast<size_t>(c)];
}

NodeChildren CreateChildren(const BranchAndBoundNode& parent, int32_t col,
                            double value,
                            const BranchImplications& implications,
                            NodeQueue* queue) {
  const double f = value - std::floor(value);
  auto make_child = [&](bool up) {
    BranchAndBoundNode* child = queue->NewNode();
    child->depth = parent.depth + 1;
    child->bound = parent.bound;
    child->branched_col = col;
    child->branched_up = up;
    child->branched_fraction = up ? 1.0 - f : f;
    std::vector<BoundChange> extra;
    if (up) {
      extra.push_back({col, std::ceil(value), kInf});
      if (std::ceil(value) >= 1.0) {
        for (const int32_t c : implications.ImpliedByUp(col)) {
          extra.push_back({c, 1.0, kInf});
        }
      }
    } else {
      extra.push_back({col, -kInf, std::floor(value)});
      if (std::floor(value) <= 0.0) {
        for (const int32_t b : implications.ImpliedByDown(col)) {
          extra.push_back({b, -kInf, 0.0});
        }
      }
    }
    child->changes = parent.changes;
    for (const BoundChange& e : extra) AddBoundChange(e, &child->changes);
    return child;
  };
  const bool prefer_up = f >= 0.5 || !implications.ImpliedByUp(col).empty();
  NodeChildren children;
  children.preferred = make_child(prefer_up);
  children.other = make_child(!prefer_up);
  return children;
}

}  // namespace coverwalk
