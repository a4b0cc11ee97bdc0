// The thin CLI: each subcommand lives in its own cmd_*.cpp and registers itself here.
// A subcommand parses flags, fills settings, calls the library and maps the outcome to an
// exit code: 0 ok, 1 "the answer is no" (e.g. an invalid plan), 2 bad input, 3 solver failed.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace uavrelay::cli {

constexpr int kExitOk = 0;
constexpr int kExitInvalidPlan = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitSolverFailed = 3;

// Each register function adds one subcommand to `app`; when it runs, it stores its exit code
// in `exit_code`.
void register_generate(CLI::App& app, int& exit_code);
void register_evaluate(CLI::App& app, int& exit_code);
void register_solve(CLI::App& app, int& exit_code);
void register_simulate(CLI::App& app, int& exit_code);
void register_sweep(CLI::App& app, int& exit_code);  // sweep, merge, plot
void register_bound(CLI::App& app, int& exit_code);

// Runs `body`, turning uavrelay::InputError and file errors into messages on stderr and
// kExitBadInput. Every subcommand wraps its work in it.
int run_guarded(const std::function<int()>& body);

}  // namespace uavrelay::cli
