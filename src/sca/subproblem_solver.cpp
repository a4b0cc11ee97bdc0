// The backend policy, in one place: the attempts each backend makes on one subproblem, their
// options and which answer is kept.
#include "sca/subproblem_solver.hpp"

#include <algorithm>
#include <exception>

#include "sca/ipm_adapter.hpp"

namespace uavrelay::sca {

bool is_feasible_stop(const SubproblemSolution& s) {
  return (s.outcome == SubproblemOutcome::IterationLimit || s.outcome == SubproblemOutcome::TimeLimit) &&
         !s.solution.x.empty() && s.max_violation <= 1e-6;
}

ipm::IpmSettings interior_point_settings(const Settings& settings) {
  ipm::IpmSettings s;
  s.tolerance = settings.ipm_tolerance;
  s.max_iterations = settings.ipm_max_iterations;
  s.warm_mu = settings.ipm_warm_mu;
  return s;
}

IpoptOptions ipopt_options(const Settings& settings) {
  IpoptOptions options;
  options.tolerance = settings.ipopt_tolerance;
  options.max_iterations = settings.ipopt_max_iterations;
  options.print_level = settings.ipopt_print_level;
  options.warm_start = settings.warm_start;
  options.mu_strategy = settings.ipopt_mu_strategy;
  options.bound_push = settings.ipopt_bound_push;
  options.max_hessian_perturbation = settings.ipopt_max_hessian_perturbation;
  options.extra_options = settings.ipopt_options;
  options.convexified_hessian = settings.convexified_hessian;
  return options;
}

std::unique_ptr<SubproblemSolver> make_subproblem_solver(const Settings& settings) {
  if (settings.backend == Backend::Ipopt) return std::make_unique<IpoptWithRetries>(ipopt_options(settings));
  return std::make_unique<InteriorPointThenIpopt>(settings);
}

// ---- The interior-point method ----

SubproblemSolution InteriorPointMethod::solve(const SubproblemRequest& request, const Budget& budget) const {
  if (budget.expired()) {  // the subproblem's construction used the time (seconds at K 5,000)
    SubproblemSolution none;
    none.outcome = SubproblemOutcome::TimeLimit;
    none.status = budget.stop_requested() ? "ipm:Interrupted" : "ipm:Time_Limit";
    return none;
  }
  ipm::IpmSettings settings = settings_;
  settings.time_limit_s = budget.leaf_time_limit();
  settings.stop = budget.stop_flag();
  return solve(request.subproblem, settings, warm_start_ ? request.warm : nullptr);
}

SubproblemSolution InteriorPointMethod::solve(const ConvexSubproblem& sub, const ipm::IpmSettings& given,
                                              const PrimalDual* warm) const {
  try {
    const Stopwatch watch;
    const SubproblemProgram program(sub);
    // The program's structure takes seconds at K 5,000: it counts against the limit.
    ipm::IpmSettings settings = given;
    if (settings.time_limit_s > 0) settings.time_limit_s = std::max(time_share::kLeafMin_s, settings.time_limit_s - watch.seconds());
    ipm::IpmResult r;
    int warm_iterations = 0;
    std::string warm_status;
    const bool warm_fits = warm != nullptr && static_cast<int>(warm->constraint_multipliers.size()) == sub.num_constraints() &&
                           static_cast<int>(warm->bound_lower_multipliers.size()) == sub.num_variables() &&
                           static_cast<int>(warm->bound_upper_multipliers.size()) == sub.num_variables();
    if (warm_fits) {
      // The expansion point moved little: the previous multipliers and a small barrier. What
      // it does not solve is solved cold (the steps of both count).
      const ipm::IpmWarmStart start{warm->constraint_multipliers, warm->bound_lower_multipliers,
                                    warm->bound_upper_multipliers};
      r = ipm::solve(program, sub.starting_point(), settings, &start);
      if (print_level_ > 0) print_ipm_report(program, sub, r);
      const bool done = r.status == ipm::IpmStatus::Solved || r.status == ipm::IpmStatus::SolvedAcceptable ||
                        r.status == ipm::IpmStatus::TimeLimit || r.status == ipm::IpmStatus::Interrupted;
      if (done) {
        r.message += " (warm start)";
        return ipm_solution(sub, r, false);
      }
      warm_iterations = r.iterations;
      warm_status = ipm::to_string(r.status);
      if (settings.time_limit_s > 0) settings.time_limit_s = std::max(time_share::kLeafMin_s, settings.time_limit_s - r.seconds);
    }
    r = ipm::solve(program, sub.starting_point(), settings);
    bool retried = false;
    // The fast path failed (but not on time): the merit-function line search and a linear
    // barrier decrease are slower but do not oscillate along the nearly flat directions of
    // unserved devices. The retry gets what is left of the time limit.
    if (!(r.status == ipm::IpmStatus::Solved || r.status == ipm::IpmStatus::SolvedAcceptable) &&
        r.status != ipm::IpmStatus::TimeLimit && r.status != ipm::IpmStatus::Interrupted) {
      ipm::IpmSettings careful = settings;
      careful.merit_line_search = true;
      careful.barrier_power = 1.0;
      if (settings.time_limit_s > 0) careful.time_limit_s = std::max(time_share::kLeafMin_s, settings.time_limit_s - r.seconds);
      const int first_iterations = r.iterations;
      const std::string first = ipm::to_string(r.status);
      r = ipm::solve(program, sub.starting_point(), careful);
      r.iterations += first_iterations;
      r.message += " (retry with line search; first: " + first + ")";
      retried = true;
    }
    if (warm_fits) {
      r.iterations += warm_iterations;
      r.message += " (after a warm start: " + warm_status + ")";
    }
    if (print_level_ > 0) print_ipm_report(program, sub, r);
    return ipm_solution(sub, r, retried);
  } catch (const std::exception& e) {
    SubproblemSolution out;
    out.status = std::string("ipm: exception: ") + e.what();
    return out;
  }
}

// ---- Ipopt ----

SubproblemSolution IpoptMethod::solve(const SubproblemRequest& request, const Budget& budget) const {
  IpoptOptions options = options_;
  if (budget.limited()) options.time_limit_s = budget.leaf_time_limit();
  options.stop = budget.stop_flag();
  const bool warm_fits = request.warm != nullptr &&
                         static_cast<int>(request.warm->x.size()) == request.subproblem.num_variables();
  return solve_with_ipopt(request.subproblem, options, warm_fits ? request.warm : nullptr);
}

namespace {

// Retry 1: the other barrier strategy and Ipopt's default bound push, cold.
IpoptOptions other_barrier(const IpoptOptions& options) {
  IpoptOptions retry = options;
  retry.mu_strategy = options.mu_strategy == "monotone" ? "adaptive" : "monotone";
  retry.bound_push = 1e-2;
  retry.warm_start = false;
  return retry;
}
// Retry 2: also Ipopt's unbounded inertia correction, which is slow (up to 1 s per Ipopt
// iteration at K 40) but sure, so it gets at most 300 Ipopt iterations.
IpoptOptions last_resort(const IpoptOptions& options) {
  IpoptOptions retry = other_barrier(options);
  retry.max_hessian_perturbation = 1e20;
  retry.max_iterations = std::min(options.max_iterations, 300);
  return retry;
}

}  // namespace

IpoptWithRetries::IpoptWithRetries(const IpoptOptions& options)
    : first_(options), other_barrier_(other_barrier(options)), last_resort_(last_resort(options)) {}

SubproblemSolution IpoptWithRetries::solve(const SubproblemRequest& request, const Budget& budget) const {
  SubproblemSolution solution = first_.solve(request, budget);
  if (!solution.usable() && !budget.expired()) solution = retry(std::move(solution), request, budget);
  return solution;
}

SubproblemSolution IpoptWithRetries::solve_cold(const SubproblemRequest& request, const Budget& budget) const {
  SubproblemRequest cold{request.subproblem};
  return first_.solve(cold, budget);
}

// Ipopt fails on a few subproblems (Restoration_Failed after an emergency step,
// docs/ALGORITHM.md). Each retry is kept when it is usable or less infeasible; the iterations
// of every attempt count.
SubproblemSolution IpoptWithRetries::retry(SubproblemSolution solution, const SubproblemRequest& request,
                                           const Budget& budget) const {
  const SubproblemRequest cold{request.subproblem};
  const std::string first_status = solution.status;
  int attempt = 1;
  for (const IpoptMethod* again : {&other_barrier_, &last_resort_}) {
    if (solution.usable() || budget.expired()) break;
    ++attempt;
    SubproblemSolution next = again->solve(cold, budget);
    next.iterations += solution.iterations;
    if (next.usable() || next.max_violation < solution.max_violation) solution = std::move(next);
    else solution.iterations = next.iterations;
  }
  solution.status += " (attempt " + std::to_string(attempt) + "; first: " + first_status + ")";
  return solution;
}

// ---- The interior-point method, then Ipopt ----

InteriorPointThenIpopt::InteriorPointThenIpopt(const Settings& settings)
    : interior_point_(interior_point_settings(settings), settings.ipm_print_level, settings.ipm_warm_start),
      ipopt_(ipopt_options(settings)),
      ipopt_max_variables_(settings.ipopt_fallback_max_variables) {}

SubproblemSolution InteriorPointThenIpopt::solve(const SubproblemRequest& request, const Budget& budget) const {
  SubproblemSolution solution = interior_point_.solve(request, budget);
  // A subproblem the interior-point method cannot solve goes to Ipopt, unless its last point
  // is feasible (the SCA takes it as a feasible stop) or the subproblem is too large for
  // Ipopt: at K 60 and more one Ipopt subproblem costs minutes.
  const bool feasible_stop = is_feasible_stop(solution);
  if (request.subproblem.num_variables() > ipopt_max_variables_) return solution;
  if (!solution.usable() && !feasible_stop && !budget.expired()) {
    const SubproblemSolution first = solution;
    solution = ipopt_.solve_cold(request, budget);
    solution.iterations += first.iterations;
    solution.status += " (after " + first.status + ")";
  } else if (feasible_stop && !budget.expired() && request.rescue_worse_stops &&
             request.worse_than_expansion(solution)) {
    // A stop below its own expansion point (which is feasible for the subproblem) is no step:
    // the interior-point method stalled near a whole-slot point (docs/ALGORITHM.md, "Stalled
    // subproblems"). Ipopt re-solves it; the better of the two is kept.
    SubproblemSolution again = ipopt_.solve_cold(request, budget);
    again.iterations += solution.iterations;
    if (again.usable() || (is_feasible_stop(again) && !request.worse_than_expansion(again))) {
      again.status += " (after " + solution.status + ", below its expansion point)";
      solution = std::move(again);
    } else {
      solution.iterations = again.iterations;
    }
  }
  if (!solution.usable() && !feasible_stop && !budget.expired()) solution = ipopt_.retry(std::move(solution), request, budget);
  return solution;
}

}  // namespace uavrelay::sca
