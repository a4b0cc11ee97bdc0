// Fading simulation of a fleet plan: each UAV's part by the single-UAV simulate() on its
// subscenario (the bands are orthogonal, so a UAV's links fade and interfere only among
// themselves), then combined (fleet.hpp).
#include <algorithm>

#include "uavrelay/fleet.hpp"

namespace uavrelay {

SimulationResult simulate(const FleetScenario& fleet, const FleetPlan& plan, const SimulationOptions& options,
                          std::vector<SimulationResult>* per_uav) {
  check_fleet_plan_shape(fleet, plan);
  check_simulation_options(options);
  // One UAV with every device: simulate() itself (no product or convolution rounding).
  if (fleet.num_uavs() == 1 && devices_of_uav(plan, 0).size() == fleet.common.devices.size()) {
    SimulationResult r = simulate(uav_subscenario(fleet, 0, all_devices(fleet)), uav_subplan(plan, 0, all_devices(fleet)),
                                  options);
    if (per_uav) per_uav->assign(1, r);
    return r;
  }
  SimulationResult total;
  total.trials = options.trials;
  total.seed = options.seed;
  total.rician_k = options.rician_k.value_or(fleet.common.rician_k);
  total.loop_fading = options.loop_fading;
  total.duplex = plan.duplex;
  total.served_distribution = {1.0};  // no UAV yet: 0 delivered surely
  double no_overflow = 1.0;
  total.devices.resize(fleet.common.devices.size());
  for (std::size_t k = 0; k < total.devices.size(); ++k) {
    total.devices[k].id = fleet.common.devices[k].id;
    total.devices[k].data_mbit = fleet.common.devices[k].data_bits / 1e6;
  }
  if (per_uav) per_uav->assign(fleet.uavs.size(), SimulationResult{});
  for (int m = 0; m < fleet.num_uavs(); ++m) {
    const std::vector<int> mine = devices_of_uav(plan, m);
    if (mine.empty()) continue;
    SimulationOptions own = options;
    own.seed = options.seed + static_cast<std::uint64_t>(m);
    SimulationResult r = simulate(uav_subscenario(fleet, m, mine), uav_subplan(plan, m, mine), own);
    total.threads = std::max(total.threads, r.threads);
    total.planned_served += r.planned_served;
    total.mean_served += r.mean_served;
    no_overflow *= 1.0 - r.cache_overflow_probability;
    std::vector<double> sum(total.served_distribution.size() + r.served_distribution.size() - 1, 0.0);
    for (std::size_t a = 0; a < total.served_distribution.size(); ++a)
      for (std::size_t b = 0; b < r.served_distribution.size(); ++b)
        sum[a + b] += total.served_distribution[a] * r.served_distribution[b];
    total.served_distribution = std::move(sum);
    for (std::size_t i = 0; i < mine.size(); ++i) total.devices[mine[i]] = r.devices[i];
    if (per_uav) (*per_uav)[m] = std::move(r);
  }
  total.served_distribution.resize(fleet.common.devices.size() + 1, 0.0);
  total.cache_overflow_probability = 1.0 - no_overflow;
  return total;
}

}  // namespace uavrelay
