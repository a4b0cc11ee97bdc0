// Experiment files ("uavrelay-experiment/1", docs/EXPERIMENTS.md): parsing with errors that
// name the field, the canonical text. The runs themselves (enumeration, settings,
// scenarios, the check before a sweep, the record): experiment_runs.cpp.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "model/json_io.hpp"
#include "model/text_number.hpp"
#include "experiments/internals.hpp"
#include "uavrelay/experiment.hpp"

namespace uavrelay {

namespace {

using json_io::describe_value;
using json_io::FieldReader;
using json_io::index_path;
using json_io::Json;
using json_io::member_path;

constexpr const char* kFormat = "uavrelay-experiment/1";

// The text a number is passed to the generator as: whole numbers without a fraction
// ("5000000", not "5e+06"), others with up to 12 significant digits.
std::string value_text(double v) {
  if (std::floor(v) == v && std::fabs(v) < 1e15) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%lld", static_cast<long long>(v));
    return buffer;
  }
  return json_io::number_text(v);
}

bool is_comment_key(const std::string& key) {
  return !key.empty() && (key[0] == '_' || key == "comment" || key == "notes" || key == "paper");
}

// Unknown keys are errors (a typo in an experiment file would silently change a figure).
void check_known_keys(FieldReader& reader, const Json& object, const std::string& path,
                      const std::vector<std::string>& known) {
  for (const auto& item : object.items()) {
    if (is_comment_key(item.key())) continue;
    if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    reader.add(member_path(path, item.key()), "unknown field (known: " + list + "; comments: \"_...\", \"notes\", \"paper\")");
  }
}

// An object of key -> number or string, kept in file order.
KeyValues read_key_values(FieldReader& reader, const Json& value, const std::string& path) {
  KeyValues out;
  if (!reader.expect_object(value, path)) return out;
  for (const auto& item : value.items()) {
    const std::string item_path = member_path(path, item.key());
    if (item.key().empty()) {
      reader.add(item_path, "empty key");
    } else if (item.value().is_number()) {
      const double v = item.value().get<double>();
      if (!std::isfinite(v))
        reader.add(item_path, "must be a finite number");
      else
        out.emplace_back(item.key(), item.value().is_number_float() ? value_text(v) : item.value().dump());
    } else if (item.value().is_string()) {
      out.emplace_back(item.key(), item.value().get<std::string>());
    } else if (item.value().is_boolean()) {
      out.emplace_back(item.key(), item.value().get<bool>() ? "true" : "false");
    } else {
      reader.add(item_path, "expected a number or a string, got " + describe_value(item.value()));
    }
  }
  return out;
}

Json key_values_json(const KeyValues& kv) {
  Json out = Json::object();
  for (const auto& [k, v] : kv) out[k] = v;
  return out;
}

}  // namespace

bool has_key(const KeyValues& kv, const std::string& key) {
  return std::any_of(kv.begin(), kv.end(), [&](const auto& p) { return p.first == key; });
}

// Problems of an InputError, their paths prefixed by where in the experiment they came from.
void add_prefixed(std::vector<InputProblem>& out, const std::vector<InputProblem>& problems,
                  const std::string& prefix) {
  for (const auto& p : problems) {
    InputProblem q{prefix, p.to_string()};
    const bool seen = std::any_of(out.begin(), out.end(), [&](const InputProblem& o) {
      return o.path == q.path && o.message == q.message;
    });
    if (!seen) out.push_back(q);
  }
}

std::string sanitize_id_part(const std::string& text) {
  std::string out = text;
  for (char& c : out) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                      c == '+' || c == '=' || c == '-';
    if (!keep) c = '-';
  }
  return out;
}

