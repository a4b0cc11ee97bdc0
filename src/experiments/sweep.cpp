// The sweep driver: one forked worker process per run (Ipopt 3.11's MUMPS is not thread-safe,
// and a crash in a run then takes down only that run), results appended as runs finish, and
// resumable from whatever a killed sweep left behind (docs/EXPERIMENTS.md).
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <tuple>

#include "model/json_io.hpp"
#include "uavrelay/evaluate.hpp"
#include "experiments/internals.hpp"
#include "uavrelay/experiment.hpp"

namespace uavrelay {

namespace fs = std::filesystem;

namespace {

using json_io::Json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

ResultRow base_row(const Experiment& e, const RunSpec& run) {
  ResultRow row;
  row.figure = e.figure;
  row.run_id = run.id;
  row.x_param = e.x_param;
  row.x = run.x;
  row.curve = run.curve;
  row.label = run_method_label(e, run);
  row.method = run.method_name;
  row.duplex = to_string(run.duplex);
  row.objective = to_string(e.objective);
  row.seed = run.seed;
  return row;
}

std::string run_provenance(const Experiment& e, const RunSpec& run, const Settings& s, const SolveResult& r) {
  Json p = Json::parse(solve_provenance_json_text("uavrelay sweep", s, r));
  p["figure"] = e.figure;
  p["run_id"] = run.id;
  Json sets = Json::object();
  for (const auto& [k, v] : e.solver_set) sets[k] = v;
  for (const auto& [k, v] : e.curves.at(run.curve_index).solver_set) sets[k] = v;
  if (!e.x_param.empty() && e.x_target == ParamTarget::Solver) sets[e.x_param] = run.x;
  p["settings"]["set"] = sets;
  if (!e.scenario_files.empty()) {  // the run seed's scenario file (its copy is in DIR/scenarios/)
    const ExperimentScenarioFile& file = e.scenario_files.at(run.seed - 1);
    p["scenario_file"] = {{"path", file.path}, {"hash", file.hash}};
  }
  return p.dump();
}

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long long s = std::llround(seconds);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  return buffer;
}

// A worker's exit code when it could not write its files (sysexits.h EX_IOERR).
constexpr int kWorkerIoError = 74;

// DIR/sweep.lock, held (flock) for as long as a sweep runs in DIR, with the holder's PID in
// it: a second sweep on the same folder is refused instead of computing every run twice.
// The kernel drops the lock when the holder dies, so a stale file never blocks.
class SweepLock {
 public:
  explicit SweepLock(const fs::path& dir) {
    const fs::path path = dir / "sweep.lock";
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw IoError(path.string(), std::string("cannot open the lock file: ") + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      char buffer[32] = {0};
      const ssize_t n = ::pread(fd_, buffer, sizeof buffer - 1, 0);
      std::string pid = n > 0 ? std::string(buffer, static_cast<std::size_t>(n)) : "?";
      while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
      ::close(fd_);
      throw InputError({{"dir", "another sweep (PID " + pid + ") is running in " + dir.string() + " (it holds " +
                                    path.string() + "); wait for it to finish or stop it"}});
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size()))
      throw IoError(path.string(), std::string("cannot write the lock file: ") + std::strerror(errno));
  }
  ~SweepLock() { ::close(fd_); }
  SweepLock(const SweepLock&) = delete;
  SweepLock& operator=(const SweepLock&) = delete;

 private:
  int fd_ = -1;
};

volatile sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int signal) { g_stop_signal = signal; }

struct Worker {
  RunSpec run;
  Clock::time_point started;
  bool timed_out = false;
};

// The row of a worker that did not write its result (it crashed, or was killed for time).
ResultRow failed_row(const Experiment& e, const RunSpec& run, const std::string& run_dir, const std::string& status,
                     const std::string& message, double wall_s) {
  ResultRow row = base_row(e, run);
  row.status = status;
  row.message = message;
  row.wall_s = wall_s;
  std::error_code ec;
  const fs::path scenario = fs::path(run_dir) / "scenario.json";
  if (fs::exists(scenario, ec)) {
    try {
      if (e.fleet) {
        const FleetScenario fleet = read_fleet_scenario(scenario.string());
        row.devices = fleet.num_devices();
        row.uavs = fleet.num_uavs();
      } else {
        row.devices = read_scenario(scenario.string()).num_devices();
      }
    } catch (const std::exception&) {
    }
  }
  if (row.devices == 0) {
    try {
      if (e.fleet) {
        const FleetScenario fleet = run_fleet_scenario(e, run);
        row.devices = fleet.num_devices();
        row.uavs = fleet.num_uavs();
      } else {
        row.devices = run_scenario(e, run).num_devices();
      }
    } catch (const std::exception&) {
    }
  }
  return row;
}

