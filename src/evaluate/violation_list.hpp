// The violation list of the evaluators' reports (single UAV and fleet): one line per
// violation, at most kReportedViolations of them, then a count per constraint of all of them,
// so that a plan broken everywhere gives a short report that still says what is wrong.
// Private to the library.
#pragma once

#include <algorithm>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "uavrelay/evaluate.hpp"

namespace uavrelay::evaluate_internal {

// How many violations a text report lists before it only counts the rest.
constexpr std::size_t kReportedViolations = 50;

// "constraint: message", the line of the text report and of the JSON "violations" list.
inline std::string violation_line(const Violation& violation) {
  return violation.constraint + ": " + violation.message;
}

// The report's section: "violations (n):", the first lines, "... and m more; by constraint:
// c1 n1; c2 n2;". Nothing when there is no violation. V is Violation or a type derived from it.
template <class V>
void write_violation_list(std::ostream& out, const std::vector<V>& violations) {
  if (violations.empty()) return;
  out << "\nviolations (" << violations.size() << "):\n";
  const std::size_t listed = std::min(violations.size(), kReportedViolations);
  for (std::size_t i = 0; i < listed; ++i) out << "  " << violation_line(violations[i]) << "\n";
  if (violations.size() == listed) return;
  std::map<std::string, std::size_t> by_constraint;
  for (const Violation& violation : violations) ++by_constraint[violation.constraint];
  out << "  ... and " << violations.size() - listed << " more; by constraint:";
  for (const auto& [constraint, count] : by_constraint) out << " " << constraint << " " << count << ";";
  out << "\n";
}

}  // namespace uavrelay::evaluate_internal
