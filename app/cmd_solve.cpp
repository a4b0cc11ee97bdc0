// TEMPORARY placeholder: replaced by the real `uavrelay solve` subcommand.
#include "commands.hpp"

namespace uavrelay::cli {
void register_solve(CLI::App& app, int& exit_code) {
  auto* sub = app.add_subcommand("solve", "not yet implemented");
  sub->callback([&exit_code] { exit_code = kExitSolverFailed; });
}
}  // namespace uavrelay::cli
