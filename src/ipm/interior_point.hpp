// A primal-dual interior-point method for smooth convex programs (convex_program.hpp), in the
// style of the conic solvers Clarabel and ECOS: an infeasible start, Mehrotra's predictor-
// corrector, one small explicit KKT system per Newton step,
//
//   [ H + Sigma + dw I     J_I^T          J_E^T   ] [dx]   [r_x]
//   [ J_I             -(S Y^-1 + dc I)     0      ] [dy] = [r_I]
//   [ J_E                  0            -dc I     ] [dw]   [r_E]
//
// regularized to quasi-definite form so that one AMD ordering and one symbolic LDL^T serve the
// whole solve, with iterative refinement against the unregularized matrix. H is the Lagrangian
// Hessian, positive semidefinite because every multiplier y of a convex row stays >= 0. Rows are
// scaled once (largest gradient entry <= max_row_gradient at the start). Private to the library.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "ipm/convex_program.hpp"

namespace uavrelay::ipm {

struct IpmSettings {
  // Converged when the scaled primal and dual residuals and every complementarity product are
  // below this, and the unscaled primal violation is below feasibility_tolerance.
  double tolerance = 1e-8;
  double feasibility_tolerance = 1e-8;
  int max_iterations = 200;
  // Wall-clock seconds from the call, 0 = none: checked before every Newton step (with the
  // step's predicted cost), and, like `stop`, between the stages of the start, between the
  // refinement steps and line-search trials and every few hundred columns of a factorization,
  // so that neither a deadline nor a stop waits for a whole Newton step.
  double time_limit_s = 0;
  // The caller's stop flag (nullptr = none): once true the solve ends with status Interrupted
  // and its last iterate.
  const std::atomic<bool>* stop = nullptr;
  // Start: variables pushed this far inside their bounds (relative, as Ipopt's bound_push),
  // slacks at least this, and every complementarity product equal to initial_mu.
  double bound_push = 1e-2;
  double initial_mu = 1e-1;
  // Fraction of the step to the boundary: max(step_to_boundary, 1 - mu).
  double step_to_boundary = 0.99;
  // Static regularization of both diagonal blocks; raised when the inertia is wrong.
  double regularization = 1e-10;
  // Dynamic regularization of the LDL^T: a pivot below dynamic_threshold (or of the wrong
  // sign) becomes +-dynamic_pivot.
  double dynamic_threshold = 1e-13;
  double dynamic_pivot = 1e-8;
  int refinement_steps = 10;
  // Halvings of the primal step while the merit function does not decrease enough, at most
  // (the last one is taken anyway: the barrier keeps the iterate inside).
  int max_backtracks = 8;
  bool merit_line_search = false;
  // Monotone update mu <- min(barrier_decrease mu, mu^barrier_power) (Ipopt: 0.2 and 1.5).
  double barrier_decrease = 0.2;
  double barrier_power = 1.5;
  double max_row_gradient = 100;
  // Same step length for primal and dual variables (safer for nonlinear rows).
  bool common_step = false;
  // Barrier update: false = monotone (Fiacco-McCormick, as Ipopt's default: mu stays until the
  // barrier problem is solved to barrier_accuracy * mu, then mu <- min(0.2 mu, mu^1.5));
  // true = Mehrotra's predictor-corrector (one more solve per step, mu chosen each step).
  bool predictor_corrector = false;
  double barrier_accuracy = 10;
  // Solved to an acceptable level: after a failure, a point within these is returned as solved.
  double acceptable_tolerance = 1e-6;
  // A warm start (solve() with an IpmWarmStart): the barrier starts at warm_mu, the point is
  // pushed as a cold start's, and every complementarity product is moved into
  // [warm_mu / warm_centrality, warm_mu warm_centrality].
  double warm_mu = 1e-4;
  double warm_centrality = 10;
  // Newton steps of a warm start, at most (and at most max_iterations): a warm start that
  // needs more than a cold one usually does is not paying, and the caller solves cold.
  int warm_max_iterations = 100;
};

// The multipliers of a nearby program's solution (the previous SCA subproblem's), in the sign
// convention of IpmResult; sizes must match the program (anything else is ignored).
struct IpmWarmStart {
  std::vector<double> row_multipliers, lower_bound_multipliers, upper_bound_multipliers;
};

enum class IpmStatus { Solved, SolvedAcceptable, IterationLimit, TimeLimit, Interrupted, Infeasible, Unbounded, NumericalFailure, EvaluationFailure };
const char* to_string(IpmStatus status);

// One Newton step, as Clarabel's and OSQP's per-iteration info.
struct IpmIteration {
  int iteration = 0;
  double objective = 0;            // c^T x (unscaled)
  double primal_residual = 0;      // scaled, infinity norm
  double dual_residual = 0;        // scaled, relative
  double mu = 0;                   // mean complementarity
  double sigma = 0;                // centering
  double step_primal = 0, step_dual = 0;
  double regularization = 0;
  double linear_residual = 0;      // relative residual of the Newton system after refinement
  int regularized_pivots = 0;      // pivots replaced by the dynamic regularization
};

struct IpmResult {
  IpmStatus status = IpmStatus::NumericalFailure;
  std::string message;
  std::vector<double> x;            // all variables, fixed ones included
  // Multipliers in Ipopt's sign convention for L = c^T x + lambda^T g - z_L^T x + z_U^T x.
  std::vector<double> row_multipliers, lower_bound_multipliers, upper_bound_multipliers;
  double objective = 0;
  double max_violation = 0;        // worst unscaled row or bound violation of x
  std::vector<double> row_residuals;  // |g - bound + slack| per row, unscaled (where progress stalls)
  int iterations = 0;
  long kkt_nonzeros = 0, factor_nonzeros = 0;
  int kkt_dimension = 0;
  double analyze_s = 0, factor_s = 0, evaluate_s = 0, seconds = 0;
  std::vector<IpmIteration> history;
};

// Solves from x0 (clipped and pushed inside the bounds). Never throws for a numerical reason;
// the status says what happened. With `warm`, the multipliers start from warm's (shifted into
// the interior) and the barrier from settings.warm_mu instead of the centred cold start.
IpmResult solve(const ConvexProgram& program, const std::vector<double>& x0, const IpmSettings& settings,
                const IpmWarmStart* warm = nullptr);

}  // namespace uavrelay::ipm
