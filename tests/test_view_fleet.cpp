// The mission view of a fleet plan (view.hpp, docs/VIEW.md "Fleets"): a hand-worked 2-UAV
// mission on the unit-rate channel, one device on each UAV and one with none; the timeline
// against the fleet evaluator (per-UAV rates, bits and cache, served), and the page's data
// (every UAV's trajectory, device -> UAV, the delivered count at the last slot).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>

#include "evaluate_fixtures.hpp"
#include "uavrelay/channel.hpp"
#include "uavrelay/view.hpp"

namespace uavrelay {
namespace {

using testing::unit_device;
using testing::unit_rate_scenario;

// Sums of a few terms of size <= 4e6 bits: rounding errors far below 1e-3 bit, itself far
// below the smallest amount asserted (1 Mbit).
constexpr double kBitsTol = 1e-3;

// Six slots, FD; u1 hovers at (0, 0) above the gateway and the devices, u2 at (20, 0); each
// UAV has the whole 1 MHz (orthogonal bands). A full slot carries 2 Mbit on u1 and less on u2
// (20 m aside, about 1.96 Mbit). In FD a device is relayed after its uplink window.
//   d1  S = 2, window 1..2, on u1: up in slot 1, down in slot 3          -> served by u1
//   d2  S = 2, window 1..2, on u2: up in slots 1 and 2, down in 3 and 4  -> served by u2
//   d3  S = 2, window 1..4, no UAV                                       -> missed from slot 4
struct FleetMission {
  FleetScenario fleet;
  FleetPlan plan;
  FleetMission() {
    Scenario s = unit_rate_scenario(6);
    s.devices = {unit_device("d1", 2.0, 1, 2), unit_device("d2", 2.0, 1, 2), unit_device("d3", 2.0, 1, 4)};
    fleet = fleet_from_scenario(s);
    fleet.single_form = false;
    FleetUav second = fleet.uavs[0];
    second.id = "u2";
    second.start_m = second.end_m = {20, 0};
    fleet.uavs.push_back(second);
    plan = empty_fleet_plan(fleet, Duplex::FD);
    plan.association = {0, 1, -1};
    auto link = [this](int k, bool up, int slot) {
      DevicePlan& d = plan.devices[k];
      (up ? d.uplink_bandwidth : d.downlink_bandwidth)[slot - 1] = 1.0;
      (up ? d.uplink_power_w : d.downlink_power_w)[slot - 1] = 1.0;
    };
    link(0, true, 1);
    link(0, false, 3);
    link(1, true, 1);
    link(1, true, 2);
    link(1, false, 3);
    link(1, false, 4);
    plan.devices[0].served = plan.devices[1].served = true;
  }
};

nlohmann::json page_data(const std::string& page) {
  const std::string open = "<script id=\"mission-data\" type=\"application/json\">";
  const std::size_t begin = page.find(open);
  if (begin == std::string::npos) return nullptr;
  const std::size_t end = page.find("</script>", begin);
  return nlohmann::json::parse(page.substr(begin + open.size(), end - begin - open.size()));
}

TEST(FleetMissionTimeline, EachDeviceFollowsItsOwnUav) {
  const FleetMission m;
  const FleetEvaluation evaluation = evaluate(m.fleet, m.plan);
  ASSERT_TRUE(evaluation.valid) << fleet_evaluation_report(m.fleet, evaluation);
  ASSERT_EQ(evaluation.served, 2);
  const MissionTimeline t = mission_timeline(m.fleet, m.plan, evaluation);
  ASSERT_EQ(t.devices.size(), 3u);
  EXPECT_EQ(t.served, evaluation.served);
  EXPECT_EQ(t.devices[0].uav, 0);
  EXPECT_EQ(t.devices[1].uav, 1);
  EXPECT_EQ(t.devices[2].uav, -1);
  // The rates are those of each UAV's own subscenario (u2 is farther: below u1's 2 Mbit/s).
  const std::vector<int> on_u2 = {1};
  const PlanRates u2_rates = plan_rates(uav_subscenario(m.fleet, 1, on_u2), uav_subplan(m.plan, 1, on_u2));
  for (int n = 0; n < 6; ++n) {
    EXPECT_DOUBLE_EQ(t.devices[1].uplink_bps[n], u2_rates.uplink_bps[0][n]) << n;
    EXPECT_DOUBLE_EQ(t.devices[1].downlink_bps[n], u2_rates.downlink_bps[0][n]) << n;
  }
  EXPECT_NEAR(t.devices[0].uplink_bps[0], 2e6, 1.0);
  EXPECT_LT(t.devices[1].uplink_bps[0], 1.99e6);
  EXPECT_GT(t.devices[1].uplink_bps[0], 1.9e6);
  // One cache series per UAV, the evaluator's.
  ASSERT_EQ(t.cache_bits.size(), 2u);
  for (int u = 0; u < 2; ++u) EXPECT_EQ(t.cache_bits[u], evaluation.uavs[u].cache_bits) << u;
  // Bits at the end are the evaluator's.
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(t.devices[k].collected_bits.back(), evaluation.devices[k].collected_bits, kBitsTol) << k;
    EXPECT_NEAR(t.devices[k].delivered_bits.back(), evaluation.devices[k].delivered_bits, kBitsTol) << k;
  }
  // d1 is delivered from slot 3, d2 from slot 4; d3 (no UAV) waits, then is missed once its
  // window closes (slot 4).
  EXPECT_EQ(t.devices[0].state[1], DeviceState::Collected);
  EXPECT_EQ(t.devices[0].state[2], DeviceState::Delivered);
  EXPECT_EQ(t.devices[1].state[2], DeviceState::Delivering);
  EXPECT_EQ(t.devices[1].state[3], DeviceState::Delivered);
  for (int n = 0; n < 6; ++n) {
    EXPECT_EQ(t.devices[2].state[n], n + 1 >= 4 ? DeviceState::Missed : DeviceState::Waiting) << n;
    EXPECT_EQ(t.devices[2].uplink_bps[n], 0.0);
  }
  EXPECT_NE(t.devices[2].outcome.find("no UAV"), std::string::npos) << t.devices[2].outcome;
  // The CSV has a row for the device with no UAV too (its cache column is 0).
  const std::string csv = timeline_to_csv(t);
  EXPECT_NE(csv.find("\n6,d3,missed,0,0,0,0,0,0,0,0\n"), std::string::npos) << csv;
}

TEST(FleetMissionView, CarriesEveryUavAndEachDevicesUav) {
  const FleetMission m;
  const FleetEvaluation evaluation = evaluate(m.fleet, m.plan);
  const std::string page = mission_view_html(m.fleet, m.plan, evaluation);
  for (const char* remote : {"http:", "https:", "<script src", "<link"}) EXPECT_EQ(page.find(remote), std::string::npos);
  const nlohmann::json data = page_data(page);
  ASSERT_TRUE(data.is_object());
  EXPECT_EQ(data["format"], "uavrelay-view/1");
  EXPECT_EQ(data["evaluation"]["valid"], true);
  EXPECT_EQ(data["evaluation"]["served"], evaluation.served);
  EXPECT_NEAR(data["evaluation"]["min_separation_found_m"].get<double>(), 20.0, 1e-5);  // 7 digits of 20
  ASSERT_EQ(data["uavs"].size(), 2u);
  EXPECT_EQ(data["uavs"][0]["id"], "u1");
  EXPECT_EQ(data["uavs"][1]["id"], "u2");
  for (int u = 0; u < 2; ++u) {
    ASSERT_EQ(data["uavs"][u]["trajectory_m"].size(), 6u);
    for (const auto& q : data["uavs"][u]["trajectory_m"])
      EXPECT_EQ(q, nlohmann::json::array({u == 0 ? 0.0 : 20.0, 0.0}));
    ASSERT_EQ(data["uavs"][u]["cache_bits"].size(), 6u);
  }
  // u1 holds d1's 2 Mbit in slots 1 and 2; u2 holds one slot of d2's uplink after slot 1, all
  // its 2 Mbit after slot 2; both are empty at the end. 7 digits of ~2e6 bits: 1 bit.
  const std::vector<int> on_u2 = {1};
  const double u2_slot_bits =
      plan_rates(uav_subscenario(m.fleet, 1, on_u2), uav_subplan(m.plan, 1, on_u2)).uplink_bps[0][0] * 1.0;
  EXPECT_NEAR(data["uavs"][0]["cache_bits"][0].get<double>(), 2e6, 1.0);
  EXPECT_NEAR(data["uavs"][0]["cache_bits"][1].get<double>(), 2e6, 1.0);
  EXPECT_NEAR(data["uavs"][1]["cache_bits"][0].get<double>(), u2_slot_bits, 1.0);
  EXPECT_NEAR(data["uavs"][1]["cache_bits"][1].get<double>(), 2e6, 1.0);
  for (int u = 0; u < 2; ++u) EXPECT_NEAR(data["uavs"][u]["cache_bits"][5].get<double>(), 0.0, 1.0) << u;
  ASSERT_EQ(data["devices"].size(), 3u);
  EXPECT_EQ(data["devices"][0]["uav"], 0);
  EXPECT_EQ(data["devices"][1]["uav"], 1);
  EXPECT_EQ(data["devices"][2]["uav"], -1);
  // At the last slot the delivered devices are the fleet evaluator's served ones.
  int delivered = 0;
  for (const auto& d : data["devices"])
    if (d["state"][5] == static_cast<int>(DeviceState::Delivered)) ++delivered;
  EXPECT_EQ(delivered, evaluation.served);
}

TEST(FleetMissionView, AnInvalidFleetPlanShowsItsViolationsWithTheUav) {
  FleetMission m;
  m.plan.uavs[1].trajectory_m = {{20, 0}, {10, 0}, {5, 0}, {10, 0}, {20, 0}, {20, 0}};  // 5 m from u1 in slot 3
  const FleetEvaluation evaluation = evaluate(m.fleet, m.plan);
  ASSERT_FALSE(evaluation.valid);
  const nlohmann::json data = page_data(mission_view_html(m.fleet, m.plan, evaluation));
  EXPECT_EQ(data["evaluation"]["valid"], false);
  bool separation = false;
  for (const auto& v : data["evaluation"]["violations"])
    separation |= v.get<std::string>().find("separation: slot 3: UAVs u1 and u2") != std::string::npos;
  EXPECT_TRUE(separation) << data["evaluation"]["violations"].dump();
}

TEST(FleetMissionView, AShapeMismatchIsAnInputError) {
  FleetMission m;
  m.plan.association[2] = 5;  // no such UAV
  EXPECT_THROW(mission_timeline(m.fleet, m.plan, FleetEvaluation{}), InputError);
}

}  // namespace
}  // namespace uavrelay
