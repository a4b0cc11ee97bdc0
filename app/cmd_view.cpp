// `uavrelay view SCENARIO PLAN [-o PAGE.html] [--allow-invalid]`: writes the self-contained
// HTML page that plays the mission slot by slot (docs/VIEW.md), of one UAV or of a fleet. Exit 0 written, 1 the plan
// is invalid (without --allow-invalid), 2 bad input, 4 the page could not be written.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "uavrelay/evaluate.hpp"
#include "uavrelay/fleet.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"
#include "uavrelay/view.hpp"

namespace uavrelay::cli {

namespace {

struct ViewSettings {
  std::string scenario_path;
  std::string plan_path;
  std::string output_path;  // empty: the plan's path with .html for .json
  bool allow_invalid = false;
};

void require_readable(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw InputError({{path, "cannot open the file for reading"}});
}

std::string default_output(const std::string& plan_path) {
  std::filesystem::path path(plan_path);
  if (path.extension() == ".json") path.replace_extension();
  return path.string() + ".html";
}

// A fleet scenario or plan (one with "uavs"): the fleet evaluator's verdict, every UAV drawn.
int run_fleet_view(const ViewSettings& settings, const std::string& out) {
  const FleetScenario fleet = read_fleet_scenario(settings.scenario_path);
  const FleetPlan plan = read_fleet_plan(settings.plan_path);
  const FleetEvaluation evaluation = evaluate(fleet, plan);
  if (refused_invalid_plan(evaluation.valid, settings.allow_invalid, [&] { return fleet_evaluation_report(fleet, evaluation); },
                           settings.plan_path, "no page written", "view"))
    return kExitInvalidPlan;
  write_text_output(mission_view_html(fleet, plan, evaluation), out);
  std::cout << "page " << out << " (" << fleet.common.slots << " slots, " << fleet.num_uavs() << " UAVs, served "
            << evaluation.served << " of " << fleet.num_devices() << (evaluation.valid ? "" : ", INVALID plan")
            << ")\n";
  return kExitOk;
}

int run_view(const ViewSettings& settings) {
  require_readable(settings.scenario_path);
  require_readable(settings.plan_path);
  const std::string out = settings.output_path.empty() ? default_output(settings.plan_path) : settings.output_path;
  refuse_output_onto_input("-o", out, {settings.scenario_path, settings.plan_path});
  if (is_fleet_scenario_file(settings.scenario_path) || is_fleet_plan_file(settings.plan_path))
    return run_fleet_view(settings, out);
  const Scenario scenario = read_scenario(settings.scenario_path);
  const Plan plan = read_plan(settings.plan_path);
  check_plan_shape(scenario, plan);
  const Evaluation evaluation = evaluate(scenario, plan);
  if (refused_invalid_plan(evaluation.valid, settings.allow_invalid, [&] { return evaluation_report(scenario, evaluation); },
                           settings.plan_path, "no page written", "view"))
    return kExitInvalidPlan;
  write_text_output(mission_view_html(scenario, plan, evaluation), out);
  std::cout << "page " << out << " (" << scenario.slots << " slots, served " << evaluation.served << " of "
            << scenario.num_devices() << (evaluation.valid ? "" : ", INVALID plan") << ")\n";
  return kExitOk;
}

}  // namespace

void register_view(CLI::App& app, int& exit_code) {
  auto settings = std::make_shared<ViewSettings>();
  auto* sub = app.add_subcommand(
      "view", "write one self-contained HTML page that plays the mission slot by slot (map, states, cache, timeline)");
  sub->add_option("scenario", settings->scenario_path, "Scenario file (uavrelay-scenario/1; a fleet with \"uavs\" too)")->required();
  sub->add_option("plan", settings->plan_path, "Plan file (uavrelay-plan/1; a fleet plan with \"uavs\" too)")->required();
  sub->add_option("-o,--output", settings->output_path, "The page to write (default: the plan's name with .html)");
  sub->add_flag("--allow-invalid", settings->allow_invalid,
                "Write the page of a plan that does not pass the evaluator (by default it is refused with exit 1)");
  sub->footer("Exit status: 0 page written, 1 the plan does not pass the evaluator (see --allow-invalid), "
              "2 unreadable or invalid input, 4 the page could not be written. See docs/VIEW.md.");
  sub->callback([settings, &exit_code] { exit_code = run_guarded([settings] { return run_view(*settings); }); });
}

}  // namespace uavrelay::cli