namespace {

// figure, title, preset and the generator overrides of every run.
void read_header(FieldReader& r, const Json& root, Experiment& e) {
  if (auto figure = r.string_member(root, "", "figure", true)) {
    e.figure = *figure;
    if (e.figure.empty() || sanitize_id_part(e.figure) != e.figure || e.figure.find('=') != std::string::npos)
      r.add("figure", "must be a non-empty name of letters, digits, '.', '+' and '-' (it names files), got " +
                          Json(e.figure).dump());
  }
  if (auto title = r.string_member(root, "", "title", false)) e.title = *title;
  if (auto preset = r.string_member(root, "", "preset", false)) {  // none: read_scenario_files says so
    e.preset = *preset;
    const auto presets = generator_presets();
    if (std::find(presets.begin(), presets.end(), e.preset) == presets.end()) {
      std::string list;
      for (const auto& p : presets) list += (list.empty() ? "" : ", ") + p;
      r.add("preset", "unknown preset " + Json(e.preset).dump() + " (known: " + list + ")");
    }
  }
  if (const Json* set = r.member(root, "", "set", false)) e.set = read_key_values(r, *set, "set");
}

// The x axis: a generator key and its values (none: one point).
void read_x_axis(FieldReader& r, const Json& root, Experiment& e) {
  if (const Json* x = r.member(root, "", "x", false)) {
    if (r.expect_object(*x, "x")) {
      check_known_keys(r, *x, "x", {"param", "values", "label", "scale"});
      if (auto param = r.string_member(*x, "x", "param", true)) {
        e.x_param = *param;
        if (e.x_param.empty())
          r.add("x.param", "must name a generator key, a scenario field or a solver setting, got \"\"");
      }
      if (const Json* values = r.member(*x, "x", "values", true)) {
        if (r.expect_array(*values, "x.values")) {
          if (values->empty()) r.add("x.values", "must list at least one value");
          std::map<std::string, std::size_t> seen;
          for (std::size_t i = 0; i < values->size(); ++i) {
            const std::string path = index_path("x.values", i);
            const auto v = r.number((*values)[i], path);
            if (!v) continue;
            const std::string t = value_text(*v);
            const auto [it, fresh] = seen.emplace(sanitize_id_part(t), i);
            if (!fresh) {
              r.add(path, "duplicate value " + t + " (same as x.values[" + std::to_string(it->second) + "])");
              continue;
            }
            e.x_values.push_back(*v);
            e.x_texts.push_back(t);
          }
        }
      }
      if (auto label = r.member(*x, "x", "label", false)) r.string(*label, "x.label");
      if (auto scale = r.member(*x, "x", "scale", false)) {
        const auto s = r.number(*scale, "x.scale");
        if (s && !(*s > 0)) r.add("x.scale", "must be > 0 (the plot shows x * scale), got " + scale->dump());
      }
    }
  }
  if (e.x_param.empty()) {  // no x axis: one point
    e.x_values.clear();
    e.x_texts.assign(1, "");
  }
}

// The methods of a fleet experiment: the fleet methods of `uavrelay solve` on a fleet file,
// and "sca", the joint fleet solver (planned with the partitioned method while the joint
// solver is not available; docs/EXPERIMENTS.md "Fleet experiments").
const std::vector<std::string>& fleet_method_names() {
  static const std::vector<std::string> names = {"partitioned", "fixed-trajectory", "fixed-resources", "sca"};
  return names;
}

// A list of method names, no duplicates ("methods" or a curve's "methods"): single-UAV methods,
// or fleet methods when `fleet`. `names` gets the names as given, `methods` the solver method
// of each (SCA for every fleet method: solve_fleet sets each UAV's own).
void read_method_list(FieldReader& r, const Json& list, const std::string& field, bool fleet, std::vector<Method>& methods,
                      std::vector<std::string>& names) {
  methods.clear();
  names.clear();
  if (!r.expect_array(list, field)) return;
  const std::string choices = fleet ? "partitioned, fixed-trajectory, fixed-resources or sca (a fleet experiment)"
                                    : "sca, fixed-trajectory or fixed-resources";
  if (list.empty()) r.add(field, "must list at least one method (" + choices + ")");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = index_path(field, i);
    const auto name = r.string(list[i], path);
    if (!name) continue;
    Method m = Method::SCA;
    bool known = true;
    if (fleet) {
      const auto& fleet_names = fleet_method_names();
      known = std::find(fleet_names.begin(), fleet_names.end(), *name) != fleet_names.end();
    } else {
      try {
        m = method_from_string(*name);
      } catch (const InputError&) {
        known = false;
      }
    }
    if (!known)
      r.add(path, "must be " + choices + ", got " + Json(*name).dump());
    else if (std::find(names.begin(), names.end(), *name) != names.end())
      r.add(path, "duplicate method \"" + *name + "\"");
    else
      methods.push_back(m), names.push_back(*name);
  }
}

