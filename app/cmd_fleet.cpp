// Fleet files in `uavrelay solve`, `evaluate`, `bound` and `generate` (see cmd_fleet.hpp).
#include "cmd_fleet.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "uavrelay/fleet.hpp"

namespace uavrelay::cli {

namespace {

void print_fleet_summary(const FleetScenario& fleet, const Settings& settings, FleetMethod method,
                         const FleetSolveResult& r) {
  std::printf("%-22s %s\n", "scenario", fleet.common.name.c_str());
  std::printf("%-22s %s / %s / %s, %d UAVs\n", "problem", to_string(settings.objective), to_string(settings.duplex),
              to_string(method), fleet.num_uavs());
  std::printf("%-22s %s\n", "status", to_string(r.status));
  std::printf("%-22s %d / %d\n", "served", r.evaluation.served, fleet.num_devices());
  std::printf("%-22s %.3f Mbit\n", "served throughput", r.evaluation.served_throughput_bits / 1e6);
  std::printf("%-22s %.3f Mbit\n", "total throughput", r.evaluation.total_throughput_bits / 1e6);
  if (r.upper_bound >= 0)
    std::printf("%-22s %d (gap %d, %.2f s)\n", "upper bound", r.upper_bound, r.gap, r.bound_s);
  if (r.throughput_upper_bound_mbit >= 0)
    std::printf("%-22s %.3f Mbit (gap %.3f Mbit)\n", "throughput bound", r.throughput_upper_bound_mbit,
                r.throughput_gap_mbit);
  for (std::size_t m = 0; m < r.evaluation.uavs.size(); ++m) {
    const UavEvaluation& u = r.evaluation.uavs[m];
    std::printf("%-22s %d of %d served, cache %.1f / %.1f Mbit, %s\n", ("uav " + u.id).c_str(), u.served, u.devices,
                u.max_cache_bits / 1e6, fleet.uavs[m].cache_bits / 1e6,
                m < r.per_uav.size() && u.devices > 0 ? to_string(r.per_uav[m].status) : "no devices");
  }
  if (fleet.num_uavs() > 1)
    std::printf("%-22s %.3f m (min %.3f m)\n", "closest UAVs", r.evaluation.min_separation_found_m,
                fleet.min_separation_m);
  std::printf("%-22s %.2f s\n", "time", r.solve_s);
  std::printf("%-22s %s\n", "message", r.message.c_str());
}

void require_readable(const std::string& path) {
  if (!std::ifstream(path)) throw InputError({{path, "cannot open the file for reading"}});
}

}  // namespace

int run_fleet_solve(const SolveArgs& o) {
  const FleetScenario fleet = read_fleet_scenario(o.scenario_path);
  const FleetMethod method = fleet_method_from_string(o.method);
  // Each UAV's share is planned by the single-UAV solver; solve_fleet sets its method.
  const Settings settings = build_settings(solve_settings_request(o, Method::SCA));
  require_valid(settings);
  if (!o.start_path.empty())
    throw InputError({{"--start", std::string("a fleet solve starts from its own partitioned plan; --start is for one UAV")}});
  std::string out = o.output_path;
  if (out.empty()) out = std::filesystem::path(o.scenario_path).stem().string() + ".plan.json";
  refuse_output_onto_input("-o", out, {o.scenario_path});
  refuse_output_onto_input("--log", o.log_path, {o.scenario_path, out});

  ProgressCallback progress;
  if (!o.quiet) {
    progress = [](const IterationRecord& r) {
      if (r.phase == "joint-round") {  // one line per re-plan of the joint method
        std::fprintf(stderr, "[joint] %s  %7.2f s\n", r.subproblem_status.c_str(), r.elapsed_s);
        return;
      }
      std::fprintf(stderr, "[%3d] %-14s objective %12.5f  served %3d  viol %8.1e  %-28s  %7.2f s\n", r.iteration,
                   r.phase.c_str(), r.objective, r.served_rounded, r.max_violation, r.subproblem_status.c_str(),
                   r.elapsed_s);
    };
  }
  FleetSolveResult result = solve_fleet(fleet, method, settings, progress);
  if (!o.log_path.empty()) {
    std::vector<IterationRecord> history;
    for (std::size_t m = 0; m < result.per_uav.size(); ++m)
      for (IterationRecord record : result.per_uav[m].history) {
        record.phase = fleet.uavs[m].id + "/" + record.phase;
        history.push_back(std::move(record));
      }
    std::ofstream log(o.log_path);
    if (!log) throw IoError(o.log_path, "cannot open file for writing (--log)");
    log << history_to_csv(history);
    log.close();
    if (!log) throw IoError(o.log_path, "error while writing (--log; disk full?)");
  }
  print_fleet_summary(fleet, settings, method, result);
  if (!has_certified_plan(result.status) || !result.evaluation.valid) {
    std::fprintf(stderr, "error: no fleet plan passed the evaluator (%s): %s; no plan written\n",
                 to_string(result.status), result.message.c_str());
    return kExitSolverFailed;
  }
  result.plan.scenario = fleet.common.name;
  result.plan.provenance_json = fleet_provenance_json_text("uavrelay solve", method, settings, result);
  write_fleet_plan(result.plan, out);
  std::printf("%-22s %s\n", "plan", out.c_str());
  return kExitOk;
}

int run_fleet_evaluate(const std::string& scenario_path, const std::string& plan_path, bool json) {
  require_readable(scenario_path);
  require_readable(plan_path);
  const FleetScenario fleet = read_fleet_scenario(scenario_path);
  const FleetPlan plan = read_fleet_plan(plan_path);
  const FleetEvaluation evaluation = evaluate(fleet, plan);
  std::cout << (json ? fleet_evaluation_to_json_text(evaluation) : fleet_evaluation_report(fleet, evaluation));
  return evaluation.valid ? kExitOk : kExitInvalidPlan;
}

int run_fleet_bound(const std::string& scenario_path, const std::string& duplex_text, double time_limit_s, bool json) {
  const FleetScenario fleet = read_fleet_scenario(scenario_path);
  const Duplex duplex = duplex_from_string(duplex_text);
  BoundSettings settings;
  settings.time_limit_s = time_limit_s;
  const FleetBoundResult r = fleet_bound(fleet, duplex, settings);
  if (json) {
    nlohmann::ordered_json j;
    j["scenario"] = fleet.common.name;
    j["duplex"] = to_string(duplex);
    j["upper_bound"] = r.upper_bound;
    j["throughput_upper_bound_mbit"] = r.throughput_upper_bound_mbit;
    j["method"] = r.method;
    j["milp_optimal"] = r.milp_optimal;
    if (r.coupled_upper_bound >= 0) j["coupled_upper_bound"] = r.coupled_upper_bound;
    j["devices"] = fleet.num_devices();
    j["uavs"] = nlohmann::ordered_json::array();
    for (std::size_t m = 0; m < r.per_uav.size(); ++m)
      j["uavs"].push_back({{"id", fleet.uavs[m].id},
                           {"upper_bound", r.per_uav[m].upper_bound},
                           {"throughput_upper_bound_mbit", r.per_uav[m].throughput_upper_bound_mbit},
                           {"method", r.per_uav[m].method}});
    j["seconds"] = r.seconds;
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::printf("%-28s %s\n", "scenario", fleet.common.name.c_str());
  std::printf("%-28s %s\n", "duplex", to_string(duplex));
  std::printf("%-28s %d / %d\n", "upper_bound", r.upper_bound, fleet.num_devices());
  std::printf("%-28s %.3f\n", "throughput_upper_bound_mbit", r.throughput_upper_bound_mbit);
  std::printf("%-28s %s%s\n", "method", r.method.c_str(),
              r.milp_optimal ? " (solved to optimality)" : "");
  if (r.coupled_upper_bound >= 0) std::printf("%-28s %d\n", "coupled MILP", r.coupled_upper_bound);
  for (std::size_t m = 0; m < r.per_uav.size(); ++m)
    std::printf("%-28s %d (%s)\n", ("uav " + fleet.uavs[m].id + " alone").c_str(), r.per_uav[m].upper_bound,
                r.per_uav[m].method.c_str());
  std::printf("%-28s %.3f s\n", "seconds", r.seconds);
  return kExitOk;
}

int run_fleet_simulate(const std::string& scenario_path, const std::string& plan_path, const SimulationOptions& options,
                       bool allow_invalid, bool json) {
  const FleetScenario fleet = read_fleet_scenario(scenario_path);
  const FleetPlan plan = read_fleet_plan(plan_path);
  const FleetEvaluation evaluation = evaluate(fleet, plan);
  if (refused_invalid_plan(evaluation.valid, allow_invalid, [&] { return fleet_evaluation_report(fleet, evaluation); }, plan_path,
                           "not simulated", "simulate"))
    return kExitInvalidPlan;
  const SimulationResult result = simulate(fleet, plan, options);
  std::cout << (json ? simulation_to_json_text(result) : simulation_report(result));
  return kExitOk;
}

int run_fleet_generate(const GeneratorRequest& request, const std::string& output) {
  const FleetScenario fleet = generate_fleet_scenario(request);
  if (output.empty() || output == "-")
    std::cout << fleet_scenario_to_json_text(fleet);
  else
    write_fleet_scenario(fleet, output);
  return kExitOk;
}

}  // namespace uavrelay::cli
