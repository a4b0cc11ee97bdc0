// Experiment files, run enumeration, result rows, CSV and merge (docs/EXPERIMENTS.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <unistd.h>

#include "experiment_test_support.hpp"
#include "experiments/internals.hpp"
#include "model/json_io.hpp"
#include "uavrelay/evaluate.hpp"
#include "uavrelay/experiment.hpp"

namespace fs = std::filesystem;
using namespace uavrelay;

namespace {

const std::string kSource = UAVRELAY_SOURCE_DIR;
const std::string kTiny = kSource + "/tests/fixtures/tiny-experiment.json";

using uavrelay::testing::problems_of;
using uavrelay::testing::read_text;

// A valid experiment with one field replaced (or removed, when `value` is empty).
std::string with_field(const std::string& key, const std::string& value) {
  std::map<std::string, std::string> fields = {
      {"format", R"("uavrelay-experiment/1")"},
      {"figure", R"("t")"},
      {"preset", R"("paper-default")"},
      {"x", R"({"param": "cache_mbit", "values": [100, 200]})"},
      {"curves", R"([{"name": "a", "set": {"K": 5}}, {"name": "b", "set": {"K": 6}}])"},
      {"methods", R"(["sca", "fixed-trajectory"])"},
      {"duplex", R"(["fd", "hd"])"},
      {"objective", R"("max-served")"},
      {"seeds", "3"},
  };
  if (value.empty())
    fields.erase(key);
  else
    fields[key] = value;
  std::string text = "{";
  for (const auto& [k, v] : fields) text += (text.size() > 1 ? ", \"" : "\"") + k + "\": " + v;
  return text + "}";
}

bool generator_has_key(const std::string& key) {
  for (const auto& [k, _] : generator_keys())
    if (k == key) return true;
  return false;
}

std::vector<fs::path> experiment_files() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kSource + "/experiments"))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

ResultRow sample_row(const RunSpec& run, const Experiment& e) {
  ResultRow r;
  r.figure = e.figure;
  r.run_id = run.id;
  r.x_param = e.x_param;
  r.x = run.x;
  r.curve = run.curve;
  r.label = method_label(run.method, run.duplex);
  r.method = to_string(run.method);
  r.duplex = to_string(run.duplex);
  r.objective = to_string(e.objective);
  r.seed = run.seed;
  r.devices = 3;
  r.certified = run.seed % 2 == 1;
  if (r.certified) {
    r.served = static_cast<int>(run.index % 4);
    r.served_throughput_mbit = 12.5 * run.index + 0.1;
    r.total_throughput_mbit = 1.0 / 3.0 + run.index;
    r.upper_bound = 3;
    if (run.index % 3 == 0) r.throughput_upper_bound_mbit = 100.0 / 7.0 + run.index;
  }
  r.status = r.certified ? "converged" : "no-feasible-start";
  r.sca_iterations = static_cast<int>(run.index);
  r.subproblem_iterations = 7;
  r.solve_s = 0.123456789;
  r.wall_s = 0.2;
  r.message = "note, with \"quotes\"";
  return r;
}

// Writes a fake sweep directory holding `runs` (result.json only).
void write_fake_sweep(const fs::path& dir, const Experiment& e, const std::vector<RunSpec>& runs) {
  fs::remove_all(dir);
  fs::create_directories(dir / "runs");
  write_file_atomic((dir / "experiment.json").string(), e.source_text);
  for (const auto& run : runs) {
    fs::create_directories(dir / "runs" / run.id);
    write_file_atomic((dir / "runs" / run.id / "result.json").string(), result_to_json_text(sample_row(run, e)));
  }
}

}  // namespace

TEST(Experiment, EveryFigureHasAFileThatParses) {
  std::set<std::string> figures;
  for (const auto& file : experiment_files()) {
    SCOPED_TRACE(file.string());
    Experiment e;
    ASSERT_NO_THROW(e = read_experiment(file.string()));
    EXPECT_EQ(e.figure, file.stem().string());
    figures.insert(e.figure);
    EXPECT_FALSE(e.methods.empty());
    EXPECT_FALSE(e.duplexes.empty());
    EXPECT_GE(e.seeds.size(), e.figure == "fig3" ? 1u : 20u);
    const auto runs = enumerate_runs(e);
    std::size_t curve_methods = 0;  // a curve runs its own methods, or all of them
    for (const auto& c : e.curves) curve_methods += c.methods.empty() ? e.methods.size() : c.methods.size();
    EXPECT_EQ(runs.size(), e.x_texts.size() * curve_methods * e.duplexes.size() * e.seeds.size());
    // Every scenario can be generated and every setting applied; the one key the solver
    // adds later (the Figure 4/5 rate threshold) is tolerated until the generator knows it.
    for (const auto& p : check_experiment(e)) {
      const bool pending = !generator_has_key("rate_threshold_mbps") &&
                           p.to_string().find("rate_threshold_mbps") != std::string::npos;
      EXPECT_TRUE(pending) << p.to_string();
    }
  }
  for (int f = 3; f <= 11; ++f) EXPECT_TRUE(figures.count("fig" + std::to_string(f))) << "fig" << f;
}