void remove_stale(const fs::path& run_dir) {
  std::error_code ec;
  fs::remove(run_dir / "result.json", ec);
  fs::remove(run_dir / "plan.json", ec);
  if (fs::is_directory(run_dir, ec))
    for (const auto& entry : fs::directory_iterator(run_dir, ec))
      if (entry.path().filename().string().find(".tmp.") != std::string::npos) fs::remove(entry.path(), ec);
}

}  // namespace

ResultRow execute_run(const Experiment& e, const RunSpec& run, const std::string& run_dir) {
  const auto t0 = Clock::now();
  const fs::path dir(run_dir);
  fs::create_directories(dir);
  remove_stale(dir);  // result.json last, plan.json only if certified: never a stale one
  ResultRow row = base_row(e, run);
  if (e.fleet) {
    execute_fleet_run(e, run, run_dir, row);
    row.wall_s = seconds_since(t0);
    write_file_atomic((dir / "result.json").string(), result_to_json_text(row), /*sync=*/true);
    return row;
  }

  const Scenario scenario = run_scenario(e, run);
  write_file_atomic((dir / "scenario.json").string(), scenario_to_json_text(scenario));
  row.devices = scenario.num_devices();

  const Settings settings = run_settings(e, run);
  SolveResult result;
  bool solved = false;
  try {
    result = solve(scenario, settings);
    solved = true;
  } catch (const std::exception& error) {
    row.status = "error";
    row.message = error.what();
  }
  if (solved) {
    row.status = to_string(result.status);
    row.message = result.message;
    row.min_served = result.min_served;
    row.sca_iterations = result.sca_iterations;
    row.subproblem_iterations = result.subproblem_iterations;
    row.solve_s = result.solve_s;
    if (result.upper_bound >= 0) row.upper_bound = result.upper_bound;
    if (result.throughput_upper_bound_mbit >= 0) row.throughput_upper_bound_mbit = result.throughput_upper_bound_mbit;
    if (has_certified_plan(result.status)) {
      // The evaluator decides, again, from the plan alone.
      result.plan.scenario = scenario.name;
      const Evaluation evaluation = evaluate(scenario, result.plan);
      if (evaluation.valid) {
        result.plan.provenance_json = run_provenance(e, run, settings, result);
        write_file_atomic((dir / "plan.json").string(), plan_to_json_text(result.plan));
        row.certified = true;
        row.served = evaluation.served;
        row.served_throughput_mbit = evaluation.served_throughput_bits / 1e6;
        row.total_throughput_mbit = evaluation.total_throughput_bits / 1e6;
        if (result.plan.delivery_target > 0) {
          row.guaranteed = result.plan.summary.guaranteed;
          row.expected_delivered_devices = result.plan.summary.expected_delivered_devices;
          row.expected_delivered_mbit = result.plan.summary.expected_delivered_mbit;
        }
      } else {
        row.message += "; the plan did not pass the evaluator (not written)";
      }
    }
  }
  row.wall_s = seconds_since(t0);
  write_file_atomic((dir / "result.json").string(), result_to_json_text(row), /*sync=*/true);
  return row;
}

