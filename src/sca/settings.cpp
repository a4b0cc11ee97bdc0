// Settings: validation, --set keys, names of the enums, the history CSV.
#include <cmath>
#include <functional>
#include <map>
#include <limits>
#include <sstream>

#include "model/text_number.hpp"

#include "uavrelay/solve.hpp"

namespace uavrelay {

const char* to_string(Method method) {
  switch (method) {
    case Method::SCA: return "sca";
    case Method::FixedTrajectory: return "fixed-trajectory";
    case Method::FixedResources: return "fixed-resources";
  }
  return "?";
}

Method method_from_string(const std::string& text) {
  if (text == "sca") return Method::SCA;
  if (text == "fixed-trajectory") return Method::FixedTrajectory;
  if (text == "fixed-resources") return Method::FixedResources;
  throw InputError({{"method", "must be sca, fixed-trajectory or fixed-resources, got \"" + text + "\""}});
}

const char* to_string(Backend backend) {
  switch (backend) {
    case Backend::InteriorPoint: return "ipm";
    case Backend::Ipopt: return "ipopt";
  }
  return "?";
}

Backend backend_from_string(const std::string& text) {
  if (text == "ipm") return Backend::InteriorPoint;
  if (text == "ipopt") return Backend::Ipopt;
  throw InputError({{"backend", "must be ipm or ipopt, got \"" + text + "\""}});
}

const char* to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::Converged: return "converged";
    case SolveStatus::Optimal: return "optimal";
    case SolveStatus::IterationLimit: return "iteration-limit";
    case SolveStatus::TimeLimit: return "time-limit";
    case SolveStatus::SubproblemFailed: return "subproblem-failed";
    case SolveStatus::NoFeasibleStart: return "no-feasible-start";
    case SolveStatus::TooFewServed: return "too-few-served";
    case SolveStatus::InvalidSettings: return "invalid-settings";
    case SolveStatus::CertificationFailed: return "certification-failed";
    case SolveStatus::Interrupted: return "interrupted";
  }
  return "?";
}

bool has_certified_plan(SolveStatus status) {
  return status == SolveStatus::Converged || status == SolveStatus::Optimal || status == SolveStatus::IterationLimit ||
         status == SolveStatus::TimeLimit || status == SolveStatus::SubproblemFailed ||
         status == SolveStatus::Interrupted;
}

std::vector<std::string> Settings::validate() const {
  std::vector<std::string> bad;
  auto need = [&](bool ok, const std::string& field, const std::string& rule, double value) {
    if (ok) return;
    std::ostringstream out;
    out << field << ": " << rule << ", got " << value;
    bad.push_back(out.str());
  };
  need(max_iterations >= 1, "max_iterations", "must be >= 1", max_iterations);
  need(std::isfinite(objective_tolerance) && objective_tolerance > 0, "objective_tolerance", "must be > 0", objective_tolerance);
  need(std::isfinite(time_limit_s) && time_limit_s >= 0, "time_limit_s", "must be >= 0 (0 = none)", time_limit_s);
  need(relaxation_iterations >= 0, "relaxation_iterations", "must be >= 0", relaxation_iterations);
  need(std::isfinite(penalty_initial) && penalty_initial >= 0, "penalty_initial", "must be >= 0", penalty_initial);
  need(std::isfinite(penalty_growth) && penalty_growth >= 1, "penalty_growth", "must be >= 1", penalty_growth);
  need(std::isfinite(penalty_max) && penalty_max >= penalty_initial, "penalty_max", "must be >= penalty_initial", penalty_max);
  need(std::isfinite(binary_tolerance) && binary_tolerance > 0 && binary_tolerance < 0.5, "binary_tolerance",
       "must be in (0, 0.5)", binary_tolerance);
  need(std::isfinite(served_margin) && served_margin >= 1e-6 && served_margin <= 0.1, "served_margin",
       "must be in [1e-6, 0.1] (above the evaluator's tolerance)", served_margin);
  need(certify_iterations >= 1, "certify_iterations", "must be >= 1", certify_iterations);
  need(certify_add_attempts >= 0, "certify_add_attempts", "must be >= 0", certify_add_attempts);
  need(std::isfinite(ipopt_tolerance) && ipopt_tolerance > 0 && ipopt_tolerance < 1e-3, "ipopt_tolerance",
       "must be in (0, 1e-3)", ipopt_tolerance);
  need(std::isfinite(ipopt_bound_push) && ipopt_bound_push > 0 && ipopt_bound_push <= 0.5, "ipopt_bound_push",
       "must be in (0, 0.5]", ipopt_bound_push);
  need(std::isfinite(ipopt_max_hessian_perturbation) && ipopt_max_hessian_perturbation > 0,
       "ipopt_max_hessian_perturbation", "must be > 0", ipopt_max_hessian_perturbation);
  need(std::isfinite(ipm_tolerance) && ipm_tolerance > 0 && ipm_tolerance < 1e-3, "ipm_tolerance",
       "must be in (0, 1e-3)", ipm_tolerance);
  need(ipm_max_iterations >= 1, "ipm_max_iterations", "must be >= 1", ipm_max_iterations);
  need(ipm_print_level >= 0 && ipm_print_level <= 1, "ipm_print_level", "must be 0 or 1", ipm_print_level);
  need(ipopt_max_iterations >= 1, "ipopt_max_iterations", "must be >= 1", ipopt_max_iterations);
  need(ipopt_print_level >= 0 && ipopt_print_level <= 12, "ipopt_print_level", "must be in 0..12", ipopt_print_level);
  need(min_served >= -1, "min_served", "must be >= 0, or -1 for the max-served count", min_served);
  return bad;
}

