#include "solvers/lp_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "core/check.h"
#include "core/errors.h"

namespace coverwalk {
namespace internal {

void ValidateLpBounds(const char* what, int64_t id, double lo, double hi) {
  std::ostringstream out;
  if (std::isnan(lo) || std::isnan(hi)) {
    out << what << " " << id << ": bounds must not be NaN, got [" << lo << ", "
        << hi << "]";
  } else if (lo > hi) {
    out << what << " " << id << ": lower bound " << lo
        << " is above upper bound " << hi;
  } else if (lo == kLpInfinity || hi == -kLpInfinity) {
    out << what << " " << id << ": bounds [" << lo << ", " << hi
        << "] leave no feasible value (lower must be < +inf, upper > -inf)";
  }
  if (!out.str().empty()) throw InputError(out.str());
}

}  // namespace internal

namespace {

// Validates sparse terms against `limit` ids; returns the non-zero ones.
std::vector<LpTerm> CheckedTerms(const char* what, int64_t id,
                                 std::span<const LpTerm> terms, int32_t limit,
                                 const char* index_name) {
  std::vector<LpTerm> kept;
  kept.reserve(terms.size());
  for (size_t t = 0; t < terms.size(); ++t) {
    const LpTerm& term = terms[t];
    if (term.index < 0 || term.index >= limit) {
      std::ostringstream out;
      out << what << " " << id << " term " << t << ": " << index_name
          << " index " << term.index << " out of range [0, " << limit << ")";
      throw InputError(out.str());
    }
    if (!std::isfinite(term.value)) {
      std::ostringstream out;
      out << what << " " << id << " term " << t << " (" << index_name << " "
          << term.index << "): coefficient must be finite, got " << term.value;
      throw InputError(out.str());
    }
    if (term.value != 0.0) kept.push_back(term);
  }
  std::sort(kept.begin(), kept.end(),
            [](const LpTerm& a, const LpTerm& b) { return a.index < b.index; });
  for (size_t t = 1; t < kept.size(); ++t) {
    if (kept[t].index == kept[t - 1].index) {
      std::ostringstream out;
      out << what << " " << id << ": " << index_name << " " << kept[t].index
          << " appears twice (each coefficient must be given once)";
      throw InputError(out.str());
    }
  }
  return kept;
}

LpSparseMatrix Compress(int32_t num_major, const std::vector<int32_t>& major,
                        const std::vector<int32_t>& minor,
                        const std::vector<double>& value) {
  LpSparseMatrix m;
  m.num_major = num_major;
  m.start.assign(static_cast<size_t>(num_major) + 1, 0);
  for (int32_t k : major) ++m.start[static_cast<size_t>(k) + 1];
  for (int32_t k = 0; k < num_major; ++k) m.start[k + 1] += m.start[k];
  m.index.resize(major.size());
  m.value.resize(major.size());
  // Bucket by major id (counting sort), then order each bucket by minor id.
  std::vector<int64_t> fill(m.start.begin(), m.start.end() - 1);
  for (size_t e = 0; e < major.size(); ++e) {
    const int64_t k = fill[major[e]]++;
    m.index[k] = minor[e];
    m.value[k] = value[e];
  }
  std::vector<std::pair<int32_t, double>> bucket;
  for (int32_t k = 0; k < num_major; ++k) {
    const int64_t b = m.start[k], e = m.start[k + 1];
    if (std::is_sorted(m.index.begin() + b, m.index.begin() + e)) continue;
    bucket.clear();
    for (int64_t q = b; q < e; ++q) bucket.emplace_back(m.index[q], m.value[q]);
    std::sort(bucket.begin(), bucket.end());
    for (int64_t q = b; q < e; ++q) {
      m.index[q] = bucket[q - b].first;
      m.value[q] = bucket[q - b].second;
    }
  }
  return m;
}

}  // namespace

namespace internal {

LpRow ValidatedLpRow(const char* what, int64_t id, const LpRow& row,
                     int32_t num_cols) {
  ValidateLpBounds(what, id, row.lo, row.hi);
  LpRow out;
  out.lo = row.lo;
  out.hi = row.hi;
  out.terms = CheckedTerms(what, id, row.terms, num_cols, "column");
  return out;
}

}  // namespace internal

int32_t LpModel::AddColumn(double cost, double lo, double hi,
                           std::span<const LpTerm> entries) {
  const int32_t j = num_cols();
  if (!std::isfinite(cost)) {
    std::ostringstream out;
    out << "LpModel::AddColumn: column " << j << ": cost must be finite, got "
        << cost;
    throw InputError(out.str());
  }
  internal::ValidateLpBounds("LpModel::AddColumn: column", j, lo, hi);
  const std::vector<LpTerm> kept =
      CheckedTerms("LpModel::AddColumn: column", j, entries, num_rows(), "row");
  cost_.push_back(cost);
  col_lo_.push_back(lo);
  col_hi_.push_back(hi);
  for (const LpTerm& t : kept) {
    entry_row_.push_back(t.index);
    entry_col_.push_back(j);
    entry_value_.push_back(t.value);
  }
  return j;
}

int32_t LpModel::AddRow(double lo, double hi, std::span<const LpTerm> terms) {
  const int32_t i = num_rows();
  internal::ValidateLpBounds("LpModel::AddRow: row", i, lo, hi);
  const std::vector<LpTerm> kept =
      CheckedTerms("LpModel::AddRow: row", i, terms, num_cols(), "column");
  row_lo_.push_back(lo);
  row_hi_.push_back(hi);
  for (const LpTerm& t : kept) {
    entry_row_.push_back(i);
    entry_col_.push_back(t.index);
    entry_value_.push_back(t.value);
  }
  return i;
}

void LpModel::SetCost(int32_t col, double cost) {
  if (col < 0 || col >= num_cols() || !std::isfinite(cost)) {
    std::ostringstream out;
    out << "LpModel::SetCost: column " << col << " (of " << num_cols()
        << "), cost " << cost << ": need a valid column and a finite cost";
    throw InputError(out.str());
  }
  cost_[col] = cost;
}

void LpModel::SetColumnBounds(int32_t col, double lo, double hi) {
  if (col < 0 || col >= num_cols()) {
    std::ostringstream out;
    out << "LpModel::SetColumnBounds: column " << col << " out of range [0, "
        << num_cols() << ")";
    throw InputError(out.str());
  }
  internal::ValidateLpBounds("LpModel::SetColumnBounds: column", col, lo, hi);
  col_lo_[col] = lo;
  col_hi_[col] = hi;
}

void LpModel::SetRowBounds(int32_t row, double lo, double hi) {
  if (row < 0 || row >= num_rows()) {
    std::ostringstream out;
    out << "LpModel::SetRowBounds: row " << row << " out of range [0, "
        << num_rows() << ")";
    throw InputError(out.str());
  }
  internal::ValidateLpBounds("LpModel::SetRowBounds: row", row, lo, hi);
  row_lo_[row] = lo;
  row_hi_[row] = hi;
}

void LpModel::RemoveRows(std::span<const int32_t> rows) {
  std::vector<uint8_t> removed(static_cast<size_t>(num_rows()), 0);
  for (int32_t r : rows) {
    if (r < 0 || r >= num_rows()) {
      std::ostringstream out;
      out << "LpModel::RemoveRows: row " << r << " out of range [0, "
          << num_rows() << ")";
      throw InputError(out.str());
    }
    if (removed[r]) {
      std::ostringstream out;
      out << "LpModel::RemoveRows: row " << r << " listed twice";
      throw InputError(out.str());
    }
    removed[r] = 1;
  }
  std::vector<int32_t> new_id(removed.size(), -1);
  int32_t next = 0;
  for (size_t i = 0; i < removed.size(); ++i) {
    if (removed[i]) continue;
    new_id[i] = next;
    row_lo_[next] = row_lo_[i];
    row_hi_[next] = row_hi_[i];
    ++next;
  }
  row_lo_.resize(next);
  row_hi_.resize(next);
  size_t kept = 0;
  for (size_t e = 0; e < entry_row_.size(); ++e) {
    const int32_t r = new_id[entry_row_[e]];
    if (r < 0) continue;
    entry_row_[kept] = r;
    entry_col_[kept] = entry_col_[e];
    entry_value_[kept] = entry_value_[e];
    ++kept;
  }
  entry_row_.resize(kept);
  entry_col_.resize(kept);
  entry_value_.resize(kept);
}

LpSparseMatrix LpModel::ColumnMajor() const {
  return Compress(num_cols(), entry_col_, entry_row_, entry_value_);
}

LpSparseMatrix LpModel::RowMajor() const {
  return Compress(num_rows(), entry_row_, entry_col_, entry_value_);
}

double LpModel::Objective(std::span<const double> x) const {
  CW_CHECK(x.size() == cost_.size(), "LpModel::Objective: x has wrong size");
  double sum = 0.0;
  for (size_t j = 0; j < x.size(); ++j) sum += cost_[j] * x[j];
  return sum;
}

std::vector<double> LpModel::RowActivity(std::span<const double> x) const {
  CW_CHECK(x.size() == cost_.size(), "LpModel::RowActivity: x has wrong size");
  std::vector<double> ax(row_lo_.size(), 0.0);
  for (size_t e = 0; e < entry_row_.size(); ++e) {
    ax[entry_row_[e]] += entry_value_[e] * x[entry_col_[e]];
  }
  return ax;
}

std::vector<double> LpModel::ReducedCosts(std::span<const double> y) const {
  CW_CHECK(y.size() == row_lo_.size(),
           "LpModel::ReducedCosts: y has wrong size");
  std::vector<double> d = cost_;
  for (size_t e = 0; e < entry_row_.size(); ++e) {
    d[entry_col_[e]] -= entry_value_[e] * y[entry_row_[e]];
  }
  return d;
}

}  // namespace coverwalk
