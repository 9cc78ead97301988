#include "solvers/lp_backend.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/check.h"
#include "core/errors.h"
#include "solvers/clp_lp_backend.h"
#include "solvers/ipopt_lp_backend.h"

namespace coverwalk {

const char* LpStatusName(LpStatus status) {
  switch (status) {
    case LpStatus::kOptimal:
      return "optimal";
    case LpStatus::kInfeasible:
      return "infeasible";
    case LpStatus::kUnbounded:
      return "unbounded";
    case LpStatus::kIterationLimit:
      return "iteration limit";
    case LpStatus::kTimeLimit:
      return "time limit";
    case LpStatus::kNumericalError:
      return "numerical error";
  }
  return "unknown";
}

const char* LpBackendKindName(LpBackendKind kind) {
  switch (kind) {
    case LpBackendKind::kIpopt:
      return "ipopt";
    case LpBackendKind::kClp:
      return "clp";
  }
  return "unknown";
}

LpBackendKind ParseLpBackendKind(std::string_view name) {
  if (name == "ipopt") return LpBackendKind::kIpopt;
  if (name == "clp") return LpBackendKind::kClp;
  throw InputError("unknown LP backend '" + std::string(name) +
                   "': accepted values are 'ipopt' and 'clp'");
}

bool LpBackendOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  auto in_range = [](double v, double lo, double hi) {
    return !std::isnan(v) && v > lo && v <= hi;
  };
  if (std::isnan(time_limit_seconds) || time_limit_seconds <= 0.0) {
    out << "time_limit_seconds must be > 0 (or infinity), got "
        << time_limit_seconds;
  } else if (simplex_iteration_limit < 1) {
    out << "simplex_iteration_limit must be >= 1, got "
        << simplex_iteration_limit;
  } else if (ipopt_iteration_limit < 1) {
    out << "ipopt_iteration_limit must be >= 1, got " << ipopt_iteration_limit;
  } else if (ipopt_mehrotra_iterations < 1) {
    out << "ipopt_mehrotra_iterations must be >= 1, got "
        << ipopt_mehrotra_iterations;
  } else if (!in_range(primal_tolerance, 0.0, 1e-2)) {
    out << "primal_tolerance must be in (0, 1e-2], got " << primal_tolerance;
  } else if (!in_range(dual_tolerance, 0.0, 1e-2)) {
    out << "dual_tolerance must be in (0, 1e-2], got " << dual_tolerance;
  } else if (!in_range(ipopt_tol, 0.0, 1e-2)) {
    out << "ipopt_tol must be in (0, 1e-2], got " << ipopt_tol;
  } else if (std::isnan(ipopt_bound_snap) || ipopt_bound_snap < 0.0 ||
             ipopt_bound_snap > 1e-4) {
    out << "ipopt_bound_snap must be in [0, 1e-4], got " << ipopt_bound_snap;
  } else if (std::isnan(ipopt_warm_start_push) ||
             ipopt_warm_start_push <= 0.0 || ipopt_warm_start_push > 0.5) {
    out << "ipopt_warm_start_push must be in (0, 0.5], got "
        << ipopt_warm_start_push;
  } else if (verbosity < 0 || verbosity > 2) {
    out << "verbosity must be 0, 1 or 2, got " << verbosity;
  }
  if (error != nullptr) *error = out.str();
  return out.str().empty();
}

std::string LpResult::BriefReport() const {
  std::ostringstream out;
  out << LpBackendKindName(backend) << ": " << LpStatusName(status)
      << ", objective " << objective << ", " << iterations << " iterations, "
      << seconds << " s";
  return out.str();
}

std::string LpResult::FullReport() const {
  std::ostringstream out;
  out << BriefReport() << "\n"
      << "  columns " << x.size() << ", rows " << row_activity.size() << "\n"
      << "  message: " << message << "\n";
  return out.str();
}

namespace {

void ThrowIfInvalid(const LpBackendOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) {
    throw InputError("LpBackendOptions: " + error);
  }
}

}  // namespace

LpBackend::LpBackend(LpBackendKind kind, const LpBackendOptions& options)
    : kind_(kind), options_(options) {
  ThrowIfInvalid(options_);
}

LpBackend::~LpBackend() = default;

template <typename F>
void LpBackend::Guarded(F&& change) {
  try {
    change();
  } catch (...) {
    loaded_ = false;  // the library's state no longer matches model_
    throw;
  }
}

void LpBackend::SetOptions(const LpBackendOptions& options) {
  ThrowIfInvalid(options);
  options_ = options;
}

void LpBackend::Load(const LpModel& model) {
  if (model.num_cols() < 1) {
    throw InputError("LpBackend::Load: the LP has no columns (need >= 1)");
  }
  model_ = model;
  loaded_ = true;
  ++stats_.loads;
  Guarded([&] { DoLoad(); });
}

namespace {

void ThrowIfNotLoaded(bool loaded, const char* what) {
  if (!loaded) {
    throw InputError(std::string(what) +
                     ": no LP loaded (call Load first, or again after a "
                     "backend failure)");
  }
}

}  // namespace

int32_t LpBackend::AddRows(std::span<const LpRow> rows) {
  ThrowIfNotLoaded(loaded_, "LpBackend::AddRows");
  const int32_t first = model_.num_rows();
  std::vector<LpRow> clean;
  clean.reserve(rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    clean.push_back(internal::ValidatedLpRow("LpBackend::AddRows: new row",
                                             first + static_cast<int64_t>(r),
                                             rows[r], model_.num_cols()));
  }
  if (clean.empty()) return first;
  for (const LpRow& row : clean) model_.AddRow(row);
  stats_.rows_added += static_cast<int64_t>(clean.size());
  Guarded([&] { DoAddRows(clean); });
  return first;
}