namespace {

using Setter = std::function<void(Settings&, const std::string&)>;

double parse_double(const std::string& key, const std::string& text) {
  const auto v = detail::parse_real(text);
  if (!v) throw InputError({{key, "expected a finite number, got \"" + text + "\""}});
  return *v;
}

int parse_int(const std::string& key, const std::string& text) {
  const auto v = detail::parse_whole(text);
  if (!v || *v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max())
    throw InputError({{key, "expected an integer, got \"" + text + "\""}});
  return static_cast<int>(*v);
}

bool parse_bool(const std::string& key, const std::string& text) {
  if (text == "true" || text == "1" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "0" || text == "no" || text == "off") return false;
  throw InputError({{key, "expected true or false, got \"" + text + "\""}});
}

const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = {
      {"duplex", [](Settings& s, const std::string& v) { s.duplex = duplex_from_string(v); }},
      {"objective", [](Settings& s, const std::string& v) { s.objective = objective_from_string(v); }},
      {"method", [](Settings& s, const std::string& v) { s.method = method_from_string(v); }},
      {"min_served", [](Settings& s, const std::string& v) { s.min_served = parse_int("min_served", v); }},
      {"allow_fewer", [](Settings& s, const std::string& v) { s.allow_fewer = parse_bool("allow_fewer", v); }},
      {"max_iterations", [](Settings& s, const std::string& v) { s.max_iterations = parse_int("max_iterations", v); }},
      {"objective_tolerance", [](Settings& s, const std::string& v) { s.objective_tolerance = parse_double("objective_tolerance", v); }},
      {"time_limit_s", [](Settings& s, const std::string& v) { s.time_limit_s = parse_double("time_limit_s", v); }},
      {"relaxation_iterations", [](Settings& s, const std::string& v) { s.relaxation_iterations = parse_int("relaxation_iterations", v); }},
      {"penalty_initial", [](Settings& s, const std::string& v) { s.penalty_initial = parse_double("penalty_initial", v); }},
      {"penalty_growth", [](Settings& s, const std::string& v) { s.penalty_growth = parse_double("penalty_growth", v); }},
      {"penalty_max", [](Settings& s, const std::string& v) { s.penalty_max = parse_double("penalty_max", v); }},
      {"binary_tolerance", [](Settings& s, const std::string& v) { s.binary_tolerance = parse_double("binary_tolerance", v); }},
      {"served_margin", [](Settings& s, const std::string& v) { s.served_margin = parse_double("served_margin", v); }},
      {"certify_iterations", [](Settings& s, const std::string& v) { s.certify_iterations = parse_int("certify_iterations", v); }},
      {"certify_add_attempts", [](Settings& s, const std::string& v) { s.certify_add_attempts = parse_int("certify_add_attempts", v); }},
      {"balanced_product_split", [](Settings& s, const std::string& v) { s.balanced_product_split = parse_bool("balanced_product_split", v); }},
      {"running_sum_cache", [](Settings& s, const std::string& v) { s.running_sum_cache = parse_bool("running_sum_cache", v); }},
      {"convexified_hessian", [](Settings& s, const std::string& v) { s.convexified_hessian = parse_bool("convexified_hessian", v); }},
      {"implied_bounds", [](Settings& s, const std::string& v) { s.implied_bounds = parse_bool("implied_bounds", v); }},
      {"warm_start", [](Settings& s, const std::string& v) { s.warm_start = parse_bool("warm_start", v); }},
      {"backend", [](Settings& s, const std::string& v) { s.backend = backend_from_string(v); }},
      {"ipm_tolerance", [](Settings& s, const std::string& v) { s.ipm_tolerance = parse_double("ipm_tolerance", v); }},
      {"ipm_max_iterations", [](Settings& s, const std::string& v) { s.ipm_max_iterations = parse_int("ipm_max_iterations", v); }},
      {"ipm_print_level", [](Settings& s, const std::string& v) { s.ipm_print_level = parse_int("ipm_print_level", v); }},
      {"compute_bound", [](Settings& s, const std::string& v) { s.compute_bound = parse_bool("compute_bound", v); }},
      {"ipopt_tolerance", [](Settings& s, const std::string& v) { s.ipopt_tolerance = parse_double("ipopt_tolerance", v); }},
      {"ipopt_max_iterations", [](Settings& s, const std::string& v) { s.ipopt_max_iterations = parse_int("ipopt_max_iterations", v); }},
      {"ipopt_mu_strategy", [](Settings& s, const std::string& v) {
         if (v != "monotone" && v != "adaptive")
           throw InputError({{"ipopt_mu_strategy", "must be monotone or adaptive, got \"" + v + "\""}});
         s.ipopt_mu_strategy = v;
       }},
      {"ipopt_bound_push", [](Settings& s, const std::string& v) { s.ipopt_bound_push = parse_double("ipopt_bound_push", v); }},
      {"ipopt_max_hessian_perturbation", [](Settings& s, const std::string& v) { s.ipopt_max_hessian_perturbation = parse_double("ipopt_max_hessian_perturbation", v); }},
      {"ipopt_print_level", [](Settings& s, const std::string& v) { s.ipopt_print_level = parse_int("ipopt_print_level", v); }},
  };
  return table;
}

}  // namespace

