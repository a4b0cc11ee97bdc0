// Helpers shared by the experiment tests (single-UAV and fleet).
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "uavrelay/experiment.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay::testing {

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// The problems of parsing `text` as an experiment, as "path: message" lines ("" = it parsed).
inline std::string problems_of(const std::string& text) {
  try {
    (void)experiment_from_json_text(text, "test.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace uavrelay::testing
