// The scenario generator: reproducible bytes, the presets' ranges (docs/MODEL.md defaults and
// docs/PAPER.md rows), the area rule, --set overrides, and its documented engine and draw order.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <random>
#include <set>

#include "uavrelay/scenario.hpp"

namespace uavrelay {
namespace {

using Json = nlohmann::ordered_json;

Scenario generate(const std::string& preset, std::uint64_t seed,
                  std::vector<std::pair<std::string, std::string>> overrides = {}) {
  GeneratorRequest request;
  request.preset = preset;
  request.seed = seed;
  request.overrides = std::move(overrides);
  return generate_scenario(request);
}

std::vector<InputProblem> problems_of_request(const std::string& preset,
                                              std::vector<std::pair<std::string, std::string>> overrides) {
  try {
    generate(preset, 1, std::move(overrides));
  } catch (const InputError& e) {
    return e.problems();
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

bool has_problem(const std::vector<InputProblem>& problems, const std::string& path, const std::string& fragment = "") {
  for (const auto& p : problems)
    if (p.path == path && p.message.find(fragment) != std::string::npos) return true;
  return false;
}

std::string all_messages(const std::vector<InputProblem>& problems) {
  std::string text;
  for (const auto& p : problems) text += p.to_string() + "\n";
  return text;
}

// What each preset must produce, written down from docs/MODEL.md "Defaults" and docs/PAPER.md.
struct PresetExpectation {
  std::string name;
  int devices, slots;
  double area;
  double data_min, data_max;
  int start_min, start_max, end_min, end_max;
  double uav_power_dbm, device_power_dbm, bandwidth_hz, cache_mbit;
};

const std::vector<PresetExpectation>& expectations() {
  static const std::vector<PresetExpectation> table = {
      {"paper-default", 20, 70, 500, 10, 70, 2, 15, 25, 50, 18, 10, 20e6, 1000},
      {"fig3", 20, 70, 700, 10, 55, 2, 15, 25, 50, 19, 10, 20e6, 1000},
      {"fig4", 20, 70, 500, 10, 70, 2, 15, 25, 50, 18, 10, 20e6, 1000},
      {"fig5", 20, 70, 500, 10, 70, 2, 15, 25, 50, 20, 10, 20e6, 1000},
      {"fig6", 20, 80, 500, 10, 55, 2, 20, 40, 45, 18, 15, 20e6, 1000},
      {"fig7", 20, 70, 500, 10, 30, 2, 20, 30, 55, 18, 10, 5e6, 1000},
      {"fig8", 20, 70, 500, 10, 70, 2, 15, 25, 55, 18, 15, 10e6, 1000},
      {"fig9", 20, 70, 500, 10, 70, 2, 15, 40, 50, 18, 10, 20e6, 1000},
      {"fig10", 20, 70, 500, 20, 70, 2, 20, 30, 45, 18, 10, 10e6, 1000},
      {"fig11", 20, 70, 700, 10, 70, 2, 20, 45, 55, 18, 10, 20e6, 1000},
      // The common data of the fleet preset (its UAVs: generate_fleet_scenario, test_fleet).
      {"fleet", 60, 120, 1000, 10, 70, 2, 25, 45, 85, 18, 10, 20e6, 1000},
  };
  return table;
}

TEST(Generator, ListsEveryPresetAndKey) {
  std::set<std::string> names;
  for (const auto& name : generator_presets()) names.insert(name);
  for (const auto& e : expectations()) EXPECT_TRUE(names.count(e.name)) << e.name;
  EXPECT_EQ(names.size(), expectations().size());
  std::set<std::string> keys;
  for (const auto& [key, meaning] : generator_keys()) {
    keys.insert(key);
    EXPECT_FALSE(meaning.empty()) << key;
  }
  for (const char* key : {"K", "N", "area", "data_min_mbit", "data_max_mbit", "start_min", "start_max", "end_min",
                          "end_max", "cache_mbit", "uav_power_dbm", "device_power_dbm", "bandwidth_hz", "noise_dbm",
                          "slot_s", "max_speed_mps", "altitude_m", "pathloss_exponent", "ref_gain_db", "rsi_db",
                          "rician_k_db", "gateway_x", "gateway_y", "start_x", "start_y", "end_x", "end_y", "name"})
    EXPECT_TRUE(keys.count(key)) << key;
}

TEST(Generator, EveryPresetStaysInsideItsRanges) {
  for (const auto& e : expectations()) {
    for (std::uint64_t seed : {1ull, 2ull, 7ull, 12345ull, 0xFFFFFFFFFFFFFFFFull}) {
      SCOPED_TRACE(e.name + " seed " + std::to_string(seed));
      const Scenario s = generate(e.name, seed);
      EXPECT_TRUE(validate(s).empty()) << all_messages(validate(s));
      EXPECT_EQ(s.name, e.name + "-seed" + std::to_string(seed));
      EXPECT_EQ(s.slots, e.slots);
      EXPECT_DOUBLE_EQ(s.slot_s, 0.5);
      EXPECT_DOUBLE_EQ(s.altitude_m, 100);
      EXPECT_DOUBLE_EQ(s.max_speed_mps, 50);
      EXPECT_DOUBLE_EQ(s.pathloss_exponent, 2.4);
      EXPECT_DOUBLE_EQ(s.ref_gain, db_to_linear(-30));
      EXPECT_DOUBLE_EQ(s.rsi, db_to_linear(-80));
      EXPECT_DOUBLE_EQ(s.rician_k, db_to_linear(10));
      EXPECT_DOUBLE_EQ(s.uav_power_w, dbm_to_watt(e.uav_power_dbm));
      EXPECT_DOUBLE_EQ(s.bandwidth_hz, e.bandwidth_hz);
      EXPECT_DOUBLE_EQ(s.noise_w, default_noise_w(e.bandwidth_hz));
      EXPECT_DOUBLE_EQ(s.cache_bits, e.cache_mbit * 1e6);
      // The area rule.
      EXPECT_DOUBLE_EQ(s.gateway_m.x, 0);
      EXPECT_DOUBLE_EQ(s.gateway_m.y, e.area);
      EXPECT_DOUBLE_EQ(s.start_m.x, e.area);
      EXPECT_DOUBLE_EQ(s.start_m.y, e.area - 300);
      EXPECT_DOUBLE_EQ(s.end_m.x, 300);
      EXPECT_DOUBLE_EQ(s.end_m.y, 0);
      ASSERT_EQ(s.num_devices(), e.devices);
      for (int k = 0; k < s.num_devices(); ++k) {
        const Device& d = s.devices[k];
        EXPECT_EQ(d.id, "d" + std::to_string(k + 1));
        EXPECT_GE(d.position_m.x, 0);
        EXPECT_LE(d.position_m.x, e.area);
        EXPECT_GE(d.position_m.y, 0);
        EXPECT_LE(d.position_m.y, e.area);
        EXPECT_GE(d.data_bits, e.data_min * 1e6);
        EXPECT_LE(d.data_bits, e.data_max * 1e6);
        EXPECT_GE(d.start_slot, e.start_min);
        EXPECT_LE(d.start_slot, e.start_max);
        EXPECT_GE(d.end_slot, e.end_min);
        EXPECT_LE(d.end_slot, e.end_max);
        EXPECT_LE(d.start_slot, d.end_slot);
        EXPECT_DOUBLE_EQ(d.power_w, dbm_to_watt(e.device_power_dbm));
      }
    }
  }
}

TEST(Generator, SameRequestSameBytesDifferentSeedDifferentScenario) {
  for (const auto& name : generator_presets()) {
    SCOPED_TRACE(name);
    const std::string first = scenario_to_json_text(generate(name, 42));
    EXPECT_EQ(first, scenario_to_json_text(generate(name, 42)));
    const Scenario other = generate(name, 43);
    EXPECT_NE(first, scenario_to_json_text(other));
    EXPECT_NE(generate(name, 42).devices[0].position_m.x, other.devices[0].position_m.x);
  }
}

TEST(Generator, GeneratedFilesRoundTripAndCarryTheirProvenance) {
  const Scenario s = generate("fig6", 9, {{"K", "5"}, {"cache_mbit", "600"}});
  const std::string text = scenario_to_json_text(s);
  const Scenario back = scenario_from_json_text(text);
  EXPECT_EQ(scenario_to_json_text(back), text);
  // The re-read values are the generated ones (rounded before they were stored).
  for (int k = 0; k < s.num_devices(); ++k) {
    EXPECT_EQ(back.devices[k].position_m.x, s.devices[k].position_m.x);
    EXPECT_EQ(back.devices[k].data_bits, s.devices[k].data_bits);
  }
  const Json provenance = Json::parse(back.extra_json.at("generator"));
  EXPECT_EQ(provenance.at("preset"), "fig6");
  EXPECT_EQ(provenance.at("seed"), 9);
  EXPECT_EQ(provenance.at("overrides").at("K"), "5");
  EXPECT_EQ(provenance.at("overrides").at("cache_mbit"), "600");
  // The provenance is enough to make the same file again.
  GeneratorRequest again;
  again.preset = provenance.at("preset").get<std::string>();
  again.seed = provenance.at("seed").get<std::uint64_t>();
  for (const auto& item : provenance.at("overrides").items())
    again.overrides.emplace_back(item.key(), item.value().get<std::string>());
  EXPECT_EQ(scenario_to_json_text(generate_scenario(again)), text);
}

TEST(Generator, RoundsPositionsAndData) {
  const Scenario s = generate("paper-default", 5);
  for (const Device& d : s.devices) {
    EXPECT_NEAR(d.position_m.x * 1e3, std::round(d.position_m.x * 1e3), 1e-6);
    EXPECT_NEAR(d.position_m.y * 1e3, std::round(d.position_m.y * 1e3), 1e-6);
    EXPECT_NEAR(d.data_bits / 100.0, std::round(d.data_bits / 100.0), 1e-6);  // 1e-4 Mbit
  }
}

// docs/FILES.md: mt19937_64(seed), u = (engine() >> 11) * 2^-53, per device x, y, data,
// start, end. Recomputing the first devices by hand pins that contract down.
TEST(Generator, FollowsTheDocumentedEngineAndDrawOrder) {
  const std::uint64_t seed = 2024;
  const Scenario s = generate("paper-default", seed);
  std::mt19937_64 engine(seed);
  auto unit = [&engine] { return static_cast<double>(engine() >> 11) * 0x1.0p-53; };
  auto whole = [&unit](int low, int high) { return std::min(high, low + static_cast<int>(std::floor(unit() * (high - low + 1)))); };
  for (int k = 0; k < 3; ++k) {
    const double x = unit() * 500, y = unit() * 500, data = 10 + unit() * 60;
    const int start = whole(2, 15);
    const int end = whole(25, 50);  // the ranges do not overlap: no second draw
    EXPECT_DOUBLE_EQ(s.devices[k].position_m.x, std::round(x * 1e3) / 1e3);
    EXPECT_DOUBLE_EQ(s.devices[k].position_m.y, std::round(y * 1e3) / 1e3);
    EXPECT_DOUBLE_EQ(s.devices[k].data_bits, std::round(data * 1e4) / 1e4 * 1e6);
    EXPECT_EQ(s.devices[k].start_slot, start);
    EXPECT_EQ(s.devices[k].end_slot, end);
  }
}

TEST(Generator, DrawsCoverTheirRanges) {
  // Many devices: the draws reach both ends of the integer ranges and average near the middle.
  const Scenario s = generate("paper-default", 3, {{"K", "4000"}});
  std::set<int> starts, ends;
  double data_sum = 0, x_sum = 0;
  for (const Device& d : s.devices) {
    starts.insert(d.start_slot);
    ends.insert(d.end_slot);
    data_sum += d.data_bits / 1e6;
    x_sum += d.position_m.x;
  }
  EXPECT_EQ(starts.size(), 14u);  // 2..15
  EXPECT_EQ(*starts.begin(), 2);
  EXPECT_EQ(*starts.rbegin(), 15);
  EXPECT_EQ(ends.size(), 26u);  // 25..50
  EXPECT_NEAR(data_sum / s.num_devices(), 40.0, 1.5);  // sd of the mean ~0.27
  EXPECT_NEAR(x_sum / s.num_devices(), 250.0, 12.0);  // sd of the mean ~2.3
}

TEST(Generator, OverlappingWindowRangesStillGiveValidWindows) {
  const Scenario s = generate("paper-default", 11,
                              {{"K", "500"}, {"start_min", "10"}, {"start_max", "40"}, {"end_min", "20"}, {"end_max", "45"}});
  bool some_start_after_end_min = false;
  for (const Device& d : s.devices) {
    EXPECT_GE(d.start_slot, 10);
    EXPECT_LE(d.start_slot, 40);
    EXPECT_GE(d.end_slot, 20);
    EXPECT_LE(d.end_slot, 45);
    EXPECT_LE(d.start_slot, d.end_slot);
    if (d.start_slot > 20) some_start_after_end_min = true;
  }
  EXPECT_TRUE(some_start_after_end_min);  // the redraw case really happened
}

TEST(Generator, AreaOverrideReappliesTheAreaRule) {
  const Scenario s = generate("fig3", 1, {{"area", "900"}});
  EXPECT_DOUBLE_EQ(s.gateway_m.x, 0);
  EXPECT_DOUBLE_EQ(s.gateway_m.y, 900);
  EXPECT_DOUBLE_EQ(s.start_m.x, 900);
  EXPECT_DOUBLE_EQ(s.start_m.y, 600);
  EXPECT_DOUBLE_EQ(s.end_m.x, 300);
  EXPECT_DOUBLE_EQ(s.end_m.y, 0);
  double largest = 0;
  for (const Device& d : s.devices) largest = std::max({largest, d.position_m.x, d.position_m.y});
  EXPECT_LE(largest, 900);
  EXPECT_GT(largest, 700);  // 40 draws from [0, 900]: some beyond the preset's 700

  // Explicit positions win over the rule, whatever the order of the settings.
  const Scenario t = generate("fig3", 1, {{"gateway_x", "10"}, {"area", "900"}, {"end_y", "5"}});
  EXPECT_DOUBLE_EQ(t.gateway_m.x, 10);
  EXPECT_DOUBLE_EQ(t.gateway_m.y, 900);
  EXPECT_DOUBLE_EQ(t.end_m.x, 300);
  EXPECT_DOUBLE_EQ(t.end_m.y, 5);
  EXPECT_DOUBLE_EQ(t.start_m.y, 600);
}

TEST(Generator, OverridesAreApplied) {
  const Scenario s = generate("paper-default", 4,
                              {{"K", "7"}, {"N", "40"}, {"end_max", "39"}, {"data_min_mbit", "1"}, {"data_max_mbit", "2"},
                               {"cache_mbit", "250"}, {"uav_power_dbm", "21"}, {"device_power_dbm", "12"},
                               {"bandwidth_hz", "5e6"}, {"slot_s", "1"}, {"max_speed_mps", "30"}, {"altitude_m", "80"},
                               {"pathloss_exponent", "2"}, {"ref_gain_db", "-40"}, {"rsi_db", "-90"},
                               {"rician_k_db", "3"}, {"start_x", "450"}, {"start_y", "150"}, {"end_x", "250"},
                               {"name", "custom"}});
  EXPECT_EQ(s.name, "custom");
  EXPECT_EQ(s.num_devices(), 7);
  EXPECT_EQ(s.slots, 40);
  for (const Device& d : s.devices) {
    EXPECT_LE(d.end_slot, 39);
    EXPECT_GE(d.data_bits, 1e6);
    EXPECT_LE(d.data_bits, 2e6);
    EXPECT_DOUBLE_EQ(d.power_w, dbm_to_watt(12));
  }
  EXPECT_DOUBLE_EQ(s.cache_bits, 250e6);
  EXPECT_DOUBLE_EQ(s.uav_power_w, dbm_to_watt(21));
  EXPECT_DOUBLE_EQ(s.bandwidth_hz, 5e6);
  EXPECT_DOUBLE_EQ(s.noise_w, default_noise_w(5e6));  // noise follows the bandwidth
  EXPECT_DOUBLE_EQ(s.slot_s, 1);
  EXPECT_DOUBLE_EQ(s.max_speed_mps, 30);
  EXPECT_DOUBLE_EQ(s.altitude_m, 80);
  EXPECT_DOUBLE_EQ(s.pathloss_exponent, 2);
  EXPECT_DOUBLE_EQ(s.ref_gain, db_to_linear(-40));
  EXPECT_DOUBLE_EQ(s.rsi, db_to_linear(-90));
  EXPECT_DOUBLE_EQ(s.rician_k, db_to_linear(3));
  EXPECT_DOUBLE_EQ(s.start_m.x, 450);
  EXPECT_DOUBLE_EQ(s.start_m.y, 150);
  EXPECT_DOUBLE_EQ(s.end_m.x, 250);

  // An explicit noise is kept even when the bandwidth changes.
  const Scenario t = generate("paper-default", 4, {{"noise_dbm", "-95"}, {"bandwidth_hz", "1e6"}});
  EXPECT_NEAR(t.noise_w, dbm_to_watt(-95), 1e-25);
}

TEST(Generator, LaterSettingOfTheSameKeyWins) {
  const Scenario s = generate("paper-default", 4, {{"K", "3"}, {"K", "5"}});
  EXPECT_EQ(s.num_devices(), 5);
}

TEST(Generator, BadRequestsNameTheKey) {
  EXPECT_TRUE(has_problem(problems_of_request("paper-default", {{"bogus", "1"}}), "set.bogus", "unknown key"));
  EXPECT_TRUE(has_problem(problems_of_request("paper-default", {{"K", "abc"}}), "set.K", "got \"abc\""));
  EXPECT_TRUE(has_problem(problems_of_request("paper-default", {{"K", "0"}}), "set.K", "whole number"));
  EXPECT_TRUE(has_problem(problems_of_request("paper-default", {{"K", "2.5"}}), "set.K", "whole number"));
  EXPECT_TRUE(has_problem(problems_of_request("paper-default", {{"N", "1"}}), "set.N"));
  EXPECT_TRUE(has_problem(problems_of_request("paper-default", {{"slot_s", "-1"}}), "set.slot_s", "> 0"));
  EXPECT_TRUE(has_problem(problems_of_request("paper-default", {{"cache_mbit", "-1"}}), "set.cache_mbit", ">= 0"));
  EXPECT_TRUE(has_problem(problems_of_request("paper-default", {{"noise_dbm", "nan"}}), "set.noise_dbm", "finite"));
  EXPECT_TRUE(has_problem(problems_of_request("paper-default", {{"area", ""}}), "set.area"));
  EXPECT_TRUE(has_problem(problems_of_request("paper-default", {{"name", ""}}), "set.name"));
  EXPECT_TRUE(has_problem(problems_of_request("paper-default", {{"end_max", "80"}}), "set.end_max", "<= N (70)"));
  EXPECT_TRUE(has_problem(problems_of_request("paper-default", {{"data_max_mbit", "5"}}), "set.data_max_mbit",
                          ">= data_min_mbit (10)"));
  EXPECT_TRUE(has_problem(problems_of_request("paper-default", {{"start_max", "60"}}), "set.start_max",
                          "<= end_max (50)"));
  // Every bad setting is reported, not just the first.
  const auto problems = problems_of_request("paper-default", {{"bogus", "1"}, {"K", "x"}, {"N", "y"}});
  EXPECT_EQ(problems.size(), 3u) << all_messages(problems);
}

TEST(Generator, UnknownPresetIsNamed) {
  const auto problems = problems_of_request("fig99", {});
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].path, "preset");
  EXPECT_NE(problems[0].message.find("fig99"), std::string::npos);
  EXPECT_NE(problems[0].message.find("paper-default"), std::string::npos);
}

TEST(Generator, ScenarioThatBreaksTheModelIsRejected) {
  // 5 slots of 0.5 s at 50 m/s reach 100 m; q_I -> q_F is 283 m.
  const auto problems = problems_of_request("paper-default", {{"N", "5"}, {"start_max", "3"}, {"end_min", "4"},
                                                              {"end_max", "5"}});
  EXPECT_TRUE(has_problem(problems, "uav.end_m", "unreachable")) << all_messages(problems);
}

}  // namespace
}  // namespace uavrelay
