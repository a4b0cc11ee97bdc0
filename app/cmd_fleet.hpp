// The fleet side of solve, evaluate, bound and generate (docs/MODEL.md "Fleets"): each of those
// commands hands a fleet file (one with "uavs") to these functions, which keep the fleet
// logic out of the single-UAV commands.
#pragma once

#include <string>
#include <vector>

#include "commands.hpp"
#include "uavrelay/scenario.hpp"
#include "uavrelay/simulate.hpp"

namespace uavrelay::cli {

int run_fleet_solve(const SolveArgs& args);
int run_fleet_evaluate(const std::string& scenario_path, const std::string& plan_path, bool json);
int run_fleet_bound(const std::string& scenario_path, const std::string& duplex, double time_limit_s, bool json);
int run_fleet_simulate(const std::string& scenario_path, const std::string& plan_path, const SimulationOptions& options,
                       bool allow_invalid, bool json);
// Writes the fleet scenario of `request` to `output` ("" or "-": stdout).
int run_fleet_generate(const GeneratorRequest& request, const std::string& output);

}  // namespace uavrelay::cli
