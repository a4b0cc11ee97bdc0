// The polish after SCA (src/sca/polish.hpp, docs/ALGORITHM.md "Polish"): it never returns a
// plan worse than the one it is given, every plan it returns passes the evaluator, it serves
// more where whole downlink slots beat equal shares, and a device whose data is the whole
// cache is served.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sca/polish.hpp"
#include "test_support.hpp"
#include "uavrelay/channel.hpp"
#include "uavrelay/evaluate.hpp"
#include "uavrelay/solve.hpp"

namespace {

using namespace uavrelay;
using uavrelay::testing::default_scenario;
using uavrelay::testing::make_device;

Scenario small_drop(const std::string& preset, int seed, int devices, int slots) {
  GeneratorRequest req;
  req.preset = preset;
  req.seed = seed;
  req.overrides = {{"K", std::to_string(devices)}, {"N", std::to_string(slots)},
                   {"start_max", "5"},             {"end_min", std::to_string(slots / 3)},
                   {"end_max", std::to_string(slots / 2)}};
  return generate_scenario(req);
}

Settings settings_for(Duplex duplex, Objective objective, bool polish) {
  Settings settings;
  settings.duplex = duplex;
  settings.objective = objective;
  settings.polish = polish;
  return settings;
}

// On random small drops (seeds 1-4, FD and HD, both objectives) the solve with the polish
// serves at least as many devices as the one without, and max-throughput delivers at least as
// much; the polish runs after everything else, so the plans differ only where it improved.
TEST(Polish, NeverLowersTheServedCountOrTheThroughputOnRandomDrops) {
  int improved = 0, runs = 0;
  for (const char* preset : {"paper-default", "fig7"})
    for (int seed = 1; seed <= 2; ++seed)
      for (Duplex duplex : {Duplex::FD, Duplex::HD})
        for (Objective objective : {Objective::MaxServed, Objective::MaxThroughput}) {
          const Scenario s = small_drop(preset, seed, 8, 30);
          const SolveResult without = solve(s, settings_for(duplex, objective, false));
          const SolveResult with = solve(s, settings_for(duplex, objective, true));
          const std::string where = std::string(preset) + " seed " + std::to_string(seed) + " " + to_string(duplex) +
                                    " " + to_string(objective);
          ASSERT_TRUE(has_certified_plan(without.status)) << where;
          ASSERT_TRUE(has_certified_plan(with.status)) << where;
          // The returned plan passes the evaluator (claims included).
          const Evaluation ev = evaluate(s, with.plan);
          EXPECT_TRUE(ev.valid) << where;
          EXPECT_GE(with.evaluation.served, without.evaluation.served) << where;
          if (objective == Objective::MaxThroughput) {
            // Bits: the same plan when the polish keeps it; 1 bit of rounding otherwise.
            EXPECT_GE(with.evaluation.total_throughput_bits, without.evaluation.total_throughput_bits - 1) << where;
          }
          // Never above the upper bound (both plans pass the evaluator).
          EXPECT_LE(with.evaluation.served, with.upper_bound) << where;
          improved += with.evaluation.served > without.evaluation.served ||
                      with.evaluation.total_throughput_bits > without.evaluation.total_throughput_bits * (1 + 1e-6);
          ++runs;
        }
  EXPECT_EQ(runs, 16);
  RecordProperty("improved_runs", improved);
}

// Hand-made: four devices under the UAV's straight line, in HD, each with data between what
// the equal shares of docs/MODEL.md deliver and what a quarter of the downlink slots at full
// power deliver. The noise is that of the whole band, so a quarter of the band at a quarter of
// P_U carries less than a quarter of the time at P_U: the equal-share plan serves nobody, the
// polish (whole slots per device) serves all four on the same trajectory.
TEST(Polish, WholeSlotsServeWhatEqualSharesCannot) {
  Scenario s = default_scenario(40);
  s.start_m = {300, 200};
  s.end_m = {300, 200};  // hovering
  s.max_speed_mps = 0;
  s.cache_bits = 1e12;  // not what this case is about
  const int K = 4;
  for (int k = 0; k < K; ++k) s.devices.push_back(make_device("d" + std::to_string(k + 1), {300, 200}, 1, 1, 20));
  const Duplex duplex = Duplex::HD;
  // Downlink Mbit of one whole slot at P_U from the hover point (every slot alike).
  const double snr = link_snr(std::exp(-kEulerGamma), s.ref_gain, s.uav_power_w,
                              squared_link_distance(s.altitude_m, s.start_m, s.gateway_m), s.pathloss_exponent,
                              s.noise_w);
  const double slot_mbit = link_rate_bps(1.0, s.bandwidth_hz, snr) * s.slot_s / 1e6;
  const double shared_slot_mbit =
      link_rate_bps(1.0 / K, s.bandwidth_hz,
                    link_snr(std::exp(-kEulerGamma), s.ref_gain, s.uav_power_w / K,
                             squared_link_distance(s.altitude_m, s.start_m, s.gateway_m), s.pathloss_exponent,
                             s.noise_w)) *
      s.slot_s / 1e6;
  const int downlink_slots = 20;  // slots 21..40
  const double equal_mbit = downlink_slots * shared_slot_mbit, whole_mbit = downlink_slots * slot_mbit / K;
  ASSERT_LT(equal_mbit, 0.9 * whole_mbit);  // the case is what it claims
  // Data a little below a quarter of the slots: room for the splits between devices.
  for (Device& d : s.devices) d.data_bits = (0.5 * equal_mbit + 0.5 * whole_mbit) * 1e6;

  Plan plan = equal_share_plan(s, duplex);
  const Evaluation equal = evaluate(s, plan);
  ASSERT_EQ(equal.served, 0);
  ASSERT_TRUE(equal.valid) << equal.violations.front().message;
  Settings settings = settings_for(duplex, Objective::MaxServed, true);
  const sca::PolishResult polished = sca::polish_resources(s, settings, plan, equal, 0, 10.0);
  ASSERT_TRUE(polished.improved) << polished.note;
  EXPECT_EQ(polished.evaluation.served, K) << polished.note;
  EXPECT_TRUE(polished.milp_optimal);
  EXPECT_TRUE(evaluate(s, polished.plan).valid);
  for (int n = 0; n < s.slots; ++n) {  // the trajectory is the one given
    EXPECT_EQ(polished.plan.trajectory_m[n].x, plan.trajectory_m[n].x);
    EXPECT_EQ(polished.plan.trajectory_m[n].y, plan.trajectory_m[n].y);
  }
}

// A device whose data is exactly the cache: served needs S_k up, and the cache holds only S_k,
// so a plan that collects S_k (1 + served_margin) is refused by the evaluator. The polish plans
// it for exactly S_k: from the empty plan on the straight line it serves the device with the
// cache full to within the evaluator's tolerance; and the solve serves it.
TEST(Polish, ADeviceWhoseDataIsTheWholeCacheIsServed) {
  Scenario s = default_scenario(40);
  s.devices.push_back(make_device("edge", {450, 150}, 30, 2, 15));
  s.cache_bits = s.devices[0].data_bits;  // C == S_1
  for (Duplex duplex : {Duplex::FD, Duplex::HD}) {
    Settings settings = settings_for(duplex, Objective::MaxServed, true);
    Plan empty = equal_share_plan(s, duplex);
    for (DevicePlan& d : empty.devices) {
      d.served = false;
      for (auto* series : {&d.uplink_bandwidth, &d.uplink_power_w, &d.downlink_bandwidth, &d.downlink_power_w})
        std::fill(series->begin(), series->end(), 0.0);
    }
    const Evaluation nothing = evaluate(s, empty);
    ASSERT_TRUE(nothing.valid);
    const sca::PolishResult polished = sca::polish_resources(s, settings, empty, nothing, 0, 10.0);
    ASSERT_TRUE(polished.improved) << polished.note;
    const Evaluation ev = evaluate(s, polished.plan);
    EXPECT_TRUE(ev.valid) << to_string(duplex);
    EXPECT_TRUE(ev.devices[0].served) << to_string(duplex);
    // Collected S_k, not S_k (1 + 1e-5): the cache is full within the evaluator's 1e-6.
    EXPECT_NEAR(ev.max_cache_bits, s.cache_bits, 1e-6 * s.cache_bits);
    EXPECT_LE(ev.devices[0].uplink_bits, s.devices[0].data_bits * (1 + 1e-6));

    const SolveResult result = solve(s, settings);
    ASSERT_TRUE(has_certified_plan(result.status)) << to_string(duplex);
    EXPECT_TRUE(evaluate(s, result.plan).valid);
    EXPECT_EQ(result.evaluation.served, 1) << to_string(duplex) << ": " << result.message;
  }
}

// max-throughput: the polish keeps at least the served count it is given, and its plan passes
// the evaluator; it does not run for fixed-resources (BFD2/BHD2), whose resources are the
// benchmark's.
TEST(Polish, MaxThroughputKeepsTheServedCountAndFixedResourcesIsLeftAlone) {
  const Scenario s = small_drop("paper-default", 3, 8, 30);
  for (Duplex duplex : {Duplex::FD, Duplex::HD}) {
    Settings settings = settings_for(duplex, Objective::MaxThroughput, true);
    const Plan plan = equal_share_plan(s, duplex);
    Plan claimed = plan;
    Evaluation ev = evaluate(s, claimed);
    for (int k = 0; k < s.num_devices(); ++k) claimed.devices[k].served = ev.devices[k].served;
    ev = evaluate(s, claimed);
    if (!ev.valid) continue;  // the cache: nothing to start from
    const sca::PolishResult polished = sca::polish_resources(s, settings, claimed, ev, 0, 10.0);
    EXPECT_TRUE(evaluate(s, polished.plan).valid);
    EXPECT_GE(polished.evaluation.served, ev.served);
    EXPECT_GE(polished.evaluation.total_throughput_bits, ev.total_throughput_bits);

    settings.method = Method::FixedResources;
    settings.objective = Objective::MaxServed;
    const SolveResult fixed = solve(s, settings);
    EXPECT_EQ(fixed.message.find("polish"), std::string::npos) << fixed.message;
  }
}

}  // namespace