TEST(Experiment, FigureSettingsFollowFiguresMd) {
  const Experiment fig4 = read_experiment(kSource + "/experiments/fig4.json");
  EXPECT_EQ(fig4.x_param, "cache_mbit");
  ASSERT_EQ(fig4.curves.size(), 2u);
  EXPECT_EQ(fig4.curves[0].set, (KeyValues{{"rate_threshold_mbps", "0.5"}}));
  EXPECT_EQ(fig4.curves[1].set, (KeyValues{{"rate_threshold_mbps", "1.2"}}));
  EXPECT_EQ(fig4.duplexes, std::vector<Duplex>{Duplex::FD});
  EXPECT_EQ(fig4.methods.size(), 3u);

  const Experiment fig10 = read_experiment(kSource + "/experiments/fig10.json");
  EXPECT_EQ(fig10.objective, Objective::MaxThroughput);
  EXPECT_EQ(fig10.x_param, "area");
  EXPECT_EQ(fig10.x_texts, (std::vector<std::string>{"500", "600", "700", "800", "900"}));
  const auto runs = enumerate_runs(fig10);
  // Figure 10's min-served: the max-served count of the same method (-1).
  EXPECT_EQ(run_settings(fig10, runs.front()).min_served, -1);

  const Experiment fig11 = read_experiment(kSource + "/experiments/fig11.json");
  EXPECT_EQ(fig11.x_texts.front(), "5000000");  // passed to the generator as a whole number
  const auto request = run_generator_request(fig11, enumerate_runs(fig11).front());
  EXPECT_EQ(request.overrides.back(), (std::pair<std::string, std::string>{"bandwidth_hz", "5000000"}));

  const Experiment fig3 = read_experiment(kSource + "/experiments/fig3.json");
  EXPECT_TRUE(fig3.x_param.empty());
  EXPECT_EQ(enumerate_runs(fig3).size(), 4u);  // FD and HD, one seed, our schedule and the paper's

  // The paper's schedule (penalty from the first iteration) runs SCA only, beside every scheme.
  const Experiment fig5 = read_experiment(kSource + "/experiments/fig5.json");
  std::size_t paper_runs = 0;
  for (const auto& run : enumerate_runs(fig5)) {
    if (fig5.curves[run.curve_index].name != "PU20-paper") continue;
    ++paper_runs;
    EXPECT_EQ(run.method, Method::SCA) << run.id;
    EXPECT_EQ(run_settings(fig5, run).relaxation_iterations, 0) << run.id;
  }
  EXPECT_EQ(paper_runs, 10u * 20u);  // 10 cache sizes x 20 seeds, HD
}

TEST(Experiment, CurveMethodsSelectRunsAndMustBeTheExperimentsOwn) {
  const Experiment e = experiment_from_json_text(with_field("curves", R"([{"name": "a"}, {"name": "b", "methods": ["fixed-trajectory"]}])"));
  std::size_t a = 0, b = 0;
  for (const auto& run : enumerate_runs(e)) {
    if (run.curve == "b") {
      ++b;
      EXPECT_EQ(run.method, Method::FixedTrajectory) << run.id;
    } else {
      ++a;
    }
  }
  EXPECT_EQ(a, e.methods.size() * e.duplexes.size() * e.seeds.size() * e.x_texts.size());
  EXPECT_EQ(b, e.duplexes.size() * e.seeds.size() * e.x_texts.size());
  // Selecting runs does not change what a run computes: the directory's identity stays.
  const Experiment all = experiment_from_json_text(with_field("curves", R"([{"name": "a"}, {"name": "b"}])"));
  EXPECT_EQ(experiment_canonical_json(e), experiment_canonical_json(all));

  EXPECT_NE(problems_of(with_field("curves", R"([{"name": "a", "methods": ["simplex"]}])")).find("curves[0].methods[0]: must be"),
            std::string::npos);
  EXPECT_NE(problems_of(with_field("curves", R"([{"name": "a", "methods": []}])")).find("curves[0].methods: must list"),
            std::string::npos);
  EXPECT_NE(problems_of(with_field("curves", R"([{"name": "a", "methods": ["sca", "fixed-resources"]}])"))
                .find("curves[0].methods[1]: \"fixed-resources\" is not one of the experiment's \"methods\""),
            std::string::npos);
}

TEST(Experiment, BadFilesGiveErrorsNamingTheField) {
  EXPECT_EQ(problems_of(with_field("seeds", "3")), "");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {with_field("preset", ""), "preset: missing"},
      {with_field("preset", R"("fig99")"), "preset: unknown preset \"fig99\""},
      {with_field("format", R"("uavrelay-experiment/2")"), "format: must be"},
      {with_field("figure", R"("a b")"), "figure: must be"},
      {with_field("methods", R"(["sca", "magic"])"), "methods[1]: must be sca, fixed-trajectory or fixed-resources"},
      {with_field("methods", R"(["sca", "sca"])"), "methods[1]: duplicate method"},
      {with_field("methods", "[]"), "methods: must list at least one"},
      {with_field("duplex", R"(["fd", "xd"])"), "duplex[1]: must be \"fd\" or \"hd\""},
      {with_field("duplex", ""), "duplex: missing"},
      {with_field("objective", R"("min-cost")"), "objective: must be"},
      {with_field("seeds", "0"), "seeds: must be >= 1"},
      {with_field("seeds", R"("many")"), "seeds: expected a count N"},
      {with_field("seeds", "[1, 2, 1]"), "seeds[2]: duplicate seed 1"},
      {with_field("seeds", "[1, 2.5]"), "seeds[1]: expected an integer"},
      {with_field("x", R"({"param": "cache_mbit", "values": [100, "big"]})"), "x.values[1]: expected a number"},
      {with_field("x", R"({"param": "cache_mbit", "values": [100, 100.0]})"), "x.values[1]: duplicate value 100"},
      {with_field("x", R"({"param": "cache_mbit", "values": []})"), "x.values: must list at least one value"},
      {with_field("x", R"({"values": [1]})"), "x.param: missing"},
      {with_field("x", R"({"param": "K", "values": [1], "step": 2})"), "x.step: unknown field"},
      {with_field("curves", R"([{"name": "a"}, {"name": "a"}])"), "curves[1].name: duplicate name \"a\""},
      {with_field("curves", R"x([{"name": "e=[1,2]"}, {"name": "e=(1,2)"}])x"), "curves[1].name: duplicate name"},
      {with_field("curves", R"([{"set": {"K": 5}}])"), "curves[0].name: missing"},
      {with_field("curves", R"([{"name": "a", "set": {"K": [5]}}])"), "curves[0].set.K: expected a number or a string"},
      {with_field("curves", R"([{"name": "a", "set": {"cache_mbit": 5}}])"), "curves[0].set.cache_mbit: is the x axis parameter"},
      {with_field("curves", R"([{"name": "a", "solver_set": {"duplex": "hd"}}])"), "curves[0].solver_set.duplex: is given by"},
      {with_field("curves", R"([{"name": "a", "colour": "red"}])"), "curves[0].colour: unknown field"},
      {with_field("solver", R"({"time_limit_s": -1})"), "solver.time_limit_s: must be >= 0"},
      {with_field("solver", R"({"set": {"method": "sca"}})"), "solver.set.method: is given by"},
      {with_field("plot", R"({"y": "happiness"})"), "plot.y: must be one of"},
      {with_field("plot", R"({"panels": "seed"})"), "plot.panels: must be one of"},
      {with_field("curvse", "[]"), "curvse: unknown field"},
      {R"({"format": "uavrelay-experiment/1", "figure": "t", "preset": 5})", "preset: expected a string"},
      {"[1, 2]", "must be a JSON object"},
      {"{\"format\": \"uavrelay-experiment/1\",\n \"figure\": \"t\" \"preset\": \"x\"}", "figure: not valid JSON in test.json at line 2"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string got = problems_of(text);
    EXPECT_NE(got.find(expected), std::string::npos) << "expected \"" << expected << "\" in:\n" << got << "\nfor " << text;
  }
  // Comments are allowed.
  EXPECT_EQ(problems_of(with_field("notes", R"("anything")")), "");
  EXPECT_EQ(problems_of(with_field("_why", R"({"a": 1})")), "");
  // A missing file names the file.
  try {
    (void)read_experiment("/nonexistent/exp.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/exp.json: cannot open"), std::string::npos);
  }
}

