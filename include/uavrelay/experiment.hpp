// Experiments: the paper's figures as sweeps (docs/EXPERIMENTS.md).
//
// An experiment file ("uavrelay-experiment/1") names a generator preset or scenario files, an
// x-axis parameter and its values, the curves (generator, scenario and/or solver settings per
// curve), the methods, the duplex modes, the objective, the seeds and the solver settings.
// Every (x value, curve, method, duplex, seed) is one run: generate the scenario (or read the
// seed's scenario file and apply the fields), solve, evaluate. A run is kept in
// DIR/runs/<run id>/ (scenario.json, plan.json when certified, result.json = its result row),
// and DIR/results.csv is the table of every finished run.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "uavrelay/fleet.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"
#include "uavrelay/solve.hpp"

namespace uavrelay {

using KeyValues = std::vector<std::pair<std::string, std::string>>;

struct ExperimentCurve {
  std::string name;       // used in run ids and the CSV ("" = the single default curve)
  std::string label;      // legend text (default: name)
  KeyValues set;          // generator overrides or scenario fields (solver settings given here go to solver_set)
  KeyValues solver_set;   // solver settings (as the solver's settings table names them)
  // The experiment's methods this curve runs (empty = all of them): a solver variant such as
  // the paper's schedule need not be run for every benchmark scheme.
  std::vector<Method> methods;
  std::vector<std::string> method_names;  // the same, as the file names them (fleet method names in a fleet experiment)
};

// Where an experiment parameter (x.param) goes: the generator (preset experiments), the
// scenario files read (experiments on scenario files), or the solver settings.
enum class ParamTarget { Generator, Scenario, Solver };

// A scenario file an experiment reads instead of a preset ("scenario" or "scenarios").
struct ExperimentScenarioFile {
  std::string field;      // the experiment field naming it: "scenario" or "scenarios[2]"
  std::string path;       // as the experiment file spells it
  std::string read_from;  // the file read: a relative path is taken from the experiment file's folder
  std::string text;       // its content, as read
  std::string hash;       // "fnv1a64:<16 hex digits>" of `text`: a file changed under a sweep is detected
};

// A field of a scenario file that an experiment on scenario files may set (x.param, "set",
// a curve's "set"): its dotted path in the file ("uav.cache_mbit"; "devices.data_mbit" sets
// every device's), the generator key spelling it also accepts ("cache_mbit"; "" = none).
struct ScenarioField {
  std::string path;
  std::string alias;
  std::string meaning;
};
const std::vector<ScenarioField>& scenario_fields();

struct Experiment {
  std::string figure;       // "fig4": the CSV's figure column
  std::string title;
  std::string preset;       // generator preset ("" when the experiment reads scenario files)
  // The scenario files read instead of a preset: run seed s reads the s-th file (one drop
  // each, seeds 1..count by default). Empty for a preset experiment.
  std::vector<ExperimentScenarioFile> scenario_files;
  // Generator overrides (or scenario fields) for every run, before the curve's and x; solver
  // settings given here are moved to solver_set.
  KeyValues set;
  // The x axis: a generator key, a scenario field (experiments on scenario files) or a solver
  // setting, and its values; x_param empty = no x axis (one point).
  std::string x_param;
  ParamTarget x_target = ParamTarget::Generator;
  std::vector<double> x_values;
  std::vector<std::string> x_texts;  // the values as passed to the generator ("5000000")
  std::vector<ExperimentCurve> curves;  // at least one
  std::vector<Method> methods;          // at least one
  // A fleet experiment (preset "fleet", or "M" set or on the x axis): every run plans a fleet
  // (docs/EXPERIMENTS.md "Fleet experiments"). Its methods are fleet methods (partitioned,
  // fixed-trajectory, fixed-resources, sca), named in method_names; `methods` then holds the
  // single-UAV method each UAV's share is planned with (SCA: the fleet method decides).
  bool fleet = false;
  std::vector<std::string> method_names;  // parallel to methods: the names runs and rows use
  std::vector<Duplex> duplexes;         // at least one
  Objective objective = Objective::MaxServed;
  std::vector<std::uint64_t> seeds;     // run seeds (1..N by default)
  // Solver settings for every run.
  double time_limit_s = 0;   // Settings::time_limit_s (the solver stops itself)
  double kill_after_s = 0;   // hard wall-clock limit per run: the worker is killed (0 = none)
  KeyValues solver_set;      // apply_setting() pairs, before the curve's
  std::string plot_json;     // the "plot" object, compact JSON ("{}" when absent)
  std::string source_text;   // the file's text, as read
};

// Errors name fields, never command-line flags: an experiment field ("curves[1].set.end_min"),
// or a SweepOptions / MergeOptions member ("shard", "run", "jobs", "seeds", "dir", "output",
// "inputs") that the command line maps to its flag.
//
// Parses an experiment file. Throws InputError with every problem, each naming its field
// ("curves[1].set.end_min: expected a number or a string, got an array of 2").
Experiment experiment_from_json_text(const std::string& text, const std::string& source = "");
Experiment read_experiment(const std::string& path);
// The experiment's content as canonical JSON (same content = same text; ignores formatting).
std::string experiment_canonical_json(const Experiment& experiment);
// Replaces the seed list by 1..count.
void set_seed_count(Experiment& experiment, int count);

// One run of an experiment.
struct RunSpec {
  std::size_t index = 0;  // position in enumerate_runs() order
  std::size_t x_index = 0, curve_index = 0, method_index = 0, duplex_index = 0;
  std::string x;          // x value text ("" without an x axis)
  std::string curve;      // curve name
  Method method = Method::SCA;
  std::string method_name;  // "sca", ...; a fleet method's name ("partitioned") in a fleet experiment
  Duplex duplex = Duplex::FD;
  std::uint64_t seed = 1;
  std::string id;         // "x=500_curve=r0.5_method=sca_duplex=fd_seed=3", sanitized
};

// "FD", "BFD1", "BFD2", "HD", "BHD1", "BHD2" (paper names); other methods "<method>-<duplex>".
std::string method_label(Method method, Duplex duplex);
// The label of a run's method: method_label for one UAV; "partitioned-fd", "sca-hd" ... for fleets.
std::string run_method_label(const Experiment& experiment, const RunSpec& run);

// Every run, in the order x, curve, method, duplex, seed (the last varies fastest).
std::vector<RunSpec> enumerate_runs(const Experiment& experiment);
// How many runs enumerate_runs would list, without listing them.
std::size_t count_runs(const Experiment& experiment);
// The most runs one experiment may have: they are listed in memory before a sweep starts
// (a few hundred bytes each), and each one is a solve of seconds to minutes.
constexpr std::size_t kMaxExperimentRuns = 100000;
// "" when the experiment has at most kMaxExperimentRuns runs, else why not (for its seeds).
std::string too_many_runs_problem(const Experiment& experiment);

// The generator request and solver settings of one run.
GeneratorRequest run_generator_request(const Experiment& experiment, const RunSpec& run);
Settings run_settings(const Experiment& experiment, const RunSpec& run);
// The scenario of one run: generated from the preset, or the run seed's scenario file with
// the experiment's, the curve's and x's scenario fields applied and validated again. Throws
// InputError (paths as in the scenario file).
Scenario run_scenario(const Experiment& experiment, const RunSpec& run);
// The fleet scenario of one run of a fleet experiment (generate_fleet_scenario). Throws InputError.
FleetScenario run_fleet_scenario(const Experiment& experiment, const RunSpec& run);
// The experiment as a sweep folder records it (DIR/experiment.json): the file's text, except
// that scenario files are named by their copies "scenarios/<n>-<name>" in the folder (the
// paths as given are kept in "_scenario_files_as_given").
std::string experiment_record_json_text(const Experiment& experiment);
// Writes DIR/experiment.json and the copies of the scenario files it names (the copies first).
void write_experiment_record(const Experiment& experiment, const std::string& dir);
// Generates the scenario of every (x, curve) pair for the first seed (with scenario files:
// of every file) and builds every run's settings: every problem, each naming the experiment
// field (empty = ready to sweep).
std::vector<InputProblem> check_experiment(const Experiment& experiment);

// ---- Running ----

struct SweepOptions {
  std::string experiment_path;
  std::string dir;
  std::optional<int> seeds;    // --seeds N: seeds 1..N instead of the file's
  int jobs = 1;                // worker processes
  std::optional<std::size_t> limit;  // only the first N runs (of this shard)
  std::string shard;           // "I/N": only shard I of N (runs whose index % N == I - 1); "" = all
  std::string run_id;          // only the run with this id (a row's run_id); "" = all. Not with shard
  // Only the runs of these methods (names as in the experiment's "methods"); empty = all. It
  // selects runs like the seeds: a method left out now can be run later into the same DIR.
  std::vector<std::string> methods;
  bool retry_failed = false;   // redo runs whose status is crashed / killed-timeout / error
  bool dry_run = false;        // check and count, run nothing
  double progress_interval_s = 0;  // 0: a progress line after every run
};

struct SweepSummary {
  std::size_t selected = 0, already_done = 0, ran = 0, failed = 0;
  // Runs whose files could not be written (disk full...): not recorded, redone next time.
  std::size_t io_errors = 0;
  bool interrupted = false;
};

// The sweep driver: checks the experiment, prepares DIR (experiment.json; a DIR holding
// another experiment is refused), keeps finished runs, forks `jobs` worker processes (one
// per run; Ipopt's MUMPS is not thread-safe), appends each finished run's row to
// DIR/results.csv and, at the end, rewrites results.csv in run order. SIGINT/SIGTERM stop it
// cleanly: running workers are killed and their runs are redone next time. Progress on `log`.
SweepSummary run_sweep(const SweepOptions& options, std::ostream& log);

struct MergeOptions {
  std::vector<std::string> inputs;
  std::string output;
  bool copy_runs = true;  // hard-link (or copy) every run directory into OUTPUT/runs
};
struct MergeSummary {
  std::size_t rows = 0, duplicates = 0, expected = 0, missing = 0;
};
// Joins sweep directories (e.g. the shards of a job array) of one experiment into `output`.
MergeSummary merge_sweeps(const MergeOptions& options, std::ostream& log);

}  // namespace uavrelay
