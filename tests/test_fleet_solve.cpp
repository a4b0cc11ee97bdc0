// Fleet planning without the joint solver (docs/ALGORITHM.md "Fleets") and the fleet bound
// (docs/BOUND.md "Fleets"): a one-UAV fleet plans exactly as the single-UAV solver, the
// partition follows the documented rule, partitioned plans are certified and never exceed
// the bound, and the separation repair never lets an invalid plan out.
#include <gtest/gtest.h>

#include <algorithm>

#include "fleet_fixtures.hpp"
#include "test_support.hpp"
#include "uavrelay/fleet.hpp"

namespace uavrelay {
namespace {

using testing::make_device;

// Cheap settings: no early stop on the bound, so that the solve itself is compared.
Settings quick_settings(Duplex duplex) {
  Settings s;
  s.duplex = duplex;
  s.max_iterations = 30;
  return s;
}

GeneratorRequest small_fleet_request(std::uint64_t seed, int num_uavs) {
  GeneratorRequest request;
  request.preset = "fleet";
  request.seed = seed;
  request.overrides = {{"K", "8"},        {"N", "50"},       {"M", std::to_string(num_uavs)}, {"area", "600"},
                       {"start_max", "10"}, {"end_min", "20"}, {"end_max", "35"}};
  return request;
}

void expect_same_plan(const Plan& single, const FleetPlan& fleet) {
  ASSERT_EQ(fleet.uavs.size(), 1u);
  ASSERT_EQ(fleet.uavs[0].trajectory_m.size(), single.trajectory_m.size());
  for (std::size_t n = 0; n < single.trajectory_m.size(); ++n) {
    EXPECT_EQ(fleet.uavs[0].trajectory_m[n].x, single.trajectory_m[n].x) << "slot " << n + 1;
    EXPECT_EQ(fleet.uavs[0].trajectory_m[n].y, single.trajectory_m[n].y) << "slot " << n + 1;
  }
  ASSERT_EQ(fleet.devices.size(), single.devices.size());
  for (std::size_t k = 0; k < single.devices.size(); ++k) {
    EXPECT_EQ(fleet.association[k], 0);
    EXPECT_EQ(fleet.devices[k].served, single.devices[k].served);
    EXPECT_EQ(fleet.devices[k].uplink_bandwidth, single.devices[k].uplink_bandwidth);
    EXPECT_EQ(fleet.devices[k].uplink_power_w, single.devices[k].uplink_power_w);
    EXPECT_EQ(fleet.devices[k].downlink_bandwidth, single.devices[k].downlink_bandwidth);
    EXPECT_EQ(fleet.devices[k].downlink_power_w, single.devices[k].downlink_power_w);
  }
}

TEST(FleetSolve, OneUavFleetFormPlansExactlyAsTheSingleForm) {
  GeneratorRequest request;
  request.seed = 3;
  request.overrides = {{"K", "6"}, {"N", "40"}, {"end_min", "20"}, {"end_max", "30"}};
  // Both forms through their files (the files round dBm values to 12 digits).
  const Scenario single = scenario_from_json_text(scenario_to_json_text(generate_scenario(request)));
  // The fleet form of the same scenario, through its file.
  FleetScenario fleet_form = fleet_from_scenario(single);
  fleet_form.single_form = false;
  const FleetScenario fleet = fleet_scenario_from_json_text(fleet_scenario_to_json_text(fleet_form));
  ASSERT_FALSE(fleet.single_form);
  for (Duplex duplex : {Duplex::FD, Duplex::HD}) {
    const Settings settings = quick_settings(duplex);
    const SolveResult a = solve(single, settings);
    ASSERT_TRUE(has_certified_plan(a.status)) << a.message;
    // The joint method (the default) has nothing to coordinate with one UAV: solve() too.
    for (FleetMethod method : {FleetMethod::Partitioned, FleetMethod::Sca}) {
      const FleetSolveResult b = solve_fleet(fleet, method, settings);
      ASSERT_TRUE(has_certified_plan(b.status)) << b.message;
      EXPECT_EQ(b.evaluation.served, a.evaluation.served);
      EXPECT_EQ(b.evaluation.total_throughput_bits, a.evaluation.total_throughput_bits);
      EXPECT_EQ(b.upper_bound, a.upper_bound);
      EXPECT_EQ(b.status, a.status);
      expect_same_plan(a.plan, b.plan);
    }
  }
}

TEST(FleetSolve, PartitionFollowsTheClustersAndTheBandCaps) {
  // Two clusters of three devices, one under each UAV's path, 5 km apart, the gateway halfway.
  Scenario s = testing::default_scenario(40);
  s.start_m = {0, 0};
  s.end_m = {400, 0};
  s.gateway_m = {200, 2500};
  for (int i = 0; i < 3; ++i) s.devices.push_back(make_device("a" + std::to_string(i), {150.0 + 50 * i, 30}, 60, 2, 15));
  for (int i = 0; i < 3; ++i) s.devices.push_back(make_device("b" + std::to_string(i), {150.0 + 50 * i, 5030}, 60, 2, 15));
  FleetScenario fleet = fleet_from_scenario(s);
  fleet.single_form = false;
  fleet.uavs[0].bandwidth_hz = 10e6;
  FleetUav far = fleet.uavs[0];
  far.id = "u2";
  far.start_m = {0, 5000};
  far.end_m = {400, 5000};
  fleet.uavs.push_back(far);
  ASSERT_TRUE(validate(fleet).empty());
  const std::vector<int> association = partition_devices(fleet);
  EXPECT_EQ(association, (std::vector<int>{0, 0, 0, 1, 1, 1}));
  // Band caps: u1 with 3/4 of the band may take ceil(6 * 3/4) = 5 devices, u2 ceil(1.5) = 2.
  fleet.uavs[0].bandwidth_hz = 15e6;
  fleet.uavs[1].bandwidth_hz = 5e6;
  const std::vector<int> capped = partition_devices(fleet);
  EXPECT_LE(std::count(capped.begin(), capped.end(), 1), 2);
  EXPECT_LE(std::count(capped.begin(), capped.end(), 0), 5);
  EXPECT_EQ(capped.size(), 6u);

  // One UAV with the half band it has in the fleet cannot fetch cluster b from 5 km away
  // (60 Mbit in 14 slots; it gets about 1.2 Mbit per slot there with the whole half band);
  // the partitioned fleet serves both clusters.
  fleet.uavs[0].bandwidth_hz = fleet.uavs[1].bandwidth_hz = 10e6;
  const Settings settings = quick_settings(Duplex::FD);
  const FleetSolveResult fleet_result = solve_fleet(fleet, FleetMethod::Partitioned, settings);
  ASSERT_TRUE(has_certified_plan(fleet_result.status)) << fleet_result.message;
  const SolveResult alone = solve(uav_subscenario(fleet, 0, all_devices(fleet)), settings);
  ASSERT_TRUE(has_certified_plan(alone.status)) << alone.message;
  EXPECT_LE(alone.evaluation.served, 3);
  EXPECT_GT(fleet_result.evaluation.served, alone.evaluation.served);
  EXPECT_EQ(fleet_result.evaluation.uavs[1].served, 3);
}

TEST(FleetSolve, PartitionedPlansAreCertifiedAndNeverAboveTheBound) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const FleetScenario fleet = generate_fleet_scenario(small_fleet_request(seed, 2));
    for (Duplex duplex : {Duplex::FD, Duplex::HD}) {
      Settings settings = quick_settings(duplex);
      const FleetSolveResult r = solve_fleet(fleet, FleetMethod::Partitioned, settings);
      ASSERT_TRUE(has_certified_plan(r.status)) << "seed " << seed << ": " << r.message;
      // Certified: the fleet evaluator, run again from the plan alone, passes it.
      const FleetEvaluation again = evaluate(fleet, r.plan);
      EXPECT_TRUE(again.valid) << "seed " << seed;
      EXPECT_EQ(again.served, r.evaluation.served);
      const FleetBoundResult b = fleet_bound(fleet, duplex);
      EXPECT_EQ(b.upper_bound, r.upper_bound);  // the bound of the solve is fleet_bound
      EXPECT_LE(again.served, b.upper_bound) << "seed " << seed;
      EXPECT_LE(again.total_throughput_bits / 1e6, b.throughput_upper_bound_mbit) << "seed " << seed;
      EXPECT_GE(r.gap, 0);
    }
  }
}