TEST(Experiment, CheckNamesTheFieldThatSetABadGeneratorOrSolverKey) {
  auto check = [](const std::string& key, const std::string& value) {
    std::string text;
    for (const auto& p : check_experiment(experiment_from_json_text(with_field(key, value)))) text += p.to_string() + "\n";
    return text;
  };
  EXPECT_EQ(check("seeds", "3"), "");
  EXPECT_NE(check("curves", R"([{"name": "a", "set": {"bogus": 1}}])").find("curves[0].set.bogus: unknown key"),
            std::string::npos);
  EXPECT_NE(check("set", R"({"end_max": 500})").find("set.end_max:"), std::string::npos);
  EXPECT_NE(check("x", R"({"param": "data_max_mbit", "values": [50, -1]})").find("x.values[1]: must be > 0"),
            std::string::npos);
  EXPECT_NE(check("solver", R"({"set": {"bogus_setting": 1}})").find("solver.set.bogus_setting:"), std::string::npos);
  EXPECT_NE(check("solver", R"({"set": {"max_iterations": 0}})").find("max_iterations: must be >= 1"), std::string::npos);
  EXPECT_NE(check("curves", R"([{"name": "a", "solver_set": {"penalty_growth": "fast"}}])")
                .find("curves[0].solver_set.penalty_growth:"),
            std::string::npos);
}

TEST(Experiment, RunEnumerationCountOrderAndStableIds) {
  const Experiment e = read_experiment(kTiny);
  const auto runs = enumerate_runs(e);
  ASSERT_EQ(runs.size(), 8u);  // 2 x * 1 curve * 1 method * 2 duplex * 2 seeds
  EXPECT_EQ(runs[0].id, "x=150_curve=short_method=sca_duplex=fd_seed=1");
  EXPECT_EQ(runs[1].id, "x=150_curve=short_method=sca_duplex=fd_seed=2");
  EXPECT_EQ(runs[2].id, "x=150_curve=short_method=sca_duplex=hd_seed=1");
  EXPECT_EQ(runs[7].id, "x=250_curve=short_method=sca_duplex=hd_seed=2");
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].index, i);
  // The same file gives the same ids; ids are unique in every experiment.
  EXPECT_EQ(enumerate_runs(read_experiment(kTiny))[5].id, runs[5].id);
  for (const auto& file : experiment_files()) {
    std::set<std::string> ids;
    for (const auto& run : enumerate_runs(read_experiment(file.string()))) {
      EXPECT_TRUE(ids.insert(run.id).second) << run.id;
      EXPECT_EQ(run.id.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._=+-"),
                std::string::npos)
          << run.id;
    }
  }
  EXPECT_EQ(sanitize_id_part("e=[40, 45] ü/x"), "e=-40--45-----x");
  EXPECT_EQ(make_run_id("5000000", "", Method::FixedResources, Duplex::HD, 12),
            "x=5000000_method=fixed-resources_duplex=hd_seed=12");
  EXPECT_EQ(make_run_id("", "", Method::SCA, Duplex::FD, 1), "method=sca_duplex=fd_seed=1");
  EXPECT_EQ(method_label(Method::FixedTrajectory, Duplex::HD), "BHD1");
  EXPECT_EQ(method_label(Method::FixedResources, Duplex::FD), "BFD2");

  // --seeds N replaces the seed list by 1..N.
  Experiment more = e;
  set_seed_count(more, 5);
  EXPECT_EQ(enumerate_runs(more).size(), 20u);
  EXPECT_EQ(experiment_canonical_json(more), experiment_canonical_json(e));  // seeds do not decide a run

  // The generator request: preset, seed, base set, curve set, then x.
  const auto request = run_generator_request(e, runs[3]);
  EXPECT_EQ(request.preset, "paper-default");
  EXPECT_EQ(request.seed, 2u);
  ASSERT_FALSE(request.overrides.empty());
  EXPECT_EQ(request.overrides.front(), (std::pair<std::string, std::string>{"K", "3"}));
  EXPECT_EQ(request.overrides.back(), (std::pair<std::string, std::string>{"cache_mbit", "150"}));
  const Settings s = run_settings(e, runs[3]);
  EXPECT_EQ(s.duplex, Duplex::HD);
  EXPECT_EQ(s.time_limit_s, 60);
}

TEST(Experiment, ShardsPartitionTheRuns) {
  const auto runs = enumerate_runs(read_experiment(kSource + "/experiments/fig10.json"));
  for (int n : {1, 2, 3, 7}) {
    std::set<std::string> seen;
    std::size_t total = 0;
    for (int i = 1; i <= n; ++i) {
      const auto shard = select_shard(runs, i, n);
      EXPECT_LE(shard.size(), runs.size() / n + 1);
      for (const auto& run : shard) EXPECT_TRUE(seen.insert(run.id).second);
      total += shard.size();
    }
    EXPECT_EQ(total, runs.size());
  }
  EXPECT_EQ(parse_shard("3/10"), (std::pair<int, int>{3, 10}));
  for (const char* bad : {"0/2", "3/2", "1/0", "a/b", "1", "1/2/3", "-1/2", ""}) EXPECT_THROW(parse_shard(bad), InputError) << bad;
}

// The library names fields, never flags (issue 12): the CLI maps "shard" to --shard.
TEST(Experiment, ErrorsNameFieldsNotFlags) {
  try {
    parse_shard("3/2");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems().at(0).path, "shard");
  }
  SweepOptions o;
  o.experiment_path = kTiny;
  o.dir = ::testing::TempDir() + "uavrelay-flags-sweep";
  o.jobs = 0;
  try {
    std::ostringstream log;
    run_sweep(o, log);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems().at(0).path, "jobs");
  }
}

