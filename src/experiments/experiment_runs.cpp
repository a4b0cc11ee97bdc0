// The runs of an experiment (docs/EXPERIMENTS.md): their enumeration with stable ids, shards,
// the generator request, solver settings and scenario of each run, the check before a sweep,
// and the record a sweep folder keeps. The parsing of experiment files: experiment.cpp.
#include <algorithm>
#include <filesystem>

#include "model/json_io.hpp"
#include "model/text_number.hpp"
#include "experiments/internals.hpp"
#include "uavrelay/experiment.hpp"

namespace uavrelay {

namespace {

using json_io::FieldReader;
using json_io::index_path;
using json_io::Json;
using json_io::member_path;

namespace fs = std::filesystem;

// Defined with run_scenario below, used by check_experiment.
void check_scenario_file_runs(const Experiment& e, std::vector<InputProblem>& problems);
void check_solver_axis(const Experiment& e, std::vector<InputProblem>& problems);

}  // namespace

std::string method_label(Method method, Duplex duplex) {
  const std::string d = duplex == Duplex::FD ? "FD" : "HD";
  switch (method) {
    case Method::SCA: return d;
    case Method::FixedTrajectory: return "B" + d + "1";
    case Method::FixedResources: return "B" + d + "2";
  }
  return std::string(to_string(method)) + "-" + to_string(duplex);
}

std::string run_method_label(const Experiment& e, const RunSpec& run) {
  if (!e.fleet) return method_label(run.method, run.duplex);
  return run.method_name + "-" + to_string(run.duplex);
}

std::string make_run_id(const std::string& x, const std::string& curve, const std::string& method, Duplex duplex,
                        std::uint64_t seed) {
  std::string id;
  if (!x.empty()) id += "x=" + sanitize_id_part(x) + "_";
  if (!curve.empty()) id += "curve=" + sanitize_id_part(curve) + "_";
  id += "method=" + method + "_duplex=" + to_string(duplex) + "_seed=" + std::to_string(seed);
  return id;
}

std::string make_run_id(const std::string& x, const std::string& curve, Method method, Duplex duplex,
                        std::uint64_t seed) {
  return make_run_id(x, curve, std::string(to_string(method)), duplex, seed);
}

namespace {

// Whether curve `ci` runs the experiment's method `mi` (a curve's "methods", by name).
bool curve_runs_method(const Experiment& e, std::size_t ci, std::size_t mi) {
  const auto& only = e.curves[ci].method_names;
  return only.empty() || std::find(only.begin(), only.end(), e.method_names[mi]) != only.end();
}

}  // namespace

std::size_t count_runs(const Experiment& e) {
  std::size_t per_seed = 0;
  for (std::size_t ci = 0; ci < e.curves.size(); ++ci)
    for (std::size_t mi = 0; mi < e.methods.size(); ++mi)
      if (curve_runs_method(e, ci, mi)) per_seed += e.duplexes.size();
  return per_seed * e.x_texts.size() * e.seeds.size();
}

std::string too_many_runs_problem(const Experiment& e) {
  const std::size_t runs = count_runs(e);
  if (runs <= kMaxExperimentRuns) return "";
  const std::size_t per_seed = runs / e.seeds.size();
  return std::to_string(e.seeds.size()) + " seeds make " + std::to_string(runs) + " runs (" +
         std::to_string(per_seed) + " per seed); an experiment has at most " + std::to_string(kMaxExperimentRuns) +
         " runs, so at most " + std::to_string(kMaxExperimentRuns / per_seed) + " seeds of this one";
}

std::vector<RunSpec> enumerate_runs(const Experiment& e) {
  std::vector<RunSpec> runs;
  for (std::size_t xi = 0; xi < e.x_texts.size(); ++xi)
    for (std::size_t ci = 0; ci < e.curves.size(); ++ci)
      for (std::size_t mi = 0; mi < e.methods.size(); ++mi) {
        if (!curve_runs_method(e, ci, mi)) continue;
        for (std::size_t di = 0; di < e.duplexes.size(); ++di)
          for (std::uint64_t seed : e.seeds) {
            RunSpec run;
            run.index = runs.size();
            run.x_index = xi, run.curve_index = ci, run.method_index = mi, run.duplex_index = di;
            run.x = e.x_texts[xi];
            run.curve = e.curves[ci].name;
            run.method = e.methods[mi];
            run.method_name = e.method_names[mi];
            run.duplex = e.duplexes[di];
            run.seed = seed;
            run.id = make_run_id(run.x, run.curve, run.method_name, run.duplex, seed);
            runs.push_back(std::move(run));
          }
      }
  return runs;
}

std::vector<RunSpec> select_shard(const std::vector<RunSpec>& runs, int index, int count) {
  if (count < 1 || index < 1 || index > count)
    throw InputError({{"shard", "expected I/N with 1 <= I <= N, got " + std::to_string(index) + "/" + std::to_string(count)}});
  std::vector<RunSpec> out;
  for (const auto& run : runs)
    if (run.index % static_cast<std::size_t>(count) == static_cast<std::size_t>(index - 1)) out.push_back(run);
  return out;
}

std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  auto whole = [](const std::string& s, int& out) {
    if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
      return false;
    out = std::stoi(s);
    return true;
  };
  int i = 0, n = 0;
  if (slash == std::string::npos || !whole(text.substr(0, slash), i) || !whole(text.substr(slash + 1), n) || n < 1 ||
      i < 1 || i > n)
    throw InputError({{"shard", "expected I/N with 1 <= I <= N (e.g. 3/10), got \"" + text + "\""}});
  return {i, n};
}

