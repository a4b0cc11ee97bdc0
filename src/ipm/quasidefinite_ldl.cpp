// SuiteSparse AMD (ordering) and LDL (up-looking simplicial LDL^T) behind QuasiDefiniteLdl.
#include "ipm/quasidefinite_ldl.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

extern "C" {
#include <amd.h>
#include <ldl.h>
}

namespace uavrelay::ipm {

bool QuasiDefiniteLdl::analyze(int dim, const std::vector<int>& rows, const std::vector<int>& cols) {
  dim_ = dim;
  stopped_ = false;
  const std::size_t entries = rows.size();
  // The pattern in original indices, compressed by column, sorted, without duplicates, with
  // every diagonal entry: AMD's input (it orders A + A^T and ignores the diagonal). Built by
  // counting into flat arrays (one allocation, not one per column: 2 s less at K 5,000).
  std::vector<int> ap(dim + 1, 0);
  for (std::size_t e = 0; e < entries; ++e) {
    const int r = std::min(rows[e], cols[e]), c = std::max(rows[e], cols[e]);
    if (r < 0 || c >= dim) throw std::invalid_argument("QuasiDefiniteLdl: entry outside the matrix");
    ++ap[c + 1];
  }
  for (int c = 0; c < dim; ++c) ap[c + 1] += ap[c] + 1;  // + the diagonal
  std::vector<int> ai(ap[dim]);
  {
    std::vector<int> next(ap.begin(), ap.end() - 1);
    for (int i = 0; i < dim; ++i) ai[next[i]++] = i;
    for (std::size_t e = 0; e < entries; ++e) ai[next[std::max(rows[e], cols[e])]++] = std::min(rows[e], cols[e]);
  }
  int kept = 0;
  for (int c = 0; c < dim; ++c) {
    const auto begin = ai.begin() + ap[c], end = ai.begin() + ap[c + 1];
    std::sort(begin, end);
    const auto last = std::unique(begin, end);
    ap[c] = kept;
    kept = static_cast<int>(std::copy(begin, last, ai.begin() + kept) - ai.begin());
  }
  ap[dim] = kept;
  ai.resize(kept);
  if (stop_now()) return false;
  permutation_.assign(dim, 0);
  double control[AMD_CONTROL], info[AMD_INFO];
  amd_defaults(control);
  // Rows with more than AMD_DENSE * sqrt(dim) entries are ordered last. A slot's bandwidth,
  // power and cache rows touch every device (K entries); with AMD's default (10) they are not
  // "dense" below K ~ 10 sqrt(dim) and AMD's cost grows with their degree squared (72 s at
  // K 5000). At 1 they go last, where they form a small dense block.
  control[AMD_DENSE] = 1.0;
  const int status = amd_order(dim, ap.data(), ai.data(), permutation_.data(), control, info);
  if (status != AMD_OK && status != AMD_OK_BUT_JUMBLED) {
    // AMD only fails on memory; the identity order is still correct, just slower.
    std::iota(permutation_.begin(), permutation_.end(), 0);
  }
  if (stop_now()) return false;
  inverse_permutation_.assign(dim, 0);
  for (int k = 0; k < dim; ++k) inverse_permutation_[permutation_[k]] = k;

  // The permuted upper triangle: entry (i, j) goes to (min(pi, pj), max(pi, pj)); flat, by
  // counting, as above. Each column's (row, entry id) pairs sorted; ids of diagonals -1 - i.
  std::vector<int> start(dim + 1, 0);
  auto column_of = [&](int i, int j) { return std::max(inverse_permutation_[i], inverse_permutation_[j]); };
  for (int i = 0; i < dim; ++i) ++start[inverse_permutation_[i] + 1];
  for (std::size_t e = 0; e < entries; ++e) ++start[column_of(rows[e], cols[e]) + 1];
  for (int c = 0; c < dim; ++c) start[c + 1] += start[c];
  std::vector<std::pair<int, int>> permuted(start[dim]);  // (row, entry id), by column
  {
    std::vector<int> next(start.begin(), start.end() - 1);
    for (int i = 0; i < dim; ++i) permuted[next[inverse_permutation_[i]]++] = {inverse_permutation_[i], -1 - i};
    for (std::size_t e = 0; e < entries; ++e) {
      const int pi = inverse_permutation_[rows[e]], pj = inverse_permutation_[cols[e]];
      permuted[next[std::max(pi, pj)]++] = {std::min(pi, pj), static_cast<int>(e)};
    }
  }
  column_start_.assign(dim + 1, 0);
  row_index_.clear();
  row_index_.reserve(ap[dim]);
  slot_of_entry_.assign(entries, -1);
  diagonal_slot_.assign(dim, -1);
  for (int c = 0; c < dim; ++c) {
    const auto begin = permuted.begin() + start[c], end = permuted.begin() + start[c + 1];
    std::sort(begin, end);
    for (auto t = begin; t != end; ++t) {
      if (t == begin || t->first != (t - 1)->first) row_index_.push_back(t->first);
      const int slot = static_cast<int>(row_index_.size()) - 1;
      if (t->second < 0) diagonal_slot_[-1 - t->second] = slot;
      else slot_of_entry_[t->second] = slot;
    }
    column_start_[c + 1] = static_cast<int>(row_index_.size());
  }
  row_index_.shrink_to_fit();
  original_row_.resize(row_index_.size());
  for (std::size_t t = 0; t < row_index_.size(); ++t) original_row_[t] = permutation_[row_index_[t]];

  if (stop_now()) return false;
  factor_column_start_.assign(dim + 1, 0);
  parent_.assign(dim, 0);
  column_count_.assign(dim, 0);
  flag_work_.assign(dim, 0);
  ldl_symbolic(dim, column_start_.data(), row_index_.data(), factor_column_start_.data(), parent_.data(),
               column_count_.data(), flag_work_.data(), nullptr, nullptr);
  factor_nonzeros_ = factor_column_start_[dim];
  factor_flops_ = 0;
  for (int k = 0; k < dim; ++k) factor_flops_ += static_cast<double>(column_count_[k]) * column_count_[k];
  factor_row_index_.assign(std::max<long>(factor_nonzeros_, 1), 0);
  factor_values_.assign(std::max<long>(factor_nonzeros_, 1), 0.0);
  pivots_.assign(dim, 0.0);
  numeric_work_.assign(dim, 0.0);
  pattern_work_.assign(dim, 0);
  work_.assign(dim, 0.0);
  return true;
}

void QuasiDefiniteLdl::set_pivot_signs(const std::vector<int>& signs) {
  pivot_sign_.assign(dim_, 1);
  for (int k = 0; k < dim_; ++k) pivot_sign_[k] = signs[permutation_[k]] < 0 ? -1 : 1;
}

// Row k of L comes from a sparse triangular solve with the rows above it; the pattern of that
// solve is the set of elimination-tree paths from the entries of column k of A (Davis, Direct
// Methods for Sparse Linear Systems, 2006, ch. 4).
bool QuasiDefiniteLdl::factor(const std::vector<double>& values, double dynamic_threshold, double dynamic_pivot,
                              int& regularized_pivots) {
  regularized_pivots = 0;
  stopped_ = false;
  if (static_cast<int>(pivot_sign_.size()) != dim_) pivot_sign_.assign(dim_, 1);
  column_fill_.assign(dim_, 0);
  std::vector<double>& y = numeric_work_;
  std::vector<int>& pattern = pattern_work_;
  std::vector<int>& flag = flag_work_;
  // The stop check every 256 columns: cheap against the columns' work, and often enough that a
  // stop holds within a small part of one factorization.
  constexpr int kColumnsPerStopCheck = 256;
  for (int k = 0; k < dim_; ++k) {
    if (k % kColumnsPerStopCheck == 0 && stop_now()) return false;
    // Scatter column k of the upper triangle into y and find the pattern of row k of L.
    y[k] = 0.0;
    int top = dim_;
    flag[k] = k;
    for (int p = column_start_[k]; p < column_start_[k + 1]; ++p) {
      int i = row_index_[p];
      y[i] += values[p];
      int length = 0;
      for (; flag[i] != k; i = parent_[i]) {
        pattern[length++] = i;
        flag[i] = k;
      }
      while (length > 0) pattern[--top] = pattern[--length];
    }
    double d = y[k];
    y[k] = 0.0;
    for (; top < dim_; ++top) {
      const int i = pattern[top];
      const double yi = y[i];
      y[i] = 0.0;
      const int end = factor_column_start_[i] + column_fill_[i];
      for (int p = factor_column_start_[i]; p < end; ++p) y[factor_row_index_[p]] -= factor_values_[p] * yi;
      const double l_ki = yi / pivots_[i];
      d -= l_ki * yi;
      factor_row_index_[end] = k;
      factor_values_[end] = l_ki;
      ++column_fill_[i];
    }
    if (!std::isfinite(d)) return false;
    if (pivot_sign_[k] * d < dynamic_threshold) {
      d = pivot_sign_[k] * dynamic_pivot;
      ++regularized_pivots;
    }
    pivots_[k] = d;
  }
  return true;
}

void QuasiDefiniteLdl::solve(double* b) const {
  for (int k = 0; k < dim_; ++k) work_[k] = b[permutation_[k]];
  ldl_lsolve(dim_, work_.data(), const_cast<int*>(factor_column_start_.data()),
             const_cast<int*>(factor_row_index_.data()), const_cast<double*>(factor_values_.data()));
  ldl_dsolve(dim_, work_.data(), const_cast<double*>(pivots_.data()));
  ldl_ltsolve(dim_, work_.data(), const_cast<int*>(factor_column_start_.data()),
              const_cast<int*>(factor_row_index_.data()), const_cast<double*>(factor_values_.data()));
  for (int k = 0; k < dim_; ++k) b[permutation_[k]] = work_[k];
}

void QuasiDefiniteLdl::multiply(const std::vector<double>& values, const double* x, double* y) const {
  std::fill(y, y + dim_, 0.0);
  for (int c = 0; c < dim_; ++c) {
    const int oc = permutation_[c];
    for (int t = column_start_[c]; t < column_start_[c + 1]; ++t) {
      const int orow = original_row_[t];
      const double v = values[t];
      y[orow] += v * x[oc];
      if (orow != oc) y[oc] += v * x[orow];
    }
  }
}

}  // namespace uavrelay::ipm