TEST(Experiment, CsvAndJsonRoundTrip) {
  Experiment e = read_experiment(kTiny);
  e.curves[0].name = "odd, \"curve\"\nname";  // quoting
  std::vector<ResultRow> rows;
  for (const auto& run : enumerate_runs(e)) rows.push_back(sample_row(run, e));
  rows[1].served_throughput_mbit = 1e-300;
  rows[2].solve_s = 123456789.125;
  const std::string csv = results_to_csv(rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), results_csv_header());
  for (const char* column : {"figure", "x", "curve", "seed", "duplex", "method", "objective", "K", "served",
                             "served_throughput_mbit", "total_throughput_mbit", "solve_s", "status"})
    EXPECT_NE(std::find(result_columns().begin(), result_columns().end(), column), result_columns().end()) << column;
  const auto back = results_from_csv(csv, "r.csv");
  ASSERT_EQ(back.size(), rows.size());
  EXPECT_EQ(results_to_csv(back), csv);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(back[i].curve, rows[i].curve);
    EXPECT_EQ(back[i].served, rows[i].served);
    EXPECT_EQ(back[i].total_throughput_mbit, rows[i].total_throughput_mbit);  // exact doubles
    EXPECT_EQ(back[i].solve_s, rows[i].solve_s);
    EXPECT_EQ(back[i].throughput_upper_bound_mbit, rows[i].throughput_upper_bound_mbit);  // exact, or both unset
    const ResultRow j = result_from_json_text(result_to_json_text(rows[i]), "result.json");
    EXPECT_EQ(result_csv_line(j), result_csv_line(rows[i]));
    EXPECT_EQ(j.message, rows[i].message);
  }
  EXPECT_EQ(*rows[0].served_percent(), 100.0 * *rows[0].served / 3);
  EXPECT_FALSE(rows[1].served_percent().has_value());
  EXPECT_THROW(results_from_csv("figure,run_id\nfig,x\n", "r.csv"), InputError);
  EXPECT_THROW(results_from_csv(csv + "\"unterminated\n", "r.csv"), InputError);

  // Tables and result.json files from before the bound columns still load, with them unset.
  auto drop_column = [](const std::string& table, const std::string& column) {
    std::istringstream in(table);
    std::string line, out;
    std::size_t at = std::string::npos;
    while (std::getline(in, line)) {
      std::vector<std::string> fields;
      std::string f;
      for (std::istringstream ls(line); std::getline(ls, f, ',');) fields.push_back(f);
      if (at == std::string::npos) at = std::find(fields.begin(), fields.end(), column) - fields.begin();
      fields.erase(fields.begin() + static_cast<std::ptrdiff_t>(at));
      for (std::size_t i = 0; i < fields.size(); ++i) out += (i ? "," : "") + fields[i];
      out += "\n";
    }
    return out;
  };
  std::vector<ResultRow> plain(rows.begin() + 3, rows.begin() + 5);  // unquoted curve names
  for (auto& r : plain) r.curve = "c";
  const std::string old_csv = drop_column(drop_column(results_to_csv(plain), "upper_bound"), "throughput_upper_bound_mbit");
  const auto old_rows = results_from_csv(old_csv, "old.csv");
  ASSERT_EQ(old_rows.size(), 2u);
  EXPECT_FALSE(old_rows[0].upper_bound.has_value());
  EXPECT_FALSE(old_rows[0].throughput_upper_bound_mbit.has_value());
  EXPECT_EQ(old_rows[0].served, plain[0].served);
}

TEST(Experiment, MergeOfShardsEqualsTheWholeSweep) {
  const Experiment e = read_experiment(kTiny);
  const auto runs = enumerate_runs(e);
  const fs::path base = fs::temp_directory_path() / ("uavrelay-test-merge-" + std::to_string(::getpid()));
  write_fake_sweep(base / "whole", e, runs);
  write_fake_sweep(base / "s1", e, select_shard(runs, 1, 2));
  write_fake_sweep(base / "s2", e, select_shard(runs, 2, 2));
  std::ostringstream log;
  MergeOptions whole_opts{{(base / "whole").string()}, (base / "whole-merged").string(), true};
  merge_sweeps(whole_opts, log);
  MergeOptions shard_opts{{(base / "s2").string(), (base / "s1").string()}, (base / "merged").string(), true};
  const MergeSummary summary = merge_sweeps(shard_opts, log);
  EXPECT_EQ(summary.rows, runs.size());
  EXPECT_EQ(summary.missing, 0u);
  EXPECT_EQ(summary.duplicates, 0u);
  const std::string merged = read_text(base / "merged" / "results.csv");
  EXPECT_EQ(merged, read_text(base / "whole-merged" / "results.csv"));
  // In run order, every row once.
  std::vector<ResultRow> expected;
  for (const auto& run : runs) expected.push_back(sample_row(run, e));
  EXPECT_EQ(merged, results_to_csv(expected));
  for (const auto& run : runs) EXPECT_TRUE(fs::exists(base / "merged" / "runs" / run.id / "result.json"));
  EXPECT_EQ(read_text(base / "merged" / "experiment.json"), e.source_text);

  // Another experiment is refused; the output may not be an input.
  Experiment other = experiment_from_json_text(with_field("seeds", "3"));
  write_fake_sweep(base / "other", other, enumerate_runs(other));
  MergeOptions mixed{{(base / "s1").string(), (base / "other").string()}, (base / "mixed").string(), true};
  EXPECT_THROW(merge_sweeps(mixed, log), InputError);
  MergeOptions self{{(base / "s1").string()}, (base / "s1").string(), true};
  EXPECT_THROW(merge_sweeps(self, log), InputError);
  // A shard merged twice counts its rows once.
  MergeOptions twice{{(base / "s1").string(), (base / "s1").string()}, (base / "twice").string(), false};
  const MergeSummary t = merge_sweeps(twice, log);
  EXPECT_EQ(t.rows, select_shard(runs, 1, 2).size());
  EXPECT_EQ(t.duplicates, t.rows);
  EXPECT_EQ(t.missing, runs.size() - t.rows);
  fs::remove_all(base);
}