GeneratorRequest run_generator_request(const Experiment& e, const RunSpec& run) {
  GeneratorRequest request;
  request.preset = e.preset;
  request.seed = run.seed;
  request.overrides = e.set;
  const ExperimentCurve& curve = e.curves.at(run.curve_index);
  request.overrides.insert(request.overrides.end(), curve.set.begin(), curve.set.end());
  if (!e.x_param.empty() && e.x_target == ParamTarget::Generator) request.overrides.emplace_back(e.x_param, run.x);
  return request;
}

Settings run_settings(const Experiment& e, const RunSpec& run) {
  SettingsRequest request;
  request.duplex = run.duplex;
  request.method = run.method;
  request.objective = e.objective;
  request.time_limit_s = e.time_limit_s;
  for (const auto& [k, v] : e.solver_set) request.set.emplace_back(k, v);
  for (const auto& [k, v] : e.curves.at(run.curve_index).solver_set) request.set.emplace_back(k, v);
  if (!e.x_param.empty() && e.x_target == ParamTarget::Solver) request.set.emplace_back(e.x_param, run.x);
  return build_settings(request);
}

std::vector<InputProblem> check_experiment(const Experiment& e) {
  std::vector<InputProblem> problems;
  if (e.seeds.empty()) {
    problems.push_back({"seeds", "no seeds"});
    return problems;
  }
  if (const std::string too_many = too_many_runs_problem(e); !too_many.empty()) {
    problems.push_back({"seeds", too_many});
    return problems;
  }
  // Run ids name folders (runs/<id>/) and the figure names files (figures/<figure>-summary.csv):
  // each must fit a file name (255 bytes), which the dry run must already say.
  constexpr std::size_t kMaxFileName = 255;
  const std::uint64_t largest_seed = *std::max_element(e.seeds.begin(), e.seeds.end());
  if (e.figure.size() + std::string("-summary.csv").size() > kMaxFileName)
    problems.push_back({"figure", "too long for a file name (" + std::to_string(e.figure.size()) +
                                      " bytes; figures/<figure>-summary.csv must fit in " +
                                      std::to_string(kMaxFileName) + ")"});
  for (std::size_t ci = 0; ci < e.curves.size(); ++ci) {
    std::size_t longest = 0;
    for (const std::string& x : e.x_texts.empty() ? std::vector<std::string>{""} : e.x_texts)
      for (const std::string& m : e.method_names)
        for (Duplex d : e.duplexes)
          longest = std::max(longest, make_run_id(x, e.curves[ci].name, m, d, largest_seed).size());
    if (longest > kMaxFileName)
      problems.push_back({member_path(index_path("curves", ci), "name"),
                          "too long for a file name: run ids (folders runs/<run id>/) with it are up to " +
                              std::to_string(longest) + " bytes, at most " + std::to_string(kMaxFileName)});
  }
  check_scenario_file_runs(e, problems);
  // Generator: every (x, curve) for the first seed; a problem names the field that set the key.
  for (std::size_t xi = 0; xi < e.x_texts.size() && e.scenario_files.empty(); ++xi)
    for (std::size_t ci = 0; ci < e.curves.size(); ++ci) {
      RunSpec run;
      run.x_index = xi, run.curve_index = ci, run.x = e.x_texts[xi], run.seed = e.seeds.front();
      try {
        if (e.fleet)
          (void)generate_fleet_scenario(run_generator_request(e, run));
        else
          (void)generate_scenario(run_generator_request(e, run));
      } catch (const InputError& error) {
        for (const auto& p : error.problems()) {
          std::string where;
          const std::string prefix = "set.";
          if (p.path.rfind(prefix, 0) == 0) {
            const std::string key = p.path.substr(prefix.size());
            if (key == e.x_param)
              where = index_path("x.values", xi);
            else if (has_key(e.curves[ci].set, key))
              where = member_path(member_path(index_path("curves", ci), "set"), key);
            else if (has_key(e.set, key))
              where = member_path("set", key);
          }
          InputProblem problem = p;
          if (where.empty())
            where = "preset " + e.preset + (e.x_param.empty() ? "" : ", x = " + e.x_texts[xi]) +
                    (e.curves[ci].name.empty() ? "" : ", curve " + e.curves[ci].name);
          else
            problem.path.clear();  // `where` names the same key, as the file spells it
          add_prefixed(problems, {problem}, where);
        }
      }
    }
  // Solver settings of every curve, method and duplex.
  for (std::size_t ci = 0; ci < e.curves.size(); ++ci)
    for (Method m : e.methods)
      for (Duplex d : e.duplexes) {
        Settings s;
        // Say which field: apply them one group at a time.
        try {
          s = Settings{};
          s.duplex = d, s.method = m, s.objective = e.objective, s.time_limit_s = e.time_limit_s;
          for (const auto& [k, v] : e.solver_set) {
            try {
              apply_setting(s, k, v);
            } catch (const InputError& error) {
              add_prefixed(problems, error.problems(), member_path("solver.set", k));
            }
          }
          for (const auto& [k, v] : e.curves[ci].solver_set) {
            try {
              apply_setting(s, k, v);
            } catch (const InputError& error) {
              add_prefixed(problems, error.problems(), member_path(member_path(index_path("curves", ci), "solver_set"), k));
            }
          }
        } catch (const std::exception& error) {
          problems.push_back({"solver", error.what()});
        }
        // (with a solver setting as x, check_solver_axis validates the settings with each x)
        for (const auto& bad : e.x_target == ParamTarget::Solver ? std::vector<std::string>{} : s.validate()) {
          InputProblem p{"solver", bad};
          if (std::none_of(problems.begin(), problems.end(),
                           [&](const InputProblem& o) { return o.path == p.path && o.message == p.message; }))
            problems.push_back(p);
        }
      }
  check_solver_axis(e, problems);
  return problems;
}

