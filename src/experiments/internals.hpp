// Internals of the experiments (src/experiments/): one run in this process, run ids, shards
// and atomic files. Private to the library (not installed); the tests include it.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "experiments/results.hpp"
#include "model/file_io.hpp"
#include "uavrelay/experiment.hpp"

namespace uavrelay {

// Runs one run in this process: generate, write run_dir/scenario.json, solve, write
// run_dir/plan.json (certified plans only), evaluate, write run_dir/result.json (last).
// Solver failures become a row with their status; only unexpected exceptions escape.
ResultRow execute_run(const Experiment& experiment, const RunSpec& run, const std::string& run_dir);
// The fleet part of execute_run (experiment.fleet): generates and writes scenario.json, plans,
// evaluates, writes plan.json, and fills `row` (result.json is execute_run's).
void execute_fleet_run(const Experiment& experiment, const RunSpec& run, const std::string& run_dir, ResultRow& row);

// Keeps [A-Za-z0-9.+=-], replaces every other character by '-'.
std::string sanitize_id_part(const std::string& text);
// The run id of one (x, curve, method, duplex, seed); parts with an empty x or curve are left out.
std::string make_run_id(const std::string& x, const std::string& curve, Method method, Duplex duplex,
                        std::uint64_t seed);
std::string make_run_id(const std::string& x, const std::string& curve, const std::string& method, Duplex duplex,
                        std::uint64_t seed);

// Shard `index` of `count` (1-based): runs whose index % count == index - 1.
std::vector<RunSpec> select_shard(const std::vector<RunSpec>& runs, int index, int count);
// Parses "I/N" (1 <= I <= N); throws InputError naming the field "shard".
std::pair<int, int> parse_shard(const std::string& text);

// Shared by the parsing (experiment.cpp) and the runs (experiment_runs.cpp) of an experiment:
// whether `kv` sets `key`; the problems of an InputError appended once each under `prefix`;
// the scenario field a name or its alias spells (nullptr: none); and "" when run seed `seed`
// names one of the experiment's scenario files, else why not.
bool has_key(const KeyValues& kv, const std::string& key);
void add_prefixed(std::vector<InputProblem>& out, const std::vector<InputProblem>& problems,
                  const std::string& prefix);
const ScenarioField* find_scenario_field(const std::string& name);
std::string scenario_seed_problem(const Experiment& e, std::uint64_t seed);

// Writes through a temporary file in the same folder and a rename (model/file_io.hpp).
using file_io::write_file_atomic;

}  // namespace uavrelay