TEST(Experiment, ScanSkipsUnreadableResultsAndSortsInRunOrder) {
  const Experiment e = read_experiment(kTiny);
  const auto runs = enumerate_runs(e);
  const fs::path dir = fs::temp_directory_path() / ("uavrelay-test-scan-" + std::to_string(::getpid()));
  std::vector<RunSpec> reversed(runs.rbegin(), runs.rend());
  write_fake_sweep(dir, e, reversed);
  // A half-written result (impossible with write_file_atomic, but a disk may do anything).
  std::ofstream(dir / "runs" / runs[2].id / "result.json") << "{\"figure\": \"tiny\", \"run_";
  // A temporary file left by a killed writer is no result.
  fs::create_directories(dir / "runs" / "x=999_curve=short_method=sca_duplex=fd_seed=1");
  std::ofstream(dir / "runs" / "x=999_curve=short_method=sca_duplex=fd_seed=1" / "result.json.tmp.42") << "{}";
  std::vector<std::string> skipped;
  auto rows = scan_results(dir.string(), &skipped);
  EXPECT_EQ(rows.size(), runs.size() - 1);
  EXPECT_EQ(skipped.size(), 1u);
  sort_results(e, rows);
  std::vector<std::string> ids;
  for (const auto& r : rows) ids.push_back(r.run_id);
  std::vector<std::string> expected;
  for (const auto& run : runs)
    if (run.index != 2) expected.push_back(run.id);
  EXPECT_EQ(ids, expected);
  fs::remove_all(dir);
}

TEST(Experiment, ExecuteRunWritesScenarioPlanAndResult) {
  const Experiment e = read_experiment(kTiny);
  const auto runs = enumerate_runs(e);
  const fs::path dir = fs::temp_directory_path() / ("uavrelay-test-run-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "plan.json") << "stale";  // from a run cut off earlier
  const ResultRow row = execute_run(e, runs[0], dir.string());
  EXPECT_EQ(row.run_id, runs[0].id);
  EXPECT_EQ(row.devices, 3);
  EXPECT_EQ(row.figure, "tiny");
  EXPECT_EQ(row.x, "150");
  EXPECT_EQ(row.seed, 1u);
  const Scenario scenario = read_scenario((dir / "scenario.json").string());
  EXPECT_EQ(scenario.num_devices(), 3);
  EXPECT_DOUBLE_EQ(scenario.cache_bits, 150e6);
  const ResultRow stored = result_from_json_text(read_text(dir / "result.json"));
  EXPECT_EQ(result_csv_line(stored), result_csv_line(row));
  if (row.certified) {
    const Plan plan = read_plan((dir / "plan.json").string());
    const Evaluation ev = evaluate(scenario, plan);
    EXPECT_TRUE(ev.valid);
    EXPECT_EQ(ev.served, *row.served);
  } else {
    EXPECT_FALSE(fs::exists(dir / "plan.json"));
  }
  fs::remove_all(dir);
}

// ---- Experiments on scenario files; solver settings and scenario fields as parameters ----

namespace {

const std::string kDrop1 = kSource + "/tests/fixtures/sweep-drop1.scenario.json";
const std::string kDrop2 = kSource + "/tests/fixtures/sweep-drop2.scenario.json";

// A folder holding copies of the two drop fixtures (a.json, b.json) and `experiment` as
// exp.json, so that relative scenario paths are tested from the experiment file's folder.
fs::path scenario_experiment_dir(const std::string& name, const std::string& experiment) {
  const fs::path dir = fs::temp_directory_path() / ("uavrelay-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "own");
  fs::copy_file(kDrop1, dir / "own" / "a.json");
  fs::copy_file(kDrop2, dir / "own" / "b.json");
  std::ofstream(dir / "own" / "exp.json") << experiment;
  return dir;
}

// A small experiment on the two drops: `fields` are extra top-level members.
// A JSON object may not repeat a key, so the default "solver" object is left out where
// `fields` brings its own.
std::string own_experiment(const std::string& fields) {
  const bool own_solver = fields.find("\"solver\"") != std::string::npos;
  return R"({"format": "uavrelay-experiment/1", "figure": "own", "methods": ["sca"], "duplex": ["fd"], )" +
         std::string(own_solver ? "" : R"("solver": {"time_limit_s": 20}, )") + fields + "}";
}

// Every problem of reading and checking `experiment` (in a folder with a.json and b.json).
std::string problems_of_own(const std::string& experiment) {
  const fs::path dir = scenario_experiment_dir("own-problems", experiment);
  std::string out;
  try {
    const Experiment e = read_experiment((dir / "own" / "exp.json").string());
    for (const auto& p : check_experiment(e)) out += p.to_string() + "\n";
  } catch (const InputError& error) {
    out = error.what();
  }
  fs::remove_all(dir);
  return out;
}

std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + needle.size())) ++n;
  return n;
}

}  // namespace

