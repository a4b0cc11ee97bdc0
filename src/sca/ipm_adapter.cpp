// The subproblem seen as an ipm::ConvexProgram: one traversal gives the rows, the Jacobian
// and the multiplier-weighted Hessian together.
#include "sca/ipm_adapter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace uavrelay::sca {

SubproblemProgram::SubproblemProgram(const ConvexSubproblem& sub)
    : sub_(sub), jac_(jacobian_structure(sub)), hess_(hessian_structure(sub)) {
  shape_.num_variables = sub.num_variables();
  shape_.num_rows = sub.num_constraints();
  sub.objective_gradient(shape_.cost);
  sub.bounds(shape_.x_lower, shape_.x_upper, shape_.row_lower, shape_.row_upper);
  shape_.jacobian_rows = jac_.rows;
  shape_.jacobian_cols = jac_.cols;
  // ipm wants the lower triangle (row >= col); the traversal emits i >= j already.
  shape_.hessian_rows = hess_.rows;
  shape_.hessian_cols = hess_.cols;
}

bool SubproblemProgram::rows(const double* x, double* g) const { return evaluate_rows(sub_, x, g); }

bool SubproblemProgram::derivatives(const double* x, const double* row_weights, double* g, double* jacobian,
                                    double* hessian) const {
  struct AllSink : Sink {
    double *g, *jac, *hess;
    const double* weights;
    const std::vector<int>* jac_slot;
    const std::vector<int>* hess_slot;
    std::size_t jac_entry = 0, hess_entry = 0;
    bool finite = true;
    void value(int row, double v) override {
      g[row] = v;
      finite = finite && std::isfinite(v);
    }
    void jacobian(int, int, double v) override {
      jac[(*jac_slot)[jac_entry++]] += v;
      finite = finite && std::isfinite(v);
    }
    void hessian(int row, int, int, double v) override {
      hess[(*hess_slot)[hess_entry++]] += weights[row] * v;
      finite = finite && std::isfinite(v);
    }
  } sink;
  sink.g = g;
  sink.jac = jacobian;
  sink.hess = hessian;
  sink.weights = row_weights;
  sink.jac_slot = &jac_.slot_of_entry;
  sink.hess_slot = &hess_.slot_of_entry;
  std::fill(g, g + shape_.num_rows, 0.0);
  std::fill(jacobian, jacobian + jac_.rows.size(), 0.0);
  std::fill(hessian, hessian + hess_.rows.size(), 0.0);
  sub_.traverse(x, sink);
  return sink.finite;
}

namespace {

SubproblemOutcome outcome_of(ipm::IpmStatus s) {
  switch (s) {
    case ipm::IpmStatus::Solved: return SubproblemOutcome::Solved;
    case ipm::IpmStatus::SolvedAcceptable: return SubproblemOutcome::SolvedAcceptable;
    case ipm::IpmStatus::IterationLimit: return SubproblemOutcome::IterationLimit;
    case ipm::IpmStatus::TimeLimit: return SubproblemOutcome::TimeLimit;
    case ipm::IpmStatus::Interrupted: return SubproblemOutcome::TimeLimit;  // the SCA winds down alike
    case ipm::IpmStatus::Infeasible: return SubproblemOutcome::Infeasible;
    default: return SubproblemOutcome::Failed;
  }
}

}  // namespace

void print_ipm_report(const SubproblemProgram& program, const ConvexSubproblem& sub, const ipm::IpmResult& r) {
  std::fprintf(stderr, "ipm: n %d m %d kkt %d nnz %ld L %ld status %s (%s) analyze %.4f factor %.4f eval %.4f\n",
               program.shape().num_variables, program.shape().num_rows, r.kkt_dimension, r.kkt_nonzeros,
               r.factor_nonzeros, ipm::to_string(r.status), r.message.c_str(), r.analyze_s, r.factor_s, r.evaluate_s);
  for (const auto& h : r.history)
    std::fprintf(stderr, "  %3d obj %.8e pr %.2e du %.2e mu %.2e sig %.2e ap %.2e ad %.2e reg %.1e lin %.1e piv %d\n", h.iteration,
                 h.objective, h.primal_residual, h.dual_residual, h.mu, h.sigma, h.step_primal, h.step_dual,
                 h.regularization, h.linear_residual, h.regularized_pivots);
  std::vector<int> idx(r.row_residuals.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  std::partial_sort(idx.begin(), idx.begin() + std::min<std::size_t>(8, idx.size()), idx.end(),
                    [&](int a, int b) { return r.row_residuals[a] > r.row_residuals[b]; });
  for (std::size_t i = 0; i < std::min<std::size_t>(8, idx.size()); ++i)
    std::fprintf(stderr, "  worst row %s residual %.2e\n", sub.row_name(idx[i]).c_str(), r.row_residuals[idx[i]]);
}

SubproblemSolution ipm_solution(const ConvexSubproblem& sub, const ipm::IpmResult& r, bool retried) {
  SubproblemSolution out;
  out.outcome = outcome_of(r.status);
  out.status = std::string("ipm:") + ipm::to_string(r.status) + (retried ? " (attempt 2)" : "");
  out.iterations = r.iterations;
  out.objective = sub.objective(r.x.data());  // with the constant of the linearized penalty
  out.max_violation = r.max_violation;
  out.solution.x = r.x;
  out.solution.constraint_multipliers = r.row_multipliers;
  out.solution.bound_lower_multipliers = r.lower_bound_multipliers;
  out.solution.bound_upper_multipliers = r.upper_bound_multipliers;
  return out;
}

}  // namespace uavrelay::sca