// The coupled fleet bound, worked by hand. Two UAVs hover 20 m apart (start = end, V 10 m/s, 6
// slots: neither ever gets more than 30 m from its start), each with the whole 1 MHz of the
// unit-rate channel. Device a, 10 m from both, needs 2 Mbit over uplink slots 1-3 where a UAV
// above it carries about 2 Mbit a slot: either UAV alone can serve it (b_1 = b_2 = 1). Devices
// b and c are 50 km away: their SNR is 3 (100 m / 50 km)^2 = 1.2e-5, about 17 bit/s, so no UAV
// can collect their 2 Mbit. The sum of the UAVs is 2 < K = 3; the coupled MILP counts device a
// once, since it is associated with one UAV at most: 1, which a plan reaches.
TEST(FleetBound, CoupledBoundCountsADeviceOnceWhereTheSumCountsItForEveryUav) {
  Scenario s = testing::unit_rate_scenario(6);
  s.devices = {make_device("a", {10, 0}, 2.0, 1, 4, testing::kUnitDevicePowerDbm),
               make_device("b", {50000, 0}, 2.0, 1, 4, testing::kUnitDevicePowerDbm),
               make_device("c", {0, 50000}, 2.0, 1, 4, testing::kUnitDevicePowerDbm)};
  const FleetScenario fleet = testing::with_second_uav_hovering_20m_away(s);
  for (Duplex duplex : {Duplex::FD, Duplex::HD}) {
    const FleetBoundResult b = fleet_bound(fleet, duplex);
    ASSERT_EQ(b.per_uav.size(), 2u);
    EXPECT_EQ(b.per_uav[0].upper_bound, 1) << to_string(duplex);
    EXPECT_EQ(b.per_uav[1].upper_bound, 1) << to_string(duplex);
    EXPECT_EQ(b.coupled_upper_bound, 1) << to_string(duplex);
    EXPECT_EQ(b.upper_bound, 1) << to_string(duplex);
    EXPECT_EQ(b.method, "coupled-milp") << to_string(duplex);
    EXPECT_TRUE(b.milp_optimal);
    // A plan reaches it, so the bound is exact here, and the solve says optimal.
    const FleetSolveResult r = solve_fleet(fleet, FleetMethod::Partitioned, quick_settings(duplex));
    ASSERT_TRUE(has_certified_plan(r.status)) << r.message;
    EXPECT_EQ(r.evaluation.served, 1) << to_string(duplex);
    EXPECT_EQ(r.upper_bound, 1);
    EXPECT_EQ(r.status, SolveStatus::Optimal) << r.message;
  }
}

