#include "solvers/cut_pool.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "core/check.h"

namespace coverwalk {

namespace {

// FNV-1a over the bit patterns of the bounds and the terms.
uint64_t HashRow(const LpRow& row) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](uint64_t v) {
    h ^= v;
    h *= 1099511628211ull;
  };
  auto bits = [](double d) {
    uint64_t u;
    std::memcpy(&u, &d, sizeof u);
    return u;
  };
  mix(bits(row.lo));
  mix(bits(row.hi));
  for (const LpTerm& t : row.terms) {
    mix(static_cast<uint64_t>(t.index));
    mix(bits(t.value));
  }
  return h;
}

bool SameRow(const LpRow& a, const LpRow& b) {
  if (a.lo != b.lo || a.hi != b.hi || a.terms.size() != b.terms.size()) {
    return false;
  }
  for (size_t k = 0; k < a.terms.size(); ++k) {
    if (a.terms[k].index != b.terms[k].index ||
        a.terms[k].value != b.terms[k].value) {
      return false;
    }
  }
  return true;
}

double RowActivity(const LpRow& row, std::span<const double> x) {
  double sum = 0.0;
  for (const LpTerm& t : row.terms) sum += t.value * x[t.index];
  return sum;
}

// How far x is outside [lo, hi] of the row (0 when inside).
double RowViolation(const LpRow& row, std::span<const double> x) {
  const double a = RowActivity(row, x);
  return std::max({0.0, row.lo - a, a - row.hi});
}

}  // namespace

CutPool::CutPool(int32_t num_cols, int32_t base_rows,
                 const CutPoolOptions& options)
    : num_cols_(num_cols), base_rows_(base_rows), options_(options) {
  CW_CHECK(num_cols >= 1 && base_rows >= 0 &&
               options.violation_tolerance > 0.0 && options.age_limit >= 1,
           "CutPool: bad sizes or options");
}

const LpRow& CutPool::cut(int32_t id) const {
  CW_DCHECK(id >= 0 && id < size());
  return pool_[static_cast<size_t>(id)].row;
}

bool CutPool::in_lp(int32_t id) const {
  CW_DCHECK(id >= 0 && id < size());
  return pool_[static_cast<size_t>(id)].in_lp;
}

int32_t CutPool::CutOfLpRow(int32_t row) const {
  CW_DCHECK(row >= base_rows_ && row < base_rows_ + num_lp_rows());
  return lp_cut_[static_cast<size_t>(row - base_rows_)];
}

int32_t CutPool::AgeOfLpRow(int32_t row) const {
  CW_DCHECK(row >= base_rows_ && row < base_rows_ + num_lp_rows());
  return lp_age_[static_cast<size_t>(row - base_rows_)];
}

void CutPool::EnterLp(int32_t id) {
  pool_[static_cast<size_t>(id)].in_lp = true;
  lp_cut_.push_back(id);
  lp_age_.push_back(0);
}

int32_t CutPool::AddCuts(std::vector<LpRow>* cuts, std::span<const double> x,
                         LpBackend* backend) {
  std::vector<LpRow> rows;
  for (LpRow& cut : *cuts) {
    LpRow row =
        internal::ValidatedLpRow("BranchAndCut: cut", 0, cut, num_cols_);
    if (RowViolation(row, x) <= options_.violation_tolerance) continue;
    const uint64_t h = HashRow(row);
    int32_t id = -1;
    auto [begin, end] = index_.equal_range(h);
    for (auto it = begin; it != end; ++it) {
      if (SameRow(pool_[static_cast<size_t>(it->second)].row, row)) {
        id = it->second;
        break;
      }
    }
    if (id >= 0 && pool_[static_cast<size_t>(id)].in_lp) continue;
    if (id < 0) {
      id = size();
      pool_.push_back({row, false});
      index_.emplace(h, id);
      ++stats_.added;
    } else {
      ++stats_.from_pool;
    }
    EnterLp(id);
    rows.push_back(std::move(row));
  }
  cuts->clear();
  if (!rows.empty()) backend->AddRows(rows);
  return static_cast<int32_t>(rows.size());
}

int32_t CutPool::AddViolatedPoolCuts(std::span<const double> x,
                                     LpBackend* backend) {
  std::vector<LpRow> rows;
  for (int32_t id = 0; id < size(); ++id) {
    const Entry& entry = pool_[static_cast<size_t>(id)];
    if (entry.in_lp) continue;
    if (RowViolation(entry.row, x) <= options_.violation_tolerance) continue;
    EnterLp(id);
    rows.push_back(entry.row);
    ++stats_.from_pool;
  }
  if (!rows.empty()) backend->AddRows(rows);
  return static_cast<int32_t>(rows.size());
}

void CutPool::AgeLpRows(const LpResult& lp, LpBackend* backend) {
  CW_DCHECK(backend->num_rows() == base_rows_ + num_lp_rows());
  std::vector<int32_t> remove;
  const LpModel& model = backend->model();
  for (size_t k = 0; k < lp_cut_.size(); ++k) {
    const int32_t row = base_rows_ + static_cast<int32_t>(k);
    const double a = lp.row_activity[static_cast<size_t>(row)];
    const double tol = 1e-6 * std::max(1.0, std::abs(a));
    const bool tight = std::abs(a - model.row_lo(row)) <= tol ||
                       std::abs(a - model.row_hi(row)) <= tol ||
                       std::abs(lp.row_duals[static_cast<size_t>(row)]) > 1e-9;
    lp_age_[k] = tight ? 0 : lp_age_[k] + 1;
    if (lp_age_[k] >= options_.age_limit) remove.push_back(row);
  }
  if (remove.empty()) return;
  std::vector<int32_t> keep_cut, keep_age;
  size_t r = 0;
  for (size_t k = 0; k < lp_cut_.size(); ++k) {
    const int32_t row = base_rows_ + static_cast<int32_t>(k);
    if (r < remove.size() && remove[r] == row) {
      pool_[static_cast<size_t>(lp_cut_[k])].in_lp = false;
      ++r;
      continue;
    }
    keep_cut.push_back(lp_cut_[k]);
    keep_age.push_back(lp_age_[k]);
  }
  lp_cut_ = std::move(keep_cut);
  lp_age_ = std::move(keep_age);
  backend->RemoveRows(remove);
  stats_.removed += static_cast<int64_t>(remove.size());
}

}  // namespace coverwalk
