// Speed of `uavrelay simulate`: 10,000 fading trials of a K = 20, N = 70 plan (docs/MODEL.md
// defaults), on 1 and 2 threads, Rayleigh (G = 0) and Rician G = 10 dB (the default scenario's
// factor; two uniforms per gain instead of one), and FD with a Rayleigh loop gain.
// Run: build/bench/bench_simulate --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// The plan is the equal-share plan (every device gets 1/K of the band and its full power in its
// whole uplink window, 1/K of the band and P_U/K in its whole downlink window): every link that
// can carry bits does, the most work a plan of this size can ask for.
#include <benchmark/benchmark.h>

#include "sim/fading_model.hpp"
#include "sim/random.hpp"

#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"
#include "test_support.hpp"
#include "uavrelay/simulate.hpp"

namespace {

using namespace uavrelay;

// docs/MODEL.md defaults with K = 20 devices drawn from a fixed stream (uniform positions in the
// 500 m square, S_k in [10, 70] Mbit, s_k in [2, 15], e_k in [25, 50]).
Scenario default_k20_n70_scenario() {
  Scenario s = testing::default_scenario(70);
  s.name = "bench-k20-n70";
  RandomStream stream(2024, 0);
  auto integer_in = [&](int low, int high) {
    return low + static_cast<int>(stream.uniform_open0() * (high - low + 1) - 1e-12);
  };
  for (int k = 0; k < 20; ++k) {
    Device d;
    d.id = "d" + std::to_string(k + 1);
    d.position_m = {500 * stream.uniform_open0(), 500 * stream.uniform_open0()};
    d.data_bits = (10 + 60 * stream.uniform_open0()) * 1e6;
    d.start_slot = integer_in(2, 15);
    d.end_slot = integer_in(25, 50);
    d.power_w = dbm_to_watt(10);
    s.devices.push_back(d);
  }
  return s;
}

const Scenario& bench_scenario() {
  static const Scenario scenario = default_k20_n70_scenario();
  return scenario;
}

const Plan& bench_plan() {
  static const Plan plan = equal_share_plan(bench_scenario(), Duplex::FD);
  return plan;
}

// Args: threads, Rician factor in dB (-1 = Rayleigh, G = 0), loop fading (0 none, 1 Rayleigh).
void BM_Simulate10000Trials(benchmark::State& state) {
  SimulationOptions options;
  options.trials = 10000;
  options.seed = 1;
  options.threads = static_cast<int>(state.range(0));
  options.rician_k = state.range(1) < 0 ? 0.0 : db_to_linear(static_cast<double>(state.range(1)));
  options.loop_fading = state.range(2) ? LoopFading::Rayleigh : LoopFading::None;
  double checksum = 0;
  for (auto _ : state) {
    const SimulationResult result = simulate(bench_scenario(), bench_plan(), options);
    checksum += result.mean_served;
    benchmark::DoNotOptimize(checksum);
  }
  // Links that draw a gain in every trial: the unit of work.
  const sim::FadingModel model(bench_scenario(), bench_plan());
  std::size_t links = 0;
  for (const auto& device : model.devices()) links += device.uplink.size() + device.downlink.size();
  state.counters["links_per_trial"] = static_cast<double>(links);
  state.counters["trials_per_s"] = benchmark::Counter(10000.0 * static_cast<double>(state.iterations()),
                                                      benchmark::Counter::kIsRate);
}

BENCHMARK(BM_Simulate10000Trials)
    ->ArgNames({"threads", "rician_k_db", "loop"})
    ->Args({1, -1, 0})
    ->Args({2, -1, 0})
    ->Args({1, 10, 0})
    ->Args({2, 10, 0})
    ->Args({2, 10, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