// A fleet experiment: the preset "fleet", or the number of UAVs M set or on the x axis.
bool is_fleet_experiment(const Experiment& e) {
  if (!e.scenario_files.empty()) return false;
  if (e.preset == "fleet" || e.x_param == "M" || has_key(e.set, "M")) return true;
  for (const auto& c : e.curves)
    if (has_key(c.set, "M")) return true;
  return false;
}

// The curves, each with its generator and solver overrides (none: one unnamed curve).
// A curve's "methods" is read with the experiment's (read_methods): whether they are fleet
// methods depends on every curve's "set".
void read_curves(FieldReader& r, const Json& root, Experiment& e, std::vector<std::pair<std::size_t, Json>>& curve_methods) {
  if (const Json* curves = r.member(root, "", "curves", false)) {
    if (r.expect_array(*curves, "curves")) {
      if (curves->empty()) r.add("curves", "must list at least one curve (or leave \"curves\" out)");
      std::map<std::string, std::size_t> seen;
      for (std::size_t i = 0; i < curves->size(); ++i) {
        const std::string path = index_path("curves", i);
        const Json& c = (*curves)[i];
        if (!r.expect_object(c, path)) continue;
        check_known_keys(r, c, path, {"name", "label", "set", "solver_set", "methods"});
        ExperimentCurve curve;
        if (auto name = r.string_member(c, path, "name", true)) {
          curve.name = *name;
          if (curve.name.empty()) r.add(member_path(path, "name"), "must not be empty");
          // The name is a column of results.csv and of every report.
          if (const std::string bad = json_io::control_character_problem(curve.name); !bad.empty())
            r.add(member_path(path, "name"), bad);
          const auto [it, fresh] = seen.emplace(sanitize_id_part(curve.name), i);
          if (!fresh)
            r.add(member_path(path, "name"), "duplicate name " + Json(curve.name).dump() + " (in run ids it is the same as curves[" +
                                                 std::to_string(it->second) + "].name)");
        }
        if (auto label = r.string_member(c, path, "label", false)) {
          curve.label = *label;
          if (const std::string bad = json_io::control_character_problem(curve.label); !bad.empty())
            r.add(member_path(path, "label"), bad);
        }
        if (curve.label.empty()) curve.label = curve.name;
        if (const Json* set = r.member(c, path, "set", false)) curve.set = read_key_values(r, *set, member_path(path, "set"));
        if (const Json* set = r.member(c, path, "solver_set", false))
          curve.solver_set = read_key_values(r, *set, member_path(path, "solver_set"));
        if (!e.x_param.empty() && has_key(curve.set, e.x_param))
          r.add(member_path(member_path(path, "set"), e.x_param), "is the x axis parameter (x.param); a curve may not set it");
        for (const char* own : {"duplex", "method", "objective"})
          if (has_key(curve.solver_set, own))
            r.add(member_path(member_path(path, "solver_set"), own),
                  "is given by the experiment's \"methods\", \"duplex\" and \"objective\"");
        if (const Json* methods = r.member(c, path, "methods", false)) curve_methods.emplace_back(i, *methods);
        e.curves.push_back(std::move(curve));
      }
    }
  } else {
    e.curves.push_back({});  // one unnamed curve
  }
}

// The methods, at least one, no duplicates; a curve's methods must be among them.
void read_methods(FieldReader& r, const Json& root, Experiment& e,
                  const std::vector<std::pair<std::size_t, Json>>& curve_methods) {
  e.fleet = is_fleet_experiment(e);
  if (const Json* methods = r.member(root, "", "methods", true))
    read_method_list(r, *methods, "methods", e.fleet, e.methods, e.method_names);
  for (const auto& [ci, list] : curve_methods) {
    ExperimentCurve& c = e.curves[ci];
    const std::string path = member_path(index_path("curves", ci), "methods");
    read_method_list(r, list, path, e.fleet, c.methods, c.method_names);
    for (std::size_t i = 0; i < c.method_names.size(); ++i)
      if (std::find(e.method_names.begin(), e.method_names.end(), c.method_names[i]) == e.method_names.end())
        r.add(index_path(path, i), "\"" + c.method_names[i] + "\" is not one of the experiment's \"methods\"");
  }
}

