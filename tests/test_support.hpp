// Scenarios built in code for tests: the same Scenario struct the JSON reader produces.
#pragma once

#include <string>

#include "uavrelay/scenario.hpp"

namespace uavrelay::testing {

// docs/MODEL.md defaults (area 500, GW (0,500), q_I (500,200), q_F (300,0), H 100, B 20 MHz,
// P_U 18 dBm, P_k 10 dBm, V 50, alpha 2.4, omega_0 -30 dB, delta 0.5, rho_RSI -80 dB,
// C 1000 Mbit) with `slots` slots and no devices.
inline Scenario default_scenario(int slots) {
  Scenario s;
  s.name = "test";
  s.slots = slots;
  s.slot_s = 0.5;
  s.gateway_m = {0, 500};
  s.altitude_m = 100;
  s.max_speed_mps = 50;
  s.start_m = {500, 200};
  s.end_m = {300, 0};
  s.uav_power_w = dbm_to_watt(18);
  s.cache_bits = 1000e6;
  s.bandwidth_hz = 20e6;
  s.noise_w = default_noise_w(20e6);
  s.ref_gain = db_to_linear(-30);
  s.pathloss_exponent = 2.4;
  s.rsi = db_to_linear(-80);
  s.rician_k = db_to_linear(10);
  return s;
}

inline Device make_device(const std::string& id, Vec2 position, double data_mbit, int start_slot,
                          int end_slot, double power_dbm = 10) {
  Device d;
  d.id = id;
  d.position_m = position;
  d.data_bits = data_mbit * 1e6;
  d.start_slot = start_slot;
  d.end_slot = end_slot;
  d.power_w = dbm_to_watt(power_dbm);
  return d;
}

}  // namespace uavrelay::testing
