// The Monte Carlo fading simulation of a plan (docs/SIMULATE.md): the plan reduced to a
// FadingModel once, trials spread over threads, every statistic reduced in trial order.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "sim/fading_model.hpp"
#include "sim/random.hpp"
#include "uavrelay/channel.hpp"
#include "uavrelay/simulate.hpp"

namespace uavrelay {

namespace sim {

namespace {
// As plan_rates: a negative bandwidth or power earns nothing and interferes with nothing.
double physical(double value) { return std::max(value, 0.0); }
}  // namespace

FadingModel::FadingModel(const Scenario& scenario, const Plan& plan)
    : slots_(scenario.slots), cache_bits_(scenario.cache_bits) {
  const int num_devices = scenario.num_devices();
  std::vector<double> total_downlink_w(slots_, 0.0);
  for (const auto& device_plan : plan.devices)
    for (int n = 0; n < slots_; ++n) total_downlink_w[n] += physical(device_plan.downlink_power_w[n]);

  devices_.resize(num_devices);
  for (int k = 0; k < num_devices; ++k) {
    const Device& device = scenario.devices[k];
    const DevicePlan& device_plan = plan.devices[k];
    const Windows windows = device_windows(scenario, k, plan.duplex);
    DeviceLinks& links = devices_[k];
    links.data_bits = device.data_bits;

    for (int slot = std::max(windows.uplink_first, 1); slot <= std::min(windows.uplink_last, slots_); ++slot) {
      const int n = slot - 1;
      const double bandwidth = physical(device_plan.uplink_bandwidth[n]);
      const double power = physical(device_plan.uplink_power_w[n]);
      if (bandwidth == 0.0 || power == 0.0) continue;
      const double other_downlink_w = std::max(total_downlink_w[n] - physical(device_plan.downlink_power_w[n]), 0.0);
      const double nu = uplink_noise_plus_interference_w(plan.duplex, scenario.rsi, other_downlink_w, scenario.noise_w);
      const double interference_w = uplink_noise_plus_interference_w(plan.duplex, scenario.rsi, other_downlink_w, 0.0);
      const double d2 = squared_link_distance(scenario.altitude_m, plan.trajectory_m[n], device.position_m);
      FadingLink link;
      link.slot_index = n;
      link.bits_per_log2 = scenario.slot_s * bandwidth * scenario.bandwidth_hz;
      link.snr_per_gain = link_snr(1.0, scenario.ref_gain, power, d2, scenario.pathloss_exponent, nu);
      link.snr_per_gain_noise_only =
          link_snr(1.0, scenario.ref_gain, power, d2, scenario.pathloss_exponent, scenario.noise_w);
      link.interference_to_noise = interference_w / scenario.noise_w;
      links.uplink.push_back(link);
    }

    for (int slot = std::max(windows.downlink_first, 1); slot <= std::min(windows.downlink_last, slots_); ++slot) {
      const int n = slot - 1;
      const double bandwidth = physical(device_plan.downlink_bandwidth[n]);
      const double power = physical(device_plan.downlink_power_w[n]);
      if (bandwidth == 0.0 || power == 0.0) continue;
      const double d2 = squared_link_distance(scenario.altitude_m, plan.trajectory_m[n], scenario.gateway_m);
      FadingLink link;
      link.slot_index = n;
      link.bits_per_log2 = scenario.slot_s * bandwidth * scenario.bandwidth_hz;
      link.snr_per_gain = link_snr(1.0, scenario.ref_gain, power, d2, scenario.pathloss_exponent, scenario.noise_w);
      link.snr_per_gain_noise_only = link.snr_per_gain;
      links.downlink.push_back(link);
    }
  }
}

TrialScratch FadingModel::make_scratch() const {
  TrialScratch scratch;
  scratch.loop_gain.assign(slots_, 1.0);
  scratch.collected_increment.assign(slots_, 0.0);
  scratch.delivered_increment.assign(slots_, 0.0);
  return scratch;
}

TrialOutcome FadingModel::make_outcome() const {
  TrialOutcome outcome;
  outcome.uplink_bits.assign(devices_.size(), 0.0);
  outcome.downlink_bits.assign(devices_.size(), 0.0);
  return outcome;
}

}  // namespace sim

namespace {

std::string number_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

bool reaches(double bits, double data_bits) {
  return data_bits - bits <= sim::kRelativeTolerance * data_bits;
}

int resolve_threads(int requested, int trials) {
  int threads = requested;
  if (threads == 0) threads = static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(threads, 1, trials);
}

struct MeanAndError {
  double mean = 0;
  double standard_error = 0;
};

// Two-pass mean and standard error of the mean (sample std with n - 1, over sqrt(n)).
MeanAndError mean_and_standard_error(const double* values, int count) {
  MeanAndError result;
  double sum = 0;
  for (int i = 0; i < count; ++i) sum += values[i];
  result.mean = sum / count;
  if (count < 2) return result;
  double squares = 0;
  for (int i = 0; i < count; ++i) squares += (values[i] - result.mean) * (values[i] - result.mean);
  result.standard_error = std::sqrt(squares / (count - 1) / count);
  return result;
}

}  // namespace

const char* to_string(LoopFading loop_fading) { return loop_fading == LoopFading::None ? "none" : "rayleigh"; }

LoopFading loop_fading_from_string(const std::string& text) {
  if (text == "none") return LoopFading::None;
  if (text == "rayleigh") return LoopFading::Rayleigh;
  throw InputError({{"loop_fading", "must be \"none\" or \"rayleigh\", got \"" + text + "\""}});
}

void check_simulation_options(const SimulationOptions& options) {
  std::vector<InputProblem> problems;
  if (options.trials < 1)
    problems.push_back({"trials", "must be at least 1, got " + std::to_string(options.trials)});
  if (options.rician_k && !(std::isfinite(*options.rician_k) && *options.rician_k >= 0.0))
    problems.push_back({"rician_k", "must be a finite number >= 0 (linear), got " + number_text(*options.rician_k)});
  if (options.threads < 0)
    problems.push_back({"threads", "must be >= 0 (0 = all hardware threads), got " + std::to_string(options.threads)});
  if (!problems.empty()) throw InputError(std::move(problems));
}

SimulationResult simulate(const Scenario& scenario, const Plan& plan, const SimulationOptions& options) {
  check_simulation_options(options);
  check_plan_shape(scenario, plan);
  const double rician_k = options.rician_k.value_or(scenario.rician_k);
  if (!(std::isfinite(rician_k) && rician_k >= 0.0))
    throw InputError(std::vector<InputProblem>{
        {"channel.rician_k_db", "the scenario's Rician factor must be finite and >= 0 (linear)"}});

  const int trials = options.trials;
  const int num_devices = scenario.num_devices();
  const sim::FadingModel model(scenario, plan);
  const bool draw_loop = plan.duplex == Duplex::FD && options.loop_fading == LoopFading::Rayleigh;

  // Per-trial results, device-major ([k * trials + t]) so that each device's column is contiguous.
  std::vector<double> uplink_bits(static_cast<std::size_t>(num_devices) * trials);
  std::vector<double> downlink_bits(uplink_bits.size());
  std::vector<char> cache_overflow(trials, 0);

  auto run_trials = [&](int first_trial, int end_trial) {
    sim::TrialScratch scratch = model.make_scratch();
    sim::TrialOutcome outcome = model.make_outcome();
    for (int t = first_trial; t < end_trial; ++t) {
      sim::DrawnGains gains(RandomStream(options.seed, static_cast<std::uint64_t>(t)), rician_k, draw_loop);
      model.run_trial(gains, scratch, outcome);
      for (int k = 0; k < num_devices; ++k) {
        uplink_bits[static_cast<std::size_t>(k) * trials + t] = outcome.uplink_bits[k];
        downlink_bits[static_cast<std::size_t>(k) * trials + t] = outcome.downlink_bits[k];
      }
      cache_overflow[t] = outcome.cache_overflow ? 1 : 0;
    }
  };

  const int threads = resolve_threads(options.threads, trials);
  if (threads == 1) {
    run_trials(0, trials);
  } else {
    std::vector<std::thread> workers;
    workers.reserve(threads);
    for (int i = 0; i < threads; ++i) {
      const int first = static_cast<int>(static_cast<long long>(trials) * i / threads);
      const int end = static_cast<int>(static_cast<long long>(trials) * (i + 1) / threads);
      workers.emplace_back(run_trials, first, end);
    }
    for (auto& worker : workers) worker.join();
  }

  // Reductions, serial and in trial order: the numbers do not depend on the thread count.
  SimulationResult result;
  result.trials = trials;
  result.seed = options.seed;
  result.rician_k = rician_k;
  result.loop_fading = options.loop_fading;
  result.duplex = plan.duplex;
  result.threads = threads;

  const PlanRates planned = plan_rates(scenario, plan);
  std::vector<int> delivered_count(trials, 0);
  std::vector<double> column(trials);
  for (int k = 0; k < num_devices; ++k) {
    const Device& device = scenario.devices[k];
    DeviceSimulation out;
    out.id = device.id;
    out.data_mbit = device.data_bits / 1e6;
    double planned_uplink_bps = 0, planned_downlink_bps = 0;
    for (int n = 0; n < scenario.slots; ++n) {
      planned_uplink_bps += planned.uplink_bps[k][n];
      planned_downlink_bps += planned.downlink_bps[k][n];
    }
    const double planned_uplink_bits = scenario.slot_s * planned_uplink_bps;
    const double planned_downlink_bits = scenario.slot_s * planned_downlink_bps;
    out.planned_served = reaches(planned_uplink_bits, device.data_bits) && reaches(planned_downlink_bits, device.data_bits);
    out.planned_uplink_mbit = planned_uplink_bits / 1e6;
    out.planned_downlink_mbit = planned_downlink_bits / 1e6;

    const double* uplink = uplink_bits.data() + static_cast<std::size_t>(k) * trials;
    const double* downlink = downlink_bits.data() + static_cast<std::size_t>(k) * trials;
    int delivered = 0;
    for (int t = 0; t < trials; ++t) {
      if (reaches(uplink[t], device.data_bits) && reaches(downlink[t], device.data_bits)) {
        ++delivered;
        ++delivered_count[t];
      }
    }
    out.delivery_probability = static_cast<double>(delivered) / trials;

    const MeanAndError uplink_mean = mean_and_standard_error(uplink, trials);
    const MeanAndError downlink_mean = mean_and_standard_error(downlink, trials);
    out.mean_uplink_mbit = uplink_mean.mean / 1e6;
    out.stderr_uplink_mbit = uplink_mean.standard_error / 1e6;
    out.mean_downlink_mbit = downlink_mean.mean / 1e6;
    out.stderr_downlink_mbit = downlink_mean.standard_error / 1e6;

    column.assign(uplink, uplink + trials);
    out.p05_uplink_mbit = nearest_rank_percentile(column, 5.0) / 1e6;
    column.assign(downlink, downlink + trials);
    out.p05_downlink_mbit = nearest_rank_percentile(column, 5.0) / 1e6;

    if (out.planned_served) ++result.planned_served;
    result.devices.push_back(std::move(out));
  }

  std::vector<long long> served_histogram(num_devices + 1, 0);
  long long served_sum = 0, overflows = 0;
  for (int t = 0; t < trials; ++t) {
    ++served_histogram[delivered_count[t]];
    served_sum += delivered_count[t];
    overflows += cache_overflow[t];
  }
  result.mean_served = static_cast<double>(served_sum) / trials;
  result.served_distribution.resize(num_devices + 1);
  for (int m = 0; m <= num_devices; ++m)
    result.served_distribution[m] = static_cast<double>(served_histogram[m]) / trials;
  result.cache_overflow_probability = static_cast<double>(overflows) / trials;
  return result;
}

}  // namespace uavrelay
