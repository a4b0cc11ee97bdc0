// Sparse LDL^T of a symmetric quasi-definite matrix with a fixed pattern: one fill-reducing
// ordering (AMD) and one symbolic analysis, then any number of numeric factorizations and
// solves. Quasi-definite ([[A, B^T], [B, -C]] with A and C positive definite) means every
// symmetric permutation has an LDL^T without pivoting, so the ordering is chosen for fill alone
// (Vanderbei 1995). Wraps SuiteSparse AMD and LDL; private to the library.
#pragma once

#include <functional>
#include <vector>

namespace uavrelay::ipm {

class QuasiDefiniteLdl {
 public:
  // The pattern: entries (rows[e], cols[e]) of the UPPER triangle (row <= col) of a symmetric
  // matrix of size `dim`, duplicates allowed (their values are summed). Every diagonal entry is
  // added whether listed or not. After analyze(), slot_of_entry()[e] is where entry e's value
  // goes in the value array that factor() and multiply() read.
  // False only when the stop check (set_stop_check) asked to stop between its stages.
  bool analyze(int dim, const std::vector<int>& rows, const std::vector<int>& cols);
  const std::vector<int>& slot_of_entry() const { return slot_of_entry_; }
  // Slot of diagonal entry i (always present).
  int diagonal_slot(int i) const { return diagonal_slot_[i]; }
  int num_slots() const { return static_cast<int>(row_index_.size()); }
  int dimension() const { return dim_; }
  long factor_nonzeros() const { return factor_nonzeros_; }
  // Floating-point operations of one numeric factorization (sum of squared column counts),
  // known after analyze(): what a time limit needs to predict the cost of a Newton step.
  double factor_flops() const { return factor_flops_; }

  // The sign each pivot must have (+1 for the primal block, -1 for the dual block), original
  // ordering. A pivot of the wrong sign or smaller than dynamic_threshold in magnitude is
  // replaced by sign * dynamic_pivot (dynamic regularization, as Clarabel's QDLDL variant):
  // the factor is then of a nearby quasi-definite matrix, and refinement against the true
  // matrix recovers the accuracy.
  void set_pivot_signs(const std::vector<int>& signs);
  // Called between the stages of analyze() and every few hundred columns of factor(): true
  // ends them early (stopped() then says so), so that a stop or a deadline holds within a
  // fraction of one factorization of a huge matrix. Empty = never.
  void set_stop_check(std::function<bool()> stop_check) { stop_check_ = std::move(stop_check); }
  bool stopped() const { return stopped_; }

  // Numeric LDL^T (up-looking, on the symbolic analysis) of the matrix with these slot values.
  // False on a non-finite value or a stop. `regularized_pivots` counts the pivots replaced.
  bool factor(const std::vector<double>& values, double dynamic_threshold, double dynamic_pivot,
              int& regularized_pivots);
  // Overwrites b (original ordering) by the solution of (L D L^T) x = b.
  void solve(double* b) const;
  // y = A x for the symmetric matrix with these slot values (original ordering).
  void multiply(const std::vector<double>& values, const double* x, double* y) const;

 private:
  int dim_ = 0;
  // The permuted matrix P A P^T, upper triangle, compressed by column (LDL's input form).
  std::vector<int> column_start_, row_index_;
  std::vector<int> original_row_;  // permutation_[row_index_[t]], for multiply()
  std::vector<int> permutation_, inverse_permutation_;  // permuted position -> original, inverse
  std::vector<int> slot_of_entry_, diagonal_slot_;
  // Symbolic factorization (elimination tree and column counts), then the numeric factor.
  std::vector<int> factor_column_start_, parent_, column_count_, factor_row_index_;
  std::vector<double> factor_values_, pivots_;
  long factor_nonzeros_ = 0;
  double factor_flops_ = 0;
  mutable std::vector<double> work_;
  std::vector<double> numeric_work_;
  std::vector<int> pattern_work_, flag_work_, pivot_sign_, column_fill_;
  std::function<bool()> stop_check_;
  bool stopped_ = false;
  bool stop_now() {
    stopped_ = stopped_ || (stop_check_ && stop_check_());
    return stopped_;
  }
};

}  // namespace uavrelay::ipm
