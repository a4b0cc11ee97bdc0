// Small shared pieces of the data model: the input error, unit conversions, enum names.
#include <cmath>
#include <sstream>

#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay {

namespace {
std::string join_problems(const std::vector<InputProblem>& problems) {
  std::ostringstream out;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    if (i) out << "\n";
    out << problems[i].to_string();
  }
  return out.str();
}
}  // namespace

InputError::InputError(std::vector<InputProblem> problems)
    : std::runtime_error(join_problems(problems)), problems_(std::move(problems)) {}

double dbm_to_watt(double dbm) { return std::pow(10.0, (dbm - 30.0) / 10.0); }
double watt_to_dbm(double watt) { return 10.0 * std::log10(watt) + 30.0; }
double db_to_linear(double db) { return std::pow(10.0, db / 10.0); }
double linear_to_db(double linear) { return 10.0 * std::log10(linear); }
double default_noise_w(double bandwidth_hz) { return dbm_to_watt(-174.0 + 10.0 * std::log10(bandwidth_hz)); }

const char* to_string(Duplex duplex) { return duplex == Duplex::FD ? "fd" : "hd"; }
const char* to_string(Objective objective) {
  return objective == Objective::MaxServed ? "max-served" : "max-throughput";
}
Duplex duplex_from_string(const std::string& text) {
  if (text == "fd") return Duplex::FD;
  if (text == "hd") return Duplex::HD;
  throw InputError({{"duplex", "must be \"fd\" or \"hd\", got \"" + text + "\""}});
}
Objective objective_from_string(const std::string& text) {
  if (text == "max-served") return Objective::MaxServed;
  if (text == "max-throughput") return Objective::MaxThroughput;
  throw InputError({{"objective", "must be \"max-served\" or \"max-throughput\", got \"" + text + "\""}});
}

}  // namespace uavrelay