void LpBackend::RemoveRows(std::span<const int32_t> rows) {
  ThrowIfNotLoaded(loaded_, "LpBackend::RemoveRows");
  std::vector<int32_t> sorted(rows.begin(), rows.end());
  std::sort(sorted.begin(), sorted.end());
  for (size_t k = 0; k < sorted.size(); ++k) {
    if (sorted[k] < 0 || sorted[k] >= model_.num_rows()) {
      std::ostringstream out;
      out << "LpBackend::RemoveRows: row " << sorted[k] << " out of range [0, "
          << model_.num_rows() << ")";
      throw InputError(out.str());
    }
    if (k > 0 && sorted[k] == sorted[k - 1]) {
      std::ostringstream out;
      out << "LpBackend::RemoveRows: row " << sorted[k] << " listed twice";
      throw InputError(out.str());
    }
  }
  if (sorted.empty()) return;
  model_.RemoveRows(sorted);
  stats_.rows_removed += static_cast<int64_t>(sorted.size());
  Guarded([&] { DoRemoveRows(sorted); });
}

void LpBackend::SetColumnBounds(int32_t col, double lo, double hi) {
  SetColumnBounds(std::span<const int32_t>(&col, 1),
                  std::span<const double>(&lo, 1),
                  std::span<const double>(&hi, 1));
}

void LpBackend::SetColumnBounds(std::span<const int32_t> cols,
                                std::span<const double> lo,
                                std::span<const double> hi) {
  ThrowIfNotLoaded(loaded_, "LpBackend::SetColumnBounds");
  if (lo.size() != cols.size() || hi.size() != cols.size()) {
    std::ostringstream out;
    out << "LpBackend::SetColumnBounds: " << cols.size() << " columns but "
        << lo.size() << " lower and " << hi.size() << " upper bounds";
    throw InputError(out.str());
  }
  std::vector<uint8_t> seen(static_cast<size_t>(model_.num_cols()), 0);
  for (size_t k = 0; k < cols.size(); ++k) {
    const int32_t j = cols[k];
    if (j < 0 || j >= model_.num_cols()) {
      std::ostringstream out;
      out << "LpBackend::SetColumnBounds: column " << j << " out of range [0, "
          << model_.num_cols() << ")";
      throw InputError(out.str());
    }
    if (seen[j]) {
      std::ostringstream out;
      out << "LpBackend::SetColumnBounds: column " << j << " listed twice";
      throw InputError(out.str());
    }
    seen[j] = 1;
    internal::ValidateLpBounds("LpBackend::SetColumnBounds: column", j, lo[k],
                               hi[k]);
  }
  if (cols.empty()) return;
  for (size_t k = 0; k < cols.size(); ++k) {
    model_.SetColumnBounds(cols[k], lo[k], hi[k]);
  }
  stats_.bound_changes += static_cast<int64_t>(cols.size());
  Guarded([&] { DoSetColumnBounds(cols); });
}

LpResult LpBackend::Solve() {
  ThrowIfNotLoaded(loaded_, "LpBackend::Solve");
  const auto start = std::chrono::steady_clock::now();
  LpResult result;
  Guarded([&] { result = DoSolve(); });
  result.backend = kind_;
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  const size_t n = static_cast<size_t>(model_.num_cols());
  const size_t m = static_cast<size_t>(model_.num_rows());
  CW_CHECK(result.x.size() == n && result.reduced_costs.size() == n &&
               result.row_activity.size() == m && result.row_duals.size() == m,
           "LpBackend::DoSolve returned vectors of the wrong size");
  // The libraries return points up to their (scaled) feasibility tolerance
  // outside the column bounds (Clp: -1.5e-6 on a column >= 0, on the ship
  // stern): callers get x within them.
  for (size_t j = 0; j < n; ++j) {
    const int32_t col = static_cast<int32_t>(j);
    result.x[j] =
        std::clamp(result.x[j], model_.col_lo(col), model_.col_hi(col));
  }
  ++stats_.solves;
  if (result.optimal()) ++stats_.optimal_solves;
  stats_.iterations += result.iterations;
  stats_.solve_seconds += result.seconds;
  if (options_.verbosity >= 1) {
    std::fprintf(stderr, "%s\n", result.BriefReport().c_str());
  }
  return result;
}

LpWarmStart LpBackend::SaveWarmStart() const {
  if (!loaded_) return {};
  LpWarmStart start = DoSaveWarmStart();
  if (!start.empty()) {
    start.kind = kind_;
    start.num_cols = model_.num_cols();
    start.num_rows = model_.num_rows();
  }
  return start;
}

bool LpBackend::RestoreWarmStart(const LpWarmStart& start) {
  if (!loaded_ || start.empty() || start.kind != kind_ ||
      start.num_cols != model_.num_cols() ||
      start.num_rows != model_.num_rows()) {
    return false;
  }
  Guarded([&] { DoRestoreWarmStart(start); });
  return true;
}

std::unique_ptr<LpBackend> MakeLpBackend(LpBackendKind kind,
                                         const LpBackendOptions& options) {
  switch (kind) {
    case LpBackendKind::kIpopt:
      return std::make_unique<IpoptLpBackend>(options);
    case LpBackendKind::kClp:
      return std::make_unique<ClpLpBackend>(options);
  }
  throw InputError("MakeLpBackend: unknown LpBackendKind value " +
                   std::to_string(static_cast<int>(kind)));
}

}  // namespace coverwalk
