// uavrelay command line: parse, dispatch to a subcommand, return its exit code.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <new>

#include "commands.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay::cli {

namespace {

// An existing file through any spelling or link; else (a file not written yet) the same path
// once normalized.
bool same_file(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  std::error_code ec, ec_a, ec_b;
  if (std::filesystem::equivalent(a, b, ec) && !ec) return true;
  const auto canonical_a = std::filesystem::weakly_canonical(a, ec_a);
  const auto canonical_b = std::filesystem::weakly_canonical(b, ec_b);
  return !ec_a && !ec_b && canonical_a == canonical_b;
}

}  // namespace

void refuse_same_output(const std::string& flag, const std::string& output, const std::string& other_flag,
                        const std::string& other) {
  if (same_file(output, other))
    throw uavrelay::InputError({{flag, "\"" + output + "\" is also the " + other_flag + " file (" + other +
                                           "); one would overwrite the other"}});
}

bool refused_invalid_plan(bool valid, bool allow_invalid, const std::function<std::string()>& report,
                          const std::string& plan_path,
                          const std::string& not_done, const std::string& verb) {
  if (valid || allow_invalid) return false;
  std::cerr << report();
  std::cerr << "error: " << plan_path << ": the plan does not pass the evaluator (reasons above); " << not_done
            << " (--allow-invalid to " << verb << " it anyway)\n";
  return true;
}

void refuse_output_onto_input(const std::string& flag, const std::string& output,
                              const std::vector<std::string>& inputs) {
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (!output.empty() && !input.empty() && std::filesystem::equivalent(output, input, ec) && !ec)
      throw uavrelay::InputError({{flag, "\"" + output + "\" is an input file (" + input + "); it would be overwritten"}});
  }
}

namespace {

// The problem's path with a library key replaced by its flag ("shard" -> "--shard").
std::string flag_path(const std::string& path, const FlagNames& flags) {
  for (const auto& [key, flag] : flags) {
    if (path.compare(0, key.size(), key) != 0) continue;
    // A key ending in '.' is a plain prefix ("set." -> "--set "), else a whole field.
    if (key.back() == '.' || path.size() == key.size() || path[key.size()] == '.' || path[key.size()] == '[')
      return flag + path.substr(key.size());
  }
  return path;
}

}  // namespace

int run_guarded(const std::function<int()>& body, const FlagNames& flags) {
  try {
    return body();
  } catch (const InputError& e) {
    for (auto p : e.problems()) {
      p.path = flag_path(p.path, flags);
      std::cerr << "error: " << p.to_string() << "\n";
    }
    if (e.problems().empty()) std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory: the problem is too large for this machine (fewer slots or devices, "
                 "or more memory)\n";
    return kExitSolverFailed;
  } catch (const IoError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitIoError;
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
  register_view(app, exit_code);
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
  // A full disk or a closed pipe shows only here, when the buffers are flushed: a report
  // that did not reach its reader is a failure, not exit 0.
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "error: cannot write to standard output (disk full or pipe closed?)\n");
    return kExitIoError;
  }
  return exit_code;
}
