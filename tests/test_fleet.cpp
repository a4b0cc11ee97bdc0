// Fleet scenarios and plans (docs/MODEL.md "Fleets", docs/FILES.md): files round-trip, bad
// files name the field, the subscenario of a UAV is the model restricted to it (band, noise,
// HD e_max), and the fleet evaluator catches every violation of its own checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "evaluate_fixtures.hpp"
#include "fleet_fixtures.hpp"
#include "test_support.hpp"
#include "uavrelay/fleet.hpp"

namespace uavrelay {
namespace {

using json_io_test_json = nlohmann::ordered_json;
using testing::unit_device;
using testing::unit_rate_scenario;

// True when some problem of `error` is at `path` (and its message contains `text`).
bool names_field(const InputError& error, const std::string& path, const std::string& text = "") {
  for (const auto& p : error.problems())
    if (p.path == path && p.message.find(text) != std::string::npos) return true;
  return false;
}

std::string problems_text(const InputError& error) {
  std::string all;
  for (const auto& p : error.problems()) all += p.to_string() + "\n";
  return all;
}

// Two hovering UAVs of the unit-rate channel: u1 at (0, 0), u2 at (20, 0), each with the whole
// 1 MHz (so that a1 = 1 at full power still carries 2 Mbit per slot on either), 6 slots.
FleetScenario two_hovering_uavs() {
  Scenario s = unit_rate_scenario(6);
  s.devices = {unit_device("d1", 2.0, 1, 2), unit_device("d2", 2.0, 1, 2), unit_device("d3", 2.0, 1, 4)};
  return testing::with_second_uav_hovering_20m_away(s);
}

bool has_violation(const FleetEvaluation& e, const std::string& constraint, const std::string& uav) {
  return std::any_of(e.violations.begin(), e.violations.end(),
                     [&](const FleetViolation& v) { return v.constraint == constraint && v.uav == uav; });
}

TEST(FleetFiles, GeneratedFleetRoundTripsByteForByte) {
  GeneratorRequest request;
  request.preset = "fleet";
  request.seed = 7;
  request.overrides = {{"K", "8"}, {"N", "90"}};
  const FleetScenario fleet = generate_fleet_scenario(request);
  ASSERT_EQ(fleet.num_uavs(), 3);
  EXPECT_DOUBLE_EQ(fleet.uavs[1].bandwidth_hz, 20e6 / 3);
  EXPECT_DOUBLE_EQ(fleet.uavs[2].start_m.y - fleet.uavs[0].start_m.y, 40.0);  // starts 20 m apart
  const std::string text = fleet_scenario_to_json_text(fleet);
  EXPECT_NE(text.find("\"uavs\""), std::string::npos);
  EXPECT_EQ(text.find("\"uav\":"), std::string::npos);
  const FleetScenario back = fleet_scenario_from_json_text(text);
  EXPECT_EQ(fleet_scenario_to_json_text(back), text);
  ASSERT_EQ(back.num_uavs(), 3);
  EXPECT_EQ(back.uavs[2].id, "u3");
  EXPECT_DOUBLE_EQ(back.min_separation_m, 10.0);
  EXPECT_EQ(back.common.devices.size(), 8u);
}

TEST(FleetFiles, SingleFormReadsAsAFleetOfOneAndWritesBackUnchanged) {
  GeneratorRequest request;
  request.overrides = {{"K", "5"}};
  const Scenario single = generate_scenario(request);
  const std::string text = scenario_to_json_text(single);
  const FleetScenario fleet = fleet_scenario_from_json_text(text);
  ASSERT_EQ(fleet.num_uavs(), 1);
  EXPECT_EQ(fleet.uavs[0].id, "u1");
  EXPECT_TRUE(fleet.single_form);
  EXPECT_EQ(fleet_scenario_to_json_text(fleet), text);
  // The subscenario of the only UAV with every device is the single scenario exactly.
  EXPECT_EQ(scenario_to_json_text(uav_subscenario(fleet, 0, all_devices(fleet))), text);
}

TEST(FleetFiles, FleetPlanRoundTripsAndKeepsTheAssociation) {
  const FleetScenario fleet = two_hovering_uavs();
  FleetPlan plan = empty_fleet_plan(fleet, Duplex::FD);
  plan.association = {0, 1, -1};
  plan.devices[0].uplink_bandwidth[0] = 0.25;
  const std::string text = fleet_plan_to_json_text(plan);
  EXPECT_NE(text.find("\"uav\": null"), std::string::npos);
  const FleetPlan back = fleet_plan_from_json_text(text);
  EXPECT_EQ(back.association, plan.association);
  ASSERT_EQ(back.uavs.size(), 2u);
  EXPECT_EQ(back.uavs[1].id, "u2");
  EXPECT_DOUBLE_EQ(back.uavs[1].trajectory_m[3].x, 20.0);
  EXPECT_DOUBLE_EQ(back.devices[0].uplink_bandwidth[0], 0.25);
  EXPECT_EQ(fleet_plan_to_json_text(back), text);
}

TEST(FleetFiles, BadFleetFilesNameTheField) {
  const std::string good = fleet_scenario_to_json_text(two_hovering_uavs());
  auto expect_error = [&](const std::string& text, const std::string& path, const std::string& message) {
    try {
      fleet_scenario_from_json_text(text);
      ADD_FAILURE() << "accepted a bad file; expected a problem at " << path;
    } catch (const InputError& error) {
      EXPECT_TRUE(names_field(error, path, message)) << "expected " << path << " (" << message << "), got:\n"
                                                     << problems_text(error);
    }
  };
  auto edited = [&](const std::function<void(json_io_test_json&)>& change) {
    json_io_test_json root = json_io_test_json::parse(good);
    change(root);
    return root.dump();
  };
  // A third UAV with the id of the first.
  expect_error(edited([](auto& j) {
                 auto third = j["uavs"][1];
                 third["id"] = "u1";
                 third["start_m"] = {40, 0};
                 third["end_m"] = {40, 0};
                 j["uavs"].push_back(third);
               }),
               "uavs[2].id", "duplicate");
  expect_error(edited([](auto& j) { j["min_separation_m"] = "ten"; }), "min_separation_m", "number");
  expect_error(edited([](auto& j) { j["min_separation_m"] = -1; }), "min_separation_m", ">= 0");
  expect_error(edited([](auto& j) { j["uavs"][1]["bandwidth_hz"] = 0; }), "uavs[1].bandwidth_hz", "> 0");
  expect_error(edited([](auto& j) { j["uavs"][1]["max_speed_mps"] = -3; }), "uavs[1].max_speed_mps", "> 0");
  expect_error(edited([](auto& j) { j["uavs"][0].erase("id"); }), "uavs[0].id", "missing");
  expect_error(edited([](auto& j) { j["uavs"] = json_io_test_json::array(); }), "uavs", "at least 1");
  expect_error(edited([](auto& j) { j["uav"] = j["uavs"][0]; }), "uav", "exactly one");
  // u2 hovering 5 m from u1: the start (and end) points break the 10 m separation.
  expect_error(edited([](auto& j) {
                 j["uavs"][1]["start_m"] = {5, 0};
                 j["uavs"][1]["end_m"] = {5, 0};
               }),
               "uavs[1].start_m", "min_separation_m");
  // Hostile shapes: too many UAVs (refused before any is read), a UAV that is not an object,
  // "uavs" that is not an array, a NaN-like null.
  expect_error(edited([](auto& j) {
                 auto one = j["uavs"][0];
                 for (int m = 0; m < 101; ++m) j["uavs"].push_back(one);
               }),
               "uavs", "at most 100");
  expect_error(edited([](auto& j) { j["uavs"][0] = 5; }), "uavs[0]", "expected an object");
  expect_error(edited([](auto& j) { j["uavs"] = "u1"; }), "uavs", "expected an array");
  expect_error(edited([](auto& j) { j["uavs"][1]["altitude_m"] = nullptr; }), "uavs[1].altitude_m", "number");
  // A bad common field is still named as in a single-UAV file.
  expect_error(edited([](auto& j) { j["devices"][2]["data_mbit"] = -1; }), "devices[2].data_mbit", "> 0");
}

TEST(FleetFiles, BadFleetPlanNamesTheDeviceUav) {
  const FleetScenario fleet = two_hovering_uavs();
  FleetPlan plan = empty_fleet_plan(fleet, Duplex::FD);
  json_io_test_json root = json_io_test_json::parse(fleet_plan_to_json_text(plan));
  root["devices"][1]["uav"] = "u9";
  try {
    fleet_plan_from_json_text(root.dump());
    ADD_FAILURE() << "accepted a device of an unknown UAV";
  } catch (const InputError& error) {
    EXPECT_TRUE(names_field(error, "devices[1].uav", "u9")) << problems_text(error);
  }
  root["devices"][1].erase("uav");
  try {
    fleet_plan_from_json_text(root.dump());
    ADD_FAILURE() << "accepted a device without \"uav\"";
  } catch (const InputError& error) {
    EXPECT_TRUE(names_field(error, "devices[1].uav", "missing")) << problems_text(error);
  }
}

TEST(FleetModel, SubscenarioHasTheUavsBandNoiseAndTheFleetsLastUplinkSlot) {
  FleetScenario fleet = two_hovering_uavs();
  fleet.uavs[1].bandwidth_hz = 0.25e6;
  // u2 serves d1 alone (e_1 = 2) while d3 of the fleet sends until slot 4.
  const Scenario sub = uav_subscenario(fleet, 1, {0});
  EXPECT_DOUBLE_EQ(sub.bandwidth_hz, 0.25e6);
  EXPECT_DOUBLE_EQ(sub.noise_w, fleet.common.noise_w * 0.25);  // same noise density
  EXPECT_TRUE(validate(sub).empty());
  EXPECT_EQ(device_windows(sub, 0, Duplex::HD).downlink_first, 5);  // after the fleet's e_max 4
  EXPECT_EQ(device_windows(sub, 0, Duplex::FD).downlink_first, 3);  // FD: after its own e_k
  // With every device the override is not needed (its own e_max is the fleet's).
  EXPECT_EQ(uav_subscenario(fleet, 1, all_devices(fleet)).hd_last_uplink_slot, 0);
}

TEST(FleetModel, LastUplinkSlotOverrideIsValidatedAndMovesOnlyHdWindows) {
  Scenario s = unit_rate_scenario(6);
  s.devices = {unit_device("d1", 2.0, 1, 2)};
  s.hd_last_uplink_slot = 4;
  EXPECT_TRUE(validate(s).empty());
  EXPECT_EQ(last_uplink_slot(s), 4);
  EXPECT_EQ(device_windows(s, 0, Duplex::HD).downlink_first, 5);
  EXPECT_EQ(device_windows(s, 0, Duplex::FD).downlink_first, 3);
  for (int bad : {1, 7}) {  // before the devices' own last end_slot 2, or after N = 6
    s.hd_last_uplink_slot = bad;
    const auto problems = validate(s);
    ASSERT_EQ(problems.size(), 1u) << bad;
    EXPECT_EQ(problems[0].path, "hd_last_uplink_slot");
  }
}

// ---- The evaluator: one hand-built plan per check ----

TEST(FleetEvaluator, AnEmptyPlanIsValid) {
  const FleetScenario fleet = two_hovering_uavs();
  const FleetEvaluation e = evaluate(fleet, empty_fleet_plan(fleet, Duplex::FD));
  EXPECT_TRUE(e.valid) << (e.violations.empty() ? "" : e.violations.front().message);
  EXPECT_EQ(e.served, 0);
  EXPECT_DOUBLE_EQ(e.min_separation_found_m, 20.0);
}

TEST(FleetEvaluator, CatchesTwoUavsTooCloseInOneSlot) {
  const FleetScenario fleet = two_hovering_uavs();
  FleetPlan plan = empty_fleet_plan(fleet, Duplex::FD);
  // u2 flies (20,0) -> (10,0) -> (5,0) -> (10,0) -> (20,0) -> (20,0): steps within V delta = 10 m,
  // 5 m from u1 in slot 3 only.
  plan.uavs[1].trajectory_m = {{20, 0}, {10, 0}, {5, 0}, {10, 0}, {20, 0}, {20, 0}};
  const FleetEvaluation e = evaluate(fleet, plan);
  EXPECT_FALSE(e.valid);
  int separations = 0;
  for (const FleetViolation& v : e.violations) {
    EXPECT_EQ(v.constraint, "separation") << v.message;
    if (v.constraint != "separation") continue;
    ++separations;
    EXPECT_EQ(v.slot, 3);
    EXPECT_EQ(v.uav, "u1");
    EXPECT_EQ(v.other_uav, "u2");
    EXPECT_NEAR(v.amount, 5.0, 1e-12);
  }
  EXPECT_EQ(separations, 1);
  // 9.9995 m is within the 1e-3 m tolerance of 10 m; 9.998 m is not.
  plan.uavs[1].trajectory_m = {{20, 0}, {10, 0}, {9.9995, 0}, {10, 0}, {20, 0}, {20, 0}};
  EXPECT_TRUE(evaluate(fleet, plan).valid);
  plan.uavs[1].trajectory_m[2] = {9.998, 0};
  EXPECT_FALSE(evaluate(fleet, plan).valid);
  // A different altitude counts (3-D): 10 m above, 5 m aside is 11.2 m.
  FleetScenario layered = fleet;
  layered.uavs[1].altitude_m = 110;
  plan.uavs[1].trajectory_m[2] = {5, 0};
  EXPECT_TRUE(evaluate(layered, plan).valid);
}

TEST(FleetEvaluator, BudgetsArePerUav) {
  const FleetScenario fleet = two_hovering_uavs();
  FleetPlan plan = empty_fleet_plan(fleet, Duplex::FD);
  // d1 and d2 each take 0.6 of the uplink band in slot 1: fine on two UAVs (orthogonal bands) ...
  plan.association = {0, 1, -1};
  plan.devices[0].uplink_bandwidth[0] = plan.devices[1].uplink_bandwidth[0] = 0.6;
  plan.devices[0].uplink_power_w[0] = plan.devices[1].uplink_power_w[0] = 1.0;
  EXPECT_TRUE(evaluate(fleet, plan).valid);
  // ... but both in u1's budget they exceed it, and the violation names u1.
  plan.association = {0, 0, -1};
  const FleetEvaluation e = evaluate(fleet, plan);
  EXPECT_FALSE(e.valid);
  EXPECT_TRUE(has_violation(e, "uplink-bandwidth", "u1"));
  EXPECT_FALSE(has_violation(e, "uplink-bandwidth", "u2"));
}

TEST(FleetEvaluator, CatchesLinksOfAnUnassociatedDeviceAndItsServedClaim) {
  const FleetScenario fleet = two_hovering_uavs();
  FleetPlan plan = empty_fleet_plan(fleet, Duplex::FD);
  plan.devices[2].downlink_power_w[4] = 0.5;  // d3 has no UAV but transmits
  FleetEvaluation e = evaluate(fleet, plan);
  EXPECT_FALSE(e.valid);
  ASSERT_EQ(e.violations.size(), 1u);
  EXPECT_EQ(e.violations[0].constraint, "unassociated-links");
  EXPECT_EQ(e.violations[0].device, "d3");
  plan.devices[2].downlink_power_w[4] = 0;
  plan.devices[2].served = true;
  e = evaluate(fleet, plan);
  ASSERT_EQ(e.violations.size(), 1u);
  EXPECT_EQ(e.violations[0].constraint, "served-claim");
}

TEST(FleetEvaluator, CatchesACacheOverflowOnOneUavOnly) {
  FleetScenario fleet = two_hovering_uavs();
  fleet.uavs[1].cache_bits = 1e6;  // u2 holds 1 Mbit; d2 brings its 1.5 Mbit in slot 1
  fleet.common.devices[1].data_bits = 1.5e6;  // u2 is 20 m aside: 1.96 Mbit per full slot
  FleetPlan plan = empty_fleet_plan(fleet, Duplex::FD);
  plan.association = {0, 1, -1};
  for (int k = 0; k < 2; ++k) {
    plan.devices[k].uplink_bandwidth[0] = 1.0;
    plan.devices[k].uplink_power_w[0] = 1.0;  // d1: 2 Mbit up in slot 1 (unit-rate channel)
    plan.devices[k].downlink_bandwidth[2] = 1.0;
    plan.devices[k].downlink_power_w[2] = 1.0;  // all of it down in slot 3
    plan.devices[k].served = true;
  }
  const FleetEvaluation e = evaluate(fleet, plan);
  EXPECT_FALSE(e.valid);
  EXPECT_TRUE(has_violation(e, "cache", "u2"));
  EXPECT_FALSE(has_violation(e, "cache", "u1"));
  for (const FleetViolation& v : e.violations) EXPECT_EQ(v.constraint, "cache") << v.message;
  EXPECT_EQ(e.served, 2);
  EXPECT_NEAR(e.uavs[1].max_cache_bits, 1.5e6, 1e-3);  // U = min(S, raw) is held until slot 3
  // With room for it the same plan is valid.
  fleet.uavs[1].cache_bits = 1.5e6;
  EXPECT_TRUE(evaluate(fleet, plan).valid);
}

TEST(FleetEvaluator, HdRelaysOnlyAfterTheFleetsLastUplinkSlot) {
  const FleetScenario fleet = two_hovering_uavs();
  FleetPlan plan = empty_fleet_plan(fleet, Duplex::HD);
  plan.association = {0, 1, 1};  // u1 has d1 (e = 2); d3 on u2 sends until slot 4
  plan.devices[0].uplink_bandwidth[0] = 1.0;
  plan.devices[0].uplink_power_w[0] = 1.0;
  plan.devices[0].downlink_bandwidth[2] = 1.0;  // slot 3: before the fleet's e_max + 1 = 5
  plan.devices[0].downlink_power_w[2] = 1.0;
  FleetEvaluation e = evaluate(fleet, plan);
  EXPECT_FALSE(e.devices[0].served);
  EXPECT_DOUBLE_EQ(e.devices[0].downlink_bits, 0.0);
  // In slot 5 it counts.
  std::swap(plan.devices[0].downlink_bandwidth[2], plan.devices[0].downlink_bandwidth[4]);
  std::swap(plan.devices[0].downlink_power_w[2], plan.devices[0].downlink_power_w[4]);
  plan.devices[0].served = true;
  e = evaluate(fleet, plan);
  EXPECT_TRUE(e.valid) << (e.violations.empty() ? "" : e.violations.front().message);
  EXPECT_TRUE(e.devices[0].served);
}

TEST(FleetEvaluator, OneUavFleetGivesTheSingleEvaluatorsNumbers) {
  Scenario s = unit_rate_scenario(6);
  s.devices = {unit_device("d1", 2.0, 1, 2), unit_device("d2", 3.0, 1, 3)};
  Plan plan = empty_plan(s, Duplex::FD);
  plan.devices[0].uplink_bandwidth[0] = 0.7;
  plan.devices[0].uplink_power_w[0] = 1.0;
  plan.devices[0].downlink_bandwidth[3] = 1.0;
  plan.devices[0].downlink_power_w[3] = 1.5;
  const Evaluation single = evaluate(s, plan);
  const FleetScenario fleet = fleet_from_scenario(s);
  const FleetEvaluation e = evaluate(fleet, fleet_plan_from_plan(fleet, plan));
  EXPECT_EQ(e.served, single.served);
  EXPECT_EQ(e.total_throughput_bits, single.total_throughput_bits);
  EXPECT_EQ(e.violations.size(), single.violations.size());
  EXPECT_EQ(e.uavs[0].cache_bits, single.cache_bits);
}

TEST(FleetEvaluator, ReportListsFiftyViolationsThenCountsEveryOneByConstraint) {
  const FleetScenario fleet = two_hovering_uavs();
  FleetPlan plan = empty_fleet_plan(fleet, Duplex::FD);
  // Every entry of the three devices, all on u1, negative: 3 devices x 6 slots x 4 entries =
  // 72 range violations, more than the 50 a report lists.
  std::fill(plan.association.begin(), plan.association.end(), 0);
  for (DevicePlan& d : plan.devices)
    for (auto* v : {&d.uplink_bandwidth, &d.uplink_power_w, &d.downlink_bandwidth, &d.downlink_power_w})
      for (double& x : *v) x = -0.5;
  const FleetEvaluation e = evaluate(fleet, plan);
  ASSERT_GT(e.violations.size(), 50u);
  const std::string report = fleet_evaluation_report(fleet, e);
  const std::string more = "  ... and " + std::to_string(e.violations.size() - 50) + " more; by constraint:";
  const std::size_t at = report.find(more);
  ASSERT_NE(at, std::string::npos) << report;
  // Exactly 50 listed lines between the header and the count.
  const std::size_t header = report.find("\nviolations (" + std::to_string(e.violations.size()) + "):\n");
  ASSERT_NE(header, std::string::npos) << report;
  const std::string listed = report.substr(header, at - header);
  EXPECT_EQ(std::count(listed.begin(), listed.end(), '\n'), 2 + 50) << listed;
  // The counts "name n;" after it add up to every violation.
  std::istringstream counts(report.substr(at + more.size()));
  std::size_t total = 0;
  std::string name, count;
  while (counts >> name >> count && count.back() == ';') total += std::stoul(count);
  EXPECT_EQ(total, e.violations.size()) << report.substr(at);
  // The JSON list has every violation, each as its report line.
  const auto json = nlohmann::json::parse(fleet_evaluation_to_json_text(e));
  ASSERT_EQ(json["violations"].size(), e.violations.size());
  EXPECT_EQ(json["violations"][0].get<std::string>(), e.violations[0].constraint + ": " + e.violations[0].message);
}

}  // namespace
}  // namespace uavrelay
