// `uavrelay generate`: a random scenario from a preset, a seed and key=value overrides, written
// to a file (-o) or to stdout. `--list` shows the presets and the keys.
#include <cerrno>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cmd_fleet.hpp"
#include "commands.hpp"
#include "uavrelay/fleet.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay::cli {

namespace {

struct GenerateOptions {
  std::string preset = "paper-default";
  std::string seed = "1";              // parsed by us: CLI11 would wrap "-1" to 2^64 - 1
  std::vector<std::string> settings;  // "key=value"
  std::string output;                 // empty: stdout
  bool list = false;
};

// A seed is a decimal whole number in [0, 2^64 - 1].
std::uint64_t parse_seed(const std::string& text) {
  const bool digits_only = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  errno = 0;
  char* end = nullptr;
  const unsigned long long value = digits_only ? std::strtoull(text.c_str(), &end, 10) : 0;
  if (!digits_only || errno == ERANGE || *end != '\0')
    throw InputError({{"--seed", "expected a whole number in [0, 18446744073709551615], got \"" + text + "\""}});
  return value;
}

void print_list(std::ostream& out) {
  out << "presets:\n";
  for (const auto& name : generator_presets()) out << "  " << name << "\n";
  out << "keys for --set key=value:\n";
  std::size_t width = 0;
  for (const auto& [key, meaning] : generator_keys()) width = std::max(width, key.size());
  for (const auto& [key, meaning] : generator_keys())
    out << "  " << key << std::string(width - key.size() + 2, ' ') << meaning << "\n";
  out << "  M" << std::string(width > 1 ? width - 1 + 2 : 2, ' ') << "number of UAVs: writes a fleet scenario (\"uavs\"; preset fleet: 3)\n";
  out << "  uav_spacing_m  distance between consecutive UAV starts and ends of a fleet (m, default 20)\n";
  out << "  uav_altitude_step_m  altitude of fleet UAV m above the first: m times this (m, default 10)\n";
}

int run_generate(const GenerateOptions& options) {
  if (options.list) {
    print_list(std::cout);
    return kExitOk;
  }
  GeneratorRequest request;
  request.preset = options.preset;
  request.seed = parse_seed(options.seed);
  std::vector<InputProblem> problems;
  for (const auto& setting : options.settings) {
    const auto equals = setting.find('=');
    if (equals == std::string::npos || equals == 0) {
      problems.push_back({"--set", "expected key=value, got \"" + setting + "\""});
      continue;
    }
    request.overrides.emplace_back(setting.substr(0, equals), setting.substr(equals + 1));
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  if (is_fleet_request(request)) return run_fleet_generate(request, options.output);

  const Scenario scenario = generate_scenario(request);
  if (options.output.empty() || options.output == "-")
    std::cout << scenario_to_json_text(scenario);
  else
    write_scenario(scenario, options.output);
  return kExitOk;
}

}  // namespace

void register_generate(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<GenerateOptions>();
  auto* sub = app.add_subcommand("generate", "write a random scenario from a preset and a seed");
  sub->add_option("--preset", options->preset, "preset (see --list)")->capture_default_str();
  sub->add_option("--seed", options->seed, "seed of the random drop (mt19937_64)")->capture_default_str();
  sub->add_option("--set", options->settings, "override key=value (repeatable; see --list)");
  sub->add_option("-o,--output", options->output, "scenario file to write (default: stdout)");
  sub->add_flag("--list", options->list, "list the presets and the --set keys");
  sub->callback([options, &exit_code] { exit_code = run_guarded([options] { return run_generate(*options); },
                                                  {{"preset", "--preset"}, {"set.", "--set "}}); });
}

}  // namespace uavrelay::cli