namespace {

// read_experiment, its problems prefixed by the file ("exp.json: seeds: ..."), as the check's
// are: a field of the file is then never taken for the option of the same name (--seeds).
Experiment read_experiment_of_sweep(const std::string& path) {
  try {
    return read_experiment(path);
  } catch (const InputError& error) {
    std::vector<InputProblem> named;
    for (const auto& p : error.problems())
      named.push_back(p.path == path || p.path.empty() ? p : InputProblem{path + ": " + p.path, p.message});
    throw InputError(named);
  }
}

// The experiment of a sweep, checked with the options: every problem names its field.
Experiment sweep_experiment(const SweepOptions& o) {
  Experiment e = read_experiment_of_sweep(o.experiment_path);
  if (o.seeds) {
    if (*o.seeds < 1) throw InputError({{"seeds", "must be >= 1, got " + std::to_string(*o.seeds)}});
    set_seed_count(e, *o.seeds);
    if (!e.scenario_files.empty() && static_cast<std::size_t>(*o.seeds) > e.scenario_files.size())
      throw InputError({{"seeds", "must be <= " + std::to_string(e.scenario_files.size()) + " for " + o.experiment_path +
                                      ": seed s runs its s-th scenario file (a fixed scenario has nothing random)"}});
    // Named here as the option: every run is listed in memory before the sweep starts.
    if (const std::string too_many = too_many_runs_problem(e); !too_many.empty())
      throw InputError({{"seeds", too_many}});
  }
  if (o.jobs < 1) throw InputError({{"jobs", "must be >= 1, got " + std::to_string(o.jobs)}});
  if (o.dir.empty()) throw InputError({{"dir", std::string("give the sweep directory")}});
  {
    // An output that is an input (or any file) is refused before anything is written.
    std::error_code ec;
    if (fs::exists(o.dir, ec) && !fs::is_directory(o.dir, ec))
      throw InputError({{"dir", o.dir + " is a file, not a sweep folder" +
                                    (fs::equivalent(o.dir, o.experiment_path, ec) ? " (it is the experiment file)" : "")}});
  }
  const auto problems = check_experiment(e);
  if (!problems.empty()) {
    std::vector<InputProblem> all;
    for (const auto& p : problems) all.push_back({o.experiment_path + ": " + p.path, p.message});
    throw InputError(all);
  }
  return e;
}

// One experiment per directory: a DIR/experiment.json that decides other runs is refused.
void check_same_experiment(const SweepOptions& o, const Experiment& e, const fs::path& stored) {
  std::error_code ec;
  if (!fs::exists(stored, ec)) return;
  Experiment previous;
  try {
    previous = read_experiment(stored.string());
  } catch (const InputError& error) {
    throw InputError({{stored.string(), std::string("cannot read the stored experiment: ") + error.what()}});
  }
  if (experiment_canonical_json(previous) != experiment_canonical_json(e))
    throw InputError({{"dir", o.dir + " holds a sweep of another experiment (its experiment.json differs from " +
                                 o.experiment_path + " in what decides the runs); use another directory"}});
}

// A sweep of scenario files keeps copies of them (DIR/scenarios/): a file changed since the
// sweep started is refused by name (its runs would mix with those of the old content), and
// an experiment file that is DIR/experiment.json itself is never rewritten.
void check_same_scenario_files(const SweepOptions& o, const Experiment& e, const fs::path& stored) {
  if (e.scenario_files.empty()) return;
  std::error_code ec;
  if (fs::exists(stored, ec) && fs::equivalent(o.experiment_path, stored, ec) &&
      experiment_record_json_text(e) != e.source_text)
    throw InputError({{"dir", o.experiment_path + " is the experiment.json that the sweep writes in " + o.dir +
                                  " (naming the folder's copies of the scenario files); use another directory"}});
  if (!fs::exists(stored, ec)) return;
  Experiment previous;
  try {
    previous = read_experiment(stored.string());
  } catch (const InputError&) {
    return;  // check_same_experiment says what is wrong with it
  }
  if (previous.scenario_files.size() != e.scenario_files.size()) return;  // another experiment altogether
  for (std::size_t i = 0; i < e.scenario_files.size(); ++i) {
    const ExperimentScenarioFile& now = e.scenario_files[i];
    const ExperimentScenarioFile& then = previous.scenario_files[i];
    if (now.hash == then.hash) continue;
    throw InputError({{o.experiment_path + ": " + now.field,
                       now.read_from + " changed since the sweep in " + o.dir + " started (content " + now.hash +
                           "; the sweep's copy " + then.read_from + " has " + then.hash +
                           "): runs of both versions would mix in one table; restore the file or use another directory"}});
  }
}

// The finished runs that stay finished (their ids go into `done`): not a failure to retry, and
// a certified run still has its plan.json, unless scripts/restore_sweep.py rebuilt the run from
// a committed table (which holds no plans) and marked it so.
std::vector<ResultRow> kept_results(const SweepOptions& o, const fs::path& dir, const std::string& tag,
                                    std::ostream& log, std::set<std::string>& done) {
  std::vector<std::string> skipped;
  std::vector<ResultRow> keep;
  std::error_code ec;
  for (auto& row : scan_results(o.dir, &skipped)) {
    if (o.retry_failed && row.is_failure()) continue;  // its result.json goes when it reruns
    const fs::path run_dir = dir / "runs" / row.run_id;
    if (row.certified && !fs::exists(run_dir / "plan.json", ec) && !fs::exists(run_dir / "restored", ec)) {
      log << tag << ": " << row.run_id << " is recorded as certified but its plan.json is missing; redone\n";
      continue;
    }
    done.insert(row.run_id);
    keep.push_back(std::move(row));
  }
  for (const auto& s : skipped) log << tag << ": ignored an unreadable result (the run is redone): " << s << "\n";
  return keep;
}

// SIGINT/SIGTERM/SIGHUP stop the sweep cleanly (the killed runs are redone next time), and a
// closed stderr (sweep ... 2>&1 | head) must not kill it; the old handlers come back on exit.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
    sigaction(SIGHUP, &action, &old_hup_);
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGPIPE, &ignore, &old_pipe_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    sigaction(SIGHUP, &old_hup_, nullptr);
    sigaction(SIGPIPE, &old_pipe_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {}, old_hup_ {}, old_pipe_ {};
};

// The worker processes of one sweep: one fork per run, at most `jobs` at a time; each finished
// run's row is appended to results.csv and counted in the summary.
class WorkerPool {
 public:
  WorkerPool(const Experiment& e, const SweepOptions& o, const fs::path& dir, const std::vector<RunSpec>& todo,
             std::size_t selected, const std::string& tag, SweepSummary& summary, std::ostream& log)
      : e_(e), o_(o), dir_(dir), todo_(todo), selected_(selected), tag_(tag), summary_(summary), log_(log),
        append_(dir / "results.csv", std::ios::app) {}