// The duplex modes, at least one, no duplicates.
void read_duplexes(FieldReader& r, const Json& root, Experiment& e) {
  if (const Json* duplex = r.member(root, "", "duplex", true)) {
    if (r.expect_array(*duplex, "duplex")) {
      if (duplex->empty()) r.add("duplex", "must list at least one of \"fd\", \"hd\"");
      for (std::size_t i = 0; i < duplex->size(); ++i) {
        const std::string path = index_path("duplex", i);
        const auto name = r.string((*duplex)[i], path);
        if (!name) continue;
        if (*name != "fd" && *name != "hd") {
          r.add(path, "must be \"fd\" or \"hd\", got " + Json(*name).dump());
          continue;
        }
        const Duplex d = duplex_from_string(*name);
        if (std::find(e.duplexes.begin(), e.duplexes.end(), d) != e.duplexes.end())
          r.add(path, "duplicate duplex \"" + *name + "\"");
        else
          e.duplexes.push_back(d);
      }
    }
  }
}

// The objective (default max-served).
void read_objective(FieldReader& r, const Json& root, Experiment& e) {
  if (auto objective = r.string_member(root, "", "objective", false)) {
    if (*objective == "max-served")
      e.objective = Objective::MaxServed;
    else if (*objective == "max-throughput")
      e.objective = Objective::MaxThroughput;
    else
      r.add("objective", "must be \"max-served\" or \"max-throughput\", got " + Json(*objective).dump());
  }
}

// The seeds: a count N (1..N) or a list (default 1..20).
void read_seeds(FieldReader& r, const Json& root, Experiment& e) {
  if (const Json* seeds = r.member(root, "", "seeds", false)) {
    if (seeds->is_array()) {
      if (seeds->empty()) r.add("seeds", "must list at least one seed");
      std::set<std::uint64_t> seen;
      for (std::size_t i = 0; i < seeds->size(); ++i) {
        const std::string path = index_path("seeds", i);
        const auto s = r.integer((*seeds)[i], path);
        if (!s) continue;
        if (*s < 0) {
          r.add(path, "must be >= 0, got " + std::to_string(*s));
          continue;
        }
        if (!seen.insert(static_cast<std::uint64_t>(*s)).second) {
          r.add(path, "duplicate seed " + std::to_string(*s));
          continue;
        }
        e.seeds.push_back(static_cast<std::uint64_t>(*s));
      }
    } else if (!seeds->is_number()) {
      r.add("seeds", "expected a count N (seeds 1..N) or a list of seeds, got " + describe_value(*seeds));
    } else {
      const auto n = r.integer(*seeds, "seeds");
      if (n && *n < 1) r.add("seeds", "must be >= 1 (seeds 1..N), got " + std::to_string(*n));
      // Each seed is a run at least: a larger count is refused before 1..N is listed.
      if (n && *n > static_cast<long long>(kMaxExperimentRuns))
        r.add("seeds", "must be <= " + std::to_string(kMaxExperimentRuns) + " (an experiment has at most " +
                           std::to_string(kMaxExperimentRuns) + " runs), got " + std::to_string(*n));
      else if (n && *n >= 1) set_seed_count(e, static_cast<int>(*n));
    }
  } else {
    set_seed_count(e, 20);
  }
}

