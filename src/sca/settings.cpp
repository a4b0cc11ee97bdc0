// Names of the enums and statuses, the history CSV. The settings table: settings_table.cpp.
#include <cmath>
#include <functional>
#include <map>
#include <limits>
#include <sstream>

#include "model/csv_text.hpp"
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

Settings build_settings(const SettingsRequest& request) {
  Settings settings;
  settings.duplex = request.duplex;
  settings.objective = request.objective;
  settings.method = request.method;
  settings.min_served = request.min_served;
  settings.allow_fewer = request.allow_fewer;
  settings.time_limit_s = request.time_limit_s;
  for (const auto& [name, value] : request.set) apply_setting(settings, name, value);
  return settings;
}

std::string history_to_csv(const std::vector<IterationRecord>& history) {
  std::ostringstream out;
  out.precision(10);
  out << "iteration,phase,objective,lambda_sum,penalty,mu,served_rounded,max_violation,subproblem_status,"
         "subproblem_iterations,approximate_s,solve_s,evaluate_s,elapsed_s,assign_s,assigned\n";
  for (const auto& r : history) {
    out << r.iteration << ',' << csv_quote(r.phase) << ',' << r.objective << ',' << r.lambda_sum << ',' << r.penalty << ','
        << r.mu << ',' << r.served_rounded << ',' << r.max_violation << ',' << csv_quote(r.subproblem_status) << ','
        << r.subproblem_iterations << ',' << r.approximate_s << ',' << r.solve_s << ',' << r.evaluate_s << ','
        << r.elapsed_s << ',' << r.assign_s << ',' << (r.assigned ? "true" : "false") << '\n';
  }
  return out.str();
}

}  // namespace uavrelay