  // Runs every run of `todo` (or until a stop signal); kills the running workers on a stop.
  void run_all() {
    while (!g_stop_signal && (next_ < todo_.size() || !workers_.empty())) {
      while (!g_stop_signal && workers_.size() < static_cast<std::size_t>(o_.jobs) && next_ < todo_.size())
        launch(todo_[next_++]);
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, WNOHANG);
      if (pid > 0) {
        finish(pid, status);
        continue;
      }
      if (pid < 0 && errno != EINTR && errno != ECHILD)
        throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
      kill_overdue();
      if (o_.progress_interval_s > 0 && seconds_since(last_progress_) >= o_.progress_interval_s) progress(nullptr, true);
      struct timespec pause {0, 20 * 1000 * 1000};
      ::nanosleep(&pause, nullptr);
    }
    if (g_stop_signal) stop();
  }
  double elapsed() const { return seconds_since(started_); }

 private:
  void launch(const RunSpec& run) {
    const fs::path run_dir = dir_ / "runs" / run.id;
    fs::create_directories(run_dir);
    log_.flush();
    std::fflush(stdout);
    std::fflush(stderr);
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
    if (pid == 0) work(run, run_dir);  // never returns
    workers_[pid] = Worker{run, Clock::now(), false};
  }

  // ---- the worker process ----
  [[noreturn]] void work(const RunSpec& run, const fs::path& run_dir) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // the sweep killed (even -9): its workers go too
    if (::getppid() != parent_) ::_exit(111);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    signal(SIGHUP, SIG_DFL);
    signal(SIGPIPE, SIG_DFL);
    const int out = ::open((run_dir / "worker.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out >= 0) {
      ::dup2(out, 1);
      ::dup2(out, 2);
      ::close(out);
    }
    int code = 0;
    try {
      (void)execute_run(e_, run, run_dir.string());
    } catch (const IoError& error) {
      // A file could not be written (disk full...): no result, so the run is redone next
      // time instead of being recorded as a permanent "error".
      std::fprintf(stderr, "error: %s\n", error.what());
      code = kWorkerIoError;
    } catch (const std::exception& error) {
      // Unexpected: still leave a row, with the reason.
      std::fprintf(stderr, "error: %s\n", error.what());
      try {
        ResultRow row = base_row(e_, run);
        row.status = "error";
        row.message = error.what();
        write_file_atomic((run_dir / "result.json").string(), result_to_json_text(row), true);
      } catch (...) {
        code = 3;
      }
    }
    std::fflush(stdout);
    std::fflush(stderr);
    ::_exit(code);
  }