// The solver settings of every run.
void read_solver(FieldReader& r, const Json& root, Experiment& e) {
  if (const Json* solver = r.member(root, "", "solver", false)) {
    if (r.expect_object(*solver, "solver")) {
      check_known_keys(r, *solver, "solver", {"time_limit_s", "kill_after_s", "set"});
      if (auto t = r.number_member(*solver, "solver", "time_limit_s", false)) {
        if (!(*t >= 0)) r.add("solver.time_limit_s", "must be >= 0 (0 = none), got " + json_io::number_text(*t));
        e.time_limit_s = *t;
      }
      if (auto t = r.number_member(*solver, "solver", "kill_after_s", false)) {
        if (!(*t >= 0)) r.add("solver.kill_after_s", "must be >= 0 (0 = none), got " + json_io::number_text(*t));
        e.kill_after_s = *t;
      }
      if (const Json* set = r.member(*solver, "solver", "set", false)) e.solver_set = read_key_values(r, *set, "solver.set");
      for (const char* own : {"duplex", "method", "objective"})
        if (has_key(e.solver_set, own))
          r.add(member_path("solver.set", own), "is given by the experiment's \"methods\", \"duplex\" and \"objective\"");
      if (has_key(e.solver_set, "time_limit_s"))
        r.add("solver.set.time_limit_s", "use solver.time_limit_s");
    }
  }
}

// The "plot" object (read by scripts/plot_sweep.py; checked here so that a typo shows early).
void read_plot(FieldReader& r, const Json& root, Experiment& e) {
  e.plot_json = "{}";
  if (const Json* plot = r.member(root, "", "plot", false)) {
    if (r.expect_object(*plot, "plot")) {
      check_known_keys(r, *plot, "plot",
                       {"kind", "y", "xlabel", "ylabel", "x_scale", "panels", "ylim", "legend", "reference_x", "reference_label"});
      auto one_of = [&](const char* key, const std::vector<std::string>& allowed) {
        const Json* v = r.member(*plot, "plot", key, false);
        if (!v) return;
        const auto s = r.string(*v, member_path("plot", key));
        if (!s) return;
        if (std::find(allowed.begin(), allowed.end(), *s) == allowed.end()) {
          std::string list;
          for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
          r.add(member_path("plot", key), "must be one of " + list + ", got " + Json(*s).dump());
        }
      };
      one_of("kind", {"lines", "trajectory"});
      one_of("y", {"served_percent", "served", "served_throughput_mbit", "total_throughput_mbit", "guaranteed",
                   "expected_delivered_devices", "expected_delivered_mbit"});
      one_of("panels", {"none", "duplex", "method", "curve"});
      for (const char* key : {"xlabel", "ylabel", "reference_label"})
        if (const Json* v = r.member(*plot, "plot", key, false)) r.string(*v, member_path("plot", key));
      if (const Json* v = r.member(*plot, "plot", "x_scale", false)) {
        const auto s = r.number(*v, "plot.x_scale");
        if (s && !(*s > 0)) r.add("plot.x_scale", "must be > 0, got " + v->dump());
      }
      // Every series' mean at this x drawn across the plot (Fleets: M = 1, one UAV with the whole band).
      if (const Json* v = r.member(*plot, "plot", "reference_x", false)) {
        const auto x = r.number(*v, "plot.reference_x");
        if (x && std::find(e.x_values.begin(), e.x_values.end(), *x) == e.x_values.end())
          r.add("plot.reference_x", "must be one of x.values, got " + v->dump());
      }
      e.plot_json = plot->dump();
    }
  }
}

}  // namespace

// ---- Experiments on scenario files, and parameters of any kind (docs/EXPERIMENTS.md) ----

namespace {

namespace fs = std::filesystem;

// More scenario files than this in one experiment is a mistake (a glob gone wrong).
constexpr std::size_t kMaxScenarioFiles = 10000;

// FNV-1a, 64 bits: enough to tell that a file changed (not a defence against forgery).
std::string content_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

}  // namespace

const ScenarioField* find_scenario_field(const std::string& name) {
  for (const auto& f : scenario_fields())
    if (f.path == name || (!f.alias.empty() && f.alias == name)) return &f;
  return nullptr;
}

