// A sparse linear program, built incrementally.
//
//   min  c^T x
//   s.t. row_lo <= A x <= row_hi          (m rows)
//        col_lo <=  x  <= col_hi          (n columns)
//
// The sense is always minimisation. Bounds may be infinite (kLpInfinity):
// row_lo = row_hi is an equality row, row_lo = -inf and row_hi = +inf a free
// row; col_lo = col_hi fixes a column. Costs and coefficients are finite.
//
// A is kept as a list of (row, column, value) entries, appended by AddColumn
// (a new column with entries in existing rows: the natural way to add an arc
// to node-balance rows) and AddRow (a new row over existing columns: covering
// rows, cuts). Each (row, column) pair appears at most once, and explicit zero
// coefficients are dropped. ColumnMajor() and RowMajor() give compressed
// copies for backends.
//
// Every mutator validates its arguments and throws coverwalk::InputError,
// naming the offending index and value, before changing anything; a model is
// therefore always valid.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <span>
#include <vector>

namespace coverwalk {

inline constexpr double kLpInfinity = std::numeric_limits<double>::infinity();

// One coefficient of a row (index = column) or of a column (index = row).
struct LpTerm {
  int32_t index = 0;
  double value = 0.0;
};

// A row to add: lo <= sum_t value_t * x[index_t] <= hi.
struct LpRow {
  double lo = -kLpInfinity;
  double hi = kLpInfinity;
  std::vector<LpTerm> terms;
};

// Compressed sparse matrix. Column-major (CSC): the entries of column j are
// index[start[j] .. start[j+1]) (row ids) and value[...]; row-major (CSR) the
// same with rows and columns swapped. Within a column (row) the entries are
// in increasing row (column) order.
struct LpSparseMatrix {
  int32_t num_major = 0;       // columns for CSC, rows for CSR
  std::vector<int64_t> start;  // size num_major + 1
  std::vector<int32_t> index;  // size nnz
  std::vector<double> value;   // size nnz
};

class LpModel {
 public:
  // Appends column x_j with objective coefficient `cost`, bounds [lo, hi] and
  // coefficients `entries` (index = an existing row). Returns j.
  int32_t AddColumn(double cost, double lo, double hi,
                    std::span<const LpTerm> entries = {});
  // Appends row lo <= sum value * x[index] <= hi over existing columns.
  // Returns the row id.
  int32_t AddRow(double lo, double hi, std::span<const LpTerm> terms);
  int32_t AddRow(const LpRow& row) { return AddRow(row.lo, row.hi, row.terms); }
  // Brace-list forms: m.AddRow(1, kLpInfinity, {{0, 1.0}, {3, 2.0}}).
  int32_t AddColumn(double cost, double lo, double hi,
                    std::initializer_list<LpTerm> entries) {
    return AddColumn(cost, lo, hi,
                     std::span<const LpTerm>(entries.begin(), entries.size()));
  }
  int32_t AddRow(double lo, double hi, std::initializer_list<LpTerm> terms) {
    return AddRow(lo, hi, std::span<const LpTerm>(terms.begin(), terms.size()));
  }

  void SetCost(int32_t col, double cost);
  void SetColumnBounds(int32_t col, double lo, double hi);
  void SetRowBounds(int32_t row, double lo, double hi);
  // Deletes the given rows (distinct ids, any order). The remaining rows keep
  // their relative order and are renumbered 0..m'-1.
  void RemoveRows(std::span<const int32_t> rows);

  int32_t num_cols() const { return static_cast<int32_t>(cost_.size()); }
  int32_t num_rows() const { return static_cast<int32_t>(row_lo_.size()); }
  int64_t num_nonzeros() const {
    return static_cast<int64_t>(entry_row_.size());
  }

  double cost(int32_t col) const { return cost_[col]; }
  double col_lo(int32_t col) const { return col_lo_[col]; }
  double col_hi(int32_t col) const { return col_hi_[col]; }
  double row_lo(int32_t row) const { return row_lo_[row]; }
  double row_hi(int32_t row) const { return row_hi_[row]; }
  const std::vector<double>& costs() const { return cost_; }
  const std::vector<double>& col_lo() const { return col_lo_; }
  const std::vector<double>& col_hi() const { return col_hi_; }
  const std::vector<double>& row_lo() const { return row_lo_; }
  const std::vector<double>& row_hi() const { return row_hi_; }

  // The entries of A in insertion order: A[entry_rows()[e], entry_cols()[e]]
  // = entry_values()[e].
  const std::vector<int32_t>& entry_rows() const { return entry_row_; }
  const std::vector<int32_t>& entry_cols() const { return entry_col_; }
  const std::vector<double>& entry_values() const { return entry_value_; }

  LpSparseMatrix ColumnMajor() const;
  LpSparseMatrix RowMajor() const;

  // c^T x, A x and c - A^T y (the reduced costs of row duals y, see
  // lp_backend.h). Sizes must match the model (CW_CHECK).
  double Objective(std::span<const double> x) const;
  std::vector<double> RowActivity(std::span<const double> x) const;
  std::vector<double> ReducedCosts(std::span<const double> y) const;

 private:
  std::vector<double> cost_, col_lo_, col_hi_;
  std::vector<double> row_lo_, row_hi_;
  std::vector<int32_t> entry_row_, entry_col_;
  std::vector<double> entry_value_;
};

namespace internal {
// Throws InputError unless [lo, hi] is a valid bound pair: no NaN,
// lo <= hi, lo < +inf, hi > -inf. `what` names the caller and the item
// ("LpModel::AddColumn: column 3").
void ValidateLpBounds(const char* what, int64_t id, double lo, double hi);
// Validates `row` as LpModel::AddRow does (against `num_cols` columns) and
// returns a copy with its terms sorted by column and zeros dropped.
LpRow ValidatedLpRow(const char* what, int64_t id, const LpRow& row,
                     int32_t num_cols);
}  // namespace internal

}  // namespace coverwalk
