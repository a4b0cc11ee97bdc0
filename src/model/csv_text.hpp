// One CSV field as RFC 4180 writes it: quoted when it holds a comma, a quote or a line break
// (a subproblem status such as "Solve_Succeeded (after ipm:..., ...)" does).
#pragma once

#include <string>

namespace uavrelay {

inline std::string csv_quote(const std::string& field) {
  if (field.find_first_of(",\"\n\r") == std::string::npos) return field;
  std::string out = "\"";
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace uavrelay
