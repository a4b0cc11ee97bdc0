// `uavrelay sweep`, `uavrelay merge`, `uavrelay plot`: the paper's figures as sweeps
// (docs/EXPERIMENTS.md). The work is in the library (src/experiments/); plotting is
// scripts/plot_sweep.py (matplotlib), which `plot` runs.
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "uavrelay/experiment.hpp"

namespace uavrelay::cli {

namespace {

namespace fs = std::filesystem;

constexpr int kExitInterrupted = 130;
constexpr long long kUnset = -9223372036854775807LL;  // an option not given

struct SweepCliOptions {
  std::string experiment;
  std::string dir;
  long long seeds = kUnset;
  int jobs = 1;
  long long limit = kUnset;
  std::string shard;
  std::string run_id;
  bool run_given = false;  // --run "" names no run: refused like any unknown id, not "all runs"
  std::vector<std::string> methods;
  bool retry_failed = false;
  bool dry_run = false;
  double progress_s = 0;
};

int run_sweep_command(const SweepCliOptions& c) {
  SweepOptions o;
  o.experiment_path = c.experiment;
  o.dir = c.dir;
  if (c.seeds != kUnset) {
    if (c.seeds < 1 || c.seeds > 1000000) throw InputError({{"--seeds", "must be in 1..1000000, got " + std::to_string(c.seeds)}});
    o.seeds = static_cast<int>(c.seeds);
  }
  o.jobs = c.jobs;
  if (c.limit != kUnset) {
    if (c.limit < 0) throw InputError({{"--limit", "must be >= 0, got " + std::to_string(c.limit)}});
    o.limit = static_cast<std::size_t>(c.limit);
  }
  if (!(c.progress_s >= 0)) throw InputError({{"--progress-every", std::string("must be >= 0 seconds")}});
  o.shard = c.shard;
  if (c.run_given && c.run_id.empty())
    throw InputError({{"--run", std::string("no run \"\" (an empty id): give a run_id of results.csv, or leave out --run")}});
  o.run_id = c.run_id;
  o.methods = c.methods;
  o.retry_failed = c.retry_failed;
  o.dry_run = c.dry_run;
  o.progress_interval_s = c.progress_s;
  const SweepSummary s = run_sweep(o, std::cerr);
  if (s.interrupted) return kExitInterrupted;
  if (s.io_errors > 0) {
    std::cerr << "error: " << s.io_errors << " run(s) could not write their files (disk full?); they are redone next time\n";
    return kExitIoError;
  }
  return kExitOk;
}

// The directory holding scripts/: $UAVRELAY_SOURCE_DIR, next to the executable (build dirs
// live in the source tree), or the source tree this file was compiled from.
std::string find_script(const std::string& name) {
  std::vector<fs::path> roots;
  if (const char* env = std::getenv("UAVRELAY_SOURCE_DIR")) roots.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    roots.push_back(exe.parent_path().parent_path());
    roots.push_back(exe.parent_path());
  }
  roots.push_back(fs::path(__FILE__).parent_path().parent_path());
  for (const auto& root : roots) {
    const fs::path candidate = root / "scripts" / name;
    if (fs::exists(candidate, ec)) return candidate.string();
  }
  throw InputError({{"--script", "cannot find scripts/" + name + " (set UAVRELAY_SOURCE_DIR or give --script)"}});
}

int run_program(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    ::execvp(args[0], args.data());
    std::fprintf(stderr, "error: cannot run %s: %s\n", args[0], std::strerror(errno));
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

struct PlotCliOptions {
  std::vector<std::string> dirs;
  std::string out;
  std::string report;
  std::string python;
  std::string script;
};

int run_plot_command(const PlotCliOptions& c) {
  for (const auto& dir : c.dirs)
    if (!fs::exists(fs::path(dir) / "results.csv"))
      throw InputError({{dir, "no results.csv: not a sweep directory (uavrelay sweep EXPERIMENT -o DIR)"}});
  std::string python = c.python;
  if (python.empty()) python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string script = c.script.empty() ? find_script("plot_sweep.py") : c.script;
  std::vector<std::string> argv = {python, script};
  argv.insert(argv.end(), c.dirs.begin(), c.dirs.end());
  if (!c.out.empty()) argv.insert(argv.end(), {"--out", c.out});
  if (!c.report.empty()) argv.insert(argv.end(), {"--report", c.report});
  const int rc = run_program(argv);
  if (rc != 0) {
    std::cerr << "error: " << script << " exited with " << rc << "\n";
    return rc == 2 ? kExitBadInput : kExitSolverFailed;
  }
  return kExitOk;
}

}  // namespace

void register_sweep(CLI::App& app, int& exit_code) {
  // ---- sweep ----
  auto opts = std::make_shared<SweepCliOptions>();
  auto* sub = app.add_subcommand("sweep", "run an experiment (a figure): every x value, curve, method, duplex and seed");
  sub->add_option("experiment", opts->experiment, "experiment file (experiments/fig*.json)")->required();
  sub->add_option("-o,--output", opts->dir, "sweep directory: results.csv, runs/<run id>/ (resumable)")->required();
  sub->add_option("--seeds", opts->seeds, "seeds 1..N instead of the file's seeds");
  sub->add_option("--jobs,-j", opts->jobs, "worker processes (default 1)");
  sub->add_option("--limit", opts->limit, "run only the first N runs (of this shard): a smoke test");
  sub->add_option("--shard", opts->shard, "I/N: run only shard I of N (a job array task; join with uavrelay merge)");
  auto* run = sub->add_option("--run", opts->run_id, "RUN_ID: only this run (a results.csv run_id): recheck one row");
  sub->add_option("--method", opts->methods, "NAME: only the runs of this method of the experiment (repeatable)")
      ->allow_extra_args(false);
  sub->add_flag("--retry-failed", opts->retry_failed, "redo runs whose worker crashed, was killed for time, or hit an error");
  sub->add_flag("--dry-run", opts->dry_run, "check the experiment and count the runs; run nothing");
  sub->add_option("--progress-every", opts->progress_s, "seconds between progress lines (default: one per finished run)");
  sub->callback([opts, run, &exit_code] {
    opts->run_given = run->count() > 0;
    exit_code = run_guarded([&] { return run_sweep_command(*opts); },
                            {{"shard", "--shard"}, {"run", "--run"}, {"seeds", "--seeds"}, {"jobs", "--jobs"}, {"dir", "-o"}, {"methods", "--method"}});
  });

  // ---- merge ----
  auto merge = std::make_shared<MergeOptions>();
  auto no_runs = std::make_shared<bool>(false);
  auto* m = app.add_subcommand("merge", "join sweep directories of one experiment (e.g. the shards of a job array)");
  m->add_option("dirs", merge->inputs, "sweep directories")->required();
  m->add_option("-o,--output", merge->output, "merged sweep directory")->required();
  m->add_flag("--no-runs", *no_runs, "write only results.csv and experiment.json (do not link the run directories)");
  m->callback([merge, no_runs, &exit_code] {
    exit_code = run_guarded([&] {
      MergeOptions o = *merge;
      o.copy_runs = !*no_runs;
      merge_sweeps(o, std::cerr);
      return kExitOk;
    }, {{"output", "-o"}, {"inputs", "dirs"}});
  });

  // ---- plot ----
  auto plot = std::make_shared<PlotCliOptions>();
  auto* p = app.add_subcommand("plot", "draw sweeps' figures as PNG (DIR/figures/), via scripts/plot_sweep.py");
  p->add_option("dirs", plot->dirs, "sweep directories")->required();
  p->add_option("--out", plot->out, "also copy the PNGs here (e.g. docs/figures)");
  p->add_option("--report", plot->report, "also write the Markdown tables of the means (95% CI) of all DIRs here");
  p->add_option("--python", plot->python, "Python with matplotlib (default /usr/bin/python3)");
  p->add_option("--script", plot->script, "the plot script (default scripts/plot_sweep.py of the source tree)");
  p->callback([plot, &exit_code] { exit_code = run_guarded([&] { return run_plot_command(*plot); }); });
}

}  // namespace uavrelay::cli