namespace {

bool is_generator_key(const std::string& name) {
  for (const auto& [key, meaning] : generator_keys())
    if (key == name) return true;
  for (const auto& [key, meaning] : fleet_generator_keys())
    if (key == name) return true;
  return false;
}

bool is_solver_setting(const std::string& name) {
  for (const auto& s : settings_table())
    if (s.name == name) return true;
  return false;
}

// Solver settings an experiment gives by its own fields, never as a setting.
std::string own_field_problem(const std::string& key) {
  if (key == "duplex" || key == "method" || key == "objective")
    return "is given by the experiment's \"methods\", \"duplex\" and \"objective\"";
  return "";
}

// The message for a parameter that is none of what the experiment accepts.
std::string unknown_parameter_message(const std::string& name, bool scenario_files) {
  std::string settings;
  for (const auto& s : settings_table()) settings += (settings.empty() ? "" : ", ") + s.name;
  if (scenario_files) {
    std::string fields;
    for (const auto& f : scenario_fields())
      fields += (fields.empty() ? "" : ", ") + f.path + (f.alias.empty() ? "" : " (" + f.alias + ")");
    return "unknown parameter " + Json(name).dump() + ": neither a scenario field (" + fields +
           ") nor a solver setting (" + settings + ")" +
           (is_generator_key(name) ? "; it is a generator key, and this experiment reads scenario files, not a preset"
                                   : "");
  }
  std::string keys;
  for (const auto& [key, meaning] : generator_keys()) keys += (keys.empty() ? "" : ", ") + key;
  for (const auto& [key, meaning] : fleet_generator_keys()) keys += (keys.empty() ? "" : ", ") + key;
  return "unknown parameter " + Json(name).dump() + ": neither a generator key (" + keys + ") nor a solver setting (" +
         settings + ")";
}

// One scenario file: read (a relative path from `base`) and checked by the scenario reader.
void read_one_scenario_file(FieldReader& r, const std::string& given, const std::string& field, const fs::path& base,
                            Experiment& e) {
  if (given.empty()) {
    r.add(field, "must name a scenario file, got \"\"");
    return;
  }
  ExperimentScenarioFile file;
  file.field = field;
  file.path = given;
  const fs::path p(given);
  file.read_from = (p.is_absolute() ? p : base / p).lexically_normal().string();
  for (const auto& other : e.scenario_files)
    if (other.read_from == file.read_from) {
      r.add(field, "the same file as " + other.field + " (" + file.read_from + ")");
      return;
    }
  try {
    file.text = json_io::read_text_file(file.read_from);
  } catch (const InputError& error) {
    for (const auto& problem : error.problems()) r.add(field, problem.to_string());
    return;
  }
  try {
    (void)scenario_from_json_text(file.text);
  } catch (const InputError& error) {
    for (const auto& problem : error.problems()) r.add(field, "in " + file.read_from + ": " + problem.to_string());
    return;
  }
  file.hash = content_hash(file.text);
  e.scenario_files.push_back(std::move(file));
}

// Exactly one of "preset", "scenario" (one file) and "scenarios" (a list of files). Relative
// file paths are taken from the folder of `source` (the experiment file).
void read_scenario_files(FieldReader& r, const Json& root, Experiment& e, const std::string& source) {
  const bool has_preset = root.contains("preset"), has_one = root.contains("scenario"),
             has_list = root.contains("scenarios");
  if (!has_preset && !has_one && !has_list) {
    r.add("preset", "missing: give a generator preset, or scenario files as \"scenario\": \"FILE\" or "
                    "\"scenarios\": [\"FILE\", ...]");
    return;
  }
  if (has_one && has_preset) r.add("scenario", "give one of \"preset\", \"scenario\" and \"scenarios\", not several");
  if (has_list && (has_preset || has_one))
    r.add("scenarios", "give one of \"preset\", \"scenario\" and \"scenarios\", not several");
  if (has_preset) return;
  fs::path base = source.empty() ? fs::path() : fs::path(source).parent_path();
  if (base.empty()) base = ".";
  if (has_one) {
    if (auto given = r.string_member(root, "", "scenario", true)) read_one_scenario_file(r, *given, "scenario", base, e);
    return;
  }
  const Json& list = root["scenarios"];
  if (!r.expect_array(list, "scenarios")) return;
  if (list.empty()) r.add("scenarios", "must list at least one scenario file");
  if (list.size() > kMaxScenarioFiles) {
    r.add("scenarios", "lists " + std::to_string(list.size()) + " files; at most " +
                           std::to_string(kMaxScenarioFiles) + " (one run seed each)");
    return;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string field = index_path("scenarios", i);
    if (auto given = r.string(list[i], field)) read_one_scenario_file(r, *given, field, base, e);
  }
}

// With scenario files, run seed s is the s-th file: seeds 1..count by default, and a seed
// that names no file is refused (a fixed scenario has nothing random to draw, so more seeds
// would only repeat the same run and shrink the confidence intervals falsely).
}  // namespace

