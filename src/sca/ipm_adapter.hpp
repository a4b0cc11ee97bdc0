// Private: solves one ConvexSubproblem with the library's own interior-point method
// (src/ipm/), the default backend. Same result type as the Ipopt adapter.
#pragma once

#include "ipm/interior_point.hpp"
#include "sca/subproblem_solution.hpp"

namespace uavrelay::sca {

// print_level 1 prints the interior-point history and the rows with the largest residual to
// stderr (for diagnosing a subproblem).
SubproblemSolution solve_subproblem_ipm(const ConvexSubproblem& subproblem, const ipm::IpmSettings& settings,
                                        int print_level = 0);

// The subproblem as an ipm::ConvexProgram (exposed for the KKT and derivative tests).
class SubproblemProgram : public ipm::ConvexProgram {
 public:
  explicit SubproblemProgram(const ConvexSubproblem& subproblem);
  const ipm::ProgramShape& shape() const override { return shape_; }
  bool rows(const double* x, double* g) const override;
  bool derivatives(const double* x, const double* row_weights, double* g, double* jacobian,
                   double* hessian) const override;

 private:
  const ConvexSubproblem& sub_;
  SparseStructure jac_, hess_;
  ipm::ProgramShape shape_;
};

}  // namespace uavrelay::sca
