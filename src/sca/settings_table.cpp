// The one table of solver settings (as HiGHS's option records): name, type, default, range,
// description and the Settings member, for every field. It drives apply_setting (`--set`),
// Settings::validate, the provenance written into every plan (settings_to_json_text) and
// `solve --list-settings`. Adding a setting is one row in settings_records() below.
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "model/text_number.hpp"
#include "sca/ipopt_adapter.hpp"
#include "sca/ipopt_option_policy.hpp"
#include "sca/name_value_list.hpp"
#include "uavrelay/solve.hpp"

namespace uavrelay {

namespace {

using Json = nlohmann::ordered_json;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string number_text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// A numeric range with open or closed ends; `note` is appended to the rule ("0 = none").
struct Range {
  double low = -kInf, high = kInf;
  bool low_open = false, high_open = false;
  const char* note = "";

  bool contains(double v) const {
    return std::isfinite(v) && (low_open ? v > low : v >= low) && (high_open ? v < high : v <= high);
  }
  // "must be >= 1", "must be in (0, 0.5)", with the note.
  std::string rule() const {
    std::string text;
    if (high == kInf)
      text = std::string("must be ") + (low_open ? "> " : ">= ") + number_text(low);
    else if (low == -kInf)
      text = std::string("must be ") + (high_open ? "< " : "<= ") + number_text(high);
    else
      text = std::string("must be in ") + (low_open ? "(" : "[") + number_text(low) + ", " + number_text(high) +
             (high_open ? ")" : "]");
    return *note ? text + " " + note : text;
  }
  std::string text() const {
    return std::string(low_open ? "(" : "[") + (low == -kInf ? "-inf" : number_text(low)) + ", " +
           (high == kInf ? "inf" : number_text(high)) + (high_open || high == kInf ? ")" : "]");
  }
};
Range at_least(double low, const char* note = "") { return {low, kInf, false, false, note}; }
Range above(double low) { return {low, kInf, true, false, ""}; }
Range closed(double low, double high, const char* note = "") { return {low, high, false, false, note}; }
Range open_range(double low, double high) { return {low, high, true, true, ""}; }
Range left_open(double low, double high) { return {low, high, true, false, ""}; }

// One row: the public description and what the table does with the member.
struct Record {
  SettingInfo info;
  std::function<void(Settings&, const std::string&)> parse;  // throws InputError naming the key
  std::function<Json(const Settings&)> value;                // the typed value, for provenance
  std::function<std::string(const Settings&)> problem;       // "" = in range, else the rule broken
};

template <typename T>
std::string value_text(const T& value) {
  if constexpr (std::is_same_v<T, bool>) return value ? "true" : "false";
  else if constexpr (std::is_same_v<T, std::string>) return value;
  else return number_text(static_cast<double>(value));
}

Record real(const char* name, double Settings::*member, Range range, const char* description) {
  Record r;
  r.info = {name, "real", value_text(Settings{}.*member), range.text(), description};
  r.parse = [name, member](Settings& s, const std::string& text) {
    const auto v = detail::parse_real(text);
    if (!v) throw InputError({{name, "expected a finite number, got \"" + text + "\""}});
    s.*member = *v;
  };
  r.value = [member](const Settings& s) { return Json(s.*member); };
  r.problem = [member, range](const Settings& s) {
    return range.contains(s.*member) ? std::string() : range.rule() + ", got " + number_text(s.*member);
  };
  return r;
}

Record integer(const char* name, int Settings::*member, Range range, const char* description) {
  Record r;
  r.info = {name, "int", value_text(Settings{}.*member), range.text(), description};
  r.parse = [name, member](Settings& s, const std::string& text) {
    const auto v = detail::parse_whole(text);
    if (!v || *v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max())
      throw InputError({{name, "expected an integer, got \"" + text + "\""}});
    s.*member = static_cast<int>(*v);
  };
  r.value = [member](const Settings& s) { return Json(s.*member); };
  r.problem = [member, range](const Settings& s) {
    return range.contains(s.*member) ? std::string() : range.rule() + ", got " + std::to_string(s.*member);
  };
  return r;
}

Record flag(const char* name, bool Settings::*member, const char* description) {
  Record r;
  r.info = {name, "bool", value_text(Settings{}.*member), "true | false", description};
  r.parse = [name, member](Settings& s, const std::string& text) {
    if (text == "true" || text == "1" || text == "yes" || text == "on") s.*member = true;
    else if (text == "false" || text == "0" || text == "no" || text == "off") s.*member = false;
    else throw InputError({{name, "expected true or false, got \"" + text + "\""}});
  };
  r.value = [member](const Settings& s) { return Json(s.*member); };
  r.problem = [](const Settings&) { return std::string(); };
  return r;
}

// A string that is one of `choices`.
Record choice(const char* name, std::string Settings::*member, std::vector<std::string> choices,
              const char* description) {
  std::string range;
  for (const auto& c : choices) range += (range.empty() ? "" : " | ") + c;
  Record r;
  r.info = {name, "choice", value_text(Settings{}.*member), range, description};
  auto rule = [choices, range](const std::string& v) {
    for (const auto& c : choices)
      if (v == c) return std::string();
    std::string list;
    for (std::size_t i = 0; i < choices.size(); ++i)
      list += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
    return "must be " + list + ", got \"" + v + "\"";
  };
  r.parse = [name, member, rule](Settings& s, const std::string& text) {
    const std::string bad = rule(text);
    if (!bad.empty()) throw InputError({{name, bad}});
    s.*member = text;
  };
  r.value = [member](const Settings& s) { return Json(s.*member); };
  r.problem = [member, rule](const Settings& s) { return rule(s.*member); };
  return r;
}

// An enum member, spelled as to_string(E) spells it; parsed by `from_text` (which names the key).
template <typename E>
Record enumeration(const char* name, E Settings::*member, std::vector<E> values, E (*from_text)(const std::string&),
                   const char* description) {
  std::string range;
  for (E v : values) range += (range.empty() ? "" : " | ") + std::string(to_string(v));
  Record r;
  r.info = {name, "choice", to_string(Settings{}.*member), range, description};
  r.parse = [member, from_text](Settings& s, const std::string& text) { s.*member = from_text(text); };
  r.value = [member](const Settings& s) { return Json(to_string(s.*member)); };
  r.problem = [](const Settings&) { return std::string(); };
  return r;
}

// Free text checked by `rule` ("" = fine).
Record text(const char* name, std::string Settings::*member, const char* range,
            std::string (*rule)(const std::string&), const char* description) {
  Record r;
  r.info = {name, "string", value_text(Settings{}.*member), range, description};
  r.parse = [name, member, rule](Settings& s, const std::string& v) {
    const std::string bad = rule(v);
    if (!bad.empty()) throw InputError({{name, bad}});
    s.*member = v;
  };
  r.value = [member](const Settings& s) { return Json(s.*member); };
  r.problem = [member, rule](const Settings& s) { return rule(s.*member); };
  return r;
}

std::string ipopt_options_rule(const std::string& value) {
  for (const sca::NameValueItem& item : sca::name_value_items(value))
    if (!item.has_equals || item.name.empty() || item.value.empty())
      return "expected name=value,name=value (Ipopt options), got \"" + item.text + "\" in \"" + value + "\"";
  return sca::ipopt_options_problem(value);  // names and values, checked by Ipopt itself
}

// One row per Settings field, in the order --list-settings prints them. A new field is one row:
//   real("ipm_tolerance", &Settings::ipm_tolerance, open_range(0, 1e-3), "what it is"),
//   integer("ipm_max_iterations", &Settings::ipm_max_iterations, at_least(1), "..."),
//   flag("some_switch", &Settings::some_switch, "..."),
//   choice("some_text", &Settings::some_text, {"a", "b"}, "..."),
//   enumeration("duplex", &Settings::duplex, {Duplex::FD, Duplex::HD}, duplex_from_string, "..."),
// (an enumeration needs to_string(E) and E from_string(text), which throws InputError).
// Rules between fields go at the end of Settings::validate below.
const std::vector<Record>& settings_records() {
  static const std::vector<Record> table = {
      // ---- the problem ----
      enumeration("duplex", &Settings::duplex, {Duplex::FD, Duplex::HD}, duplex_from_string, "full or half duplex"),
      enumeration("objective", &Settings::objective, {Objective::MaxServed, Objective::MaxThroughput},
                  objective_from_string, "what to maximize"),
      enumeration("method", &Settings::method, {Method::SCA, Method::FixedTrajectory, Method::FixedResources},
                  method_from_string, "sca, or a benchmark of paper Section V (BFD1/BHD1, BFD2/BHD2)"),
      integer("min_served", &Settings::min_served, at_least(-1, "(-1 = the max-served count)"),
              "max-throughput: serve at least this many devices"),
      flag("allow_fewer", &Settings::allow_fewer, "max-throughput: plan for the best count when min_served cannot be met"),
      flag("throughput_assignment", &Settings::throughput_assignment,
           "max-throughput: whole-slot link assignment (an LP) before each throughput iteration"),
      flag("rescue_worse_stops", &Settings::rescue_worse_stops,
           "max-throughput: Ipopt re-solves a feasible interior-point stop that is below its expansion point"),
      flag("polish", &Settings::polish,
           "re-solve the resources of the final trajectory as a MILP; kept when certified and better"),
      // ---- the SCA outer loop ----
      integer("max_iterations", &Settings::max_iterations, at_least(1), "SCA iterations of the main phase, at most"),
      integer("throughput_max_iterations", &Settings::throughput_max_iterations, at_least(1),
              "SCA iterations of the max-throughput phase, at most"),
      real("objective_tolerance", &Settings::objective_tolerance, above(0), "converged below this relative change"),
      real("time_limit_s", &Settings::time_limit_s, at_least(0, "(0 = none)"), "wall-clock limit of the solve (s)"),
      // ---- the penalty ----
      integer("relaxation_iterations", &Settings::relaxation_iterations, at_least(0), "iterations with mu = 0 first"),
      real("penalty_initial", &Settings::penalty_initial, at_least(0), "mu after the relaxation phase"),
      real("penalty_growth", &Settings::penalty_growth, at_least(1), "growth factor of mu per iteration"),
      real("penalty_max", &Settings::penalty_max, at_least(0), "cap on mu (>= penalty_initial)"),
      real("binary_tolerance", &Settings::binary_tolerance, open_range(0, 0.5), "lambda counts as binary within this"),
      // ---- certification ----
      real("served_margin", &Settings::served_margin, closed(1e-6, 0.1, "(above the evaluator's tolerance)"),
           "a served device gets S_k (1 + margin) bits"),
      integer("certify_iterations", &Settings::certify_iterations, at_least(1),
              "SCA iterations certifying one set, at most"),
      integer("certify_add_attempts", &Settings::certify_add_attempts, at_least(0),
              "fractional devices tried after the first certification"),
      // ---- formulation variants ----
      flag("balanced_product_split", &Settings::balanced_product_split, "scale the DC split of a*Phi in (36)"),
      flag("running_sum_cache", &Settings::running_sum_cache, "cache bound (P13:g) via running sums"),
      flag("implied_bounds", &Settings::implied_bounds, "bounds every variable can never exceed"),
      flag("convexified_hessian", &Settings::convexified_hessian, "PSD Lagrangian Hessian for Ipopt"),
      flag("warm_start", &Settings::warm_start, "start Ipopt from the previous primal-dual solution"),
      // ---- the subproblem backend ----
      enumeration("backend", &Settings::backend, {Backend::InteriorPoint, Backend::Ipopt}, backend_from_string,
                  "subproblem solver: the library's interior-point method, or Ipopt (the reference)"),
      real("ipm_tolerance", &Settings::ipm_tolerance, open_range(0, 1e-3),
           "interior-point scaled primal, dual and complementarity tolerance"),
      integer("ipm_max_iterations", &Settings::ipm_max_iterations, at_least(1), "Newton steps per subproblem, at most"),
      integer("ipm_print_level", &Settings::ipm_print_level, closed(0, 1), "1 prints every Newton step to stderr"),
      flag("ipm_warm_start", &Settings::ipm_warm_start,
           "start each interior-point subproblem from the previous one's multipliers"),
      real("ipm_warm_mu", &Settings::ipm_warm_mu, open_range(0, 1), "initial barrier parameter of a warm start"),
      integer("ipopt_fallback_max_variables", &Settings::ipopt_fallback_max_variables, at_least(0, "(0 = never)"),
              "a subproblem the interior-point method cannot solve goes to Ipopt only up to this size"),
      // ---- the upper bound ----
      flag("compute_bound", &Settings::compute_bound,
           "compute the upper bound first (gap; max-served stops at it with status optimal)"),
      // ---- Ipopt ----
      real("ipopt_tolerance", &Settings::ipopt_tolerance, open_range(0, 1e-3), "Ipopt tol and constr_viol_tol"),
      integer("ipopt_max_iterations", &Settings::ipopt_max_iterations, at_least(1), "Ipopt max_iter per subproblem"),
      integer("ipopt_print_level", &Settings::ipopt_print_level, closed(0, 12), "Ipopt print_level"),
      choice("ipopt_mu_strategy", &Settings::ipopt_mu_strategy, {"monotone", "adaptive"}, "Ipopt's barrier update"),
      real("ipopt_bound_push", &Settings::ipopt_bound_push, left_open(0, 0.5), "Ipopt bound_push and bound_frac"),
      real("ipopt_max_hessian_perturbation", &Settings::ipopt_max_hessian_perturbation, above(0),
           "cap on Ipopt's inertia correction delta_w"),
      text("ipopt_options", &Settings::ipopt_options, "name=value,...", ipopt_options_rule,
           "extra Ipopt options (numbers as numbers, else strings); for experiments"),
      // ---- delivery under fading (src/robust) ----
      real("delivery_target", &Settings::delivery_target, {0, 1, false, true, "(0 = off)"},
           "plan for devices delivered with probability >= P under fading (0 = off, the nominal plan)"),
      flag("delivery_robust", &Settings::delivery_robust,
           "delivery_target: the margin loop (false = the nominal plan, certificate only)"),
      integer("delivery_trials", &Settings::delivery_trials, closed(10000, 1000000),
              "delivery_target: fading trials of each delivery estimate"),
      integer("delivery_seed", &Settings::delivery_seed, at_least(0), "delivery_target: seed of the fading trials"),
      choice("delivery_loop_fading", &Settings::delivery_loop_fading, {"none", "rayleigh"},
             "delivery_target: FD loop gain in the trials"),
      integer("delivery_max_solves", &Settings::delivery_max_solves, closed(1, 50),
              "delivery_target: solves of the margin loop, at most (the nominal one included)"),
      real("delivery_uniform_margin", &Settings::delivery_uniform_margin, closed(0, 9),
           "delivery_target with delivery_robust = false: plan for every S_k (1 + this) (0 = the nominal plan)"),
  };
  return table;
}

const Record* find_record(const std::string& name) {
  for (const Record& r : settings_records())
    if (r.info.name == name) return &r;
  return nullptr;
}

}  // namespace

std::vector<SettingInfo> settings_table() {
  std::vector<SettingInfo> out;
  for (const Record& r : settings_records()) out.push_back(r.info);
  return out;
}

void apply_setting(Settings& settings, const std::string& key, const std::string& value) {
  const Record* record = find_record(key);
  if (!record) {
    std::string known;
    for (const Record& r : settings_records()) known += (known.empty() ? "" : ", ") + r.info.name;
    throw InputError({{key, "unknown setting; known: " + known}});
  }
  record->parse(settings, value);
}

std::vector<std::string> Settings::validate() const {
  std::vector<std::string> bad;
  for (const Record& r : settings_records()) {
    const std::string problem = r.problem(*this);
    if (!problem.empty()) bad.push_back(r.info.name + ": " + problem);
    else if (r.info.name == "ipopt_options")  // options Ipopt accepts but uavrelay does not pass on
      for (const InputProblem& p : sca::ipopt_option_policy_problems(ipopt_options)) bad.push_back(p.to_string());
  }
  // Rules between fields.
  if (std::isfinite(penalty_max) && std::isfinite(penalty_initial) && penalty_max < penalty_initial)
    bad.push_back("penalty_max: must be >= penalty_initial (" + number_text(penalty_initial) + "), got " +
                  number_text(penalty_max));
  return bad;
}

void require_valid(const Settings& settings) {
  std::vector<InputProblem> problems;
  for (const std::string& bad : settings.validate()) {
    const std::size_t colon = bad.find(": ");
    problems.push_back({bad.substr(0, colon), bad.substr(colon + 2)});
  }
  if (!problems.empty()) throw InputError(std::move(problems));
}

std::string settings_to_json_text(const Settings& settings) {
  Json out = Json::object();
  for (const Record& r : settings_records()) out[r.info.name] = r.value(settings);
  return out.dump();
}

std::string settings_list_text() {
  std::size_t name_w = 4, type_w = 4, default_w = 7, range_w = 5;
  const auto table = settings_table();
  for (const auto& s : table) {
    name_w = std::max(name_w, s.name.size());
    type_w = std::max(type_w, s.type.size());
    default_w = std::max(default_w, s.default_text.size());
    range_w = std::max(range_w, s.range.size());
  }
  auto pad = [](const std::string& t, std::size_t w) { return t + std::string(w - t.size() + 2, ' '); };
  std::string out = pad("name", name_w) + pad("type", type_w) + pad("default", default_w) + pad("range", range_w) +
                    "description\n";
  for (const auto& s : table)
    out += pad(s.name, name_w) + pad(s.type, type_w) + pad(s.default_text.empty() ? "\"\"" : s.default_text, default_w) +
           pad(s.range, range_w) + s.description + "\n";
  return out;
}

std::string solve_provenance_json_text(const std::string& tool, const Settings& settings, const SolveResult& result) {
  Json p;
  p["tool"] = tool;
  p["status"] = to_string(result.status);
  p["message"] = result.message;
  p["sca_iterations"] = result.sca_iterations;
  p["subproblem_iterations"] = result.subproblem_iterations;  // subproblem iterations of either backend
  p["min_served"] = result.min_served;
  if (result.upper_bound >= 0) {
    p["upper_bound"] = result.upper_bound;
    p["gap"] = result.gap;
    p["bound_method"] = result.bound_method;
    p["bound_s"] = result.bound_s;
  }
  if (result.throughput_upper_bound_mbit >= 0) {
    p["throughput_upper_bound_mbit"] = result.throughput_upper_bound_mbit;
    p["throughput_gap_mbit"] = result.throughput_gap_mbit;
  }
  p["settings"] = Json::parse(settings_to_json_text(settings));
  if (!result.delivery_json.empty()) p["delivery"] = Json::parse(result.delivery_json);
  return p.dump();
}

}  // namespace uavrelay
