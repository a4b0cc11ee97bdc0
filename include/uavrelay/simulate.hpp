// Monte Carlo fading simulation of a plan (`uavrelay simulate`, docs/SIMULATE.md).
//
// A plan is made with the expected-rate lower bound of paper Lemma 1 (gain e^-gamma). In the
// air every link of every slot fades: each trial draws an independent Rician small-scale gain
// |h|^2 (unit mean, factor G) per link and slot, and in FD optionally a Rayleigh loop gain
// |g_U|^2 per slot, then evaluates the instantaneous rates, bits and cache of docs/MODEL.md.
// Results are a function of (scenario, plan, trials, seed, G, loop fading) only: trial t draws
// from its own stream derived from (seed, t), and every reduction runs in trial order, so the
// number of threads never changes a number.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay {

enum class LoopFading {
  None,      // |g_U|^2 = 1 in every slot (docs/MODEL.md default)
  Rayleigh,  // |g_U|^2 ~ Exp(1), drawn per slot, shared by every uplink of the slot
};
const char* to_string(LoopFading loop_fading);             // "none", "rayleigh"
LoopFading loop_fading_from_string(const std::string& text);  // throws InputError

struct SimulationOptions {
  int trials = 10000;                // >= 1
  std::uint64_t seed = 1;
  std::optional<double> rician_k;    // G (linear, >= 0); unset = the scenario's rician_k
  LoopFading loop_fading = LoopFading::None;
  int threads = 0;                   // >= 0; 0 = std::thread::hardware_concurrency()
};

// Throws InputError naming the option when an option is out of range.
void check_simulation_options(const SimulationOptions& options);

// Per device. Uplink / downlink bits are the raw sums rawU_k[N], rawD_k[N] of docs/MODEL.md, not
// capped at S_k, in Mbit.
struct DeviceSimulation {
  std::string id;
  double data_mbit = 0;              // S_k
  bool planned_served = false;       // served under the Lemma 1 planning rates
  double planned_uplink_mbit = 0;    // rawU_k[N] with gain e^-gamma
  double planned_downlink_mbit = 0;  // rawD_k[N] with gain e^-gamma
  double mean_uplink_mbit = 0;       // mean over trials of rawU_k[N]
  double mean_downlink_mbit = 0;
  double stderr_uplink_mbit = 0;     // standard error of that mean: sample std / sqrt(trials)
  double stderr_downlink_mbit = 0;
  double p05_uplink_mbit = 0;        // 5th nearest-rank percentile over trials
  double p05_downlink_mbit = 0;
  // P(rawU_k[N] >= S_k and rawD_k[N] >= S_k), with the evaluator's relative tolerance 1e-6 on
  // both inequalities.
  double delivery_probability = 0;
};

struct SimulationResult {
  int trials = 0;
  std::uint64_t seed = 0;
  double rician_k = 0;  // G used (linear)
  LoopFading loop_fading = LoopFading::None;
  Duplex duplex = Duplex::FD;
  int threads = 0;      // threads actually used (does not change any number)
  int planned_served = 0;             // devices served under the planning rates
  double mean_served = 0;             // mean number of devices delivered per trial
  std::vector<double> served_distribution;  // [m] = fraction of trials with exactly m delivered, m = 0..K
  // Fraction of trials in which the cache held sum_k (U_k[n] - D_k[n-1]) exceeds C (relative
  // tolerance 1e-6) in at least one slot.
  double cache_overflow_probability = 0;
  std::vector<DeviceSimulation> devices;  // in the scenario's order
};

// The plan's shape must match the scenario (check_plan_shape, else InputError); the options
// must be valid (check_simulation_options, else InputError).
SimulationResult simulate(const Scenario& scenario, const Plan& plan, const SimulationOptions& options = {});

// The JSON object of `uavrelay simulate --json` (keys in docs/SIMULATE.md), and the table.
std::string simulation_to_json_text(const SimulationResult& result);
std::string simulation_report(const SimulationResult& result);

}  // namespace uavrelay