std::string scenario_seed_problem(const Experiment& e, std::uint64_t seed) {
  const std::size_t n = e.scenario_files.size();
  if (seed >= 1 && seed <= n) return "";
  return "seed " + std::to_string(seed) + " names no scenario file: seed s runs the s-th file, and the experiment gives " +
         std::to_string(n) + " (a fixed scenario has nothing random: another seed would repeat the same run)";
}

namespace {

void read_scenario_seeds(FieldReader& r, const Json& root, Experiment& e) {
  if (e.scenario_files.empty()) return;
  const Json* seeds = root.contains("seeds") ? &root["seeds"] : nullptr;
  if (!seeds) {
    set_seed_count(e, static_cast<int>(e.scenario_files.size()));
    return;
  }
  for (std::size_t i = 0; i < e.seeds.size(); ++i) {
    const std::string problem = scenario_seed_problem(e, e.seeds[i]);
    if (problem.empty()) continue;
    if (seeds->is_array()) {
      r.add(index_path("seeds", i), problem);
    } else {
      r.add("seeds", "must be <= " + std::to_string(e.scenario_files.size()) + ": " + problem);
      break;
    }
  }
}

// Moves the solver settings of a "set" object (the experiment's or a curve's) to its
// solver_set, checking each value; what stays must be a generator key (preset experiments,
// checked by the generator later) or a scenario field (checked here).
void move_solver_keys(FieldReader& r, KeyValues& set, KeyValues& solver_set, const std::string& set_path,
                      const std::string& solver_path, bool scenario_files) {
  KeyValues kept;
  for (auto& [key, value] : set) {
    const std::string path = member_path(set_path, key);
    const bool data_key = scenario_files ? find_scenario_field(key) != nullptr : is_generator_key(key);
    if (data_key || !is_solver_setting(key)) {
      if (!data_key && scenario_files) r.add(path, unknown_parameter_message(key, true));
      kept.emplace_back(key, value);
      continue;
    }
    if (const std::string own = own_field_problem(key); !own.empty()) {
      r.add(path, own);
    } else if (key == "time_limit_s" && set_path == "set") {
      r.add(path, "use solver.time_limit_s");
    } else if (has_key(solver_set, key)) {
      r.add(path, "also given as " + member_path(solver_path, key) + "; give it once");
    } else {
      Settings check;
      try {
        apply_setting(check, key, value);
        solver_set.emplace_back(key, value);
      } catch (const InputError& error) {
        for (const auto& problem : error.problems()) r.add(path, problem.message);
      }
    }
  }
  set = std::move(kept);
}

// Where x.param goes (generator key, scenario field or solver setting), and the solver
// settings of every "set" moved to the solver_set beside it.
void route_parameters(FieldReader& r, Experiment& e) {
  const bool files = !e.scenario_files.empty();
  if (!e.x_param.empty()) {
    if (!files && is_generator_key(e.x_param)) {
      e.x_target = ParamTarget::Generator;
    } else if (files && find_scenario_field(e.x_param)) {
      e.x_target = ParamTarget::Scenario;
    } else if (is_solver_setting(e.x_param)) {
      e.x_target = ParamTarget::Solver;
      if (const std::string own = own_field_problem(e.x_param); !own.empty()) r.add("x.param", own);
    } else {
      r.add("x.param", unknown_parameter_message(e.x_param, files));
    }
  }
  move_solver_keys(r, e.set, e.solver_set, "set", "solver.set", files);
  for (std::size_t ci = 0; ci < e.curves.size(); ++ci) {
    ExperimentCurve& c = e.curves[ci];
    const std::string path = index_path("curves", ci);
    // (the curve's "set" holding x.param as spelled is read_curves' error)
    if (e.x_target == ParamTarget::Solver && has_key(c.solver_set, e.x_param))
      r.add(member_path(member_path(path, "solver_set"), e.x_param),
            "is the x axis parameter (x.param); a curve may not set it");
    move_solver_keys(r, c.set, c.solver_set, member_path(path, "set"), member_path(path, "solver_set"), files);
    if (e.x_param.empty()) continue;
    if (e.x_target == ParamTarget::Scenario) {
      const ScenarioField* x = find_scenario_field(e.x_param);
      for (const auto& [key, value] : c.set)
        if (key != e.x_param && find_scenario_field(key) == x)
          r.add(member_path(member_path(path, "set"), key),
                "is the x axis parameter (x.param " + Json(e.x_param).dump() + "); a curve may not set it");
    }
  }
}

}  // namespace

