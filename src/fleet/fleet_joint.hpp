// The joint fleet method (FleetMethod::Sca, docs/ALGORITHM.md "Fleets"): block-coordinate
// rounds over the UAVs from the partitioned plan. Private to the library.
#pragma once

#include <atomic>
#include <string>

#include "uavrelay/fleet.hpp"

namespace uavrelay::fleet_internal {

// The worse of two solve statuses (optimal < converged < any other).
SolveStatus worse_status(SolveStatus a, SolveStatus b);

// A fleet plan the evaluator passed, into `result`: its summary, the gaps, the status and the
// message (fleet_solve.cpp).
void finish_fleet_result(const FleetScenario& fleet, FleetMethod method, const Settings& settings,
                         const std::atomic<bool>* stop, SolveStatus status, const std::string& notes, FleetPlan plan,
                         FleetEvaluation evaluation, FleetSolveResult& result);

// True when UAV `uav` could deliver device k's data at all: over its uplink window, even at
// the least distance its speed allows in each slot, alone on the UAV's whole band and with no
// interference, it would collect S_k. A device failing this can never be served by that UAV.
bool uav_can_collect(const FleetScenario& fleet, int uav, int device, Duplex duplex);

// solve_fleet(fleet, FleetMethod::Sca, ...): the partitioned plan, then the rounds.
FleetSolveResult solve_fleet_joint(const FleetScenario& fleet, const Settings& settings, const ProgressCallback& progress,
                                   const std::atomic<bool>* stop);

}  // namespace uavrelay::fleet_internal