// ---- The runs of experiments on scenario files ----

const std::vector<ScenarioField>& scenario_fields() {
  static const std::vector<ScenarioField> fields = {
      {"slots", "N", "number of slots N (every device window must stay inside it)"},
      {"slot_s", "", "slot length delta (s)"},
      {"uav.altitude_m", "altitude_m", "UAV altitude H (m)"},
      {"uav.max_speed_mps", "max_speed_mps", "UAV maximum speed V (m/s)"},
      {"uav.power_dbm", "uav_power_dbm", "UAV power cap P_U (dBm)"},
      {"uav.cache_mbit", "cache_mbit", "UAV cache C (Mbit)"},
      {"channel.bandwidth_hz", "bandwidth_hz", "bandwidth B (Hz); the file's noise_dbm stays as written"},
      {"channel.noise_dbm", "noise_dbm", "noise power over B (dBm)"},
      {"channel.ref_gain_db", "ref_gain_db", "channel gain at 1 m omega_0 (dB)"},
      {"channel.pathloss_exponent", "pathloss_exponent", "path-loss exponent alpha"},
      {"channel.rsi_db", "rsi_db", "residual self-interference rho_RSI (dB)"},
      {"channel.rician_k_db", "rician_k_db", "Rician factor G (dB; simulation only)"},
      {"channel.rate_threshold_mbps", "rate_threshold_mbps", "minimum uplink rate of a served device (Mbit/s)"},
      {"devices.data_mbit", "", "S_k of every device (Mbit)"},
      {"devices.power_dbm", "device_power_dbm", "power cap P_k of every device (dBm)"},
  };
  return fields;
}

