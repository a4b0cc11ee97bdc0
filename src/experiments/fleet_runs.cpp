// One run of a fleet experiment (docs/EXPERIMENTS.md "Fleet experiments"): generate the fleet
// scenario, plan it with the run's fleet method, evaluate the plan with the fleet evaluator,
// and write the run's files as a single-UAV run does.
#include <filesystem>

#include "model/json_io.hpp"
#include "experiments/internals.hpp"
#include "uavrelay/fleet.hpp"

namespace uavrelay {

namespace fs = std::filesystem;

namespace {

using json_io::Json;

// The fleet method a run's name asks for. "sca" is the joint fleet solver: while the library
// has none, it is planned with the partitioned method and the row's message says so (a build
// with the joint solver plans it as the name says, with no change here).
FleetMethod fleet_method_of_run(const std::string& name, std::string& note) {
  try {
    return fleet_method_from_string(name);
  } catch (const InputError&) {
    if (name != "sca") throw;
    note = "the joint fleet solver is not available in this build; planned with the partitioned method";
    return FleetMethod::Partitioned;
  }
}

std::string fleet_run_provenance(const Experiment& e, const RunSpec& run, FleetMethod method, const Settings& s,
                                 const FleetSolveResult& r) {
  Json p = Json::parse(fleet_provenance_json_text("uavrelay sweep", method, s, r));
  p["figure"] = e.figure;
  p["run_id"] = run.id;
  p["run_method"] = run.method_name;
  Json sets = Json::object();
  for (const auto& [k, v] : e.solver_set) sets[k] = v;
  for (const auto& [k, v] : e.curves.at(run.curve_index).solver_set) sets[k] = v;
  if (!e.x_param.empty() && e.x_target == ParamTarget::Solver) sets[e.x_param] = run.x;
  p["settings"]["set"] = sets;
  return p.dump();
}

}  // namespace

void execute_fleet_run(const Experiment& e, const RunSpec& run, const std::string& run_dir, ResultRow& row) {
  const fs::path dir(run_dir);
  const FleetScenario fleet = run_fleet_scenario(e, run);
  write_file_atomic((dir / "scenario.json").string(), fleet_scenario_to_json_text(fleet));
  row.devices = fleet.num_devices();
  row.uavs = fleet.num_uavs();

  const Settings settings = run_settings(e, run);
  std::string note;
  FleetSolveResult result;
  FleetMethod method = FleetMethod::Partitioned;
  try {
    method = fleet_method_of_run(run.method_name, note);
    result = solve_fleet(fleet, method, settings);
  } catch (const std::exception& error) {
    row.status = "error";
    row.message = error.what();
    return;
  }
  row.status = to_string(result.status);
  row.message = note.empty() ? result.message : note + "; " + result.message;
  for (const SolveResult& part : result.per_uav) {
    row.sca_iterations += part.sca_iterations;
    row.subproblem_iterations += part.subproblem_iterations;
    if (part.min_served > 0) row.min_served += part.min_served;
  }
  row.solve_s = result.solve_s;
  if (result.upper_bound >= 0) row.upper_bound = result.upper_bound;
  if (result.throughput_upper_bound_mbit >= 0) row.throughput_upper_bound_mbit = result.throughput_upper_bound_mbit;
  if (!has_certified_plan(result.status)) return;
  // The fleet evaluator decides, again, from the plan alone.
  result.plan.scenario = fleet.common.name;
  const FleetEvaluation evaluation = evaluate(fleet, result.plan);
  if (!evaluation.valid) {
    row.message += "; the plan did not pass the evaluator (not written)";
    return;
  }
  result.plan.provenance_json = fleet_run_provenance(e, run, method, settings, result);
  write_file_atomic((dir / "plan.json").string(), fleet_plan_to_json_text(result.plan));
  row.certified = true;
  row.served = evaluation.served;
  row.served_throughput_mbit = evaluation.served_throughput_bits / 1e6;
  row.total_throughput_mbit = evaluation.total_throughput_bits / 1e6;
}

}  // namespace uavrelay
