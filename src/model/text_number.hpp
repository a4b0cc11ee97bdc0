// Whole-text numbers, shared by `--set` keys (solver settings), generator overrides and the
// results CSV reader: the entire text must be the number (no blanks, no trailing characters),
// so "12abc", " 3" and "" are rejected the same way everywhere. Private to the library.
#pragma once

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>

namespace uavrelay::detail {

// A real number; nan and inf only when finite_only is false.
inline std::optional<double> parse_real(const std::string& text, bool finite_only = true) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (*end != '\0') return std::nullopt;
  if (finite_only && !std::isfinite(value)) return std::nullopt;
  return value;
}

// A whole number in base 10 that fits in long long.
inline std::optional<long long> parse_whole(const std::string& text) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (*end != '\0' || errno == ERANGE) return std::nullopt;
  return value;
}

}  // namespace uavrelay::detail