void apply_setting(Settings& settings, const std::string& key, const std::string& value) {
  const auto it = setters().find(key);
  if (it == setters().end()) {
    std::string known;
    for (const auto& [name, _] : setters()) known += (known.empty() ? "" : ", ") + name;
    throw InputError({{key, "unknown setting; known: " + known}});
  }
  it->second(settings, value);
}

std::vector<std::string> setting_keys() {
  std::vector<std::string> keys;
  for (const auto& [name, _] : setters()) keys.push_back(name);
  return keys;
}

std::string history_to_csv(const std::vector<IterationRecord>& history) {
  std::ostringstream out;
  out.precision(10);
  out << "iteration,phase,objective,lambda_sum,penalty,mu,served_rounded,max_violation,subproblem_status,"
         "ipopt_iterations,approximate_s,solve_s,evaluate_s,elapsed_s\n";
  for (const auto& r : history) {
    out << r.iteration << ',' << r.phase << ',' << r.objective << ',' << r.lambda_sum << ',' << r.penalty << ','
        << r.mu << ',' << r.served_rounded << ',' << r.max_violation << ',' << r.subproblem_status << ','
        << r.ipopt_iterations << ',' << r.approximate_s << ',' << r.solve_s << ',' << r.evaluate_s << ','
        << r.elapsed_s << '\n';
  }
  return out.str();
}

}  // namespace uavrelay