namespace {

// One scenario field a run sets, and the experiment field that sets it.
struct FieldSetting {
  const ScenarioField* field;
  std::string value;
  std::string origin;  // "set.cache_mbit", "curves[1].set.uav.power_dbm", "x.values[2]"
};

// The scenario fields of one (curve, x) in the order they apply: the experiment's, the
// curve's, then x (a later one wins).
std::vector<FieldSetting> scenario_field_settings(const Experiment& e, std::size_t curve_index, std::size_t x_index,
                                                  const std::string& x) {
  std::vector<FieldSetting> out;
  for (const auto& [k, v] : e.set)
    if (const ScenarioField* f = find_scenario_field(k)) out.push_back({f, v, member_path("set", k)});
  const std::string curve_path = member_path(index_path("curves", curve_index), "set");
  for (const auto& [k, v] : e.curves.at(curve_index).set)
    if (const ScenarioField* f = find_scenario_field(k)) out.push_back({f, v, member_path(curve_path, k)});
  if (!e.x_param.empty() && e.x_target == ParamTarget::Scenario)
    out.push_back({find_scenario_field(e.x_param), x, index_path("x.values", x_index)});
  return out;
}

// Sets one field in a scenario file's JSON ("devices.X": every device's X). A missing
// object is left missing: the scenario reader reports it. Returns the value set.
Json set_scenario_field(Json& root, const FieldSetting& setting) {
  const auto number = detail::parse_real(setting.value);
  if (!number)
    throw InputError({{setting.origin, "a scenario field takes a number, got " + Json(setting.value).dump()}});
  const Json value = std::floor(*number) == *number && std::fabs(*number) < 1e15 ? Json(static_cast<long long>(*number))
                                                                                : Json(*number);
  const std::string& path = setting.field->path;
  const auto dot = path.find('.');
  if (dot == std::string::npos) {
    root[path] = value;
    return value;
  }
  const std::string head = path.substr(0, dot), leaf = path.substr(dot + 1);
  const auto it = root.find(head);
  if (it == root.end()) return value;
  if (it->is_object()) (*it)[leaf] = value;
  if (head == "devices" && it->is_array())
    for (auto& device : *it)
      if (device.is_object()) device[leaf] = value;
  return value;
}

// The scenario of scenario file `file_index` with `settings` applied, validated again, and its
// origin recorded in the scenario's "derived_from" field.
Scenario derived_scenario(const Experiment& e, std::size_t file_index, const std::vector<FieldSetting>& settings) {
  const ExperimentScenarioFile& file = e.scenario_files.at(file_index);
  Json root = json_io::parse_json_text(file.text, file.read_from);
  Json applied = Json::object();
  for (const auto& setting : settings) {
    applied[setting.field->path] = set_scenario_field(root, setting);
  }
  Scenario scenario = scenario_from_json_text(root.dump());
  scenario.extra_json["derived_from"] = Json{{"file", file.path}, {"hash", file.hash}, {"set", applied}}.dump();
  return scenario;
}

// "devices[3].power_dbm" -> "devices.power_dbm": the field a scenario problem is about.
std::string field_of_problem_path(const std::string& path) {
  if (path.rfind("devices[", 0) == 0) {
    const auto close = path.find("].");
    if (close != std::string::npos) return "devices." + path.substr(close + 2);
  }
  return path;
}

}  // namespace

FleetScenario run_fleet_scenario(const Experiment& e, const RunSpec& run) {
  return generate_fleet_scenario(run_generator_request(e, run));
}

Scenario run_scenario(const Experiment& e, const RunSpec& run) {
  if (e.scenario_files.empty()) return generate_scenario(run_generator_request(e, run));
  if (run.seed < 1 || run.seed > e.scenario_files.size())
    throw InputError({{"seeds", scenario_seed_problem(e, run.seed)}});
  return derived_scenario(e, static_cast<std::size_t>(run.seed - 1),
                          scenario_field_settings(e, run.curve_index, run.x_index, run.x));
}

