// The floor under every solve (issue 12, defect 3): `solve` never returns fewer served devices
// than the straight-line equal-share plan of docs/MODEL.md, on the scenarios where SCA's
// subproblems break down (end point reachable only at exactly full speed, a device 1e15 m
// away, 200 dBm powers), and the floor itself is a certified plan.
#include <gtest/gtest.h>

#include <cmath>

#include "sca/floor.hpp"
#include "uavrelay/evaluate.hpp"
#include "uavrelay/solve.hpp"

namespace {

using namespace uavrelay;

// The devices docs/MODEL.md's equal-share plan (1/K, P_U/K on the straight line) serves, computed
// here independently of floor.cpp: evaluate, claim what the evaluator says, and count it only
// if the plan with those claims is valid (the cache bound may fail).
int equal_share_served(const Scenario& s, Duplex duplex) {
  Plan plan = equal_share_plan(s, duplex);
  Evaluation ev = evaluate(s, plan);
  for (std::size_t k = 0; k < plan.devices.size(); ++k) plan.devices[k].served = ev.devices[k].served;
  ev = evaluate(s, plan);
  return ev.valid ? ev.served : 0;
}

Scenario paper_scenario(int devices, std::uint64_t seed) {
  GeneratorRequest request;
  request.preset = "paper-default";
  request.seed = seed;
  request.overrides = {{"K", std::to_string(devices)}};
  return generate_scenario(request);
}

// The end point exactly at the reach: V delta (N - 1) = |q_F - q_I|.
Scenario exact_reach_scenario() {
  Scenario s = paper_scenario(8, 3);
  const double distance = std::hypot(s.end_m.x - s.start_m.x, s.end_m.y - s.start_m.y);
  s.max_speed_mps = distance / (s.slot_s * (s.slots - 1));
  return s;
}

Scenario far_device_scenario() {
  Scenario s = paper_scenario(8, 3);
  s.devices.resize(3);
  s.devices[0].position_m = {1e15, 0};
  return s;
}

Scenario huge_power_scenario() {
  Scenario s = paper_scenario(8, 3);
  for (Device& d : s.devices) d.power_w = dbm_to_watt(200);
  s.uav_power_w = dbm_to_watt(200);
  return s;
}

void expect_at_least_floor(const Scenario& s, Method method, Duplex duplex, int expected_floor) {
  const int floor = equal_share_served(s, duplex);
  // The case is only a test if the floor serves someone (8, 2 and 8 devices here).
  ASSERT_EQ(floor, expected_floor);
  Settings settings;
  settings.method = method;
  settings.duplex = duplex;
  settings.time_limit_s = 5;  // the exact-reach case spends its time in failing subproblems
  const SolveResult r = solve(s, settings);
  ASSERT_TRUE(has_certified_plan(r.status)) << to_string(r.status) << ": " << r.message;
  const Evaluation ev = evaluate(s, r.plan);
  EXPECT_TRUE(ev.valid) << (ev.violations.empty() ? "" : ev.violations.front().message);
  EXPECT_EQ(ev.served, r.evaluation.served);
  EXPECT_GE(ev.served, floor) << to_string(method) << ": " << r.message;
}

TEST(Floor, EndPointReachableOnlyAtFullSpeed) {
  const Scenario s = exact_reach_scenario();
  expect_at_least_floor(s, Method::SCA, Duplex::FD, 8);
}

TEST(Floor, DeviceFarAway) {
  const Scenario s = far_device_scenario();
  for (Method m : {Method::SCA, Method::FixedTrajectory}) expect_at_least_floor(s, m, Duplex::FD, 2);
}

TEST(Floor, TwoHundredDbmPowers) {
  const Scenario s = huge_power_scenario();
  for (Method m : {Method::SCA, Method::FixedTrajectory}) expect_at_least_floor(s, m, Duplex::FD, 8);
}

// The floor is a certified plan serving at least what docs/MODEL.md's equal shares serve, in FD and
// HD, and its claims are exactly the evaluator's served set.
TEST(Floor, IsCertifiedAndAtLeastTheEqualSharePlan) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const Scenario s = paper_scenario(20, seed);
    for (Duplex d : {Duplex::FD, Duplex::HD}) {
      const sca::FloorPlan floor = sca::straight_line_floor(s, d);
      ASSERT_TRUE(floor.ok);
      const Evaluation ev = evaluate(s, floor.plan);
      EXPECT_TRUE(ev.valid);
      EXPECT_TRUE(ev.claims_true);
      EXPECT_EQ(ev.served, floor.evaluation.served);
      EXPECT_GE(ev.served, equal_share_served(s, d)) << "seed " << seed << " " << to_string(d);
    }
  }
}

// For fixed-resources the floor keeps to the benchmark's resources: every served device gets
// a1 = a2 = 1/K, p1 = P_k, p2 = P_U/K in its windows, the others nothing.
TEST(Floor, FixedResourcesFloorUsesTheBenchmarkShares) {
  const Scenario s = huge_power_scenario();
  const sca::FloorPlan floor = sca::straight_line_floor(s, Duplex::FD, 1e9, /*per_slot=*/false);
  ASSERT_TRUE(floor.ok);
  const double share = 1.0 / s.num_devices();
  for (int k = 0; k < s.num_devices(); ++k) {
    const DevicePlan& d = floor.plan.devices[k];
    const Windows w = device_windows(s, k, Duplex::FD);
    for (int n = 1; n <= s.slots; ++n) {
      const bool up = d.served && w.in_uplink(n), down = d.served && w.in_downlink(n);
      EXPECT_EQ(d.uplink_bandwidth[n - 1], up ? share : 0.0);
      EXPECT_EQ(d.uplink_power_w[n - 1], up ? s.devices[k].power_w : 0.0);
      EXPECT_EQ(d.downlink_bandwidth[n - 1], down ? share : 0.0);
      EXPECT_EQ(d.downlink_power_w[n - 1], down ? s.uav_power_w * share : 0.0);
    }
  }
  expect_at_least_floor(s, Method::FixedResources, Duplex::FD, 8);
}

// A small cache: the floor drops devices until the cache bound holds, and is still certified.
TEST(Floor, SmallCacheStillCertified) {
  Scenario s = paper_scenario(20, 1);
  s.cache_bits = 30e6;
  const sca::FloorPlan floor = sca::straight_line_floor(s, Duplex::FD);
  ASSERT_TRUE(floor.ok);
  EXPECT_TRUE(evaluate(s, floor.plan).valid);
  EXPECT_LE(floor.evaluation.max_cache_bits, s.cache_bits * (1 + 1e-6));
}

}  // namespace
