// Experiment files ("uavrelay-experiment/1", docs/EXPERIMENTS.md): parsing with errors that
// name the field, run enumeration with stable ids, and the generator request and solver
// settings of each run.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "model/json_io.hpp"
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

std::string sanitize_id_part(const std::string& text) {
  std::string out = text;
  for (char& c : out) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                      c == '+' || c == '=' || c == '-';
    if (!keep) c = '-';
  }
  return out;
}

std::string make_run_id(const std::string& x, const std::string& curve, Method method, Duplex duplex,
                        std::uint64_t seed) {
  std::string id;
  if (!x.empty()) id += "x=" + sanitize_id_part(x) + "_";
  if (!curve.empty()) id += "curve=" + sanitize_id_part(curve) + "_";
  id += std::string("method=") + to_string(method) + "_duplex=" + to_string(duplex) + "_seed=" + std::to_string(seed);
  return id;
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
  if (auto preset = r.string_member(root, "", "preset", true)) {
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
        if (e.x_param.empty()) r.add("x.param", "must be a generator key (docs/FILES.md), got \"\"");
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

// A list of method names, no duplicates ("methods" or a curve's "methods").
std::vector<Method> read_method_list(FieldReader& r, const Json& list, const std::string& field) {
  std::vector<Method> out;
  if (!r.expect_array(list, field)) return out;
  if (list.empty()) r.add(field, "must list at least one method (sca, fixed-trajectory, fixed-resources)");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = index_path(field, i);
    const auto name = r.string(list[i], path);
    if (!name) continue;
    try {
      const Method m = method_from_string(*name);
      if (std::find(out.begin(), out.end(), m) != out.end())
        r.add(path, "duplicate method \"" + *name + "\"");
      else
        out.push_back(m);
    } catch (const InputError&) {
      r.add(path, "must be sca, fixed-trajectory or fixed-resources, got " + Json(*name).dump());
    }
  }
  return out;
}

// The curves, each with its generator and solver overrides (none: one unnamed curve).
void read_curves(FieldReader& r, const Json& root, Experiment& e) {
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
          const auto [it, fresh] = seen.emplace(sanitize_id_part(curve.name), i);
          if (!fresh)
            r.add(member_path(path, "name"), "duplicate name " + Json(curve.name).dump() + " (in run ids it is the same as curves[" +
                                                 std::to_string(it->second) + "].name)");
        }
        if (auto label = r.string_member(c, path, "label", false)) curve.label = *label;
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
        if (const Json* methods = r.member(c, path, "methods", false))
          curve.methods = read_method_list(r, *methods, member_path(path, "methods"));
        e.curves.push_back(std::move(curve));
      }
    }
  } else {
    e.curves.push_back({});  // one unnamed curve
  }
}

// The methods, at least one, no duplicates; a curve's methods must be among them.
void read_methods(FieldReader& r, const Json& root, Experiment& e) {
  if (const Json* methods = r.member(root, "", "methods", true)) e.methods = read_method_list(r, *methods, "methods");
  for (std::size_t ci = 0; ci < e.curves.size(); ++ci)
    for (std::size_t i = 0; i < e.curves[ci].methods.size(); ++i)
      if (std::find(e.methods.begin(), e.methods.end(), e.curves[ci].methods[i]) == e.methods.end())
        r.add(index_path(member_path(index_path("curves", ci), "methods"), i),
              std::string("\"") + to_string(e.curves[ci].methods[i]) + "\" is not one of the experiment's \"methods\"");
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
      if (n && *n >= 1) set_seed_count(e, static_cast<int>(*n));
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
      check_known_keys(r, *plot, "plot", {"kind", "y", "xlabel", "ylabel", "x_scale", "panels", "ylim", "legend"});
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
      one_of("y", {"served_percent", "served", "served_throughput_mbit", "total_throughput_mbit"});
      one_of("panels", {"none", "duplex", "method", "curve"});
      for (const char* key : {"xlabel", "ylabel"})
        if (const Json* v = r.member(*plot, "plot", key, false)) r.string(*v, member_path("plot", key));
      if (const Json* v = r.member(*plot, "plot", "x_scale", false)) {
        const auto s = r.number(*v, "plot.x_scale");
        if (s && !(*s > 0)) r.add("plot.x_scale", "must be > 0, got " + v->dump());
      }
      e.plot_json = plot->dump();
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
                   {"format", "figure", "title", "preset", "set", "x", "curves", "methods", "duplex", "objective",
                    "seeds", "solver", "plot"});
  r.check_format(root, kFormat);
  read_header(r, root, e);
  read_x_axis(r, root, e);
  read_curves(r, root, e);
  read_methods(r, root, e);
  read_duplexes(r, root, e);
  read_objective(r, root, e);
  read_seeds(r, root, e);
  read_solver(r, root, e);
  read_plot(r, root, e);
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
  for (Method m : e.methods) methods.push_back(to_string(m));
  j["methods"] = methods;
  Json duplex = Json::array();
  for (Duplex d : e.duplexes) duplex.push_back(to_string(d));
  j["duplex"] = duplex;
  j["objective"] = to_string(e.objective);
  j["time_limit_s"] = e.time_limit_s;
  j["kill_after_s"] = e.kill_after_s;
  j["solver_set"] = key_values_json(e.solver_set);
  return j.dump();
}

std::vector<RunSpec> enumerate_runs(const Experiment& e) {
  std::vector<RunSpec> runs;
  for (std::size_t xi = 0; xi < e.x_texts.size(); ++xi)
    for (std::size_t ci = 0; ci < e.curves.size(); ++ci)
      for (std::size_t mi = 0; mi < e.methods.size(); ++mi) {
        const auto& only = e.curves[ci].methods;
        if (!only.empty() && std::find(only.begin(), only.end(), e.methods[mi]) == only.end()) continue;
        for (std::size_t di = 0; di < e.duplexes.size(); ++di)
          for (std::uint64_t seed : e.seeds) {
            RunSpec run;
            run.index = runs.size();
            run.x_index = xi, run.curve_index = ci, run.method_index = mi, run.duplex_index = di;
            run.x = e.x_texts[xi];
            run.curve = e.curves[ci].name;
            run.method = e.methods[mi];
            run.duplex = e.duplexes[di];
            run.seed = seed;
            run.id = make_run_id(run.x, run.curve, run.method, run.duplex, seed);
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
  if (!e.x_param.empty()) request.overrides.emplace_back(e.x_param, run.x);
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
  return build_settings(request);
}

std::vector<InputProblem> check_experiment(const Experiment& e) {
  std::vector<InputProblem> problems;
  if (e.seeds.empty()) {
    problems.push_back({"seeds", "no seeds"});
    return problems;
  }
  // Generator: every (x, curve) for the first seed; a problem names the field that set the key.
  for (std::size_t xi = 0; xi < e.x_texts.size(); ++xi)
    for (std::size_t ci = 0; ci < e.curves.size(); ++ci) {
      RunSpec run;
      run.x_index = xi, run.curve_index = ci, run.x = e.x_texts[xi], run.seed = e.seeds.front();
      try {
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
        for (const auto& bad : s.validate()) {
          InputProblem p{"solver", bad};
          if (std::none_of(problems.begin(), problems.end(),
                           [&](const InputProblem& o) { return o.path == p.path && o.message == p.message; }))
            problems.push_back(p);
        }
      }
  return problems;
}

}  // namespace uavrelay
