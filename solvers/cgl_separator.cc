#include "solvers/cgl_separator.h"

#include <CglClique.hpp>
#include <CglGomory.hpp>
#include <CglKnapsackCover.hpp>
#include <CglMixedIntegerRounding2.hpp>
#include <CglTreeInfo.hpp>
#include <CglTwomir.hpp>
#include <CglZeroHalf.hpp>
#include <ClpSimplex.hpp>
#include <CoinPackedVector.hpp>
#include <OsiClpSolverInterface.hpp>
#include <OsiCuts.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <utility>
#include <vector>

#include "core/check.h"
#include "core/errors.h"
#include "core/parallel_for.h"

namespace coverwalk {

namespace {

// Generator indices of CglSeparatorStats::generator_*.
enum : int { kGomory, kMir, kTwomir, kZeroHalf, kKnapsack, kClique };

// A generator of `kind`, set up as this separator uses it.
std::unique_ptr<CglCutGenerator> MakeGenerator(int kind) {
  switch (kind) {
    case kGomory: {
      auto gomory = std::make_unique<CglGomory>();
      gomory->setLimitAtRoot(1000);
      gomory->setLimit(1000);
      return gomory;
    }
    case kMir:
      return std::make_unique<CglMixedIntegerRounding2>();
    case kTwomir:
      return std::make_unique<CglTwomir>();
    case kZeroHalf:
      return std::make_unique<CglZeroHalf>();
    case kKnapsack:
      return std::make_unique<CglKnapsackCover>();
    default: {
      auto clique = std::make_unique<CglClique>();
      clique->setStarCliqueReport(false);
      clique->setRowCliqueReport(false);
      return clique;
    }
  }
}

double ToCoin(double v) {
  if (v == kLpInfinity) return COIN_DBL_MAX;
  if (v == -kLpInfinity) return -COIN_DBL_MAX;
  return v;
}

double FromCoin(double v) {
  if (v >= COIN_DBL_MAX) return kLpInfinity;
  if (v <= -COIN_DBL_MAX) return -kLpInfinity;
  return v;
}

// Loads `lp` into `si` with its integer columns marked.
void LoadInto(const LpModel& lp, std::span<const uint8_t> integer,
              OsiClpSolverInterface* si) {
  const LpSparseMatrix csc = lp.ColumnMajor();
  const std::vector<CoinBigIndex> start(csc.start.begin(), csc.start.end());
  std::vector<double> col_lo(lp.col_lo().size()), col_hi(lp.col_hi().size());
  std::transform(lp.col_lo().begin(), lp.col_lo().end(), col_lo.begin(), ToCoin);
  std::transform(lp.col_hi().begin(), lp.col_hi().end(), col_hi.begin(), ToCoin);
  std::vector<double> row_lo(lp.row_lo().size()), row_hi(lp.row_hi().size());
  std::transform(lp.row_lo().begin(), lp.row_lo().end(), row_lo.begin(), ToCoin);
  std::transform(lp.row_hi().begin(), lp.row_hi().end(), row_hi.begin(), ToCoin);
  si->loadProblem(lp.num_cols(), lp.num_rows(), start.data(), csc.index.data(),
                  csc.value.data(), col_lo.data(), col_hi.data(),
                  lp.costs().data(), row_lo.data(), row_hi.data());
  for (int32_t j = 0; j < lp.num_cols(); ++j) {
    if (integer[static_cast<size_t>(j)]) si->setInteger(j);
  }
}

}  // namespace

bool CglSeparatorOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& what) {
    if (error != nullptr) *error = "CglSeparatorOptions: " + what;
    return false;
  };
  if (max_cuts_per_round < 1) {
    return fail("max_cuts_per_round = " + std::to_string(max_cuts_per_round) +
                " must be >= 1");
  }
  if (!(min_efficacy > 0.0) || !std::isfinite(min_efficacy)) {
    std::ostringstream out;
    out << "min_efficacy = " << min_efficacy << " must be finite and > 0";
    return fail(out.str());
  }
  if (!(max_dynamism >= 1.0)) {
    std::ostringstream out;
    out << "max_dynamism = " << max_dynamism << " must be >= 1";
    return fail(out.str());
  }
  if (threads < 0) {
    return fail("threads = " + std::to_string(threads) + " must be >= 0");
  }
  if (max_rounds < 0) {
    return fail("max_rounds = " + std::to_string(max_rounds) + " must be >= 0");
  }
  return true;
}

CglSeparator::CglSeparator(const CglSeparatorOptions& options)
    : CutSeparator("cgl", CutScope::kRootOnly), options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw InputError(error);
}

CglSeparator::~CglSeparator() = default;