TEST(ExperimentOnScenarioFiles, EachFileIsOneDropAndFieldsApplyToTheFileRead) {
  const fs::path dir = scenario_experiment_dir(
      "own-read", own_experiment(R"("scenarios": ["a.json", "b.json"], "set": {"uav.power_dbm": 20},
                                    "x": {"param": "cache_mbit", "values": [5, 400]},
                                    "curves": [{"name": "lo", "set": {"devices.data_mbit": 12}}])"));
  const Experiment e = read_experiment((dir / "own" / "exp.json").string());
  ASSERT_EQ(e.scenario_files.size(), 2u);
  EXPECT_EQ(e.scenario_files[1].path, "b.json");
  EXPECT_EQ(e.scenario_files[1].read_from, (dir / "own" / "b.json").lexically_normal().string());
  EXPECT_EQ(e.scenario_files[0].hash.rfind("fnv1a64:", 0), 0u);
  EXPECT_NE(e.scenario_files[0].hash, e.scenario_files[1].hash);
  EXPECT_EQ(e.x_target, ParamTarget::Scenario);
  EXPECT_EQ(e.seeds, (std::vector<std::uint64_t>{1, 2}));  // one seed per file
  EXPECT_TRUE(check_experiment(e).empty());
  const auto runs = enumerate_runs(e);
  ASSERT_EQ(runs.size(), 4u);
  const Scenario file_b = read_scenario(kDrop2);
  const Scenario s = run_scenario(e, runs[3]);  // x = 400, seed 2 = b.json
  EXPECT_EQ(runs[3].seed, 2u);
  EXPECT_EQ(s.name, file_b.name);
  EXPECT_DOUBLE_EQ(s.cache_bits, 400e6);
  EXPECT_NEAR(s.uav_power_w, 0.1, 1e-12);  // 20 dBm; the conversion rounds to 12 digits
  for (const auto& d : s.devices) EXPECT_DOUBLE_EQ(d.data_bits, 12e6);
  // What is not set stays as in the file.
  EXPECT_EQ(s.slots, file_b.slots);
  EXPECT_EQ(s.devices.size(), file_b.devices.size());
  EXPECT_DOUBLE_EQ(s.devices[0].position_m.x, file_b.devices[0].position_m.x);
  // The run's scenario says where it came from.
  const auto derived = json_io::Json::parse(s.extra_json.at("derived_from"));
  EXPECT_EQ(derived["file"], "b.json");
  EXPECT_EQ(derived["hash"], e.scenario_files[1].hash);
  EXPECT_EQ(derived["set"]["uav.cache_mbit"], 400);
  // The canonical form depends on the files' content, not where they are.
  fs::create_directories(dir / "moved");
  fs::copy_file(dir / "own" / "a.json", dir / "moved" / "a.json");
  fs::copy_file(dir / "own" / "b.json", dir / "moved" / "b.json");
  fs::copy_file(dir / "own" / "exp.json", dir / "moved" / "exp.json");
  EXPECT_EQ(experiment_canonical_json(read_experiment((dir / "moved" / "exp.json").string())),
            experiment_canonical_json(e));
  std::ofstream(dir / "moved" / "b.json", std::ios::app) << "\n";  // same scenario, other bytes
  EXPECT_NE(experiment_canonical_json(read_experiment((dir / "moved" / "exp.json").string())),
            experiment_canonical_json(e));
  fs::remove_all(dir);
}

TEST(ExperimentOnScenarioFiles, SweepWithASolverSettingAsXRecordsIt) {
  // One fixed scenario; x = max_iterations: 1 iteration stops on the limit, 80 do not.
  const fs::path dir = scenario_experiment_dir(
      "own-solver-x", own_experiment(R"("scenario": "a.json", "set": {"cache_mbit": 60, "compute_bound": false},
                                        "x": {"param": "max_iterations", "values": [1, 80]})"));
  const Experiment e = read_experiment((dir / "own" / "exp.json").string());
  EXPECT_EQ(e.x_target, ParamTarget::Solver);
  EXPECT_EQ(e.seeds, (std::vector<std::uint64_t>{1}));
  // compute_bound, given in "set", is a solver setting: moved to solver_set.
  EXPECT_EQ(e.set, (KeyValues{{"cache_mbit", "60"}}));
  EXPECT_EQ(e.solver_set, (KeyValues{{"compute_bound", "false"}}));
  const auto runs = enumerate_runs(e);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(run_settings(e, runs[0]).max_iterations, 1);
  EXPECT_EQ(run_settings(e, runs[1]).max_iterations, 80);
  SweepOptions o;
  o.experiment_path = (dir / "own" / "exp.json").string();
  o.dir = (dir / "sweep").string();
  o.jobs = 2;
  std::ostringstream log;
  const SweepSummary summary = run_sweep(o, log);
  EXPECT_EQ(summary.ran, 2u) << log.str();
  const auto rows = results_from_csv(read_text(dir / "sweep" / "results.csv"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].x_param, "max_iterations");
  EXPECT_EQ(rows[0].x, "1");
  EXPECT_EQ(rows[0].status, "iteration-limit");
  EXPECT_NE(rows[1].status, "iteration-limit");
  EXPECT_FALSE(rows[0].upper_bound.has_value());  // compute_bound = false applied
  for (std::size_t i = 0; i < 2; ++i) {
    ASSERT_TRUE(rows[i].certified) << rows[i].message;
    const fs::path run_dir = dir / "sweep" / "runs" / rows[i].run_id;
    const Plan plan = read_plan((run_dir / "plan.json").string());
    const auto provenance = json_io::Json::parse(plan.provenance_json);
    EXPECT_EQ(provenance["settings"]["max_iterations"], i == 0 ? 1 : 80);
    EXPECT_EQ(provenance["settings"]["set"]["max_iterations"], rows[i].x);
    EXPECT_EQ(provenance["scenario_file"]["path"], "a.json");
    EXPECT_EQ(provenance["scenario_file"]["hash"], e.scenario_files[0].hash);
    // The run's scenario is the file with cache_mbit 60, and the plan passes on it.
    const Scenario s = read_scenario((run_dir / "scenario.json").string());
    EXPECT_DOUBLE_EQ(s.cache_bits, 60e6);
    EXPECT_TRUE(evaluate(s, plan).valid);
  }
  // The folder keeps the experiment with its copy of the file: a merge reads it alone.
  EXPECT_EQ(read_text(dir / "sweep" / "scenarios" / "1-a.json"), read_text(kDrop1));
  const Experiment stored = read_experiment((dir / "sweep" / "experiment.json").string());
  EXPECT_EQ(stored.scenario_files.at(0).path, "scenarios/1-a.json");
  EXPECT_EQ(experiment_canonical_json(stored), experiment_canonical_json(e));
  EXPECT_EQ(experiment_record_json_text(stored), read_text(dir / "sweep" / "experiment.json"));  // a fixed point
  fs::remove_all(dir);
}

TEST(ExperimentOnScenarioFiles, SweepWithAScenarioFieldAsXAndAChangedFileOnResume) {
  const fs::path dir = scenario_experiment_dir(
      "own-field-x", own_experiment(R"("scenarios": ["a.json", "b.json"],
                                       "x": {"param": "uav.cache_mbit", "values": [5, 400]})"));
  SweepOptions o;
  o.experiment_path = (dir / "own" / "exp.json").string();
  o.dir = (dir / "sweep").string();
  o.jobs = 2;
  std::ostringstream log;
  EXPECT_EQ(run_sweep(o, log).ran, 4u) << log.str();
  const auto rows = results_from_csv(read_text(dir / "sweep" / "results.csv"));
  ASSERT_EQ(rows.size(), 4u);
  // With a 5 Mbit cache the bound proves that no device can be served; with 400 all 4 are.
  for (const auto& row : rows) {
    EXPECT_EQ(row.status, "optimal") << row.run_id;
    ASSERT_TRUE(row.served.has_value()) << row.run_id;
    EXPECT_EQ(*row.served, row.x == "5" ? 0 : 4) << row.run_id;
    const Scenario s = read_scenario((dir / "sweep" / "runs" / row.run_id / "scenario.json").string());
    EXPECT_DOUBLE_EQ(s.cache_bits, row.x == "5" ? 5e6 : 400e6);
    EXPECT_EQ(s.name, read_scenario(row.seed == 1 ? kDrop1 : kDrop2).name);
  }
  // Resumed with the same files: nothing to do. With b.json changed: refused, naming it.
  EXPECT_EQ(run_sweep(o, log).ran, 0u);
  std::ofstream(dir / "own" / "b.json", std::ios::app) << "\n";
  try {
    run_sweep(o, log);
    ADD_FAILURE() << "a changed scenario file was not refused";
  } catch (const InputError& error) {
    ASSERT_EQ(error.problems().size(), 1u);
    EXPECT_EQ(error.problems()[0].path, o.experiment_path + ": scenarios[1]");
    EXPECT_NE(error.problems()[0].message.find("changed since the sweep"), std::string::npos);
  }
  // A merge of the folder brings the copies along; the merged folder reads alone.
  MergeOptions m{{o.dir}, (dir / "merged").string(), false};
  EXPECT_EQ(merge_sweeps(m, log).rows, 4u);
  EXPECT_EQ(read_text(dir / "merged" / "scenarios" / "2-b.json"), read_text(kDrop2));
  EXPECT_EQ(read_experiment((dir / "merged" / "experiment.json").string()).scenario_files.size(), 2u);
  fs::remove_all(dir);
}

TEST(ExperimentOnScenarioFiles, APresetAndScenarioFilesTogetherAreRefusedByName) {
  const std::string p = problems_of_own(own_experiment(R"("preset": "paper-default", "scenario": "a.json")"));
  EXPECT_NE(p.find("scenario: give one of \"preset\", \"scenario\" and \"scenarios\""), std::string::npos) << p;
  const std::string q = problems_of_own(own_experiment(R"("scenario": "a.json", "scenarios": ["b.json"])"));
  EXPECT_NE(q.find("scenarios: give one of"), std::string::npos) << q;
  const std::string none = problems_of_own(own_experiment(R"("seeds": 1)"));
  EXPECT_NE(none.find("preset: missing: give a generator preset, or scenario files"), std::string::npos) << none;
}

TEST(ExperimentOnScenarioFiles, AMissingOrInvalidScenarioFileIsNamedByItsField) {
  const std::string missing = problems_of_own(own_experiment(R"("scenarios": ["a.json", "nope.json"])"));
  EXPECT_NE(missing.find("scenarios[1]: "), std::string::npos) << missing;
  EXPECT_NE(missing.find("nope.json: cannot open file for reading"), std::string::npos) << missing;
  const std::string invalid =
      problems_of_own(own_experiment("\"scenario\": \"" + kSource + "/tests/fixtures/negative-data.scenario.json\""));
  EXPECT_NE(invalid.find("scenario: in "), std::string::npos) << invalid;
  EXPECT_NE(invalid.find("data_mbit"), std::string::npos) << invalid;
  const std::string twice = problems_of_own(own_experiment(R"("scenarios": ["a.json", "./a.json"])"));
  EXPECT_NE(twice.find("scenarios[1]: the same file as scenarios[0]"), std::string::npos) << twice;
  EXPECT_NE(problems_of_own(own_experiment(R"("scenarios": [])")).find("scenarios: must list at least one"),
            std::string::npos);
}

TEST(ExperimentOnScenarioFiles, AnUnknownXParamIsNamedOnceAtXParam) {
  // Before: "x.values[0]: unknown key" and "x.values[1]: unknown key", naming the values.
  const std::string preset = problems_of_own(
      own_experiment(R"("preset": "paper-default", "x": {"param": "no_such_param", "values": [1, 2]})"));
  EXPECT_EQ(count_of(preset, "\n"), 0u) << preset;  // one problem
  EXPECT_EQ(preset.rfind("x.param: unknown parameter \"no_such_param\": neither a generator key", 0), 0u) << preset;
  EXPECT_EQ(preset.find("x.values"), std::string::npos) << preset;
  // A generator key in an experiment on scenario files says so.
  const std::string files =
      problems_of_own(own_experiment(R"("scenario": "a.json", "x": {"param": "K", "values": [3, 4]})"));
  EXPECT_EQ(files.rfind("x.param: unknown parameter \"K\": neither a scenario field", 0), 0u) << files;
  EXPECT_NE(files.find("it is a generator key"), std::string::npos) << files;
  EXPECT_EQ(count_of(files, "x.param"), 1u) << files;
}

TEST(ExperimentOnScenarioFiles, ASolverSettingIsAnXAxisOfAPresetExperimentToo) {
  // The issue's case: x.param "penalty_max" on a preset.
  const Experiment e = experiment_from_json_text(
      with_field("x", R"({"param": "penalty_max", "values": [5, 20]})"), "test.json");
  EXPECT_EQ(e.x_target, ParamTarget::Solver);
  EXPECT_TRUE(check_experiment(e).empty());
  const auto runs = enumerate_runs(e);
  EXPECT_DOUBLE_EQ(run_settings(e, runs.front()).penalty_max, 5);
  EXPECT_DOUBLE_EQ(run_settings(e, runs.back()).penalty_max, 20);
  // ... and the generator does not get it.
  for (const auto& [key, value] : run_generator_request(e, runs.front()).overrides) EXPECT_NE(key, "penalty_max");
}

TEST(ExperimentOnScenarioFiles, ABadSolverSettingValueOnXNamesTheValue) {
  const std::string p = problems_of_own(
      own_experiment(R"("scenario": "a.json", "x": {"param": "penalty_max", "values": [0.5, 20, -1]})"));
  // 0.5 < penalty_initial 1; -1 < 0: each named by its x value, 20 not at all.
  EXPECT_NE(p.find("x.values[0]: penalty_max: must be >= penalty_initial"), std::string::npos) << p;
  EXPECT_NE(p.find("x.values[2]: penalty_max: must be >= 0"), std::string::npos) << p;
  EXPECT_EQ(p.find("x.values[1]"), std::string::npos) << p;
  EXPECT_EQ(p.find("solver:"), std::string::npos) << p;
  // A base that only x makes valid is no problem: penalty_initial 20 needs penalty_max >= 20.
  EXPECT_EQ(problems_of_own(own_experiment(R"("scenario": "a.json", "solver": {"set": {"penalty_initial": 20}},
                                              "x": {"param": "penalty_max", "values": [30, 40]})")),
            "");
}

TEST(ExperimentOnScenarioFiles, ABadScenarioFieldValueNamesTheExperimentField) {
  const std::string x = problems_of_own(
      own_experiment(R"("scenario": "a.json", "x": {"param": "cache_mbit", "values": [-1, 20]})"));
  EXPECT_NE(x.find("x.values[0]: uav.cache_mbit: must be >= 0, got -1"), std::string::npos) << x;
  EXPECT_EQ(x.find("x.values[1]"), std::string::npos) << x;
  const std::string slots =
      problems_of_own(own_experiment(R"("scenario": "a.json", "x": {"param": "slots", "values": [16.5]})"));
  EXPECT_NE(slots.find("x.values[0]: slots: expected an integer, got number 16.5"), std::string::npos) << slots;
  const std::string curve = problems_of_own(own_experiment(
      R"("scenario": "a.json", "curves": [{"name": "c", "set": {"devices.power_dbm": "loud"}}])"));
  EXPECT_NE(curve.find("curves[0].set.devices.power_dbm: a scenario field takes a number, got \"loud\""),
            std::string::npos)
      << curve;
  const std::string unknown =
      problems_of_own(own_experiment(R"("scenario": "a.json", "set": {"uav.colour": 3})"));
  EXPECT_EQ(unknown.rfind("set.uav.colour: unknown parameter", 0), 0u) << unknown;
}

TEST(ExperimentOnScenarioFiles, ASolverSettingInSetIsCheckedAndNamedThere) {
  const std::string bad =
      problems_of_own(own_experiment(R"("scenario": "a.json", "set": {"served_margin": "lots"})"));
  EXPECT_EQ(bad.rfind("set.served_margin: ", 0), 0u) << bad;
  const std::string twice = problems_of_own(own_experiment(
      R"("scenario": "a.json", "set": {"penalty_max": 5}, "solver": {"set": {"penalty_max": 6}})"));
  EXPECT_NE(twice.find("set.penalty_max: also given as solver.set.penalty_max"), std::string::npos) << twice;
  const std::string own = problems_of_own(own_experiment(R"("scenario": "a.json", "set": {"duplex": "hd"})"));
  EXPECT_NE(own.find("set.duplex: is given by the experiment's"), std::string::npos) << own;
  const std::string curve_x = problems_of_own(own_experiment(
      R"("scenario": "a.json", "x": {"param": "penalty_max", "values": [5]},
         "curves": [{"name": "c", "solver_set": {"penalty_max": 7}}])"));
  EXPECT_NE(curve_x.find("curves[0].solver_set.penalty_max: is the x axis parameter"), std::string::npos) << curve_x;
}

TEST(ExperimentOnScenarioFiles, SeedsThatNameNoFileAreRefused) {
  const std::string count = problems_of_own(own_experiment(R"("scenario": "a.json", "seeds": 3)"));
  EXPECT_NE(count.find("seeds: must be <= 1: seed 2 names no scenario file"), std::string::npos) << count;
  const std::string list = problems_of_own(own_experiment(R"("scenarios": ["a.json", "b.json"], "seeds": [2, 5])"));
  EXPECT_NE(list.find("seeds[1]: seed 5 names no scenario file"), std::string::npos) << list;
  EXPECT_EQ(list.find("seeds[0]"), std::string::npos) << list;
  // A subset of the files is fine (the second drop alone); --seeds beyond the files is refused.
  EXPECT_EQ(problems_of_own(own_experiment(R"("scenarios": ["a.json", "b.json"], "seeds": [2])")), "");
  const fs::path dir = scenario_experiment_dir("own-seeds", own_experiment(R"("scenario": "a.json")"));
  SweepOptions o;
  o.experiment_path = (dir / "own" / "exp.json").string();
  o.dir = (dir / "sweep").string();
  o.seeds = 2;
  o.dry_run = true;
  std::ostringstream log;
  try {
    run_sweep(o, log);
    ADD_FAILURE() << "seeds 1..2 of one scenario file were not refused";
  } catch (const InputError& error) {
    ASSERT_EQ(error.problems().size(), 1u);
    EXPECT_EQ(error.problems()[0].path, "seeds");
  }
  // The file's own "seeds" is named as the file's field, never as the option (--seeds).
  std::ofstream(dir / "own" / "exp.json") << own_experiment(R"("scenario": "a.json", "seeds": 3)");
  o.seeds.reset();
  try {
    run_sweep(o, log);
    ADD_FAILURE() << "seeds 1..3 of one scenario file were not refused";
  } catch (const InputError& error) {
    ASSERT_EQ(error.problems().size(), 1u);
    EXPECT_EQ(error.problems()[0].path, o.experiment_path + ": seeds");
  }
  fs::remove_all(dir);
}

TEST(Results, TheOldNameOfSubproblemIterationsIsStillRead) {
  // Committed results (docs/results/*.csv) and run folders from before the rename name the
  // column ipopt_iterations.
  const std::string csv =
      "figure,run_id,x_param,x,curve,label,method,duplex,objective,seed,K,certified,served,served_percent,"
      "served_throughput_mbit,total_throughput_mbit,min_served,status,sca_iterations,ipopt_iterations,solve_s,wall_s\n"
      "fig5,r1,cache_mbit,100,c,C,sca,fd,max-served,1,20,true,5,25.0,71.5,71.5,5,optimal,15,477,1.1,1.2\n";
  const std::vector<ResultRow> rows = results_from_csv(csv, "old.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].subproblem_iterations, 477);
  EXPECT_EQ(rows[0].sca_iterations, 15);
  // Written back under the new name.
  EXPECT_NE(results_to_csv(rows).find(",subproblem_iterations,"), std::string::npos);
  std::string json = result_to_json_text(rows[0]);
  const std::size_t at = json.find("subproblem_iterations");
  ASSERT_NE(at, std::string::npos);
  json.replace(at, std::string("subproblem_iterations").size(), "ipopt_iterations");
  EXPECT_EQ(result_from_json_text(json, "old result.json").subproblem_iterations, 477);
  // Every committed figure table still loads.
  for (const char* fig : {"fig5", "fig7", "fig10", "fig11"}) {
    const std::string path = std::string(UAVRELAY_SOURCE_DIR) + "/docs/results/" + fig + ".csv";
    std::vector<ResultRow> committed;
    ASSERT_NO_THROW(committed = results_from_csv(read_text(path), path)) << path;
    ASSERT_FALSE(committed.empty()) << path;
    EXPECT_GT(committed.front().subproblem_iterations, 0) << path;
  }
}
