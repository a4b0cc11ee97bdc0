// The result rows of the experiments (src/experiments/): one finished run as a row of
// DIR/results.csv and as DIR/runs/<id>/result.json (columns in docs/EXPERIMENTS.md), their
// codecs, and the scan of a sweep folder. Private to the library (not installed); the sweep
// driver, the merge and the tests use them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "uavrelay/experiment.hpp"

namespace uavrelay {

// One finished run: a row of results.csv, and the content of runs/<id>/result.json.
struct ResultRow {
  std::string figure, run_id, x_param, x, curve, label, method, duplex, objective;
  std::uint64_t seed = 0;
  int devices = 0;                 // K
  std::optional<int> uavs;         // M, the UAVs of a fleet run; unset for a single-UAV run
  bool certified = false;          // a certified plan exists (plan.json written)
  // The evaluator's numbers for the certified plan; unset without one.
  std::optional<int> served;
  std::optional<double> served_throughput_mbit, total_throughput_mbit;
  int min_served = 0;              // max-throughput: the served count required
  // The upper bound on the served count (docs/BOUND.md); unset when not computed (the
  // solver setting compute_bound = false, or a results file from before the column).
  std::optional<int> upper_bound;
  // Max-throughput runs: no plan delivers more total (hence served) throughput than this
  // (Mbit; docs/BOUND.md). Unset for max-served runs and when the bound is not computed.
  std::optional<double> throughput_upper_bound_mbit;
  // Runs with the solver setting delivery_target > 0 (docs/ALGORITHM.md "Delivery target"):
  // devices guaranteed, and the devices and Mbit expected to arrive whole under fading. Unset
  // otherwise.
  std::optional<int> guaranteed;
  std::optional<double> expected_delivered_devices, expected_delivered_mbit;
  std::string status;              // solver status, or "crashed", "killed-timeout", "error"
  int sca_iterations = 0, subproblem_iterations = 0;
  double solve_s = 0;              // the solver's time
  double wall_s = 0;               // the run's time (generate + solve + evaluate + files)
  std::string message;             // result.json only (not in the CSV)

  std::optional<double> served_percent() const;  // served / K * 100
  // Statuses that say the worker did not finish normally (worth a --retry-failed).
  bool is_failure() const;
};

// The columns of results.csv; a fleet experiment's (`fleet`) have M after K, a single-UAV
// experiment's table is as it was before fleets.
const std::vector<std::string>& result_columns(bool fleet = false);
std::string results_csv_header(bool fleet = false);
std::string result_csv_line(const ResultRow& row, bool fleet = false);   // no newline
std::string results_to_csv(const std::vector<ResultRow>& rows, bool fleet = false);
// Reads a CSV written by results_to_csv (columns by name, any order; extra columns ignored).
std::vector<ResultRow> results_from_csv(const std::string& text, const std::string& source = "");
std::string result_to_json_text(const ResultRow& row);
ResultRow result_from_json_text(const std::string& text, const std::string& source = "");

// Reads every DIR/runs/*/result.json (unreadable ones are skipped and named in `skipped`).
std::vector<ResultRow> scan_results(const std::string& dir, std::vector<std::string>* skipped = nullptr);
// Sorts rows in the experiment's run order (rows of unknown ids last, by id).
void sort_results(const Experiment& experiment, std::vector<ResultRow>& rows);

}  // namespace uavrelay
