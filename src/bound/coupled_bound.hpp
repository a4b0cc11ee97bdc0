// The coupled fleet bound (docs/BOUND.md "Fleets"): the relaxations (R) of every UAV alone
// over all devices in one MILP, each device served by one UAV at most. Private to the library;
// fleet_bound() (uavrelay/fleet.hpp) is its public face.
#pragma once

#include <vector>

#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay::bound_internal {

struct CoupledBound {
  int upper_bound = -1;      // -1: none (the model did not fit the time or memory)
  bool milp_optimal = false; // CBC solved the coupled MILP to optimality
  double seconds = 0;
};

// max sum_{k,m} z_k^m over the relaxation (R) of each scenario of `per_uav` (UAV m alone over
// every device, uav_subscenario), with sum_m z_k^m <= 1 for every device k; every scenario
// has the same devices in the same order; with `pair_cuts`, each UAV's proven pairwise cuts
// (docs/BOUND.md) on its own indicators. Within `time_limit_s` of wall clock; Ctrl-C stops it.
CoupledBound coupled_served_bound(const std::vector<Scenario>& per_uav, Duplex duplex, double time_limit_s,
                                  bool pair_cuts);

}  // namespace uavrelay::bound_internal
