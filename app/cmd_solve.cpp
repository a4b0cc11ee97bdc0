// `uavrelay solve`: plan a mission (max-served or max-throughput, FD or HD, any method).
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cmd_fleet.hpp"
#include "commands.hpp"
#include "uavrelay/fleet.hpp"
#include "uavrelay/interrupt.hpp"
#include "uavrelay/solve.hpp"

namespace uavrelay::cli {

SettingsRequest solve_settings_request(const SolveArgs& o, Method method) {
  SettingsRequest request;
  request.duplex = duplex_from_string(o.duplex);
  request.objective = objective_from_string(o.objective);
  request.method = method;
  request.min_served = o.min_served;
  request.allow_fewer = o.allow_fewer;
  request.time_limit_s = o.time_limit_s;
  for (const std::string& kv : o.sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw InputError({{"--set", "expected setting=value, got \"" + kv + "\""}});
    request.set.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
  }
  return request;
}

namespace {

constexpr int kExitInterrupted = 130;  // Ctrl-C (SIGINT), as a shell reports a process it ended

void print_summary(const Scenario& scenario, const Settings& settings, const SolveResult& r) {
  std::printf("%-22s %s\n", "scenario", scenario.name.c_str());
  std::printf("%-22s %s / %s / %s\n", "problem", to_string(settings.objective), to_string(settings.duplex),
              to_string(settings.method));
  std::printf("%-22s %s\n", "status", to_string(r.status));
  std::printf("%-22s %d / %d\n", "served", r.evaluation.served, scenario.num_devices());
  std::printf("%-22s %.3f Mbit\n", "served throughput", r.evaluation.served_throughput_bits / 1e6);
  std::printf("%-22s %.3f Mbit\n", "total throughput", r.evaluation.total_throughput_bits / 1e6);
  if (r.upper_bound >= 0)
    std::printf("%-22s %d (gap %d; %s, %.2f s)\n", "upper bound", r.upper_bound, r.gap, r.bound_method.c_str(), r.bound_s);
  if (r.throughput_upper_bound_mbit >= 0)
    std::printf("%-22s %.3f Mbit (gap %.3f Mbit)\n", "throughput bound", r.throughput_upper_bound_mbit,
                r.throughput_gap_mbit);
  if (settings.objective == Objective::MaxThroughput) {
    std::printf("%-22s %d\n", "min served", r.min_served);
    std::printf("%-22s %.3f Mbit (max-served start)\n", "start throughput", r.start_total_throughput_mbit);
  }
  if (r.plan.delivery_target > 0 && r.plan.summary.guaranteed) {
    std::printf("%-22s %d devices delivered with probability >= %g (Wilson 95 %% bound, %d trials, seed %d)\n",
                "guaranteed", *r.plan.summary.guaranteed, r.plan.delivery_target, settings.delivery_trials,
                settings.delivery_seed);
    std::printf("%-22s %.4f devices, %.3f Mbit (whole deliveries under fading)\n", "expected delivered",
                r.plan.summary.expected_delivered_devices.value_or(0), r.plan.summary.expected_delivered_mbit.value_or(0));
  }
  std::printf("%-22s %.1f / %.1f Mbit\n", "max cache", r.evaluation.max_cache_bits / 1e6, scenario.cache_bits / 1e6);
  std::printf("%-22s %d SCA, %d subproblem\n", "iterations", r.sca_iterations, r.subproblem_iterations);
  std::printf("%-22s %.2f s\n", "time", r.solve_s);
  std::printf("%-22s %s\n", "message", r.message.c_str());
}

int run_solve(const SolveArgs& o) {
  if (o.list_settings) {
    std::cout << settings_list_text();
    return kExitOk;
  }
  if (o.scenario_path.empty()) throw InputError({{"scenario", std::string("required: the scenario file to plan for")}});
  if (is_fleet_scenario_file(o.scenario_path))
    return run_fleet_solve(o);
  const Scenario scenario = read_scenario(o.scenario_path);
  const Settings settings = build_settings(solve_settings_request(o, method_from_string(o.method)));
  require_valid(settings);  // before reading a start plan or solving
  // Checked before solving: a long solve must not end by destroying its own input.
  std::string out = o.output_path;
  if (out.empty()) out = std::filesystem::path(o.scenario_path).stem().string() + ".plan.json";
  refuse_output_onto_input("-o", out, {o.scenario_path, o.start_path});
  refuse_output_onto_input("--log", o.log_path, {o.scenario_path, o.start_path, out});
  refuse_same_output("--log", o.log_path, "-o", out);  // also when neither exists yet
  Plan start;
  const bool has_start = !o.start_path.empty();
  if (has_start) start = read_plan(o.start_path);

  ProgressCallback progress;
  if (!o.quiet) {
    progress = [backend = std::string(to_string(settings.backend))](const IterationRecord& r) {
      // Which backend answered, from the status text, which names every attempt: "(after ...)"
      // = handed on to Ipopt, "attempt N" = retried.
      std::string solver = backend;
      if (r.subproblem_status.find("(after ") != std::string::npos) solver += "+ipopt";
      if (r.subproblem_status.find("attempt ") != std::string::npos) solver += " retried";
      std::fprintf(stderr, "[%3d] %-10s objective %12.5f  served %3d  mu %6.3g  viol %8.1e  %-28s %s %4d  %7.2f s\n",
                   r.iteration, r.phase.c_str(), r.objective, r.served_rounded, r.mu, r.max_violation,
                   r.subproblem_status.c_str(), solver.c_str(), r.subproblem_iterations, r.elapsed_s);
    };
  }
  // Ctrl-C stops the solve within a Newton step; it then ends as at its time limit, and its
  // certified plan is written (exit 130). A second Ctrl-C ends the process at once.
  std::atomic<bool> stop{false};
  SolveResult result;
  bool interrupted = false;
  {
    const StopOnInterrupt ctrl_c(stop);
    result = solve(scenario, settings, progress, has_start ? &start : nullptr, &stop);
    interrupted = StopOnInterrupt::interrupted();
  }
  if (!o.log_path.empty()) {
    std::ofstream log(o.log_path);
    if (!log) throw IoError(o.log_path, "cannot open file for writing (--log)");
    log << history_to_csv(result.history);
    log.close();
    if (!log) throw IoError(o.log_path, "error while writing (--log; disk full?)");
  }
  print_summary(scenario, settings, result);
  if (!has_certified_plan(result.status)) {
    std::fprintf(stderr, "error: solver failed (%s): %s\n", to_string(result.status), result.message.c_str());
    return interrupted ? kExitInterrupted : kExitSolverFailed;
  }
  // A plan that serves nobody after a failed subproblem is the solver failing, not an answer.
  if (result.status == SolveStatus::SubproblemFailed && result.evaluation.served == 0) {
    std::fprintf(stderr, "error: solver failed (%s) and its last certified point serves no device; no plan written: %s\n",
                 to_string(result.status), result.message.c_str());
    return interrupted ? kExitInterrupted : kExitSolverFailed;
  }
  if (!result.evaluation.valid) {  // the library certifies; this is the last line of defence
    std::fprintf(stderr, "error: the plan did not pass the evaluator; not written\n");
    return kExitSolverFailed;
  }
  result.plan.scenario = scenario.name;
  result.plan.provenance_json = solve_provenance_json_text("uavrelay solve", settings, result);
  write_plan(result.plan, out);
  std::printf("%-22s %s\n", "plan", out.c_str());
  if (interrupted) {
    std::fprintf(stderr, "interrupted (Ctrl-C): the plan written is the best certified one found so far\n");
    return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace

void register_solve(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<SolveArgs>();
  auto* sub = app.add_subcommand("solve", "plan a mission: trajectory, bandwidth and power of every link");
  sub->add_option("scenario", opts->scenario_path, "scenario JSON file (required unless --list-settings)");
  sub->add_option("--duplex", opts->duplex, "fd or hd (default fd)");
  sub->add_option("--objective", opts->objective, "max-served (default) or max-throughput");
  sub->add_option("--method", opts->method, "sca (default), fixed-trajectory (BFD1/BHD1), fixed-resources (BFD2/BHD2); fleets: sca (joint, default), partitioned");
  sub->add_option("--min-served", opts->min_served, "max-throughput: serve at least this many (default: the max-served count)");
  sub->add_flag("--allow-fewer", opts->allow_fewer, "max-throughput: plan for the best count found when --min-served cannot be met");
  sub->add_option("--start", opts->start_path, "max-throughput: start from this certified plan instead of solving max-served");
  sub->add_option("-o,--output", opts->output_path, "plan file (default <scenario stem>.plan.json)");
  sub->add_option("--log", opts->log_path, "write the per-iteration history as CSV");
  sub->add_option("--time-limit", opts->time_limit_s, "wall-clock limit in seconds (0 = none)");
  sub->add_option("--set", opts->sets, "setting=value (repeatable; see --list-settings)");
  sub->add_flag("--list-settings", opts->list_settings, "list every setting: name, type, default, range, meaning");
  sub->add_flag("-q,--quiet", opts->quiet, "no progress lines");
  sub->callback([opts, &exit_code] { exit_code = run_guarded([&] { return run_solve(*opts); }); });
}

}  // namespace uavrelay::cli
