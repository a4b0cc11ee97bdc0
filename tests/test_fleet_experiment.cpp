// Fleet experiments (docs/EXPERIMENTS.md "Fleet experiments"): the fleet preset or M makes
// every run a fleet solve; M on the x axis; fleet method names; rows with M; resume and the
// rerun of one row.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "experiment_test_support.hpp"
#include "experiments/internals.hpp"
#include "model/json_io.hpp"
#include "uavrelay/experiment.hpp"
#include "uavrelay/fleet.hpp"

namespace fs = std::filesystem;
using namespace uavrelay;

namespace {

const std::string kSource = UAVRELAY_SOURCE_DIR;

using uavrelay::testing::problems_of;
using uavrelay::testing::read_text;

// A 2-point fleet experiment (M = 1, 2) of 4 devices and 16 slots: a run takes milliseconds.
std::string tiny_fleet(const std::string& methods = R"(["partitioned", "sca"])", const std::string& x = "[1, 2]") {
  return R"({"format": "uavrelay-experiment/1", "figure": "tinyfleet", "preset": "fleet",
             "set": {"K": 4, "N": 16, "area": 300, "start_min": 1, "start_max": 3, "end_min": 8, "end_max": 14},
             "x": {"param": "M", "values": )" +
         x + R"(}, "methods": )" + methods + R"(, "duplex": ["fd", "hd"], "seeds": 1,
             "solver": {"time_limit_s": 30}})";
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("uavrelay-fleet-exp-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A row without its timing columns (the last two): what a rerun must reproduce.
std::string untimed(const ResultRow& row) {
  std::string line = result_csv_line(row, /*fleet=*/true);
  for (int i = 0; i < 2; ++i) line = line.substr(0, line.rfind(','));
  return line;
}

std::vector<ResultRow> sweep_rows(const fs::path& experiment, const fs::path& dir, SweepOptions o = {}) {
  o.experiment_path = experiment.string();
  o.dir = dir.string();
  std::ostringstream log;
  run_sweep(o, log);
  return results_from_csv(read_text(dir / "results.csv"));
}

}  // namespace

TEST(FleetExperiment, TheFigureFileParsesAsAFleetExperimentWithMOnX) {
  const Experiment e = read_experiment(kSource + "/experiments/fleet-m.json");
  EXPECT_TRUE(e.fleet);
  EXPECT_EQ(e.x_param, "M");
  EXPECT_EQ(e.x_target, ParamTarget::Generator);
  EXPECT_EQ(e.x_texts, (std::vector<std::string>{"1", "2", "3", "4"}));
  // The joint method is listed beside the partitioned benchmark.
  EXPECT_EQ(e.method_names, (std::vector<std::string>{"sca", "partitioned"}));
  const auto runs = enumerate_runs(e);
  ASSERT_EQ(runs.size(), 4u * 3u * 2u * 2u * 20u);
  EXPECT_EQ(runs[0].id, "x=1_curve=K40_method=sca_duplex=fd_seed=1");
  EXPECT_EQ(runs[40].id, "x=1_curve=K40_method=partitioned_duplex=fd_seed=1");
  EXPECT_EQ(run_method_label(e, runs[40]), "partitioned-fd");
  // Every (x, curve) generates a fleet of M UAVs with the curve's K.
  EXPECT_TRUE(check_experiment(e).empty());
  const FleetScenario last = run_fleet_scenario(e, runs.back());
  EXPECT_EQ(last.num_uavs(), 4);
  EXPECT_EQ(last.num_devices(), 120);
  EXPECT_DOUBLE_EQ(last.uavs[0].bandwidth_hz * 4, last.common.bandwidth_hz);  // equal shares of the band
}