namespace {

void check_scenario_file_runs(const Experiment& e, std::vector<InputProblem>& problems) {
  if (e.scenario_files.empty()) return;
  for (std::uint64_t seed : e.seeds)
    if (const std::string problem = scenario_seed_problem(e, seed); !problem.empty()) {
      problems.push_back({"seeds", problem});
      return;
    }
  // Every (file, x, curve): a problem names the experiment field that set the scenario field.
  for (std::size_t fi = 0; fi < e.scenario_files.size(); ++fi)
    for (std::size_t xi = 0; xi < e.x_texts.size(); ++xi)
      for (std::size_t ci = 0; ci < e.curves.size(); ++ci) {
        const auto settings = scenario_field_settings(e, ci, xi, e.x_texts[xi]);
        try {
          (void)derived_scenario(e, fi, settings);
        } catch (const InputError& error) {
          for (const auto& p : error.problems()) {
            std::string where;
            for (const auto& s : settings)
              if (s.origin == p.path || s.field->path == field_of_problem_path(p.path)) where = s.origin;
            if (where.empty())
              where = e.scenario_files[fi].field + " (" + e.scenario_files[fi].path + ")" +
                      (e.x_param.empty() ? "" : ", x = " + e.x_texts[xi]) +
                      (e.curves[ci].name.empty() ? "" : ", curve " + e.curves[ci].name);
            // The scenario field (and device) as the scenario reader names it, after `where`.
            const InputProblem problem{"", p.to_string()};
            add_prefixed(problems, {problem}, where);
          }
        }
      }
}

void check_solver_axis(const Experiment& e, std::vector<InputProblem>& problems) {
  if (e.x_param.empty() || e.x_target != ParamTarget::Solver) return;
  for (std::size_t xi = 0; xi < e.x_texts.size(); ++xi)
    for (std::size_t ci = 0; ci < e.curves.size(); ++ci)
      for (Method m : e.methods)
        for (Duplex d : e.duplexes) {
          Settings s;
          s.duplex = d, s.method = m, s.objective = e.objective, s.time_limit_s = e.time_limit_s;
          // (a bad solver.set or curve entry is check_experiment's problem)
          for (const KeyValues* set : {&e.solver_set, &e.curves[ci].solver_set})
            for (const auto& [k, v] : *set) try {
                apply_setting(s, k, v);
              } catch (const InputError&) {
              }
          const std::vector<std::string> before = s.validate();
          try {
            apply_setting(s, e.x_param, e.x_texts[xi]);
          } catch (const InputError& error) {
            for (const auto& p : error.problems()) add_prefixed(problems, {{"", p.message}}, index_path("x.values", xi));
            continue;
          }
          for (const auto& bad : s.validate()) {
            const bool x_made_it = std::find(before.begin(), before.end(), bad) == before.end();
            add_prefixed(problems, {{"", bad}}, x_made_it ? index_path("x.values", xi) : "solver");
          }
        }
}

// The copy of scenario file `index` in a sweep folder: "scenarios/<index + 1>-<file name>"
// (a path already of that form, as in a recorded experiment, is kept).
std::string record_copy_path(const Experiment& e, std::size_t index) {
  const std::string prefix = "scenarios/" + std::to_string(index + 1) + "-";
  const std::string& given = e.scenario_files.at(index).path;
  if (given.size() > prefix.size() && given.compare(0, prefix.size(), prefix) == 0 &&
      given.find('/', prefix.size()) == std::string::npos && sanitize_id_part(given.substr(prefix.size())) == given.substr(prefix.size()))
    return given;
  std::string name = sanitize_id_part(fs::path(given).filename().string());
  if (name.empty() || name == "." || name == "..") name = "scenario.json";
  return prefix + name;
}

}  // namespace

std::string experiment_record_json_text(const Experiment& e) {
  if (e.scenario_files.empty()) return e.source_text;
  Json root = json_io::parse_json_text(e.source_text, "");
  Json given = Json::array(), copies = Json::array();
  for (std::size_t i = 0; i < e.scenario_files.size(); ++i) {
    given.push_back(e.scenario_files[i].path);
    copies.push_back(record_copy_path(e, i));
  }
  if (root.contains("scenario"))
    root["scenario"] = copies[0];
  else
    root["scenarios"] = copies;
  if (!root.contains("_scenario_files_as_given")) root["_scenario_files_as_given"] = given;
  return root.dump(2) + "\n";
}

void write_experiment_record(const Experiment& e, const std::string& dir) {
  for (std::size_t i = 0; i < e.scenario_files.size(); ++i) {
    const fs::path copy = fs::path(dir) / record_copy_path(e, i);
    std::error_code ec;
    fs::create_directories(copy.parent_path(), ec);
    if (fs::exists(copy, ec) && fs::equivalent(copy, e.scenario_files[i].read_from, ec)) continue;  // the copy itself
    write_file_atomic(copy.string(), e.scenario_files[i].text);
  }
  write_file_atomic((fs::path(dir) / "experiment.json").string(), experiment_record_json_text(e));
}

}  // namespace uavrelay
