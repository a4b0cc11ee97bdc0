// The rate model of docs/MODEL.md: paper Lemma 1 planning rates, FD with residual
// self-interference, HD; the transmission windows; the rates of a whole plan.
#pragma once

#include <vector>

#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay {

// Euler-Mascheroni constant; e^-gamma is the planning gain of Lemma 1.
constexpr double kEulerGamma = 0.57721566490153286;

// The windows of a device (Windows, device_windows) are part of the model: plan.hpp.

// H^2 + |q - w|^2 (m^2): squared UAV-to-ground distance, paper (2).
double squared_link_distance(double altitude_m, Vec2 uav, Vec2 ground);

// Received SNR of a link: gain * omega_0 * p / (d^alpha * nu), with d^2 given.
// gain = e^-gamma for the Lemma 1 planning rate, |h|^2 for an instantaneous one.
double link_snr(double gain, double ref_gain, double power_w, double squared_distance_m2,
                double pathloss_exponent, double noise_plus_interference_w);

// a * B * log2(1 + snr) (bit/s), paper (10) / Lemma 1.
double link_rate_bps(double bandwidth_fraction, double bandwidth_hz, double snr);

// nu_1[k][n]: noise plus interference at the UAV for an uplink (W).
// FD: phi * sum_{j != k} p2[j][n] + sigma^2; HD: sigma^2.
double uplink_noise_plus_interference_w(Duplex duplex, double rsi, double other_downlink_power_w,
                                        double noise_w);

// Per-slot rates (bit/s) of every device of a plan, [k][n] with n = 0..N-1; zero outside the
// device's windows (docs/MODEL.md: a rate earns bits only inside its window).
struct PlanRates {
  std::vector<std::vector<double>> uplink_bps;
  std::vector<std::vector<double>> downlink_bps;
};

// Small-scale gains |h|^2 per [k][n] for an instantaneous evaluation, and the FD loop gain
// |g_U|^2 per slot. nullptr everywhere = the Lemma 1 planning rates (gain e^-gamma, loop 1).
struct LinkGains {
  const std::vector<std::vector<double>>* uplink = nullptr;
  const std::vector<std::vector<double>>* downlink = nullptr;
  const std::vector<double>* loop = nullptr;
};

// The rates of a plan whose shape has been checked (check_plan_shape).
PlanRates plan_rates(const Scenario& scenario, const Plan& plan, const LinkGains& gains = {});

}  // namespace uavrelay