TEST(FleetExperiment, MethodNamesFollowTheKindOfExperiment) {
  EXPECT_EQ(problems_of(tiny_fleet()), "");
  EXPECT_NE(problems_of(tiny_fleet(R"(["partitioned", "simplex"])")).find("methods[1]: must be partitioned, fixed-trajectory, fixed-resources or sca"),
            std::string::npos);
  EXPECT_NE(problems_of(tiny_fleet(R"(["partitioned", "partitioned"])")).find("methods[1]: duplicate method"),
            std::string::npos);
  // A single-UAV experiment has no partitioned method.
  std::string single = tiny_fleet(R"(["sca", "partitioned"])");
  single.replace(single.find("\"fleet\""), 7, "\"paper-default\"");
  single.replace(single.find("\"M\""), 3, "\"cache_mbit\"");
  EXPECT_NE(problems_of(single).find("methods[1]: must be sca, fixed-trajectory or fixed-resources"), std::string::npos);
  // M on the x axis of any preset makes a fleet experiment.
  std::string on_paper_default = tiny_fleet();
  on_paper_default.replace(on_paper_default.find("\"fleet\""), 7, "\"paper-default\"");
  EXPECT_TRUE(experiment_from_json_text(on_paper_default).fleet);
  // A bad M is named by its x value.
  const Experiment bad = experiment_from_json_text(tiny_fleet(R"(["partitioned"])", "[1, 0]"));
  const auto problems = check_experiment(bad);
  ASSERT_FALSE(problems.empty());
  EXPECT_EQ(problems[0].path, "x.values[1]") << problems[0].to_string();
}

TEST(FleetExperiment, TheReferenceXMustBeOneOfTheXValues) {
  std::string text = tiny_fleet();
  const std::string with_plot = R"("plot": {"reference_x": 1, "reference_label": "one UAV"}, "seeds")";
  text.replace(text.find("\"seeds\""), 7, with_plot);
  EXPECT_EQ(problems_of(text), "");
  std::string bad = text;
  const std::string one = R"("reference_x": 1)";
  bad.replace(bad.find(one), one.size(), R"("reference_x": 3)");
  EXPECT_NE(problems_of(bad).find("plot.reference_x: must be one of x.values, got 3"), std::string::npos) << problems_of(bad);
  bad = text;
  bad.replace(bad.find("\"one UAV\""), 9, "7");
  EXPECT_NE(problems_of(bad).find("plot.reference_label"), std::string::npos) << problems_of(bad);
}

TEST(FleetExperiment, RowsRecordMAndTheFleetColumnRoundTrips) {
  ResultRow row;
  row.figure = "f", row.run_id = "r", row.method = "partitioned", row.duplex = "fd", row.objective = "max-served";
  row.devices = 40, row.uavs = 3, row.status = "converged";
  const std::string csv = results_to_csv({row}, /*fleet=*/true);
  ASSERT_NE(csv.find(",K,M,certified,"), std::string::npos);
  // A single-UAV table has no M column: its rows are as they were before fleets.
  EXPECT_EQ(results_csv_header().find(",M,"), std::string::npos);
  const auto back = results_from_csv(csv);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].uavs, std::optional<int>(3));
  EXPECT_EQ(result_from_json_text(result_to_json_text(row)).uavs, std::optional<int>(3));
  row.uavs.reset();  // a single-UAV row has none, and its result.json no M
  EXPECT_FALSE(results_from_csv(results_to_csv({row}))[0].uavs.has_value());
  EXPECT_EQ(result_to_json_text(row).find("\"M\""), std::string::npos);
}

