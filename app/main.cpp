// uavrelay command line: parse, dispatch to a subcommand, return its exit code.
#include <iostream>

#include "commands.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay::cli {

int run_guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    for (const auto& p : e.problems()) std::cerr << "error: " << p.to_string() << "\n";
    if (e.problems().empty()) std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitSolverFailed;
  }
}

}  // namespace uavrelay::cli

int main(int argc, char** argv) {
  using namespace uavrelay::cli;
  CLI::App app{"uavrelay: plans UAV relay missions for emergency IoT networks"};
  app.require_subcommand(1);
  int exit_code = kExitOk;
  register_generate(app, exit_code);
  register_evaluate(app, exit_code);
  register_solve(app, exit_code);
  register_simulate(app, exit_code);
  register_sweep(app, exit_code);
  register_bound(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }
  return exit_code;
}