// The bound's time limit holds with the coupled MILP (within 10 % plus 1 s): a fleet-m shape
// (K 80, N 80, M 4 over 1,500 m, FD) whose coupled MILP CBC does not finish in 4 s. With
// CBC's preprocessing and heuristics on, this MILP ran 13 s past an 11 s limit on a loaded
// machine; CPU speed changes how far CBC gets, never whether it stops.
TEST(FleetBound, TimeLimitHoldsWithTheCoupledMilp) {
  GeneratorRequest request;
  request.preset = "fleet";
  request.seed = 1;
  request.overrides = {{"K", "80"},        {"N", "80"},     {"M", "4"},       {"area", "1500"},
                       {"start_min", "1"}, {"start_max", "16"}, {"end_min", "30"}, {"end_max", "56"}};
  const FleetScenario fleet = generate_fleet_scenario(request);
  BoundSettings settings;
  settings.time_limit_s = 8.0;
  const FleetBoundResult b = fleet_bound(fleet, Duplex::FD, settings);
  EXPECT_LE(b.seconds, 1.1 * settings.time_limit_s + 1.0) << b.method;
  // On an idle machine the coupled MILP is built and stopped in its share (coupled-milp-time-
  // limit); on a loaded one the per-UAV MILPs may leave it too little time to be built at
  // all, and the limit must hold either way.
  EXPECT_LE(b.upper_bound, fleet.num_devices());
  EXPECT_GE(b.upper_bound, 0);
}

TEST(FleetSolve, BenchmarkMethodsApplyToEveryUav) {
  const FleetScenario fleet = generate_fleet_scenario(small_fleet_request(4, 2));
  const Settings settings = quick_settings(Duplex::FD);
  const FleetSolveResult straight = solve_fleet(fleet, FleetMethod::FixedTrajectory, settings);
  ASSERT_TRUE(has_certified_plan(straight.status)) << straight.message;
  for (int m = 0; m < fleet.num_uavs(); ++m) {
    const auto line = straight_line(uav_subscenario(fleet, m, {}));
    ASSERT_EQ(straight.plan.uavs[m].trajectory_m.size(), line.size());
    for (std::size_t n = 0; n < line.size(); ++n) {
      EXPECT_NEAR(straight.plan.uavs[m].trajectory_m[n].x, line[n].x, 1e-9);
      EXPECT_NEAR(straight.plan.uavs[m].trajectory_m[n].y, line[n].y, 1e-9);
    }
  }
  const FleetSolveResult shares = solve_fleet(fleet, FleetMethod::FixedResources, settings);
  ASSERT_TRUE(has_certified_plan(shares.status)) << shares.message;
  EXPECT_TRUE(evaluate(fleet, shares.plan).valid);
  EXPECT_EQ(shares.plan.association, straight.plan.association);  // the same split
  // Equal shares 1/K_m among UAV m's devices: a served device's uplink fraction is 1/K_m.
  for (std::size_t k = 0; k < shares.plan.devices.size(); ++k) {
    if (!shares.plan.devices[k].served) continue;
    const int m = shares.plan.association[k];
    const double k_m = static_cast<double>(devices_of_uav(shares.plan, m).size());
    const int first = fleet.common.devices[k].start_slot;
    EXPECT_NEAR(shares.plan.devices[k].uplink_bandwidth[first - 1], 1.0 / k_m, 1e-9);
  }
}

