// Writers of a simulation result: the JSON object of `uavrelay simulate --json` and the table.
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "uavrelay/simulate.hpp"

namespace uavrelay {

namespace {

double rician_k_db(double rician_k) { return rician_k > 0 ? linear_to_db(rician_k) : -INFINITY; }

// printf into a string of the length it needs: a long id or a huge number is never cut.
template <typename... Args>
std::string format(const char* pattern, Args... args) {
  const int length = std::snprintf(nullptr, 0, pattern, args...);
  if (length <= 0) return "";
  std::string text(static_cast<std::size_t>(length) + 1, '\0');
  std::snprintf(text.data(), text.size(), pattern, args...);
  text.resize(static_cast<std::size_t>(length));
  return text;
}

}  // namespace

std::string simulation_to_json_text(const SimulationResult& result) {
  nlohmann::ordered_json out;
  out["format"] = "uavrelay-simulation/1";
  out["trials"] = result.trials;
  out["seed"] = result.seed;
  out["duplex"] = to_string(result.duplex);
  out["rician_k"] = result.rician_k;
  // JSON has no infinity: Rayleigh (G = 0) has no dB value.
  if (result.rician_k > 0)
    out["rician_k_db"] = rician_k_db(result.rician_k);
  else
    out["rician_k_db"] = nullptr;
  out["loop_fading"] = to_string(result.loop_fading);
  out["planned_served"] = result.planned_served;
  out["mean_served"] = result.mean_served;
  out["served_distribution"] = result.served_distribution;
  out["cache_overflow_probability"] = result.cache_overflow_probability;
  nlohmann::ordered_json devices = nlohmann::ordered_json::array();
  for (const auto& d : result.devices) {
    nlohmann::ordered_json device;
    device["id"] = d.id;
    device["data_mbit"] = d.data_mbit;
    device["planned_served"] = d.planned_served;
    device["planned_uplink_mbit"] = d.planned_uplink_mbit;
    device["planned_downlink_mbit"] = d.planned_downlink_mbit;
    device["mean_uplink_mbit"] = d.mean_uplink_mbit;
    device["mean_downlink_mbit"] = d.mean_downlink_mbit;
    device["stderr_uplink_mbit"] = d.stderr_uplink_mbit;
    device["stderr_downlink_mbit"] = d.stderr_downlink_mbit;
    device["p05_uplink_mbit"] = d.p05_uplink_mbit;
    device["p05_downlink_mbit"] = d.p05_downlink_mbit;
    device["delivery_probability"] = d.delivery_probability;
    devices.push_back(std::move(device));
  }
  out["devices"] = std::move(devices);
  return out.dump(1) + "\n";
}

std::string simulation_report(const SimulationResult& result) {
  std::ostringstream out;
  out << "Fading simulation: " << result.trials << " trials, seed " << result.seed << ", "
      << to_string(result.duplex) << ", Rician K "
      << (result.rician_k > 0 ? format("%.2f dB", rician_k_db(result.rician_k)) : std::string("0 (Rayleigh)"))
      << ", loop fading " << to_string(result.loop_fading) << "\n";
  out << "Bits are raw sums over the windows (not capped at S), Mbit; p05 = 5th percentile.\n\n";
  out << format("%-10s %8s %4s | %9s %9s %9s | %9s %9s %9s | %8s\n", "device", "S", "plan", "UL plan", "UL mean",
                "UL p05", "DL plan", "DL mean", "DL p05", "P(deliv)");
  for (const auto& d : result.devices)
    out << format("%-10s %8.3f %4s | %9.3f %9.3f %9.3f | %9.3f %9.3f %9.3f | %8.4f\n", d.id.c_str(), d.data_mbit,
                  d.planned_served ? "yes" : "no", d.planned_uplink_mbit, d.mean_uplink_mbit, d.p05_uplink_mbit,
                  d.planned_downlink_mbit, d.mean_downlink_mbit, d.p05_downlink_mbit, d.delivery_probability);
  out << "\nServed: planned " << result.planned_served << ", mean under fading "
      << format("%.4f", result.mean_served) << "\n";
  out << "Distribution of the number served (m: probability):";
  for (std::size_t m = 0; m < result.served_distribution.size(); ++m)
    if (result.served_distribution[m] > 0) out << " " << m << ": " << format("%.4f", result.served_distribution[m]);
  out << "\n";
  out << "Probability that the cache overflows in some slot: " << format("%.4f", result.cache_overflow_probability)
      << "\n";
  return out.str();
}

}  // namespace uavrelay
