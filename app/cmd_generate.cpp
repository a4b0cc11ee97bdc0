// TEMPORARY placeholder: replaced by the real `uavrelay generate` subcommand.
#include "commands.hpp"

namespace uavrelay::cli {
void register_generate(CLI::App& app, int& exit_code) {
  auto* sub = app.add_subcommand("generate", "not yet implemented");
  sub->callback([&exit_code] { exit_code = kExitSolverFailed; });
}
}  // namespace uavrelay::cli
