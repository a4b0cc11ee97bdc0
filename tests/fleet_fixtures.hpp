// Fixtures of the fleet tests: fleets built by hand on the unit-rate channel.
#pragma once

#include "evaluate_fixtures.hpp"
#include "uavrelay/fleet.hpp"

namespace uavrelay::testing {

// The fleet form of `s` (its UAV is u1) with a second UAV u2, a copy of u1 hovering at
// (20, 0): on the unit-rate scenario, two hovering UAVs 20 m apart, each with the whole band.
inline FleetScenario with_second_uav_hovering_20m_away(const Scenario& s) {
  FleetScenario fleet = fleet_from_scenario(s);
  fleet.single_form = false;
  FleetUav second = fleet.uavs[0];
  second.id = "u2";
  second.start_m = second.end_m = {20, 0};
  fleet.uavs.push_back(second);
  return fleet;
}

}  // namespace uavrelay::testing
