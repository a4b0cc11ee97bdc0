// The slot-by-slot view (view.hpp): a hand-worked mission on the unit-rate channel where every
// state occurs, the timeline against the evaluator (bits, cache, served), the CSV and JSON
// tables, and the HTML page (self-contained, its data parses back, hostile ids stay inert).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sstream>
#include <string>

#include "evaluate_fixtures.hpp"
#include "uavrelay/view.hpp"

namespace uavrelay {
namespace {

using testing::set_downlink;
using testing::set_uplink;
using testing::unit_device;
using testing::unit_rate_scenario;

// Sums of a few terms of size <= 4e6 bits (relative rounding ~1e-16, log2(4 (1 +- 1e-16))):
// errors below 1e-6 bit; 1e-3 bit is far below the smallest amount asserted (0.5 Mbit).
constexpr double kBitsTol = 1e-3;

// Five slots, four devices, FD, a full slot at p = 1 W carries 2 Mbit (a1 or a2 = 1):
//   a  S = 2, uplink 1..1: sends in slot 1, relayed in slot 2            -> served, delivered from 2
//   b  S = 2, uplink 2..3: sends in slot 2, idle in 3, relayed in 4 and 5 -> served, delivered at 5
//   c  S = 4, uplink 3..4: 1 Mbit in slot 3 only                        -> missed once its window closes (4)
//   d  S = 1, uplink 3..3: 1 Mbit in slot 3, only 0.5 Mbit relayed       -> missed at the last slot
struct Mission {
  Scenario scenario = unit_rate_scenario(5);
  Plan plan;
  Mission() {
    scenario.devices = {unit_device("a", 2, 1, 1), unit_device("b", 2, 2, 3), unit_device("c", 4, 3, 4),
                        unit_device("d", 1, 3, 3)};
    plan = empty_plan(scenario, Duplex::FD);
    set_uplink(plan, 0, 1, 1.0, 1.0);
    set_downlink(plan, 0, 2, 1.0, 1.0);
    set_uplink(plan, 1, 2, 1.0, 1.0);
    set_downlink(plan, 1, 4, 0.5, 1.0);
    set_downlink(plan, 1, 5, 0.5, 1.0);
    set_uplink(plan, 2, 3, 0.5, 1.0);
    set_uplink(plan, 3, 3, 0.5, 1.0);
    set_downlink(plan, 3, 4, 0.25, 1.0);
    plan.devices[0].served = plan.devices[1].served = true;
  }
};

std::string states_text(const DeviceTimeline& line) {
  std::string text;
  for (DeviceState s : line.state) text += std::string(text.empty() ? "" : " ") + to_string(s);
  return text;
}

TEST(MissionTimeline, EveryStateOfTheHandWorkedMission) {
  const Mission m;
  const Evaluation evaluation = evaluate(m.scenario, m.plan);
  ASSERT_TRUE(evaluation.valid) << evaluation_report(m.scenario, evaluation);
  ASSERT_EQ(evaluation.served, 2);
  const MissionTimeline t = mission_timeline(m.scenario, m.plan, evaluation);
  ASSERT_EQ(t.devices.size(), 4u);
  EXPECT_EQ(states_text(t.devices[0]), "uploading delivered delivered delivered delivered");
  EXPECT_EQ(states_text(t.devices[1]), "waiting uploading collected delivering delivered");
  EXPECT_EQ(states_text(t.devices[2]), "waiting waiting uploading missed missed");
  EXPECT_EQ(states_text(t.devices[3]), "waiting waiting uploading delivering missed");
  EXPECT_EQ(t.devices[0].outcome, "served: all 2.000 Mbit at the gateway by slot 2");
  EXPECT_EQ(t.devices[1].outcome, "served: all 2.000 Mbit at the gateway by slot 5");
  EXPECT_EQ(t.devices[2].outcome,
            "missed: the UAV collected 1.000 of 4.000 Mbit by the end of its uplink window (slot 4)");
  EXPECT_EQ(t.devices[3].outcome, "missed: collected, but the gateway received 0.500 of 1.000 Mbit by the last slot");
}

TEST(MissionTimeline, BitsAndCacheAreTheEvaluators) {
  const Mission m;
  const Evaluation evaluation = evaluate(m.scenario, m.plan);
  const MissionTimeline t = mission_timeline(m.scenario, m.plan, evaluation);
  const PlanRates rates = plan_rates(m.scenario, m.plan);
  // Cache by hand: 2, 4, 4, 4, 2.5 Mbit (b holds 1 Mbit and d 0.5 Mbit in slot 5).
  const double expected_cache_mbit[] = {2, 4, 4, 4, 2.5};
  ASSERT_EQ(t.cache_bits.size(), 1u);
  for (int n = 0; n < 5; ++n) {
    double held = 0;
    for (const DeviceTimeline& line : t.devices) held += line.held_bits[n];
    EXPECT_NEAR(held, evaluation.cache_bits[n], kBitsTol) << "slot " << n + 1;
    EXPECT_NEAR(t.cache_bits[0][n], expected_cache_mbit[n] * 1e6, kBitsTol) << "slot " << n + 1;
  }
  for (std::size_t k = 0; k < t.devices.size(); ++k) {
    const DeviceTimeline& line = t.devices[k];
    EXPECT_EQ(line.uplink_bps, rates.uplink_bps[k]);
    EXPECT_EQ(line.downlink_bps, rates.downlink_bps[k]);
    EXPECT_NEAR(line.collected_bits.back(), evaluation.devices[k].collected_bits, kBitsTol);
    EXPECT_NEAR(line.delivered_bits.back(), evaluation.devices[k].delivered_bits, kBitsTol);
    EXPECT_EQ(line.served, evaluation.devices[k].served);
  }
  EXPECT_NEAR(t.devices[3].delivered_bits[3], 0.5e6, kBitsTol);
  EXPECT_EQ(t.served, 2);
}

TEST(MissionTimeline, ARateBelowTheThresholdIsMissedWhenItsWindowCloses) {
  Mission m;
  // b's uplink rate is 2 Mbit/s in slot 2 and 0 in slot 3: a 1 Mbit/s threshold fails in slot 3.
  m.scenario.rate_threshold_bps = 1e6;
  m.plan.devices[1].served = false;
  m.plan.devices[0].served = true;
  const Evaluation evaluation = evaluate(m.scenario, m.plan);
  ASSERT_TRUE(evaluation.valid) << evaluation_report(m.scenario, evaluation);
  const MissionTimeline t = mission_timeline(m.scenario, m.plan, evaluation);
  EXPECT_EQ(states_text(t.devices[1]), "waiting uploading missed missed missed");
  EXPECT_EQ(t.devices[1].outcome, "missed: its uplink rate is below the rate threshold in slot 3");
}

TEST(MissionTimeline, CsvHasOneRowPerSlotAndDevice) {
  const Mission m;
  const MissionTimeline t = mission_timeline(m.scenario, m.plan, evaluate(m.scenario, m.plan));
  std::istringstream csv(timeline_to_csv(t));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "slot,device,state,uplink_bps,downlink_bps,uplink_bits,downlink_bits,collected_bits,delivered_bits,"
            "held_bits,cache_bits");
  int rows = 0;
  std::string slot3_c;
  while (std::getline(csv, line)) {
    ++rows;
    if (line.rfind("3,c,", 0) == 0) slot3_c = line;
  }
  EXPECT_EQ(rows, 5 * 4);
  // c in slot 3: uploading at half the band, 1 Mbit/s for 1 s; the UAV holds 4 Mbit then.
  ASSERT_FALSE(slot3_c.empty());
  std::istringstream fields(slot3_c);
  std::vector<std::string> f;
  for (std::string field; std::getline(fields, field, ',');) f.push_back(field);
  ASSERT_EQ(f.size(), 11u);
  EXPECT_EQ(f[2], "uploading");
  EXPECT_NEAR(std::stod(f[3]), 1e6, kBitsTol);
  EXPECT_NEAR(std::stod(f[10]), 4e6, kBitsTol);
}

TEST(MissionTimeline, JsonCarriesEveryDeviceSeries) {
  const Mission m;
  const MissionTimeline t = mission_timeline(m.scenario, m.plan, evaluate(m.scenario, m.plan));
  const nlohmann::json j = nlohmann::json::parse(timeline_to_json_text(t));
  EXPECT_EQ(j["slots"], 5);
  EXPECT_EQ(j["served"], 2);
  ASSERT_EQ(j["devices"].size(), 4u);
  EXPECT_EQ(j["devices"][2]["state"][3], "missed");
  EXPECT_EQ(j["devices"][1]["held_bits"].size(), 5u);
  EXPECT_NEAR(j["cache_bits"][0][4].get<double>(), 2.5e6, kBitsTol);
}

// The JSON of the page's #mission-data element.
nlohmann::json page_data(const std::string& page) {
  const std::string open = "<script id=\"mission-data\" type=\"application/json\">";
  const std::size_t begin = page.find(open);
  if (begin == std::string::npos) return nullptr;
  const std::size_t end = page.find("</script>", begin);
  return nlohmann::json::parse(page.substr(begin + open.size(), end - begin - open.size()));
}

TEST(MissionView, IsSelfContainedAndCarriesTheMission) {
  const Mission m;
  const Evaluation evaluation = evaluate(m.scenario, m.plan);
  const std::string page = mission_view_html(m.scenario, m.plan, evaluation);
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  // No network: nothing fetched from elsewhere.
  for (const char* remote : {"http:", "https:", "<script src", "<link", "@import", "url("})
    EXPECT_EQ(page.find(remote), std::string::npos) << remote;
  const nlohmann::json data = page_data(page);
  ASSERT_TRUE(data.is_object());
  EXPECT_EQ(data["format"], "uavrelay-view/1");
  EXPECT_EQ(data["evaluation"]["served"], 2);
  EXPECT_EQ(data["evaluation"]["valid"], true);
  ASSERT_EQ(data["uavs"].size(), 1u);
  EXPECT_EQ(data["uavs"][0]["trajectory_m"].size(), 5u);
  EXPECT_NEAR(data["uavs"][0]["cache_bits"][1].get<double>(), 4e6, 1.0);  // 7 digits of 4e6
  ASSERT_EQ(data["devices"].size(), 4u);
  EXPECT_EQ(data["devices"][1]["uplink_window"], nlohmann::json::array({2, 3}));
  EXPECT_EQ(data["devices"][1]["downlink_window"], nlohmann::json::array({4, 5}));
  EXPECT_EQ(data["devices"][2]["state"][3], static_cast<int>(DeviceState::Missed));
  EXPECT_EQ(data["states"][static_cast<int>(DeviceState::Delivered)], "delivered");
}

TEST(MissionView, AHostileDeviceIdCannotEndTheDataScript) {
  Mission m;
  const std::string hostile = "</script><script>alert(1)</script>";
  m.scenario.devices[0].id = hostile;
  m.plan.devices[0].id = hostile;
  const std::string page = mission_view_html(m.scenario, m.plan, evaluate(m.scenario, m.plan));
  std::size_t closings = 0;
  for (std::size_t at = page.find("</script>"); at != std::string::npos; at = page.find("</script>", at + 1))
    ++closings;
  EXPECT_EQ(closings, 2u);  // the data element's and the code's, none from the id
  EXPECT_EQ(page_data(page)["devices"][0]["id"], hostile);
}

TEST(MissionView, AnInvalidPlanShowsItsViolations) {
  Mission m;
  m.plan.devices[3].served = true;  // a false claim
  const Evaluation evaluation = evaluate(m.scenario, m.plan);
  ASSERT_FALSE(evaluation.valid);
  const nlohmann::json data = page_data(mission_view_html(m.scenario, m.plan, evaluation));
  EXPECT_EQ(data["evaluation"]["valid"], false);
  ASSERT_GE(data["evaluation"]["violations"].size(), 1u);
  EXPECT_NE(data["evaluation"]["violations"][0].get<std::string>().find("served-claim"), std::string::npos);
}

TEST(MissionView, AMissionTooLargeForABrowserIsRefusedByName) {
  // 2 devices x 600,000 slots: 1.2e6 device-slots, above the page's 1e6 (about 70 MB of HTML).
  Scenario s = testing::default_scenario(600000);
  s.devices = {testing::make_device("a", {0, 0}, 1, 1, 2), testing::make_device("b", {0, 0}, 1, 1, 2)};
  try {
    mission_view_html(s, Plan{}, Evaluation{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].path, "plan");
    EXPECT_NE(e.problems()[0].message.find("2 devices x 600000 slots"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uavrelay
