// `uavrelay bound SCENARIO [--duplex fd|hd] [--json]`: an upper bound on the devices any plan
// can serve and on the data any plan can deliver (docs/BOUND.md). Exit 0, 2 for bad input.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cmd_fleet.hpp"
#include "commands.hpp"
#include "uavrelay/fleet.hpp"
#include "uavrelay/bound.hpp"

namespace uavrelay::cli {

namespace {

struct BoundOptions {
  std::string scenario_path;
  std::string duplex = "fd";
  double time_limit_s = 30;
  bool json = false;
  bool no_pair_cuts = false;
};

int run_bound(const BoundOptions& o) {
  if (!std::ifstream(o.scenario_path)) throw InputError({{o.scenario_path, "cannot open the file for reading"}});
  if (!(o.time_limit_s > 0) || !std::isfinite(o.time_limit_s))
    throw InputError({{"--time-limit", "must be > 0 seconds, got " + std::to_string(o.time_limit_s)}});
  if (is_fleet_scenario_file(o.scenario_path)) return run_fleet_bound(o.scenario_path, o.duplex, o.time_limit_s, o.json);
  const Scenario scenario = read_scenario(o.scenario_path);
  const Duplex duplex = duplex_from_string(o.duplex);
  BoundSettings settings;
  settings.time_limit_s = o.time_limit_s;
  settings.pair_cuts = !o.no_pair_cuts;
  const BoundResult r = bound(scenario, duplex, settings);
  if (o.json) {
    nlohmann::ordered_json j;
    j["scenario"] = scenario.name;
    j["duplex"] = to_string(duplex);
    j["upper_bound"] = r.upper_bound;
    j["throughput_upper_bound_mbit"] = r.throughput_upper_bound_mbit;
    j["method"] = r.method;
    j["milp_optimal"] = r.milp_optimal;
    j["throughput_method"] = r.throughput_method;
    j["excluded_devices"] = r.excluded_devices;
    j["pair_cuts"] = r.pair_cuts;
    j["pair_cuts_complete"] = r.pair_cuts_complete;
    j["devices"] = scenario.num_devices();
    j["seconds"] = r.seconds;
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::printf("%-28s %s\n", "scenario", scenario.name.c_str());
  std::printf("%-28s %s\n", "duplex", to_string(duplex));
  std::printf("%-28s %d / %d\n", "upper_bound", r.upper_bound, scenario.num_devices());
  std::printf("%-28s %.3f\n", "throughput_upper_bound_mbit", r.throughput_upper_bound_mbit);
  std::printf("%-28s %s%s\n", "method", r.method.c_str(),
              r.milp_optimal ? " (relaxation solved to optimality)" : " (weaker fallback bound)");
  std::printf("%-28s %s\n", "throughput_method", r.throughput_method.c_str());
  std::printf("%-28s %d\n", "excluded_devices", r.excluded_devices);
  std::printf("%-28s %d%s\n", "pair_cuts", r.pair_cuts, r.pair_cuts_complete ? "" : " (not every pair examined)");
  std::printf("%-28s %.3f s\n", "seconds", r.seconds);
  return kExitOk;
}

}  // namespace

void register_bound(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<BoundOptions>();
  auto* sub = app.add_subcommand("bound", "an upper bound on the devices any plan can serve and the data it can deliver");
  sub->add_option("scenario", opts->scenario_path, "scenario JSON file")->required();
  sub->add_option("--duplex", opts->duplex, "fd or hd (default fd)");
  sub->add_option("--time-limit", opts->time_limit_s, "seconds for the MILP before its best proven bound is taken (default 30)");
  sub->add_flag("--no-pair-cuts", opts->no_pair_cuts, "leave out the proven pairwise cuts z_j + z_k <= 1 (docs/BOUND.md)");
  sub->add_flag("--json", opts->json, "print one JSON object (keys upper_bound, throughput_upper_bound_mbit, ...)");
  sub->footer("Exit status: 0 a bound was computed, 2 unreadable or invalid input.");
  sub->callback([opts, &exit_code] { exit_code = run_guarded([&] { return run_bound(*opts); }); });
}

}  // namespace uavrelay::cli
