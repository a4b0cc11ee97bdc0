// Private: solves one ConvexSubproblem with Ipopt (TNLP interface, exact Hessian). No Ipopt
// type escapes this header; no exception crosses into Ipopt.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "sca/formulation.hpp"
#include "sca/subproblem_solution.hpp"

namespace uavrelay::sca {

struct IpoptOptions {
  double tolerance = 1e-7;
  int max_iterations = 1000;
  double time_limit_s = 0;  // wall-clock seconds, 0 = none (Ipopt's max_cpu_time and a check per iteration)
  const std::atomic<bool>* stop = nullptr;  // the caller's stop flag, checked per iteration
  int print_level = 0;
  bool warm_start = false;
  std::string mu_strategy = "monotone";
  double bound_push = 1e-4;  // bound_push and bound_frac
  double max_hessian_perturbation = 1e-2;  // cap on Ipopt's inertia correction delta_w
  bool convexified_hessian = true;  // drop Hessian terms of rows whose multiplier has the wrong sign
  std::string extra_options;  // Settings::ipopt_options, "name=value,..."
};

SubproblemSolution solve_with_ipopt(const ConvexSubproblem& subproblem, const IpoptOptions& options,
                                    const PrimalDual* warm = nullptr);

// "" when Ipopt accepts every option of `options` ("name=value,..." as Settings::ipopt_options),
// else which one it rejects. Checked silently (no console output), once, by Settings::validate.
std::string ipopt_options_problem(const std::string& options);


}  // namespace uavrelay::sca