Experiment experiment_from_json_text(const std::string& text, const std::string& source) {
  const Json root = json_io::parse_json_text(text, source);
  FieldReader r;
  Experiment e;
  e.source_text = text;
  if (!root.is_object()) {
    r.add("", "an experiment file must be a JSON object, got " + describe_value(root));
    throw InputError(r.listed_problems());
  }
  check_known_keys(r, root, "",
                   {"format", "figure", "title", "preset", "scenario", "scenarios", "set", "x", "curves", "methods",
                    "duplex", "objective", "seeds", "solver", "plot"});
  r.check_format(root, kFormat);
  read_header(r, root, e);
  read_scenario_files(r, root, e, source);
  read_x_axis(r, root, e);
  std::vector<std::pair<std::size_t, Json>> curve_methods;
  read_curves(r, root, e, curve_methods);
  read_methods(r, root, e, curve_methods);
  read_duplexes(r, root, e);
  read_objective(r, root, e);
  read_seeds(r, root, e);
  read_scenario_seeds(r, root, e);
  read_solver(r, root, e);
  read_plot(r, root, e);
  route_parameters(r, e);
  if (r.has_problems()) throw InputError(r.listed_problems());
  return e;
}

Experiment read_experiment(const std::string& path) {
  return experiment_from_json_text(json_io::read_text_file(path), path);
}

void set_seed_count(Experiment& experiment, int count) {
  experiment.seeds.clear();
  for (int s = 1; s <= count; ++s) experiment.seeds.push_back(static_cast<std::uint64_t>(s));
}

std::string experiment_canonical_json(const Experiment& e) {
  // Only what decides the result of a run with a given id: not the title, labels, plot,
  // seed list or curve methods (they select runs; a run's result does not depend on the others).
  Json j;
  j["figure"] = e.figure;
  j["preset"] = e.preset;
  j["set"] = key_values_json(e.set);
  j["x_param"] = e.x_param;
  j["x"] = e.x_texts;
  Json curves = Json::array();
  // A curve's "methods" selects runs, like the seeds: it is left out too.
  for (const auto& c : e.curves)
    curves.push_back({{"name", c.name}, {"set", key_values_json(c.set)}, {"solver_set", key_values_json(c.solver_set)}});
  j["curves"] = curves;
  Json methods = Json::array();
  for (const std::string& m : e.method_names) methods.push_back(m);
  j["methods"] = methods;
  if (e.fleet) j["fleet"] = true;
  Json duplex = Json::array();
  for (Duplex d : e.duplexes) duplex.push_back(to_string(d));
  j["duplex"] = duplex;
  j["objective"] = to_string(e.objective);
  j["time_limit_s"] = e.time_limit_s;
  j["kill_after_s"] = e.kill_after_s;
  j["solver_set"] = key_values_json(e.solver_set);
  if (!e.scenario_files.empty()) {  // their content, not their paths: a sweep folder keeps copies
    Json hashes = Json::array();
    for (const auto& f : e.scenario_files) hashes.push_back(f.hash);
    j["scenario_files"] = hashes;
  }
  return j.dump();
}

}  // namespace uavrelay