const char* CglGeneratorName(int generator) {
  static const char* const kNames[] = {"gomory",    "mir",      "twomir",
                                       "zero_half", "knapsack", "clique"};
  return generator >= 0 && generator < kCglGenerators ? kNames[generator]
                                                       : "unknown";
}

void CglSeparator::DoSeparate(const SeparationContext& context,
                              std::vector<LpRow>* cuts) {
  if (context.depth > 0) return;  // root only (see the header)
  if (stats_.rounds >= options_.max_rounds) return;
  ++stats_.rounds;
  const LpModel& lp = *context.lp;
  const int32_t n = lp.num_cols();
  CW_CHECK(static_cast<int32_t>(context.x.size()) == n &&
               static_cast<int32_t>(context.integer.size()) == n,
           "CglSeparator: the point and the integer marks must cover the LP");

  const auto setup_start = std::chrono::steady_clock::now();
  OsiClpSolverInterface si;
  si.messageHandler()->setLogLevel(0);
  si.getModelPtr()->setLogLevel(0);
  LoadInto(lp, context.integer, &si);
  const bool has_basis = context.backend->kind() == LpBackendKind::kClp;
  if (has_basis) {
    const LpWarmStart basis = context.backend->SaveWarmStart();
    if (basis.empty() || basis.num_cols != n || basis.num_rows != lp.num_rows()) {
      return;  // no basis to start from: nothing sound to derive
    }
    // Clp's status bytes (low 3 bits: free, basic, at upper, at lower,
    // superbasic, fixed) in Osi's codes (free, basic, at upper, at lower);
    // Osi's row codes are Clp's with upper and lower swapped (Clp's row
    // variables are the negated activities), which setBasisStatus undoes.
    auto osi = [](uint8_t clp) {
      switch (clp & 7) {
        case 1: return 1;  // basic
        case 2: return 2;  // at upper bound
        case 3:            // at lower bound
        case 5: return 3;  // fixed: at its (equal) lower bound
        default: return 0;  // free, superbasic
      }
    };
    std::vector<int> cstat(static_cast<size_t>(n));
    std::vector<int> rstat(static_cast<size_t>(lp.num_rows()));
    for (int32_t j = 0; j < n; ++j) {
      cstat[static_cast<size_t>(j)] = osi(basis.data[static_cast<size_t>(j)]);
    }
    for (int32_t i = 0; i < lp.num_rows(); ++i) {
      int code = osi(basis.data[static_cast<size_t>(n + i)]);
      if (code == 2) {
        code = 3;
      } else if (code == 3) {
        code = 2;
      }
      rstat[static_cast<size_t>(i)] = code;
    }
    si.setHintParam(OsiDoPresolveInResolve, false, OsiHintDo);
    si.setBasisStatus(cstat.data(), rstat.data());
    si.resolve();
    ++stats_.basis_resolves;
    stats_.resolve_pivots += si.getIterationCount();
    if (!si.isProvenOptimal()) return;
  } else {
    // Row-based generators only, at the backend's point: Clp solves the LP
    // once so that the solver interface holds consistent arrays, then the
    // point is replaced by Ipopt's.
    si.initialSolve();
    if (!si.isProvenOptimal()) return;
    si.setColSolution(context.x.data());
    const std::vector<double> activity = lp.RowActivity(context.x);
    double* rows = si.getModelPtr()->primalRowSolution();
    if (rows == nullptr) return;
    std::copy(activity.begin(), activity.end(), rows);
  }

  stats_.setup_seconds += std::chrono::duration<double>(
                             std::chrono::steady_clock::now() - setup_start)
                             .count();
  CglTreeInfo info;
  info.level = 0;
  info.pass = context.round;
  info.formulation_rows = lp.num_rows();
  info.inTree = false;
  bool any_binary = false;
  for (int32_t j = 0; j < n; ++j) {
    if (context.integer[static_cast<size_t>(j)] && lp.col_lo(j) >= 0.0 &&
        lp.col_hi(j) <= 1.0) {
      any_binary = true;
      break;
    }
  }
  // The generators of this round, in a fixed order; each writes only its
  // own OsiCuts, so the merged list does not depend on the thread count.
  struct Job {
    int kind;
    OsiCuts cuts;
    double seconds = 0.0;
  };
  std::vector<Job> jobs;
  if (has_basis && options_.gomory) jobs.push_back({kGomory, {}, 0.0});
  if (options_.mixed_integer_rounding) jobs.push_back({kMir, {}, 0.0});
  if (has_basis && options_.two_step_mir) jobs.push_back({kTwomir, {}, 0.0});
  if (options_.zero_half) jobs.push_back({kZeroHalf, {}, 0.0});
  if (any_binary && options_.knapsack_cover) jobs.push_back({kKnapsack, {}, 0.0});
  if (any_binary && options_.clique) jobs.push_back({kClique, {}, 0.0});
  // With threads, every job but the first works on its own clone of the
  // solver (generators may use and change its factorisation).
  const int threads = std::min<int>(ResolveThreadCount(options_.threads),
                                    static_cast<int>(jobs.size()));
  std::vector<std::unique_ptr<OsiSolverInterface>> clones(jobs.size());
  if (threads > 1) {
    for (size_t k = 1; k < jobs.size(); ++k) clones[k].reset(si.clone());
  }
  ParallelFor(static_cast<int>(jobs.size()), threads, [&](int k) {
    Job& job = jobs[static_cast<size_t>(k)];
    const OsiSolverInterface& solver =
        clones[static_cast<size_t>(k)] ? *clones[static_cast<size_t>(k)] : si;
    const auto start = std::chrono::steady_clock::now();
    const std::unique_ptr<CglCutGenerator> generator = MakeGenerator(job.kind);
    if (job.kind == kZeroHalf) {
      static_cast<CglZeroHalf&>(*generator).refreshSolver(
          const_cast<OsiSolverInterface*>(&solver));
    }
    generator->generateCuts(solver, job.cuts, info);
    job.seconds = std::chrono::duration<double>(
                      std::chrono::steady_clock::now() - start)
                      .count();
  });
  OsiCuts generated;
  for (Job& job : jobs) {
    stats_.generator_seconds[static_cast<size_t>(job.kind)] += job.seconds;
    stats_.generator_cuts[static_cast<size_t>(job.kind)] += job.cuts.sizeRowCuts();
    for (int i = 0; i < job.cuts.sizeRowCuts(); ++i) {
      generated.insert(job.cuts.rowCut(i));
    }
  }

  // Filter by efficacy and dynamism at the backend's point.
  std::vector<std::pair<double, LpRow>> kept;
  for (int i = 0; i < generated.sizeRowCuts(); ++i) {
    const OsiRowCut& rc = generated.rowCut(i);
    ++stats_.cuts_generated;
    const CoinPackedVector& v = rc.row();
    LpRow row;
    row.lo = FromCoin(rc.lb());
    row.hi = FromCoin(rc.ub());
    double norm2 = 0.0, activity = 0.0;
    double amax = 0.0, amin = kLpInfinity;
    bool finite = std::isfinite(row.lo) || std::isfinite(row.hi);
    for (int k = 0; k < v.getNumElements(); ++k) {
      const int32_t j = v.getIndices()[k];
      const double a = v.getElements()[k];
      if (a == 0.0) continue;
      if (!std::isfinite(a) || j < 0 || j >= n) finite = false;
      row.terms.push_back({j, a});
      norm2 += a * a;
      activity += a * context.x[static_cast<size_t>(j)];
      amax = std::max(amax, std::abs(a));
      amin = std::min(amin, std::abs(a));
    }
    if (!finite || row.terms.empty() ||
        (std::isfinite(row.lo) && std::abs(row.lo) >= 1e20) ||
        (std::isfinite(row.hi) && std::abs(row.hi) >= 1e20)) {
      ++stats_.cuts_rejected;
      continue;
    }
    const double violation =
        std::max({0.0, row.lo - activity, activity - row.hi});
    const double efficacy = violation / std::sqrt(norm2);
    if (efficacy <= options_.min_efficacy ||
        amax / amin > options_.max_dynamism) {
      ++stats_.cuts_rejected;
      continue;
    }
    std::sort(row.terms.begin(), row.terms.end(),
              [](const LpTerm& a, const LpTerm& b) { return a.index < b.index; });
    // A column named twice is summed (the LpModel takes one entry each).
    std::vector<LpTerm> merged;
    for (const LpTerm& t : row.terms) {
      if (!merged.empty() && merged.back().index == t.index) {
        merged.back().value += t.value;
      } else {
        merged.push_back(t);
      }
    }
    merged.erase(std::remove_if(merged.begin(), merged.end(),
                                [](const LpTerm& t) { return t.value == 0.0; }),
                 merged.end());
    if (merged.empty()) {
      ++stats_.cuts_rejected;
      continue;
    }
    row.terms = std::move(merged);
    kept.emplace_back(efficacy, std::move(row));
  }
  std::stable_sort(kept.begin(), kept.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  const size_t keep =
      std::min(kept.size(), static_cast<size_t>(options_.max_cuts_per_round));
  for (size_t i = 0; i < keep; ++i) cuts->push_back(std::move(kept[i].second));
}

}  // namespace coverwalk
