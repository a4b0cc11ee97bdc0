// TEMPORARY placeholder: replaced by the real `uavrelay simulate` subcommand.
#include "commands.hpp"

namespace uavrelay::cli {
void register_simulate(CLI::App& app, int& exit_code) {
  auto* sub = app.add_subcommand("simulate", "not yet implemented");
  sub->callback([&exit_code] { exit_code = kExitSolverFailed; });
}
}  // namespace uavrelay::cli
