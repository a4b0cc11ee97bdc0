// `uavrelay simulate SCENARIO PLAN [--trials T] [--seed S] [--rician-k-db G | --rician-k G]
//  [--loop-fading none|rayleigh] [--threads N] [--json]`: Monte Carlo fading simulation of a
// plan (docs/SIMULATE.md). Exit 0 done, 1 the plan is invalid (without --allow-invalid), 2 bad input.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>

#include "cmd_fleet.hpp"
#include "commands.hpp"
#include "uavrelay/fleet.hpp"
#include "uavrelay/evaluate.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"
#include "uavrelay/simulate.hpp"

namespace uavrelay::cli {

namespace {

struct SimulateSettings {
  std::string scenario_path;
  std::string plan_path;
  int trials = 10000;
  std::uint64_t seed = 1;
  std::string rician_k_db_text;  // empty = not given
  double rician_k_linear = -1;   // < 0 = not given
  bool rician_k_linear_given = false;
  std::string loop_fading = "none";
  int threads = 0;
  bool json = false;
  bool allow_invalid = false;
};

std::string number_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

// "" when `text` is a whole number from 0 to 2^64 - 1, else what is wrong. (CLI11 alone would
// wrap "-1" around to 2^64 - 1 and clamp larger numbers to it.)
std::string seed_problem(std::string& text) {
  const std::string largest = "18446744073709551615";
  const std::size_t first_nonzero = std::min(text.find_first_not_of('0'), text.size());
  const std::string digits = text.substr(first_nonzero);
  const bool whole = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  const bool fits = digits.size() < largest.size() || (digits.size() == largest.size() && digits <= largest);
  if (whole && fits) return "";
  return "must be a whole number from 0 to 2^64-1, got \"" + text + "\"";
}

void require_readable(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw InputError({{path, "cannot open the file for reading"}});
}

// "--rician-k-db": a finite number in dB, or "-inf" / "rayleigh" for G = 0 (linear).
double rician_k_from_db_text(const std::string& text) {
  if (text == "rayleigh" || text == "-inf") return 0.0;
  errno = 0;
  char* end = nullptr;
  const double db = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(db))
    throw InputError({{"--rician-k-db",
                       "must be a finite number in dB, or \"-inf\" / \"rayleigh\" for G = 0, got \"" + text + "\""}});
  return db_to_linear(db);
}

SimulationOptions options_from(const SimulateSettings& settings) {
  SimulationOptions options;
  std::vector<InputProblem> problems;
  if (settings.trials < 1)
    problems.push_back({"--trials", "must be at least 1, got " + std::to_string(settings.trials)});
  if (settings.threads < 0)
    problems.push_back({"--threads", "must be >= 0 (0 = all hardware threads), got " + std::to_string(settings.threads)});
  if (settings.rician_k_linear_given && !(std::isfinite(settings.rician_k_linear) && settings.rician_k_linear >= 0))
    problems.push_back({"--rician-k", "must be a finite number >= 0 (linear), got " + number_text(settings.rician_k_linear)});
  if (!problems.empty()) throw InputError(std::move(problems));
  options.trials = settings.trials;
  options.seed = settings.seed;
  options.threads = settings.threads;
  options.loop_fading = loop_fading_from_string(settings.loop_fading);
  if (!settings.rician_k_db_text.empty()) options.rician_k = rician_k_from_db_text(settings.rician_k_db_text);
  if (settings.rician_k_linear_given) options.rician_k = settings.rician_k_linear;
  return options;
}

int run_simulate(const SimulateSettings& settings) {
  const SimulationOptions options = options_from(settings);
  require_readable(settings.scenario_path);
  require_readable(settings.plan_path);
  if (is_fleet_scenario_file(settings.scenario_path) || is_fleet_plan_file(settings.plan_path))
    return run_fleet_simulate(settings.scenario_path, settings.plan_path, options, settings.allow_invalid, settings.json);
  const Scenario scenario = read_scenario(settings.scenario_path);
  const Plan plan = read_plan(settings.plan_path);
  check_plan_shape(scenario, plan);
  // The simulation assumes a plan the model allows: an invalid one (powers or bandwidths out
  // of range, a false claim) gives numbers that mean nothing, so it is refused unless asked.
  const Evaluation evaluation = evaluate(scenario, plan);
  if (refused_invalid_plan(evaluation.valid, settings.allow_invalid, [&] { return evaluation_report(scenario, evaluation); },
                           settings.plan_path, "not simulated", "simulate"))
    return kExitInvalidPlan;
  const SimulationResult result = simulate(scenario, plan, options);
  std::cout << (settings.json ? simulation_to_json_text(result) : simulation_report(result));
  return kExitOk;
}

}  // namespace

void register_simulate(CLI::App& app, int& exit_code) {
  auto settings = std::make_shared<SimulateSettings>();
  auto* sub = app.add_subcommand(
      "simulate", "Monte Carlo fading simulation of a plan: per-device bits and delivery probability under Rician fading");
  sub->add_option("scenario", settings->scenario_path, "Scenario file (uavrelay-scenario/1)")->required();
  sub->add_option("plan", settings->plan_path, "Plan file (uavrelay-plan/1)")->required();
  sub->add_option("--trials", settings->trials, "Number of fading trials (>= 1)")->capture_default_str();
  sub->add_option("--seed", settings->seed, "Seed (0 .. 2^64-1); trial t draws from a stream derived from (seed, t)")
      ->check(CLI::Validator(seed_problem, "0..2^64-1"))
      ->capture_default_str();
  auto* k_db = sub->add_option("--rician-k-db", settings->rician_k_db_text,
                               "Rician factor G in dB (default: the scenario's rician_k_db); "
                               "\"rayleigh\" or --rician-k-db=-inf for G = 0");
  auto* k_linear = sub->add_option("--rician-k", settings->rician_k_linear,
                                   "Rician factor G, linear (>= 0; 0 = Rayleigh), instead of --rician-k-db");
  k_db->excludes(k_linear);
  sub->add_option("--loop-fading", settings->loop_fading,
                  "FD loop gain |g_U|^2: none (deterministic 1, docs/MODEL.md) or rayleigh (Exp(1) per slot)")
      ->check(CLI::IsMember({"none", "rayleigh"}))
      ->capture_default_str();
  sub->add_option("--threads", settings->threads, "Worker threads (0 = all hardware threads); never changes a number")
      ->capture_default_str();
  sub->add_flag("--json", settings->json, "Print the result as one JSON object instead of the table");
  sub->add_flag("--allow-invalid", settings->allow_invalid,
                "Simulate a plan that does not pass the evaluator (by default it is refused with exit 1)");
  sub->footer("Exit status: 0 done, 1 the plan does not pass the evaluator (see --allow-invalid), "
              "2 unreadable or invalid input. See docs/SIMULATE.md.");
  sub->callback([settings, k_linear, &exit_code] {
    settings->rician_k_linear_given = k_linear->count() > 0;
    exit_code = run_guarded([settings] { return run_simulate(*settings); });
  });
}

}  // namespace uavrelay::cli
