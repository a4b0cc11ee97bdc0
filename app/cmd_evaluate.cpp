// TEMPORARY placeholder: replaced by the real `uavrelay evaluate` subcommand.
#include "commands.hpp"

namespace uavrelay::cli {
void register_evaluate(CLI::App& app, int& exit_code) {
  auto* sub = app.add_subcommand("evaluate", "not yet implemented");
  sub->callback([&exit_code] { exit_code = kExitSolverFailed; });
}
}  // namespace uavrelay::cli