  void finish(pid_t pid, int status) {
    const auto it = workers_.find(pid);
    if (it == workers_.end()) return;
    const Worker w = it->second;
    workers_.erase(it);
    if (g_stop_signal) return;  // stopping: whatever it left is redone next time
    const fs::path run_dir = dir_ / "runs" / w.run.id;
    const fs::path result = run_dir / "result.json";
    if (WIFEXITED(status) && WEXITSTATUS(status) == kWorkerIoError) {
      ++summary_.io_errors;
      ++summary_.ran;
      log_ << tag_ << ": " << w.run.id << ": could not write its files (see " << (run_dir / "worker.log").string()
           << "); not recorded, redone next time\n";
      return;
    }
    ResultRow row;
    bool have = false;
    std::error_code ec;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && fs::exists(result, ec)) {
      try {
        row = result_from_json_text(json_io::read_text_file(result.string()), result.string());
        have = true;
      } catch (const InputError&) {
      }
    }
    if (!have) {
      std::string why;
      if (w.timed_out)
        why = "killed after solver.kill_after_s = " + json_io::number_text(e_.kill_after_s) + " s";
      else if (WIFSIGNALED(status))
        why = std::string("the worker died of signal ") + std::to_string(WTERMSIG(status)) + " (" +
              strsignal(WTERMSIG(status)) + "); see worker.log";
      else
        why = "the worker exited with code " + std::to_string(WEXITSTATUS(status)) + " without a result; see worker.log";
      row = failed_row(e_, w.run, run_dir.string(), w.timed_out ? "killed-timeout" : "crashed", why,
                       seconds_since(w.started));
      write_file_atomic(result.string(), result_to_json_text(row), true);
    }
    append_ << result_csv_line(row, e_.fleet) << "\n";
    append_.flush();
    ++summary_.ran;
    if (!row.certified) ++summary_.failed;
    progress(&row, summary_.ran == todo_.size());
  }

  void kill_overdue() {
    if (e_.kill_after_s <= 0) return;
    for (auto& [pid, w] : workers_)
      if (!w.timed_out && seconds_since(w.started) > e_.kill_after_s) {
        w.timed_out = true;
        ::kill(pid, SIGKILL);
      }
  }

  void stop() {
    summary_.interrupted = true;
    log_ << tag_ << ": stopped by signal " << g_stop_signal << "; stopping " << workers_.size()
         << " running worker(s); their runs are redone next time\n";
    for (const auto& entry : workers_) ::kill(entry.first, SIGKILL);
    for (const auto& entry : workers_) {
      int status = 0;
      while (::waitpid(entry.first, &status, 0) < 0 && errno == EINTR) {
      }
    }
    workers_.clear();
  }

  void progress(const ResultRow* row, bool force) {
    if (!force && o_.progress_interval_s > 0 && seconds_since(last_progress_) < o_.progress_interval_s) return;
    last_progress_ = Clock::now();
    const double elapsed = seconds_since(started_);
    const std::size_t left = todo_.size() - summary_.ran;
    const double eta = summary_.ran ? elapsed / summary_.ran * left : NAN;
    log_ << tag_ << ": " << summary_.already_done + summary_.ran << "/" << selected_ << " done, " << summary_.failed
         << " failed (no certified plan), elapsed " << clock_text(elapsed) << ", left ~" << clock_text(eta);
    if (row) {
      log_ << "  [" << row->run_id << " " << row->status;
      if (row->served) log_ << ", served " << *row->served << "/" << row->devices;
      if (row->guaranteed) log_ << ", guaranteed " << *row->guaranteed;
      char t[32];
      std::snprintf(t, sizeof t, ", %.1f s]", row->wall_s);
      log_ << t;
    }
    log_ << "\n";
    log_.flush();
  }

  const Experiment& e_;
  const SweepOptions& o_;
  const fs::path dir_;
  const std::vector<RunSpec>& todo_;
  const std::size_t selected_;
  const std::string tag_;
  SweepSummary& summary_;
  std::ostream& log_;
  std::ofstream append_;
  const pid_t parent_ = ::getpid();
  const Clock::time_point started_ = Clock::now();
  Clock::time_point last_progress_ = Clock::now();
  std::map<pid_t, Worker> workers_;
  std::size_t next_ = 0;
};

}  // namespace

