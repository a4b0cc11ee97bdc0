// A smooth convex program as the interior-point solver sees it. Private to the library.
//
//   minimize    c^T x
//   subject to  row_lower <= g(x) <= row_upper,   x_lower <= x <= x_upper
//
// Contract (what makes it convex): a row with row_lower == row_upper is linear; a row with only
// a finite upper bound has g convex; one with only a finite lower bound has g concave; a row with
// two different finite bounds is linear. Bounds with |value| >= kInfinity are absent. Variables
// with x_lower == x_upper are fixed (the solver eliminates them). g must be defined wherever
// every variable is strictly inside its bounds.
#pragma once

#include <vector>

namespace uavrelay::ipm {

constexpr double kInfinity = 1e19;

struct ProgramShape {
  int num_variables = 0, num_rows = 0;
  std::vector<double> cost;                       // c
  std::vector<double> x_lower, x_upper;
  std::vector<double> row_lower, row_upper;
  std::vector<int> jacobian_rows, jacobian_cols;  // pattern of dg/dx, one entry per (row, col)
  std::vector<int> hessian_rows, hessian_cols;    // lower triangle (row >= col) of sum_i w_i Hess g_i
};

class ConvexProgram {
 public:
  virtual ~ConvexProgram() = default;
  virtual const ProgramShape& shape() const = 0;
  // g(x) into `g`; false when a value is not finite.
  virtual bool rows(const double* x, double* g) const = 0;
  // g(x), the Jacobian values in pattern order, and the values of sum_i w_i Hess g_i(x) in
  // pattern order (w = row_weights); false when a value is not finite.
  virtual bool derivatives(const double* x, const double* row_weights, double* g, double* jacobian,
                           double* hessian) const = 0;
};

}  // namespace uavrelay::ipm
