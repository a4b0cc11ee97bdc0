// The subproblem solvers behind one interface (as Clarabel's KKTSolver or Ceres's
// LinearSolver::Create): the SCA loop asks "solve this subproblem within this budget", and the
// whole backend policy (which method, its retries, the fallback to Ipopt, the rescue of a stop
// below its expansion point) lives in subproblem_solver.cpp. Private to the library.
#pragma once

#include <functional>
#include <memory>
#include <memory>

#include "ipm/interior_point.hpp"
#include "sca/budget.hpp"
#include "sca/ipopt_adapter.hpp"
#include "sca/subproblem_solution.hpp"
#include "uavrelay/solve.hpp"

namespace uavrelay::sca {

// What the SCA loop hands a solver besides the subproblem.
struct SubproblemRequest {
  explicit SubproblemRequest(const ConvexSubproblem& problem) : subproblem(problem) {}
  const ConvexSubproblem& subproblem;
  // The previous subproblem's primal-dual solution, or nullptr (the multipliers of the
  // interior-point warm start, Ipopt's warm start).
  const PrimalDual* warm = nullptr;
  // Max-throughput: a feasible interior-point stop whose true objective is below that of the
  // expansion point is re-solved by Ipopt (Settings::rescue_worse_stops). `worse_than_expansion`
  // tells whether a stop is so (it needs the SCA's exact objective, which the solver lacks).
  bool rescue_worse_stops = false;
  std::function<bool(const SubproblemSolution&)> worse_than_expansion;
};

// A subproblem stopped by its iteration or time budget at a feasible point (violation
// <= 1e-6): any feasible point of the inner approximation is feasible for the true problem.
bool is_feasible_stop(const SubproblemSolution& solution);

class SubproblemSolver {
 public:
  virtual ~SubproblemSolver() = default;
  // Each attempt is handed budget.leaf_time_limit(); no new attempt starts once it expired.
  virtual SubproblemSolution solve(const SubproblemRequest& request, const Budget& budget) const = 0;
};

// The solver Settings::backend names, its options translated from `settings` once:
//   ipm:   InteriorPointMethod, then (if it gives nothing usable) Ipopt with its retries;
//   ipopt: Ipopt with its retries.
std::unique_ptr<SubproblemSolver> make_subproblem_solver(const Settings& settings);

// The translations make_subproblem_solver uses (exposed for the tests).
ipm::IpmSettings interior_point_settings(const Settings& settings);
IpoptOptions ipopt_options(const Settings& settings);

// The library's interior-point method (src/ipm/): first the fast path (Ipopt's barrier rule,
// full steps); a subproblem it does not solve is retried with a merit-function line search
// and a linear barrier decrease. print_level 1 prints its history to stderr.
class InteriorPointMethod : public SubproblemSolver {
 public:
  explicit InteriorPointMethod(ipm::IpmSettings settings, int print_level = 0, bool warm_start = false)
      : settings_(std::move(settings)), print_level_(print_level), warm_start_(warm_start) {}
  SubproblemSolution solve(const SubproblemRequest& request, const Budget& budget) const override;
  // One solve with its own time limit (settings.time_limit_s), no budget; with `warm` (sizes
  // matching the subproblem) first a warm start from its multipliers, cold if that fails.
  SubproblemSolution solve(const ConvexSubproblem& subproblem, const ipm::IpmSettings& settings,
                           const PrimalDual* warm = nullptr) const;

 private:
  ipm::IpmSettings settings_;
  int print_level_ = 0;
  bool warm_start_ = false;
};

// Ipopt with fixed options, one run (the warm start when the options ask for it and it fits).
class IpoptMethod : public SubproblemSolver {
 public:
  explicit IpoptMethod(IpoptOptions options) : options_(std::move(options)) {}
  SubproblemSolution solve(const SubproblemRequest& request, const Budget& budget) const override;
  const IpoptOptions& options() const { return options_; }

 private:
  IpoptOptions options_;
};

// Ipopt, and on a failure its two retries (the ipopt backend).
class IpoptWithRetries : public SubproblemSolver {
 public:
  explicit IpoptWithRetries(const IpoptOptions& options);
  SubproblemSolution solve(const SubproblemRequest& request, const Budget& budget) const override;
  // The first run without a warm start (the fallback of the interior-point method).
  SubproblemSolution solve_cold(const SubproblemRequest& request, const Budget& budget) const;
  // The retries after a first solution that is not usable, while the budget lasts.
  SubproblemSolution retry(SubproblemSolution first, const SubproblemRequest& request, const Budget& budget) const;

 private:
  IpoptMethod first_, other_barrier_, last_resort_;
};

// The interior-point method, Ipopt (with its retries) for what it cannot solve, and Ipopt's
// rescue of a feasible stop below its expansion point (the ipm backend).
class InteriorPointThenIpopt : public SubproblemSolver {
 public:
  InteriorPointThenIpopt(const Settings& settings);
  SubproblemSolution solve(const SubproblemRequest& request, const Budget& budget) const override;

 private:
  InteriorPointMethod interior_point_;
  IpoptWithRetries ipopt_;
  int ipopt_max_variables_;
};

}  // namespace uavrelay::sca
