// Fixtures for the rate and evaluator tests: a "unit-rate" channel whose rates are round
// numbers, plan editing helpers, and the set of constraint names an evaluation reports.
#pragma once

#include <cmath>
#include <set>
#include <string>

#include "test_support.hpp"
#include "uavrelay/channel.hpp"
#include "uavrelay/evaluate.hpp"
#include "uavrelay/plan.hpp"

namespace uavrelay::testing {

// Bits one device moves in one slot of the unit-rate scenario with a = 1 at full link power:
// delta * B * log2(1 + 3) = 1 s * 1e6 Hz * 2 = 2e6 bits (see unit_rate_scenario).
constexpr double kUnitFullSlotBits = 2e6;
constexpr double kUnitDevicePowerDbm = 30;  // P_k = 1 W
constexpr double kUnitDownlinkPowerW = 1.0; // half of P_U = 2 W

// A hovering UAV (q_I = q_F = (0, 0)) right above the gateway and every device placed at
// (0, 0), so both distances are d = H = 100 m; alpha = 2, B = 1 MHz, delta = 1 s, no RSI.
// omega_0 is chosen so that the Lemma 1 SNR at 1 W is exactly 3:
//   e^-gamma * omega_0 * 1 W / (H^2 * sigma^2) = 3  =>  omega_0 = 3 e^gamma H^2 sigma^2 / 1 W,
// hence an uplink at p1 = P_k = 1 W and a downlink at p2 = 1 W each carry a * 2 Mbit per slot.
inline Scenario unit_rate_scenario(int slots) {
  Scenario s = default_scenario(slots);
  s.name = "unit-rate";
  s.slot_s = 1.0;
  s.gateway_m = {0, 0};
  s.start_m = {0, 0};
  s.end_m = {0, 0};
  s.altitude_m = 100;
  s.max_speed_mps = 10;
  s.uav_power_w = 2.0;
  s.bandwidth_hz = 1e6;
  s.noise_w = 1e-13;
  s.pathloss_exponent = 2;
  s.rsi = 0;
  s.ref_gain = 3.0 * std::exp(kEulerGamma) * s.altitude_m * s.altitude_m * s.noise_w / 1.0;
  s.cache_bits = 1000e6;
  return s;
}

inline Device unit_device(const std::string& id, double data_mbit, int start_slot, int end_slot) {
  return make_device(id, {0, 0}, data_mbit, start_slot, end_slot, kUnitDevicePowerDbm);
}

// Sets device k's uplink in a 1-based slot.
inline void set_uplink(Plan& plan, int device, int slot, double fraction, double power_w) {
  plan.devices[device].uplink_bandwidth[slot - 1] = fraction;
  plan.devices[device].uplink_power_w[slot - 1] = power_w;
}

inline void set_downlink(Plan& plan, int device, int slot, double fraction, double power_w) {
  plan.devices[device].downlink_bandwidth[slot - 1] = fraction;
  plan.devices[device].downlink_power_w[slot - 1] = power_w;
}

// The distinct constraint names of an evaluation's violations.
inline std::set<std::string> violated_constraints(const Evaluation& evaluation) {
  std::set<std::string> names;
  for (const auto& violation : evaluation.violations) names.insert(violation.constraint);
  return names;
}

// A trajectory along the straight line q_I -> q_F whose first step has length first_step_m,
// the other N-2 steps sharing the rest of the line equally; q[1] = q_I and q[N] = q_F.
inline std::vector<Vec2> line_with_first_step(const Scenario& scenario, double first_step_m) {
  const double dx = scenario.end_m.x - scenario.start_m.x, dy = scenario.end_m.y - scenario.start_m.y;
  const double length = std::hypot(dx, dy);
  const int slots = scenario.slots;
  std::vector<Vec2> q(slots);
  for (int n = 1; n <= slots; ++n) {
    const double along = n == 1 ? 0.0 : first_step_m + (length - first_step_m) * (n - 2) / (slots - 2);
    q[n - 1] = {scenario.start_m.x + dx * along / length, scenario.start_m.y + dy * along / length};
  }
  q.back() = scenario.end_m;
  return q;
}

}  // namespace uavrelay::testing
