// `uavrelay evaluate SCENARIO PLAN [--json] [--per-slot]`: checks a plan against docs/MODEL.md from
// the two files alone and prints the report (or its JSON), or with --per-slot the bits of every
// device in every slot (CSV, or JSON with --json). Exit 0 valid, 1 invalid plan, 2 bad input.
#include <fstream>
#include <iostream>
#include <memory>

#include "cmd_fleet.hpp"
#include "commands.hpp"
#include "uavrelay/fleet.hpp"
#include "uavrelay/evaluate.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"
#include "uavrelay/view.hpp"

namespace uavrelay::cli {

namespace {

struct EvaluateSettings {
  std::string scenario_path;
  std::string plan_path;
  bool json = false;
  bool per_slot = false;
};

// A missing or unreadable file is bad input (exit 2), named by its path.
void require_readable(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw InputError({{path, "cannot open the file for reading"}});
}

int run_evaluate(const EvaluateSettings& settings) {
  require_readable(settings.scenario_path);
  require_readable(settings.plan_path);
  if (is_fleet_scenario_file(settings.scenario_path) || is_fleet_plan_file(settings.plan_path)) {
    if (!settings.per_slot) return run_fleet_evaluate(settings.scenario_path, settings.plan_path, settings.json);
    // The per-slot table of a fleet: every device with its own UAV's rates and cache.
    const FleetScenario fleet = read_fleet_scenario(settings.scenario_path);
    const FleetPlan plan = read_fleet_plan(settings.plan_path);
    const FleetEvaluation evaluation = evaluate(fleet, plan);
    const MissionTimeline timeline = mission_timeline(fleet, plan, evaluation);
    std::cout << (settings.json ? timeline_to_json_text(timeline) : timeline_to_csv(timeline));
    return evaluation.valid ? kExitOk : kExitInvalidPlan;
  }
  const Scenario scenario = read_scenario(settings.scenario_path);
  const Plan plan = read_plan(settings.plan_path);
  check_plan_shape(scenario, plan);
  const Evaluation evaluation = evaluate(scenario, plan);
  if (settings.per_slot) {
    const MissionTimeline timeline = mission_timeline(scenario, plan, evaluation);
    std::cout << (settings.json ? timeline_to_json_text(timeline) : timeline_to_csv(timeline));
  } else {
    std::cout << (settings.json ? evaluation_to_json_text(evaluation) : evaluation_report(scenario, evaluation));
  }
  return evaluation.valid ? kExitOk : kExitInvalidPlan;
}

}  // namespace

void register_evaluate(CLI::App& app, int& exit_code) {
  auto settings = std::make_shared<EvaluateSettings>();
  auto* sub = app.add_subcommand(
      "evaluate", "check a plan against docs/MODEL.md: served devices, bits, cache, every violation");
  sub->add_option("scenario", settings->scenario_path, "Scenario file (uavrelay-scenario/1)")->required();
  sub->add_option("plan", settings->plan_path, "Plan file (uavrelay-plan/1)")->required();
  sub->add_flag("--json", settings->json, "Print the evaluation as one JSON object instead of the text report");
  sub->add_flag("--per-slot", settings->per_slot,
                "Print, instead of the report, every device's rates, bits, bits held and state in every slot and "
                "the cache (CSV: one row per slot and device; JSON with --json)");
  sub->footer("Exit status: 0 valid plan, 1 invalid plan (a violation or a false claim), 2 unreadable or invalid input.");
  sub->callback([settings, &exit_code] { exit_code = run_guarded([settings] { return run_evaluate(*settings); }); });
}

}  // namespace uavrelay::cli