SweepSummary run_sweep(const SweepOptions& o, std::ostream& log) {
  const Experiment e = sweep_experiment(o);
  const std::vector<RunSpec> all_runs = enumerate_runs(e);
  int shard_index = 1, shard_count = 1;
  if (!o.shard.empty()) std::tie(shard_index, shard_count) = parse_shard(o.shard);
  std::vector<RunSpec> runs = select_shard(all_runs, shard_index, shard_count);
  if (!o.run_id.empty()) {
    // One run by its id: anyone can redo a single committed row.
    if (!o.shard.empty()) throw InputError({{"run", std::string("give either a run id or a shard, not both")}});
    const auto it = std::find_if(all_runs.begin(), all_runs.end(), [&](const RunSpec& r) { return r.id == o.run_id; });
    if (it == all_runs.end())
      throw InputError({{"run", "no run \"" + o.run_id + "\" in " + o.experiment_path + " (" +
                                    std::to_string(all_runs.size()) + " runs, seeds 1.." +
                                    std::to_string(e.seeds.empty() ? 0 : e.seeds.back()) +
                                    "; a row of a sweep run with --seeds N needs the same --seeds)"}});
    runs = {*it};
  }
  if (!o.methods.empty()) {
    for (std::size_t i = 0; i < o.methods.size(); ++i)
      if (std::find(e.method_names.begin(), e.method_names.end(), o.methods[i]) == e.method_names.end()) {
        std::string known;
        for (const auto& m : e.method_names) known += (known.empty() ? "" : ", ") + m;
        throw InputError({{"methods", "\"" + o.methods[i] + "\" is not one of the methods of " + o.experiment_path + " (" +
                                          known + ")"}});
      }
    std::vector<RunSpec> kept;
    for (const auto& run : runs)
      if (std::find(o.methods.begin(), o.methods.end(), run.method_name) != o.methods.end()) kept.push_back(run);
    runs = std::move(kept);
  }
  if (o.limit && *o.limit < runs.size()) runs.resize(*o.limit);

  SweepSummary summary;
  summary.selected = runs.size();
  const fs::path dir(o.dir);
  const fs::path csv = dir / "results.csv";
  const fs::path stored = dir / "experiment.json";
  const std::string tag = "sweep " + e.figure +
                          (shard_count > 1 ? " shard " + std::to_string(shard_index) + "/" + std::to_string(shard_count)
                                           : "") +
                          (o.run_id.empty() ? "" : " run " + o.run_id);
  check_same_scenario_files(o, e, stored);
  check_same_experiment(o, e, stored);
  std::optional<SweepLock> lock;  // not for a dry run, which writes nothing
  if (!o.dry_run) {
    fs::create_directories(dir);
    lock.emplace(dir);
  }
  std::set<std::string> done;
  std::vector<ResultRow> finished = kept_results(o, dir, tag, log, done);
  std::vector<RunSpec> todo;
  for (const auto& run : runs)
    if (!done.count(run.id)) todo.push_back(run);
  summary.already_done = runs.size() - todo.size();

  log << tag << ": " << all_runs.size() << " runs in the experiment";
  if (shard_count > 1) log << ", " << select_shard(all_runs, shard_index, shard_count).size() << " in this shard";
  if (o.limit) log << ", limited to " << runs.size();
  log << "; " << summary.already_done << " already done, " << todo.size() << " to do, " << o.jobs << " worker"
      << (o.jobs == 1 ? "" : "s") << "\n";
  if (o.dry_run) {
    for (std::size_t i = 0; i < todo.size() && i < 5; ++i) log << "  " << todo[i].id << "\n";
    if (todo.size() > 5) log << "  ... (" << todo.size() - 5 << " more)\n";
    return summary;
  }

  fs::create_directories(dir / "runs");
  write_experiment_record(e, o.dir);  // experiment.json and the copies of its scenario files
  // results.csv: rebuilt from the result.json files, so a cut-off append never counts.
  sort_results(e, finished);
  write_file_atomic(csv.string(), results_to_csv(finished, e.fleet));
  if (todo.empty()) {
    log << tag << ": nothing to do; " << csv.string() << " has " << finished.size() << " runs\n";
    return summary;
  }

  double elapsed = 0;
  {
    const StopSignals signals;
    WorkerPool pool(e, o, dir, todo, runs.size(), tag, summary, log);
    pool.run_all();
    elapsed = pool.elapsed();
  }
  // The final table, in run order, from the result files themselves.
  std::vector<ResultRow> rows = scan_results(o.dir);
  sort_results(e, rows);
  write_file_atomic(csv.string(), results_to_csv(rows, e.fleet));
  log << tag << ": " << (summary.interrupted ? "interrupted" : "finished") << ": ran " << summary.ran << " ("
      << summary.failed << " without a certified plan) in " << clock_text(elapsed) << "; " << csv.string() << " has "
      << rows.size() << " runs\n";
  return summary;
}

}  // namespace uavrelay
