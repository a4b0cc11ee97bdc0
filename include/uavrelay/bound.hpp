// An upper bound on what any plan can achieve (docs/BOUND.md): the most devices any plan that
// passes the evaluator can serve, and the most data it can deliver. Every plan's served count
// is at most `upper_bound`, so served / upper_bound is a certificate of how good a plan is.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay {

struct BoundSettings {
  // Wall-clock limit of the whole bound (s), every phase. When it runs out, the best bound
  // proven so far is returned (never below the optimum): the MILP's best proven bound
  // (milp_optimal = false), else the knapsack, else (method "trivial") the devices that have
  // both windows; for the throughput the simple bound, else all the data.
  double time_limit_s = 30;
  // Also solve the throughput LP (throughput_upper_bound_mbit); false leaves it at the
  // simple bound sum_k S_k capped by what each device's link could carry.
  bool throughput = true;
  // Add the proven pairwise cuts z_j + z_k <= 1 to the MILP (docs/BOUND.md, "Pairwise cuts").
  bool pair_cuts = true;
};

struct BoundResult {
  // No plan satisfying MODEL.md (as the evaluator checks it, tolerances included) serves
  // more devices than this.
  int upper_bound = 0;
  // No plan delivers more total throughput (sum_k D_k[N]) than this (Mbit).
  double throughput_upper_bound_mbit = 0;
  // How upper_bound was obtained: "milp" (the relaxation solved to optimality),
  // "milp-time-limit" (CBC stopped: its best proven bound), "knapsack" (CBC gave nothing
  // usable, or the MILP could not fit in the time or memory: the cardinality knapsack of the
  // per-slot capacities), "trivial" (the time ran out before the capacities).
  std::string method;
  // True when the MILP relaxation was solved to optimality (method "milp").
  bool milp_optimal = false;
  // "lp" (the throughput LP solved to optimality), "simple" (sum of capped S_k) or "trivial"
  // (sum of S_k).
  std::string throughput_method;
  // Devices the bound's preprocessing excludes (no window, rate threshold out of reach,
  // S_k more than the reachable links or the cache can carry).
  int excluded_devices = 0;
  // Pairwise cuts z_j + z_k <= 1 proven and added to the MILP, and whether every pair of
  // servable devices was examined (false: their time share ran out, or no MILP was built).
  int pair_cuts = 0;
  bool pair_cuts_complete = false;
  // The device index pairs (j < k, 0-based) of those cuts: no plan serves both.
  std::vector<std::pair<int, int>> pair_cut_devices;
  double seconds = 0;  // wall clock of the whole bound
  // Ctrl-C (SIGINT) arrived while the bound ran: it stopped early with a weaker but valid
  // bound, and the signal was passed on to the handler in place before (docs/BOUND.md).
  bool interrupted = false;
};

// The scenario must be valid (require_valid is called). Never throws for a valid scenario.
BoundResult bound(const Scenario& scenario, Duplex duplex, const BoundSettings& settings = {});

}  // namespace uavrelay