TEST(FleetSolve, SeparationIsRepairedOrNoPlanIsReturned) {
  // Two UAVs on the same altitude start 20 m apart with devices between their paths: their
  // optimized trajectories tend to meet; whatever happens, the plan returned is valid.
  FleetScenario fleet = generate_fleet_scenario(small_fleet_request(5, 2));
  fleet.uavs[1].altitude_m = fleet.uavs[0].altitude_m;
  fleet.min_separation_m = 15;
  const FleetSolveResult r = solve_fleet(fleet, FleetMethod::Partitioned, quick_settings(Duplex::FD));
  if (has_certified_plan(r.status)) {
    const FleetEvaluation e = evaluate(fleet, r.plan);
    EXPECT_TRUE(e.valid) << r.message;
    EXPECT_GE(e.min_separation_found_m, 15 - 1e-3);
  } else {
    EXPECT_EQ(r.status, SolveStatus::CertificationFailed);
  }
}

TEST(FleetSolve, RefusesAnUnknownMethodNameAndASingleMethodSetting) {
  EXPECT_EQ(fleet_method_from_string("sca"), FleetMethod::Sca);
  EXPECT_THROW(fleet_method_from_string("joint"), InputError);
  const FleetScenario fleet = generate_fleet_scenario(small_fleet_request(1, 2));
  Settings settings;
  settings.method = Method::FixedTrajectory;
  EXPECT_THROW(solve_fleet(fleet, FleetMethod::Partitioned, settings), InputError);
  // min_served would be asked of every UAV: refused for M > 1, naming the field.
  Settings throughput;
  throughput.objective = Objective::MaxThroughput;
  throughput.min_served = 3;
  try {
    solve_fleet(fleet, FleetMethod::Partitioned, throughput);
    ADD_FAILURE() << "accepted min_served on a fleet";
  } catch (const InputError& error) {
    ASSERT_FALSE(error.problems().empty());
    EXPECT_EQ(error.problems()[0].path, "min_served");
  }
}

}  // namespace
}  // namespace uavrelay

namespace uavrelay {
namespace {

TEST(FleetSimulate, OneUavIsSimulateAndUavsCombineIndependently) {
  const FleetScenario fleet = generate_fleet_scenario(small_fleet_request(6, 2));
  const FleetSolveResult r = solve_fleet(fleet, FleetMethod::Partitioned, quick_settings(Duplex::FD));
  ASSERT_TRUE(has_certified_plan(r.status)) << r.message;
  SimulationOptions options;
  options.trials = 200;
  options.seed = 9;
  std::vector<SimulationResult> per_uav;
  const SimulationResult total = simulate(fleet, r.plan, options, &per_uav);
  ASSERT_EQ(per_uav.size(), 2u);
  EXPECT_EQ(total.planned_served, r.evaluation.served);
  EXPECT_NEAR(total.mean_served, per_uav[0].mean_served + per_uav[1].mean_served, 1e-12);
  ASSERT_EQ(total.served_distribution.size(), 9u);  // 0..K
  double mass = 0, mean = 0;
  for (std::size_t n = 0; n < total.served_distribution.size(); ++n) {
    mass += total.served_distribution[n];
    mean += n * total.served_distribution[n];
  }
  EXPECT_NEAR(mass, 1.0, 1e-12);
  EXPECT_NEAR(mean, total.mean_served, 1e-9);  // the convolution keeps the mean
  // UAV 1 draws from seed + 1: its part alone, simulated with that seed, gives its numbers.
  const std::vector<int> mine = devices_of_uav(r.plan, 1);
  SimulationOptions second = options;
  second.seed = 10;
  const SimulationResult alone = simulate(uav_subscenario(fleet, 1, mine), uav_subplan(r.plan, 1, mine), second);
  EXPECT_EQ(alone.mean_served, per_uav[1].mean_served);

  // One UAV: exactly simulate() of the single scenario.
  GeneratorRequest request;
  request.overrides = {{"K", "4"}, {"N", "40"}, {"end_min", "20"}, {"end_max", "30"}};
  const Scenario single = generate_scenario(request);
  const SolveResult s = solve(single, quick_settings(Duplex::FD));
  ASSERT_TRUE(has_certified_plan(s.status)) << s.message;
  const FleetScenario one = fleet_from_scenario(single);
  const SimulationResult a = simulate(single, s.plan, options);
  const SimulationResult b = simulate(one, fleet_plan_from_plan(one, s.plan), options);
  EXPECT_EQ(simulation_to_json_text(a), simulation_to_json_text(b));
}

}  // namespace
}  // namespace uavrelay
