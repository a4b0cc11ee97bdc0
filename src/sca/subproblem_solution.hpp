// What a backend returns for one convex subproblem, and the subproblem's sparsity. Private.
#pragma once

#include <string>
#include <vector>

#include "sca/formulation.hpp"

namespace uavrelay::sca {

// A primal-dual point to start from (warm start); sizes must match the subproblem.
struct PrimalDual {
  std::vector<double> x, bound_lower_multipliers, bound_upper_multipliers, constraint_multipliers;
};

enum class SubproblemOutcome { Solved, SolvedAcceptable, IterationLimit, TimeLimit, Infeasible, Failed };

struct SubproblemSolution {
  SubproblemOutcome outcome = SubproblemOutcome::Failed;
  std::string status;   // Ipopt's return status, as text
  int iterations = 0;
  double objective = 0;
  double max_violation = 0;  // worst constraint or bound violation of `solution.x`
  PrimalDual solution;
  bool usable() const {
    return outcome == SubproblemOutcome::Solved || outcome == SubproblemOutcome::SolvedAcceptable;
  }
};

// The exact Lagrangian-Hessian and Jacobian sparsity of a subproblem (row, col) with duplicates
// merged, in the order of the first emission by ConvexSubproblem::traverse.
struct SparseStructure {
  std::vector<int> rows, cols;
  std::vector<int> slot_of_entry;  // emission order -> index in rows/cols
};
SparseStructure jacobian_structure(const ConvexSubproblem& subproblem);
// The row values g(x) of a subproblem (num_constraints() entries); false when one is not finite.
bool evaluate_rows(const ConvexSubproblem& subproblem, const double* x, double* g);
SparseStructure hessian_structure(const ConvexSubproblem& subproblem);

}  // namespace uavrelay::sca
