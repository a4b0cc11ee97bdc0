// The rate model of docs/MODEL.md ("Rates", "Windows", "Fading"): paper Lemma 1 planning rates
// (eq. Lemma1_1, Lemma1_2), the instantaneous rates of paper (10), the FD residual
// self-interference of paper (8), and the transmission windows of each device.
#include <algorithm>
#include <cmath>

#include "uavrelay/channel.hpp"

namespace uavrelay {

namespace {

// Lemma 1 replaces the small-scale gain |h|^2 by e^-gamma in the planning rate.
double planning_gain() {
  static const double gain = std::exp(-kEulerGamma);
  return gain;
}

// A negative bandwidth or power is a constraint violation (docs/MODEL.md 2, 3) that the evaluator
// reports; for the rates it earns nothing and interferes with nothing, so that a broken plan
// never yields NaN or negative bits.
double physical(double value) { return std::max(value, 0.0); }

// |h|^2 of one link in one slot: the given gain, or e^-gamma for the planning rate.
double small_scale_gain(const std::vector<std::vector<double>>* gains, int device, int slot_index) {
  return gains ? (*gains)[device][slot_index] : planning_gain();
}

// |g_U|^2 of the FD loop in one slot, 1 unless drawn (docs/MODEL.md "Fading").
double loop_gain(const std::vector<double>* loop, int slot_index) {
  return loop ? (*loop)[slot_index] : 1.0;
}

// Sum over all devices of the downlink power of every slot, sum_j p2[j][n]. All of it
// interferes in FD, inside or outside the devices' windows (docs/MODEL.md "Windows").
std::vector<double> total_downlink_power_per_slot(const Plan& plan, int slots) {
  std::vector<double> total(slots, 0.0);
  for (const auto& device : plan.devices)
    for (int n = 0; n < slots; ++n) total[n] += physical(device.downlink_power_w[n]);
  return total;
}

// d^alpha = (d^2)^(alpha/2): the inverse of the large-scale gain omega_0 d^-alpha / omega_0,
// paper (2_11).
double path_loss(double squared_distance_m2, double pathloss_exponent) {
  return std::pow(squared_distance_m2, 0.5 * pathloss_exponent);
}

double snr_given_path_loss(double gain, double ref_gain, double power_w, double path_loss_value,
                           double noise_plus_interference_w) {
  return gain * ref_gain * power_w / (path_loss_value * noise_plus_interference_w);
}

// d_0[n]^alpha for every slot: the UAV-to-gateway link is shared by all devices' downlinks,
// so its path loss is computed once per slot.
std::vector<double> gateway_path_loss_per_slot(const Scenario& scenario, const Plan& plan) {
  std::vector<double> loss(scenario.slots);
  for (int n = 0; n < scenario.slots; ++n)
    loss[n] = path_loss(squared_link_distance(scenario.altitude_m, plan.trajectory_m[n], scenario.gateway_m),
                        scenario.pathloss_exponent);
  return loss;
}

}  // namespace

double squared_link_distance(double altitude_m, Vec2 uav, Vec2 ground) {
  const double dx = uav.x - ground.x;
  const double dy = uav.y - ground.y;
  return altitude_m * altitude_m + dx * dx + dy * dy;  // paper (2), squared
}

double link_snr(double gain, double ref_gain, double power_w, double squared_distance_m2,
                double pathloss_exponent, double noise_plus_interference_w) {
  return snr_given_path_loss(gain, ref_gain, power_w, path_loss(squared_distance_m2, pathloss_exponent),
                             noise_plus_interference_w);
}

double link_rate_bps(double bandwidth_fraction, double bandwidth_hz, double snr) {
  return bandwidth_fraction * bandwidth_hz * std::log2(1.0 + snr);
}

double uplink_noise_plus_interference_w(Duplex duplex, double rsi, double other_downlink_power_w,
                                        double noise_w) {
  // nu_1[k][n] of Lemma 1: FD hears the UAV's own downlink to the other devices' data.
  if (duplex == Duplex::HD) return noise_w;
  return rsi * other_downlink_power_w + noise_w;
}

PlanRates plan_rates(const Scenario& scenario, const Plan& plan, const LinkGains& gains) {
  const int slots = scenario.slots;
  const int num_devices = scenario.num_devices();
  PlanRates rates;
  rates.uplink_bps.assign(num_devices, std::vector<double>(slots, 0.0));
  rates.downlink_bps.assign(num_devices, std::vector<double>(slots, 0.0));

  const std::vector<double> total_downlink_w = total_downlink_power_per_slot(plan, slots);
  const std::vector<double> gateway_path_loss = gateway_path_loss_per_slot(scenario, plan);

  for (int k = 0; k < num_devices; ++k) {
    const Device& device = scenario.devices[k];
    const DevicePlan& device_plan = plan.devices[k];
    const Windows windows = device_windows(scenario, k, plan.duplex);

    // Uplink r1[k][n], device k -> UAV, inside {s_k..e_k} only.
    for (int slot = std::max(windows.uplink_first, 1); slot <= std::min(windows.uplink_last, slots); ++slot) {
      const int n = slot - 1;
      const double bandwidth = physical(device_plan.uplink_bandwidth[n]);
      const double power = physical(device_plan.uplink_power_w[n]);
      if (bandwidth == 0.0 || power == 0.0) continue;
      // Total minus own; max() guards the rounding of the subtraction.
      const double other_downlink_w = std::max(total_downlink_w[n] - physical(device_plan.downlink_power_w[n]), 0.0);
      const double rsi = scenario.rsi * loop_gain(gains.loop, n);  // phi = rho_RSI |g_U|^2
      const double nu = uplink_noise_plus_interference_w(plan.duplex, rsi, other_downlink_w, scenario.noise_w);
      const double d2 = squared_link_distance(scenario.altitude_m, plan.trajectory_m[n], device.position_m);
      const double snr = link_snr(small_scale_gain(gains.uplink, k, n), scenario.ref_gain, power, d2,
                                  scenario.pathloss_exponent, nu);
      rates.uplink_bps[k][n] = link_rate_bps(bandwidth, scenario.bandwidth_hz, snr);
    }

    // Downlink r2[k][n], UAV -> gateway carrying k's data, inside the downlink window only;
    // the gateway hears noise only (paper (9)).
    for (int slot = std::max(windows.downlink_first, 1); slot <= std::min(windows.downlink_last, slots); ++slot) {
      const int n = slot - 1;
      const double bandwidth = physical(device_plan.downlink_bandwidth[n]);
      const double power = physical(device_plan.downlink_power_w[n]);
      if (bandwidth == 0.0 || power == 0.0) continue;
      const double snr = snr_given_path_loss(small_scale_gain(gains.downlink, k, n), scenario.ref_gain, power,
                                             gateway_path_loss[n], scenario.noise_w);
      rates.downlink_bps[k][n] = link_rate_bps(bandwidth, scenario.bandwidth_hz, snr);
    }
  }
  return rates;
}

}  // namespace uavrelay
