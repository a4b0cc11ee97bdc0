// Speed of the evaluator: evaluate() on a random plan (fixed seed) for K 200 x N 1000 and the
// paper size K 20 x N 70, FD and HD. The work is O(K N): one rate per link and slot in its
// window, one pass per constraint, one pass per device for the bits and the cache.
#include <benchmark/benchmark.h>

#include <random>
#include <string>

#include "uavrelay/evaluate.hpp"
#include "uavrelay/plan.hpp"
#include "test_support.hpp"
#include "uavrelay/scenario.hpp"

namespace {

using namespace uavrelay;

// docs/MODEL.md defaults with K devices and N slots; the windows scale with N as in the paper
// (s_k in [2, 15], e_k in [25, 50] for N = 70).
Scenario random_scenario(int num_devices, int slots, std::mt19937_64& rng) {
  Scenario s = testing::default_scenario(slots);
  s.name = "bench";
  std::uniform_real_distribution<double> area(0, 500), data_mbit(10, 70);
  std::uniform_int_distribution<int> start(2, std::max(2, slots * 15 / 70)),
      end(slots * 25 / 70, slots * 50 / 70);
  for (int k = 0; k < num_devices; ++k) {
    Device d;
    d.id = "d" + std::to_string(k + 1);
    d.position_m = {area(rng), area(rng)};
    d.data_bits = data_mbit(rng) * 1e6;
    d.start_slot = start(rng);
    d.end_slot = std::max(d.start_slot, end(rng));
    d.power_w = dbm_to_watt(10);
    s.devices.push_back(d);
  }
  return s;
}

// Random shares and powers in every slot (also outside the windows, so that FD interference
// and the budgets see them), mostly within the budgets; random claims.
Plan random_plan(const Scenario& s, Duplex duplex, std::mt19937_64& rng) {
  Plan plan = empty_plan(s, duplex);
  std::uniform_real_distribution<double> unit(0, 1);
  const double share = 1.0 / s.num_devices();
  for (int k = 0; k < s.num_devices(); ++k) {
    DevicePlan& d = plan.devices[k];
    d.served = unit(rng) < 0.5;
    for (int n = 0; n < s.slots; ++n) {
      d.uplink_bandwidth[n] = share * unit(rng);
      d.uplink_power_w[n] = s.devices[k].power_w * unit(rng);
      d.downlink_bandwidth[n] = share * unit(rng);
      d.downlink_power_w[n] = s.uav_power_w * share * unit(rng);
    }
  }
  return plan;
}

void BM_Evaluate(benchmark::State& state) {
  const int num_devices = static_cast<int>(state.range(0));
  const int slots = static_cast<int>(state.range(1));
  const Duplex duplex = state.range(2) == 0 ? Duplex::FD : Duplex::HD;
  std::mt19937_64 rng(20240607);
  const Scenario scenario = random_scenario(num_devices, slots, rng);
  const Plan plan = random_plan(scenario, duplex, rng);
  std::size_t violations = 0;
  for (auto _ : state) {
    Evaluation evaluation = evaluate(scenario, plan);
    violations = evaluation.violations.size();
    benchmark::DoNotOptimize(evaluation);
  }
  state.counters["violations"] = static_cast<double>(violations);
  state.SetLabel(duplex == Duplex::FD ? "fd" : "hd");
}

BENCHMARK(BM_Evaluate)
    ->ArgNames({"K", "N", "hd"})
    ->Args({200, 1000, 0})
    ->Args({200, 1000, 1})
    ->Args({20, 70, 0})
    ->Args({20, 70, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
