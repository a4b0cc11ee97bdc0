// The straight-line, equal-share floor of docs/MODEL.md: for each scenario file given, the devices
// that the plan "straight line q_I -> q_F, a1 = a2 = 1/K, p1 = P_k, p2 = P_U/K inside the
// windows" serves in FD and in HD, with no optimization at all (and whether that plan keeps
// the cache bound). Usage: equal_share_floor SCENARIO.json...
#include <cstdio>

#include "uavrelay/evaluate.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"

int main(int argc, char** argv) {
  using namespace uavrelay;
  std::printf("%-40s %8s %8s %10s %10s\n", "scenario", "fd", "hd", "fd-valid", "hd-valid");
  for (int i = 1; i < argc; ++i) {
    try {
      const Scenario s = read_scenario(argv[i]);
      int served[2];
      bool cache_ok[2];
      for (int d = 0; d < 2; ++d) {
        Plan plan = equal_share_plan(s, d == 0 ? Duplex::FD : Duplex::HD);
        Evaluation ev = evaluate(s, plan);
        for (std::size_t k = 0; k < plan.devices.size(); ++k) plan.devices[k].served = ev.devices[k].served;
        ev = evaluate(s, plan);  // with true claims: only real constraint violations remain
        served[d] = ev.served;
        cache_ok[d] = ev.valid;
      }
      std::printf("%-40s %8d %8d %10s %10s\n", s.name.c_str(), served[0], served[1], cache_ok[0] ? "yes" : "no",
                  cache_ok[1] ? "yes" : "no");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", argv[i], e.what());
      return 2;
    }
  }
  return 0;
}
