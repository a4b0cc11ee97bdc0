// Speed of the straight-line equal-share floor (src/sca/floor.cpp) that every solve builds
// after certification: paper-default scenarios (seed 1) with K = 20 .. 20000 devices, FD.
// Its work is O(K N log K): about log2 K rounds of one evaluation plus a certification.
#include <benchmark/benchmark.h>

#include <string>

#include "sca/floor.hpp"
#include "uavrelay/scenario.hpp"

namespace {

using namespace uavrelay;

Scenario paper_scenario(int devices) {
  GeneratorRequest request;
  request.preset = "paper-default";
  request.seed = 1;
  request.overrides = {{"K", std::to_string(devices)}};
  return generate_scenario(request);
}

void BM_Floor(benchmark::State& state) {
  const Scenario s = paper_scenario(static_cast<int>(state.range(0)));
  int served = 0;
  for (auto _ : state) {
    const sca::FloorPlan floor = sca::straight_line_floor(s, Duplex::FD);
    served = floor.evaluation.served;
    benchmark::DoNotOptimize(served);
  }
  state.counters["served"] = served;
}
BENCHMARK(BM_Floor)->Arg(20)->Arg(1000)->Arg(5000)->Arg(20000)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
