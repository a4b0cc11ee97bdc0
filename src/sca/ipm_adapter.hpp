// Private: one ConvexSubproblem as a program of the library's own interior-point method
// (src/ipm/), the default backend, and its result in the type the Ipopt adapter returns. The
// attempts and retries: subproblem_solver.cpp.
#pragma once

#include "ipm/interior_point.hpp"
#include "sca/subproblem_solution.hpp"

namespace uavrelay::sca {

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

// An interior-point result as a SubproblemSolution (`retried`: by the second attempt).
SubproblemSolution ipm_solution(const ConvexSubproblem& subproblem, const ipm::IpmResult& result, bool retried);
// The interior-point history and the rows with the largest residual, to stderr (for
// diagnosing a subproblem).
void print_ipm_report(const SubproblemProgram& program, const ConvexSubproblem& subproblem,
                      const ipm::IpmResult& result);

}  // namespace uavrelay::sca