TEST(FleetExperiment, ATinySweepPlansCertifiedFleetsResumesMergesAndRerunsARowIdentically) {
  const fs::path dir = fresh_dir("sweep");
  const fs::path exp = dir / "exp.json";
  std::ofstream(exp) << tiny_fleet();
  // The whole sweep in one go: 2 M x 2 methods x 2 duplex.
  const auto whole = sweep_rows(exp, dir / "whole");
  ASSERT_EQ(whole.size(), 8u);
  for (const auto& row : whole) {
    SCOPED_TRACE(row.run_id);
    ASSERT_TRUE(row.certified) << row.message;
    EXPECT_EQ(row.uavs, std::optional<int>(std::stoi(row.x)));
    EXPECT_EQ(row.devices, 4);
    ASSERT_TRUE(row.upper_bound.has_value());
    EXPECT_LE(*row.served, *row.upper_bound);
    // The run's plan is a fleet plan that the fleet evaluator passes on the run's scenario.
    const fs::path run_dir = dir / "whole" / "runs" / row.run_id;
    const FleetScenario fleet = read_fleet_scenario((run_dir / "scenario.json").string());
    EXPECT_EQ(fleet.num_uavs(), *row.uavs);
    const FleetPlan plan = read_fleet_plan((run_dir / "plan.json").string());
    const FleetEvaluation evaluation = evaluate(fleet, plan);
    EXPECT_TRUE(evaluation.valid);
    EXPECT_EQ(evaluation.served, *row.served);
    EXPECT_EQ(json_io::Json::parse(plan.provenance_json)["run_id"], row.run_id);
  }
  // The joint method never serves fewer than the partitioned benchmark of the same drop.
  for (const auto& sca : whole)
    for (const auto& part : whole) {
      if (sca.method == "sca" && part.method == "partitioned" && sca.x == part.x && sca.duplex == part.duplex) {
        EXPECT_GE(*sca.served, *part.served) << sca.run_id;
      }
    }

  // Resumed: 3 runs, then the rest, equals the whole sweep (timing aside).
  SweepOptions first;
  first.limit = 3;
  ASSERT_EQ(sweep_rows(exp, dir / "resumed", first).size(), 3u);
  const auto resumed = sweep_rows(exp, dir / "resumed");
  ASSERT_EQ(resumed.size(), whole.size());
  for (std::size_t i = 0; i < whole.size(); ++i) EXPECT_EQ(untimed(resumed[i]), untimed(whole[i]));

  // Shards 1/2 and 2/2 merged are the whole sweep, M column included.
  for (const char* shard : {"1/2", "2/2"}) {
    SweepOptions part;
    part.shard = shard;
    sweep_rows(exp, dir / (std::string("shard") + shard[0]), part);
  }
  MergeOptions merge;
  merge.inputs = {(dir / "shard1").string(), (dir / "shard2").string()};
  merge.output = (dir / "merged").string();
  std::ostringstream merge_log;
  EXPECT_EQ(merge_sweeps(merge, merge_log).rows, whole.size());
  const std::string merged_csv = read_text(dir / "merged" / "results.csv");
  EXPECT_EQ(merged_csv.substr(0, merged_csv.find('\n')), results_csv_header(/*fleet=*/true));
  const auto merged = results_from_csv(merged_csv);
  ASSERT_EQ(merged.size(), whole.size());
  for (std::size_t i = 0; i < whole.size(); ++i) EXPECT_EQ(untimed(merged[i]), untimed(whole[i]));

  // One row rerun by its id into another folder is the same row.
  SweepOptions one;
  one.run_id = whole[5].run_id;
  const auto rerun = sweep_rows(exp, dir / "rerun", one);
  ASSERT_EQ(rerun.size(), 1u);
  EXPECT_EQ(untimed(rerun[0]), untimed(whole[5]));
  fs::remove_all(dir);
}

TEST(FleetExperiment, SweepMethodsSelectRunsAndAnUnknownOneIsNamed) {
  const fs::path dir = fresh_dir("methods");
  const fs::path exp = dir / "exp.json";
  std::ofstream(exp) << tiny_fleet();
  SweepOptions only;
  only.methods = {"partitioned"};
  only.dry_run = true;
  only.experiment_path = exp.string();
  only.dir = (dir / "s").string();
  std::ostringstream log;
  EXPECT_EQ(run_sweep(only, log).selected, 4u);
  only.methods = {"joint"};
  try {
    run_sweep(only, log);
    ADD_FAILURE() << "an unknown method was not refused";
  } catch (const InputError& error) {
    ASSERT_EQ(error.problems().size(), 1u);
    EXPECT_EQ(error.problems()[0].path, "methods");
    EXPECT_NE(error.problems()[0].message.find("(partitioned, sca)"), std::string::npos);
  }
  fs::remove_all(dir);
}
