// The thin CLI: each subcommand lives in its own cmd_*.cpp and registers itself here.
// A subcommand parses flags, fills settings, calls the library and maps the outcome to an
// exit code: 0 ok, 1 "the answer is no" (e.g. an invalid plan), 2 bad input, 3 solver failed,
// 4 an output could not be written.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "uavrelay/solve.hpp"

namespace uavrelay::cli {

constexpr int kExitOk = 0;
constexpr int kExitInvalidPlan = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitSolverFailed = 3;
constexpr int kExitIoError = 4;  // an output could not be written (disk full, permissions)

// The arguments of `uavrelay solve`, shared by its single-UAV side (cmd_solve.cpp) and its
// fleet side (cmd_fleet.cpp).
struct SolveArgs {
  std::string scenario_path;
  std::string duplex = "fd";
  std::string objective = "max-served";
  std::string method = "sca";
  int min_served = -1;
  bool allow_fewer = false;
  std::string start_path;
  std::string output_path;
  std::string log_path;
  double time_limit_s = 0;
  std::vector<std::string> sets;  // --set NAME=VALUE, in order
  bool quiet = false;
  bool list_settings = false;
};
// The settings request of those arguments (throws InputError naming --set on a pair without
// '='); `method` is the single-UAV method each UAV is planned with.
SettingsRequest solve_settings_request(const SolveArgs& args, Method method);

// Each register function adds one subcommand to `app`; when it runs, it stores its exit code
// in `exit_code`.
void register_generate(CLI::App& app, int& exit_code);
void register_evaluate(CLI::App& app, int& exit_code);
void register_solve(CLI::App& app, int& exit_code);
void register_simulate(CLI::App& app, int& exit_code);
void register_sweep(CLI::App& app, int& exit_code);  // sweep, merge, plot
void register_bound(CLI::App& app, int& exit_code);
void register_view(CLI::App& app, int& exit_code);

// An invalid plan (without --allow-invalid) is refused: the evaluator's `report()` (made only then) and one error
// line saying what was `not_done` go to stderr, and the caller exits kExitInvalidPlan.
// Returns true when refused.
bool refused_invalid_plan(bool valid, bool allow_invalid, const std::function<std::string()>& report,
                          const std::string& plan_path,
                          const std::string& not_done, const std::string& verb);
// Refuses (InputError naming `flag`, exit 2) when the output path `output` is the same file
// as one of `inputs` (also through another spelling or a link): writing would destroy it.
void refuse_output_onto_input(const std::string& flag, const std::string& output,
                              const std::vector<std::string>& inputs);
// Refuses (InputError naming `flag`, exit 2) two outputs that are the same file or path,
// existing or not (`solve -o X --log X`: the log would replace the plan).
void refuse_same_output(const std::string& flag, const std::string& output, const std::string& other_flag,
                        const std::string& other);

// Runs `body`, turning uavrelay::InputError into messages on stderr and kExitBadInput,
// uavrelay::IoError into kExitIoError, anything else into kExitSolverFailed. Every subcommand wraps its work in it.
// `flags` maps the library's field keys to this command's flags ({"jobs", "--jobs"}): the
// library never names a flag, so a problem at "jobs" (or inside it) is printed as "--jobs";
// a key ending in '.' maps a prefix ({"set.", "--set "}: "set.K" is printed as "--set K").
using FlagNames = std::vector<std::pair<std::string, std::string>>;
int run_guarded(const std::function<int()>& body, const FlagNames& flags = {});

}  // namespace uavrelay::cli
