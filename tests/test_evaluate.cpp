// The evaluator (evaluate.hpp) against docs/MODEL.md: one crafted plan per constraint that breaks
// only that constraint, the tolerance edges, the cache accounting worked by hand, the windows,
// valid plans, the report and the JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "evaluate_fixtures.hpp"

namespace uavrelay {
namespace {

using testing::default_scenario;
using testing::kUnitDownlinkPowerW;
using testing::kUnitFullSlotBits;
using testing::line_with_first_step;
using testing::make_device;
using testing::set_downlink;
using testing::set_uplink;
using testing::unit_device;
using testing::unit_rate_scenario;
using testing::violated_constraints;

// Bits are sums of at most a few dozen terms of size <= 1e7 computed in double (relative
// rounding ~1e-16 each, plus log2(4 (1 +- 1e-16)) in the unit-rate channel): the error is below
// 1e-6 bit, so 1e-3 bit is safe while still far below the smallest quantity asserted (0.5 Mbit).
constexpr double kBitsTol = 1e-3;
// Distances are built from ~500 m coordinates (ulp ~1e-13 m); 1e-9 m is well above rounding
// and well below the 1e-5 m amounts asserted.
constexpr double kMetresTol = 1e-9;

using Names = std::set<std::string>;

// docs/MODEL.md defaults, N = 20 (straight-line steps 282.8/19 = 14.9 m < V delta = 25 m), two
// devices; its empty plan breaks nothing and serves nobody.
Scenario paper_scenario() {
  Scenario s = default_scenario(20);
  s.devices.push_back(make_device("d1", {100, 100}, 30, 2, 10));
  s.devices.push_back(make_device("d2", {400, 300}, 20, 3, 12));
  return s;
}

const Violation& only_violation(const Evaluation& evaluation) {
  EXPECT_EQ(1u, evaluation.violations.size());
  static const Violation none{};
  return evaluation.violations.empty() ? none : evaluation.violations.front();
}

TEST(EvaluateValid, EmptyPlanBreaksNothingAndServesNobody) {
  const Scenario s = paper_scenario();
  const Evaluation e = evaluate(s, empty_plan(s, Duplex::FD));
  EXPECT_TRUE(e.valid);
  EXPECT_TRUE(e.claims_true);
  EXPECT_TRUE(e.violations.empty());
  EXPECT_EQ(0, e.served);
  EXPECT_EQ(0.0, e.total_throughput_bits);
  EXPECT_EQ(0.0, e.max_cache_bits);
  EXPECT_EQ(20u, e.cache_bits.size());
}

// Unit-rate channel, N = 4: the device sends 2 full slots (4 Mbit raw) of its S = 1 Mbit and
// relays 2 full slots (4 Mbit raw): served with a margin of 3 Mbit on each link.
TEST(EvaluateValid, DeviceServedWithMarginPasses) {
  Scenario s = unit_rate_scenario(4);
  s.devices.push_back(unit_device("d1", 1, 1, 2));
  Plan plan = empty_plan(s, Duplex::FD);
  for (int slot : {1, 2}) set_uplink(plan, 0, slot, 1.0, s.devices[0].power_w);
  for (int slot : {3, 4}) set_downlink(plan, 0, slot, 1.0, kUnitDownlinkPowerW);
  plan.devices[0].served = true;
  const Evaluation e = evaluate(s, plan);
  EXPECT_TRUE(e.valid) << evaluation_report(s, e);
  EXPECT_EQ(1, e.served);
  ASSERT_EQ(1u, e.devices.size());
  EXPECT_TRUE(e.devices[0].served);
  EXPECT_NEAR(2 * kUnitFullSlotBits, e.devices[0].uplink_bits, kBitsTol);
  EXPECT_NEAR(2 * kUnitFullSlotBits, e.devices[0].downlink_bits, kBitsTol);
  EXPECT_NEAR(1e6, e.devices[0].collected_bits, kBitsTol);
  EXPECT_NEAR(1e6, e.devices[0].delivered_bits, kBitsTol);
  EXPECT_NEAR(1e6, e.served_throughput_bits, kBitsTol);
  EXPECT_NEAR(1e6, e.total_throughput_bits, kBitsTol);
  // Held: 1 Mbit collected in slot 1, kept through slot 3 (delivery counts from the next slot:
  // D[n-1]), gone in slot 4.
  const std::vector<double> held_mbit = {1, 1, 1, 0};
  for (int n = 0; n < 4; ++n) EXPECT_NEAR(held_mbit[n] * 1e6, e.cache_bits[n], kBitsTol) << n;
}

TEST(EvaluateValid, RateThresholdIsPartOfServed) {
  // Uplink a = 1 in slot 1 (2 Mbit/s) and a = 0.25 in slot 2 (0.5 Mbit/s): 2.5 Mbit >= 1 Mbit.
  Scenario s = unit_rate_scenario(4);
  s.devices.push_back(unit_device("d1", 1, 1, 2));
  Plan plan = empty_plan(s, Duplex::FD);
  set_uplink(plan, 0, 1, 1.0, s.devices[0].power_w);
  set_uplink(plan, 0, 2, 0.25, s.devices[0].power_w);
  for (int slot : {3, 4}) set_downlink(plan, 0, slot, 1.0, kUnitDownlinkPowerW);
  plan.devices[0].served = true;
  // A threshold of 0.5 Mbit/s is met in both slots (slot 2 exactly: inside the tolerance).
  s.rate_threshold_bps = 0.5e6;
  EXPECT_TRUE(evaluate(s, plan).valid);
  // 0.6 Mbit/s is not met in slot 2: the device is not served and the claim is false.
  s.rate_threshold_bps = 0.6e6;
  const Evaluation e = evaluate(s, plan);
  EXPECT_FALSE(e.devices[0].served);
  EXPECT_FALSE(e.devices[0].meets_rate_threshold);
  EXPECT_EQ(2, e.devices[0].first_slot_below_threshold);
  ASSERT_EQ(1u, e.violations.size());
  EXPECT_EQ("served-claim", e.violations[0].constraint);
  EXPECT_EQ(2, e.violations[0].slot);
}

// ---- Constraint 1: end points and speed ----

TEST(EvaluateTrajectory, StartPointOffBreaksOnlyStartPoint) {
  const Scenario s = paper_scenario();
  Plan plan = empty_plan(s, Duplex::FD);
  plan.trajectory_m.front().x += 0.01;
  const Evaluation e = evaluate(s, plan);
  EXPECT_FALSE(e.valid);
  EXPECT_EQ(Names{"start-point"}, violated_constraints(e));
  EXPECT_NEAR(0.01, only_violation(e).amount, kMetresTol);
  EXPECT_EQ(1, only_violation(e).slot);
}

TEST(EvaluateTrajectory, EndPointOffBreaksOnlyEndPoint) {
  const Scenario s = paper_scenario();
  Plan plan = empty_plan(s, Duplex::FD);
  plan.trajectory_m.back().y += 0.01;
  const Evaluation e = evaluate(s, plan);
  EXPECT_EQ(Names{"end-point"}, violated_constraints(e));
  EXPECT_EQ(20, only_violation(e).slot);
}

TEST(EvaluateTrajectory, EndPointToleranceIsOneMillimetre) {
  const Scenario s = paper_scenario();
  Plan plan = empty_plan(s, Duplex::FD);
  plan.trajectory_m.back().y += 0.9e-3;
  plan.trajectory_m.front().x -= 0.9e-3;
  EXPECT_TRUE(evaluate(s, plan).valid);
  plan.trajectory_m.back().y += 0.2e-3;  // now 1.1 mm off
  EXPECT_EQ(Names{"end-point"}, violated_constraints(evaluate(s, plan)));
}

TEST(EvaluateTrajectory, TooLongStepBreaksOnlySpeed) {
  const Scenario s = paper_scenario();
  const double max_step = s.max_speed_mps * s.slot_s;  // 25 m
  Plan plan = empty_plan(s, Duplex::FD);
  plan.trajectory_m = line_with_first_step(s, 1.01 * max_step);
  const Evaluation e = evaluate(s, plan);
  EXPECT_EQ(Names{"speed"}, violated_constraints(e));
  EXPECT_EQ(2, only_violation(e).slot);
  EXPECT_NEAR(0.01 * max_step, only_violation(e).amount, kMetresTol);
}

TEST(EvaluateTrajectory, SpeedToleranceIsRelativeToVDelta) {
  const Scenario s = paper_scenario();
  const double max_step = s.max_speed_mps * s.slot_s;
  Plan plan = empty_plan(s, Duplex::FD);
  // Allowed excess 1e-6 * 25 m = 2.5e-5 m: 0.5e-6 relative passes, 2e-6 relative fails.
  plan.trajectory_m = line_with_first_step(s, max_step * (1 + 0.5e-6));
  EXPECT_TRUE(evaluate(s, plan).valid);
  plan.trajectory_m = line_with_first_step(s, max_step * (1 + 2e-6));
  const Evaluation e = evaluate(s, plan);
  EXPECT_EQ(Names{"speed"}, violated_constraints(e));
  EXPECT_NEAR(2e-6 * max_step, only_violation(e).amount, kMetresTol);
}

// ---- Constraint 2: bandwidth ----

TEST(EvaluateBandwidth, UplinkSumAboveOneBreaksOnlyUplinkBandwidth) {
  const Scenario s = paper_scenario();
  Plan plan = empty_plan(s, Duplex::FD);
  set_uplink(plan, 0, 5, 0.6, 0.0);
  set_uplink(plan, 1, 5, 0.6, 0.0);
  const Evaluation e = evaluate(s, plan);
  EXPECT_EQ(Names{"uplink-bandwidth"}, violated_constraints(e));
  EXPECT_EQ(5, only_violation(e).slot);
  EXPECT_NEAR(0.2, only_violation(e).amount, 1e-12);  // 0.6 + 0.6 - 1 up to a few ulps
}

TEST(EvaluateBandwidth, DownlinkSumAboveOneBreaksOnlyDownlinkBandwidth) {
  const Scenario s = paper_scenario();
  Plan plan = empty_plan(s, Duplex::FD);
  set_downlink(plan, 0, 15, 0.7, 0.0);
  set_downlink(plan, 1, 15, 0.7, 0.0);
  const Evaluation e = evaluate(s, plan);
  EXPECT_EQ(Names{"downlink-bandwidth"}, violated_constraints(e));
  EXPECT_EQ(15, only_violation(e).slot);
}

TEST(EvaluateBandwidth, NegativeFractionBreaksOnlyTheRange) {
  const Scenario s = paper_scenario();
  Plan plan = empty_plan(s, Duplex::FD);
  plan.devices[1].uplink_bandwidth[6] = -0.1;
  const Evaluation e = evaluate(s, plan);
  EXPECT_EQ(Names{"uplink-bandwidth-range"}, violated_constraints(e));
  EXPECT_EQ("d2", only_violation(e).device);
  EXPECT_EQ(7, only_violation(e).slot);
  EXPECT_NEAR(0.1, only_violation(e).amount, 1e-15);
}

TEST(EvaluateBandwidth, FractionAboveOneBreaksTheRangeAndHenceTheSum) {
  // A single fraction above 1 makes its slot's sum above 1 too: both are reported.
  const Scenario s = paper_scenario();
  Plan plan = empty_plan(s, Duplex::FD);
  plan.devices[0].downlink_bandwidth[12] = 1.2;
  const Evaluation e = evaluate(s, plan);
  EXPECT_EQ((Names{"downlink-bandwidth-range", "downlink-bandwidth"}), violated_constraints(e));
  for (const auto& v : e.violations) EXPECT_NEAR(0.2, v.amount, 1e-12) << v.constraint;
}

// ---- Constraint 3: power ----

TEST(EvaluatePower, UplinkAboveCapBreaksOnlyUplinkPower) {
  const Scenario s = paper_scenario();
  Plan plan = empty_plan(s, Duplex::FD);
  plan.devices[0].uplink_power_w[3] = 1.01 * s.devices[0].power_w;
  const Evaluation e = evaluate(s, plan);
  EXPECT_EQ(Names{"uplink-power"}, violated_constraints(e));
  EXPECT_EQ("d1", only_violation(e).device);
  EXPECT_EQ(4, only_violation(e).slot);
  EXPECT_NEAR(0.01 * s.devices[0].power_w, only_violation(e).amount, 1e-15);  // 1e-4 W, ulp 1e-18
}

TEST(EvaluatePower, UplinkPowerToleranceIsRelativeToPk) {
  const Scenario s = paper_scenario();
  Plan plan = empty_plan(s, Duplex::FD);
  plan.devices[0].uplink_power_w[3] = (1 + 0.5e-6) * s.devices[0].power_w;
  EXPECT_TRUE(evaluate(s, plan).valid);
  plan.devices[0].uplink_power_w[3] = (1 + 2e-6) * s.devices[0].power_w;
  EXPECT_EQ(Names{"uplink-power"}, violated_constraints(evaluate(s, plan)));
}

TEST(EvaluatePower, NegativeUplinkPowerBreaksOnlyItsSign) {
  const Scenario s = paper_scenario();
  Plan plan = empty_plan(s, Duplex::FD);
  set_uplink(plan, 1, 4, 0.5, -0.001);
  const Evaluation e = evaluate(s, plan);
  EXPECT_EQ(Names{"uplink-power-negative"}, violated_constraints(e));
  EXPECT_EQ(0.0, e.devices[1].uplink_bits);  // a negative power earns nothing
}

TEST(EvaluatePower, NegativeDownlinkPowerBreaksOnlyItsSign) {
  const Scenario s = paper_scenario();
  Plan plan = empty_plan(s, Duplex::FD);
  plan.devices[0].downlink_power_w[15] = -0.001;
  EXPECT_EQ(Names{"downlink-power-negative"}, violated_constraints(evaluate(s, plan)));
}

// Entries just above -1e-6 pass their own range check but count as 0 in the rates, so they
// count as 0 in the slot sums too: they free no budget for the other devices (docs/BOUND.md).
TEST(EvaluateBandwidth, NegativeEntriesWithinToleranceFreeNoBandwidth) {
  Scenario s = paper_scenario();
  for (int k = 0; k < 1000; ++k) s.devices.push_back(make_device("n" + std::to_string(k), {200, 200}, 1, 2, 10));
  Plan plan = empty_plan(s, Duplex::FD);
  set_uplink(plan, 0, 4, 1.0, 0.0);
  set_uplink(plan, 1, 4, 0.5e-3, 0.0);  // the positive shares sum to 1.0005
  // 1000 shares of -0.9e-6, each within its range: signed they would bring the sum to 0.9996.
  for (int k = 2; k < s.num_devices(); ++k) plan.devices[k].uplink_bandwidth[3] = -0.9e-6;
  const Evaluation e = evaluate(s, plan);
  EXPECT_EQ(Names{"uplink-bandwidth"}, violated_constraints(e));
  EXPECT_NEAR(0.5e-3, only_violation(e).amount, 1e-12);  // a 1002-term sum of values <= 1
  // Without the second device's share the plan is valid, negative entries and all.
  plan.devices[1].uplink_bandwidth[3] = 0.0;
  EXPECT_TRUE(evaluate(s, plan).valid);
}

TEST(EvaluatePower, NegativeEntriesWithinToleranceFreeNoDownlinkPower) {
  Scenario s = paper_scenario();
  for (int k = 0; k < 200; ++k) s.devices.push_back(make_device("n" + std::to_string(k), {200, 200}, 1, 2, 10));
  Plan plan = empty_plan(s, Duplex::FD);
  plan.devices[0].downlink_power_w[15] = s.uav_power_w * (1 + 1e-4);
  // 200 entries of -0.9e-6 P_U each, every one within its range: signed, they would bring the
  // slot's sum down to P_U (1 - 0.8e-4); clipped, the sum stays 1e-4 above P_U.
  for (int k = 2; k < s.num_devices(); ++k) plan.devices[k].downlink_power_w[15] = -0.9e-6 * s.uav_power_w;
  const Evaluation e = evaluate(s, plan);
  EXPECT_EQ(Names{"downlink-power"}, violated_constraints(e));
  EXPECT_NEAR(1e-4 * s.uav_power_w, only_violation(e).amount, 1e-9 * s.uav_power_w);  // rounding of a 200-term sum
}

TEST(EvaluatePower, DownlinkSumAbovePuBreaksOnlyDownlinkPower) {
  const Scenario s = paper_scenario();
  Plan plan = empty_plan(s, Duplex::FD);
  plan.devices[0].downlink_power_w[15] = 0.6 * s.uav_power_w;
  plan.devices[1].downlink_power_w[15] = 0.6 * s.uav_power_w;
  const Evaluation e = evaluate(s, plan);
  EXPECT_EQ(Names{"downlink-power"}, violated_constraints(e));
  EXPECT_EQ(16, only_violation(e).slot);
  EXPECT_NEAR(0.2 * s.uav_power_w, only_violation(e).amount, 1e-15);  // ~1.3e-2 W, ulp 1e-18
}

TEST(EvaluatePower, DownlinkSumToleranceIsRelativeToPu) {
  const Scenario s = paper_scenario();
  Plan plan = empty_plan(s, Duplex::FD);
  for (int k : {0, 1}) plan.devices[k].downlink_power_w[15] = 0.5 * (1 + 0.5e-6) * s.uav_power_w;
  EXPECT_TRUE(evaluate(s, plan).valid);
  for (int k : {0, 1}) plan.devices[k].downlink_power_w[15] = 0.5 * (1 + 2e-6) * s.uav_power_w;
  EXPECT_EQ(Names{"downlink-power"}, violated_constraints(evaluate(s, plan)));
}

// ---- Constraint 4: cache ----

// Unit-rate channel, N = 4, S = 2 Mbit, C = 1 Mbit: collect 2 Mbit in slot 1, relay them in
// slot 3. Held (Mbit): slot 1: 2, slot 2: 2, slot 3: 2 (D[2] = 0), slot 4: 0.
TEST(EvaluateCache, HoldingMoreThanCBreaksOnlyCache) {
  Scenario s = unit_rate_scenario(4);
  s.cache_bits = 1e6;
  s.devices.push_back(unit_device("d1", 2, 1, 2));
  Plan plan = empty_plan(s, Duplex::FD);
  set_uplink(plan, 0, 1, 1.0, s.devices[0].power_w);
  set_downlink(plan, 0, 3, 1.0, kUnitDownlinkPowerW);
  plan.devices[0].served = true;
  const Evaluation e = evaluate(s, plan);
  EXPECT_EQ(Names{"cache"}, violated_constraints(e));
  ASSERT_EQ(3u, e.violations.size());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(i + 1, e.violations[i].slot);
    EXPECT_NEAR(1e6, e.violations[i].amount, kBitsTol);  // 2 Mbit held - 1 Mbit capacity
  }
  EXPECT_NEAR(2e6, e.max_cache_bits, kBitsTol);
  EXPECT_TRUE(e.devices[0].served);
}

// Collected bits are capped at S, so the held amount is exactly S = 1 Mbit; C is set just above
// or below it by a relative 0.5e-6 or 2e-6 around the tolerance 1e-6 * C.
TEST(EvaluateCache, ToleranceIsRelativeToC) {
  Scenario s = unit_rate_scenario(4);
  s.devices.push_back(unit_device("d1", 1, 1, 2));
  Plan plan = empty_plan(s, Duplex::FD);
  set_uplink(plan, 0, 1, 1.0, s.devices[0].power_w);  // 2 Mbit raw, 1 Mbit collected
  s.cache_bits = 1e6 / (1 + 0.5e-6);
  EXPECT_TRUE(evaluate(s, plan).valid);
  s.cache_bits = 1e6 / (1 + 2e-6);
  const Evaluation e = evaluate(s, plan);
  EXPECT_EQ(Names{"cache"}, violated_constraints(e));
  EXPECT_EQ(4u, e.violations.size());  // held 1 Mbit in every slot, nothing relayed
}

// The hand-worked two-device example (unit-rate channel: a full slot carries 2 Mbit).
// N = 6, FD. A: S = 3 Mbit, uplink {1,2}, FD downlink {3..6}. B: S = 2 Mbit, uplink {1..4},
// FD downlink {5,6}.
//   A uplink a1 = .75, 1 in slots 1, 2        -> 1.5 + 2 = 3.5 Mbit raw, U_A = 1.5, 3, 3, 3, 3, 3
//   A downlink a2 = 1 in slot 1 (outside, earns nothing), .5, 1, 1 in slots 3, 4, 5
//                                             -> 1 + 2 + 2 = 5 Mbit raw, D_A = 0, 0, 1, 3, 3, 3
//   B uplink a1 = .25, 0, .5, .25 in slots 1..4, .5 in slot 5 (outside)
//                                             -> .5 + 1 + .5 = 2 Mbit raw, U_B = .5, .5, 1.5, 2, 2, 2
//   B downlink a2 = .5 in slot 3 (outside), .5 in slot 6 -> 1 Mbit raw, D_B = 0, 0, 0, 0, 0, 1
// Held in slot n = sum_k U_k[n] - D_k[n-1]:
//   A: 1.5, 3, 3, 3-1=2, 3-3=0, 3-3=0 (over-delivery of 2 Mbit frees nothing: never negative)
//   B: .5, .5, 1.5, 2, 2, 2
//   total: 2, 3.5, 4.5, 4, 2, 2 Mbit
// A is served (3.5 >= 3, 5 >= 3); B is not (1 < 2). Served 3 Mbit, total 3 + 1 = 4 Mbit.
struct TwoDeviceCacheCase {
  Scenario scenario = unit_rate_scenario(6);
  Plan plan;
  explicit TwoDeviceCacheCase(Duplex duplex) {
    scenario.devices.push_back(unit_device("A", 3, 1, 2));
    scenario.devices.push_back(unit_device("B", 2, 1, 4));
    plan = empty_plan(scenario, duplex);
    const double p1 = scenario.devices[0].power_w, p2 = kUnitDownlinkPowerW;
    set_uplink(plan, 0, 1, 0.75, p1);
    set_uplink(plan, 0, 2, 1.0, p1);
    set_downlink(plan, 0, 1, 1.0, p2);
    set_downlink(plan, 0, 3, 0.5, p2);
    set_downlink(plan, 0, 4, 1.0, p2);
    set_downlink(plan, 0, 5, 1.0, p2);
    set_uplink(plan, 1, 1, 0.25, p1);
    set_uplink(plan, 1, 3, 0.5, p1);
    set_uplink(plan, 1, 4, 0.25, p1);
    set_uplink(plan, 1, 5, 0.5, p1);
    set_downlink(plan, 1, 3, 0.5, p2);
    set_downlink(plan, 1, 6, 0.5, p2);
  }
};

void expect_cache_mbit(const std::vector<double>& expected_mbit, const Evaluation& e) {
  ASSERT_EQ(expected_mbit.size(), e.cache_bits.size());
  for (std::size_t n = 0; n < expected_mbit.size(); ++n)
    EXPECT_NEAR(expected_mbit[n] * 1e6, e.cache_bits[n], kBitsTol) << "slot " << n + 1;
}

TEST(EvaluateCache, TwoDeviceHandWorkedFullDuplex) {
  TwoDeviceCacheCase c(Duplex::FD);
  c.plan.devices[0].served = true;
  const Evaluation e = evaluate(c.scenario, c.plan);
  EXPECT_TRUE(e.valid) << evaluation_report(c.scenario, e);
  const DeviceEvaluation& a = e.devices[0];
  const DeviceEvaluation& b = e.devices[1];
  EXPECT_NEAR(3.5e6, a.uplink_bits, kBitsTol);
  EXPECT_NEAR(3e6, a.collected_bits, kBitsTol);    // collection capped at S_A
  EXPECT_NEAR(5e6, a.downlink_bits, kBitsTol);     // slot 1 is outside A's window
  EXPECT_NEAR(3e6, a.delivered_bits, kBitsTol);    // delivery capped at what was collected
  EXPECT_TRUE(a.served);
  EXPECT_NEAR(2e6, b.uplink_bits, kBitsTol);       // slot 5 is outside B's window
  EXPECT_NEAR(1e6, b.downlink_bits, kBitsTol);     // slot 3 is outside B's window
  EXPECT_NEAR(1e6, b.delivered_bits, kBitsTol);
  EXPECT_FALSE(b.served);
  EXPECT_EQ(1, e.served);
  EXPECT_NEAR(3e6, e.served_throughput_bits, kBitsTol);
  EXPECT_NEAR(4e6, e.total_throughput_bits, kBitsTol);  // partial delivery of B counts
  expect_cache_mbit({2, 3.5, 4.5, 4, 2, 2}, e);
  EXPECT_NEAR(4.5e6, e.max_cache_bits, kBitsTol);
}

TEST(EvaluateCache, TwoDeviceCapacityBindsOnlyInTheFullestSlot) {
  TwoDeviceCacheCase c(Duplex::FD);
  c.plan.devices[0].served = true;
  c.scenario.cache_bits = 4e6;  // slot 4 holds exactly 4 Mbit (passes), slot 3 holds 4.5
  const Evaluation e = evaluate(c.scenario, c.plan);
  EXPECT_EQ(Names{"cache"}, violated_constraints(e));
  EXPECT_EQ(3, only_violation(e).slot);
  EXPECT_NEAR(0.5e6, only_violation(e).amount, kBitsTol);
}

// HD, same plan: e_max = 4, both downlink windows are {5, 6}; A's slots 3, 4 earn nothing.
//   A: rawD = 2 Mbit (slot 5), D_A = 0, 0, 0, 0, 2, 2  -> held 1.5, 3, 3, 3, 3, 3-2=1
//   B: unchanged (slot 6)                            -> held .5, .5, 1.5, 2, 2, 2
//   total: 2, 3.5, 4.5, 5, 5, 3 Mbit; nobody served; total throughput 2 + 1 = 3 Mbit.
TEST(EvaluateCache, TwoDeviceHandWorkedHalfDuplex) {
  TwoDeviceCacheCase c(Duplex::HD);
  const Evaluation e = evaluate(c.scenario, c.plan);
  EXPECT_TRUE(e.valid) << evaluation_report(c.scenario, e);
  EXPECT_NEAR(2e6, e.devices[0].downlink_bits, kBitsTol);
  EXPECT_NEAR(2e6, e.devices[0].delivered_bits, kBitsTol);
  EXPECT_FALSE(e.devices[0].served);
  EXPECT_NEAR(1e6, e.devices[1].downlink_bits, kBitsTol);
  EXPECT_EQ(0, e.served);
  EXPECT_EQ(0.0, e.served_throughput_bits);
  EXPECT_NEAR(3e6, e.total_throughput_bits, kBitsTol);
  expect_cache_mbit({2, 3.5, 4.5, 5, 5, 3}, e);
}

// ---- Constraint 5: claims ----

TEST(EvaluateClaims, FalseServedClaimBreaksOnlyServedClaim) {
  const Scenario s = paper_scenario();
  Plan plan = empty_plan(s, Duplex::FD);
  plan.devices[1].served = true;
  const Evaluation e = evaluate(s, plan);
  EXPECT_EQ(Names{"served-claim"}, violated_constraints(e));
  EXPECT_EQ("d2", only_violation(e).device);
  EXPECT_NEAR(s.devices[1].data_bits, only_violation(e).amount, kBitsTol);  // nothing sent at all
  EXPECT_FALSE(e.claims_true);
  EXPECT_EQ(0, e.served);
}

TEST(EvaluateClaims, ServedButDeclaredUnservedBreaksOnlyUnclaimedServed) {
  TwoDeviceCacheCase c(Duplex::FD);  // A is served, but nothing is claimed
  const Evaluation e = evaluate(c.scenario, c.plan);
  EXPECT_EQ(Names{"unclaimed-served"}, violated_constraints(e));
  EXPECT_EQ("A", only_violation(e).device);
  EXPECT_FALSE(e.claims_true);
  EXPECT_FALSE(e.valid);
}

// Served needs rawU >= S (1 - 1e-6): S = 2 Mbit, so 2 bits short passes, 4 bits short fails.
TEST(EvaluateClaims, ServedToleranceIsRelativeToS) {
  Scenario s = unit_rate_scenario(4);
  s.devices.push_back(unit_device("d1", 2, 1, 2));
  Plan plan = empty_plan(s, Duplex::FD);
  for (int slot : {3, 4}) set_downlink(plan, 0, slot, 1.0, kUnitDownlinkPowerW);
  plan.devices[0].served = true;
  set_uplink(plan, 0, 1, 1 - 0.5e-6, s.devices[0].power_w);  // 2e6 - 1 bits
  Evaluation e = evaluate(s, plan);
  EXPECT_TRUE(e.devices[0].served);
  EXPECT_TRUE(e.valid);
  set_uplink(plan, 0, 1, 1 - 2e-6, s.devices[0].power_w);  // 2e6 - 4 bits
  e = evaluate(s, plan);
  EXPECT_FALSE(e.devices[0].served);
  EXPECT_EQ(Names{"served-claim"}, violated_constraints(e));
  EXPECT_NEAR(4.0, only_violation(e).amount, kBitsTol);
}

// ---- Whole plans, shape, outputs ----

TEST(EvaluatePlans, EqualSharesBreakNoResourceConstraint) {
  Scenario s = default_scenario(70);
  for (int k = 0; k < 20; ++k)
    s.devices.push_back(make_device("d" + std::to_string(k + 1), {25.0 * k, 500 - 20.0 * k}, 10 + 3 * k,
                                    2 + k % 10, 25 + k));
  for (Duplex duplex : {Duplex::FD, Duplex::HD}) {
    const Evaluation e = evaluate(s, equal_share_plan(s, duplex));
    // Its claims are all "unserved", so the only possible complaints are unclaimed services.
    for (const auto& v : e.violations) EXPECT_EQ("unclaimed-served", v.constraint) << v.message;
    EXPECT_EQ(static_cast<std::size_t>(e.served), e.violations.size());
  }
}

TEST(EvaluatePlans, ShapeErrorsAreInputErrors) {
  const Scenario s = paper_scenario();
  Plan plan = empty_plan(s, Duplex::FD);
  plan.devices[0].downlink_bandwidth.resize(19);
  EXPECT_THROW(evaluate(s, plan), InputError);
}

TEST(EvaluateOutput, ReportNamesValidityCountsAndViolations) {
  TwoDeviceCacheCase c(Duplex::FD);
  c.scenario.cache_bits = 4e6;
  const std::string report = evaluation_report(c.scenario, evaluate(c.scenario, c.plan));
  EXPECT_NE(std::string::npos, report.find("INVALID")) << report;
  EXPECT_NE(std::string::npos, report.find("served: 1 of 2")) << report;
  EXPECT_NE(std::string::npos, report.find("cache: slot 3")) << report;
  EXPECT_NE(std::string::npos, report.find("unclaimed-served: device A")) << report;
  EXPECT_NE(std::string::npos, report.find("max cache: 4.500000 Mbit of C = 4.000000 Mbit (slot 3)")) << report;
}

TEST(EvaluateOutput, ReportCapsTheListOfViolations) {
  Scenario s = default_scenario(70);
  s.devices.push_back(make_device("d1", {0, 0}, 10, 1, 30));
  Plan plan = empty_plan(s, Duplex::FD);
  for (double& a : plan.devices[0].uplink_bandwidth) a = -0.5;  // 70 range violations
  const Evaluation e = evaluate(s, plan);
  ASSERT_EQ(70u, e.violations.size());
  const std::string report = evaluation_report(s, e);
  EXPECT_NE(std::string::npos, report.find("... and 20 more")) << report;
  EXPECT_EQ(std::string::npos, report.find("slot 51: a1")) << report;  // 51st not listed
  EXPECT_NE(std::string::npos, report.find("slot 50: a1")) << report;
}

TEST(EvaluateOutput, JsonCarriesTheEvaluation) {
  TwoDeviceCacheCase c(Duplex::FD);
  c.scenario.cache_bits = 4e6;
  const Evaluation e = evaluate(c.scenario, c.plan);
  const nlohmann::json j = nlohmann::json::parse(evaluation_to_json_text(e));
  EXPECT_FALSE(j.at("valid").get<bool>());
  EXPECT_FALSE(j.at("claims_true").get<bool>());
  EXPECT_EQ(1, j.at("served").get<int>());
  // Mbit = bits / 1e6, values of a few Mbit: 1e-9 Mbit (1e-3 bit) as kBitsTol.
  EXPECT_NEAR(3.0, j.at("served_throughput_mbit").get<double>(), 1e-9);
  EXPECT_NEAR(4.0, j.at("total_throughput_mbit").get<double>(), 1e-9);
  EXPECT_NEAR(4.5, j.at("max_cache_mbit").get<double>(), 1e-9);
  ASSERT_EQ(6u, j.at("cache_mbit").size());
  EXPECT_NEAR(3.5, j.at("cache_mbit")[1].get<double>(), 1e-9);
  ASSERT_EQ(e.violations.size(), j.at("violations").size());
  EXPECT_EQ(0u, j.at("violations")[0].get<std::string>().rfind("cache: ", 0));
  EXPECT_EQ(e.violations.size(), j.at("violation_count").get<std::size_t>());
  const auto& a = j.at("devices")[0];
  EXPECT_EQ("A", a.at("id").get<std::string>());
  EXPECT_TRUE(a.at("served").get<bool>());
  EXPECT_FALSE(a.at("claimed_served").get<bool>());
  EXPECT_NEAR(3.5, a.at("uplink_mbit").get<double>(), 1e-9);
  EXPECT_NEAR(5.0, a.at("downlink_mbit").get<double>(), 1e-9);
  EXPECT_NEAR(3.0, a.at("collected_mbit").get<double>(), 1e-9);
  EXPECT_NEAR(3.0, a.at("delivered_mbit").get<double>(), 1e-9);
}

}  // namespace
}  // namespace uavrelay
