// Names of the enums and statuses, the history CSV. The settings table: settings_table.cpp.
#include <cmath>
#include <functional>
#include <map>
#include <limits>
#include <sstream>
#include <type_traits>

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
  const char* separator = "";
  for_each_field(IterationRecord{}, [&](const char* name, const auto&) {
    out << separator << name;
    separator = ",";
  });
  out << '\n';
  for (const auto& r : history) {
    separator = "";
    for_each_field(r, [&](const char*, const auto& value) {
      using T = std::decay_t<decltype(value)>;
      out << separator;
      separator = ",";
      if constexpr (std::is_same_v<T, std::string>) out << csv_quote(value);
      else if constexpr (std::is_same_v<T, bool>) out << (value ? "true" : "false");
      else out << value;
    });
    out << '\n';
  }
  return out.str();
}

}  // namespace uavrelay
