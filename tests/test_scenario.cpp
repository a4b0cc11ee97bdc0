// Scenario rules (validate) and the scenario file format: every rule fails on its own with
// the field's path, bad files fail with a clear message, and files round-trip to the same bytes.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include "test_support.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay {
namespace {

using testing::default_scenario;
using testing::make_device;
using Json = nlohmann::ordered_json;

const std::string kTinyPath = std::string(UAVRELAY_SOURCE_DIR) + "/scenarios/example-tiny.json";
const std::string kPaperPath = std::string(UAVRELAY_SOURCE_DIR) + "/scenarios/example-paper-default.json";

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::string all_messages(const std::vector<InputProblem>& problems) {
  std::string text;
  for (const auto& p : problems) text += p.to_string() + "\n";
  return text;
}

// True if some problem is at exactly `path` and its message contains `fragment`.
bool has_problem(const std::vector<InputProblem>& problems, const std::string& path, const std::string& fragment = "") {
  for (const auto& p : problems)
    if (p.path == path && p.message.find(fragment) != std::string::npos) return true;
  return false;
}

// The problems of the InputError `action` throws (fails the test if it throws nothing).
std::vector<InputProblem> problems_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& e) {
    EXPECT_FALSE(e.problems().empty());
    return e.problems();
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

std::vector<InputProblem> problems_of_text(const std::string& text) {
  return problems_of([&] { scenario_from_json_text(text); });
}

// A valid scenario: docs/MODEL.md defaults, 30 slots, 3 devices.
Scenario valid_scenario() {
  Scenario s = default_scenario(30);
  s.devices.push_back(make_device("d1", {100, 100}, 20, 2, 10));
  s.devices.push_back(make_device("d2", {200, 300}, 30, 3, 12));
  s.devices.push_back(make_device("d3", {400, 50}, 10, 5, 20));
  return s;
}

// ---------------- validate() ----------------

TEST(Validate, ValidScenarioHasNoProblems) {
  EXPECT_TRUE(validate(valid_scenario()).empty()) << all_messages(validate(valid_scenario()));
  EXPECT_NO_THROW(require_valid(valid_scenario()));
}

struct RuleCase {
  const char* name;
  std::function<void(Scenario&)> break_it;
  const char* path;
  const char* fragment;
};

class ValidateRule : public ::testing::TestWithParam<RuleCase> {};

TEST_P(ValidateRule, FailsAloneWithPath) {
  Scenario s = valid_scenario();
  GetParam().break_it(s);
  const auto problems = validate(s);
  ASSERT_EQ(problems.size(), 1u) << all_messages(problems);
  EXPECT_EQ(problems[0].path, GetParam().path) << all_messages(problems);
  EXPECT_NE(problems[0].message.find(GetParam().fragment), std::string::npos) << all_messages(problems);
  EXPECT_THROW(require_valid(s), InputError);
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

INSTANTIATE_TEST_SUITE_P(
    EveryRule, ValidateRule,
    ::testing::Values(
        RuleCase{"SlotsBelowTwo", [](Scenario& s) { s.slots = 1; for (auto& d : s.devices) d.start_slot = d.end_slot = 1; }, "slots", ">= 2, got 1"},
        RuleCase{"SlotLengthZero", [](Scenario& s) { s.slot_s = 0; }, "slot_s", "> 0, got 0"},
        RuleCase{"SlotLengthNaN", [](Scenario& s) { s.slot_s = kNaN; }, "slot_s", "finite"},
        RuleCase{"GatewayInfinite", [](Scenario& s) { s.gateway_m.y = kInf; }, "gateway_m", "finite"},
        RuleCase{"AltitudeNegative", [](Scenario& s) { s.altitude_m = -1; }, "uav.altitude_m", "> 0, got -1"},
        RuleCase{"SpeedZero", [](Scenario& s) { s.max_speed_mps = 0; }, "uav.max_speed_mps", "> 0"},
        RuleCase{"StartNaN", [](Scenario& s) { s.start_m.x = kNaN; }, "uav.start_m", "finite"},
        RuleCase{"EndNaN", [](Scenario& s) { s.end_m.y = kNaN; }, "uav.end_m", "finite"},
        RuleCase{"UavPowerZero", [](Scenario& s) { s.uav_power_w = 0; }, "uav.power_dbm", "> 0 W"},
        RuleCase{"CacheNegative", [](Scenario& s) { s.cache_bits = -2e6; }, "uav.cache_mbit", ">= 0, got -2"},
        RuleCase{"CacheInfinite", [](Scenario& s) { s.cache_bits = kInf; }, "uav.cache_mbit", "finite"},
        RuleCase{"BandwidthNegative", [](Scenario& s) { s.bandwidth_hz = -5; }, "channel.bandwidth_hz", "> 0, got -5"},
        RuleCase{"NoiseZero", [](Scenario& s) { s.noise_w = 0; }, "channel.noise_dbm", "> 0 W"},
        RuleCase{"RefGainZero", [](Scenario& s) { s.ref_gain = 0; }, "channel.ref_gain_db", "> 0"},
        RuleCase{"PathlossZero", [](Scenario& s) { s.pathloss_exponent = 0; }, "channel.pathloss_exponent", "> 0"},
        RuleCase{"RsiNegative", [](Scenario& s) { s.rsi = -1e-8; }, "channel.rsi_db", ">= 0"},
        RuleCase{"RicianNegative", [](Scenario& s) { s.rician_k = -1; }, "channel.rician_k_db", ">= 0"},
        RuleCase{"DataNegative", [](Scenario& s) { s.devices[2].data_bits = -5e6; }, "devices[2].data_mbit", "must be > 0, got -5"},
        RuleCase{"DataZero", [](Scenario& s) { s.devices[0].data_bits = 0; }, "devices[0].data_mbit", "> 0, got 0"},
        RuleCase{"DataNaN", [](Scenario& s) { s.devices[1].data_bits = kNaN; }, "devices[1].data_mbit", "finite"},
        RuleCase{"DevicePowerNegative", [](Scenario& s) { s.devices[1].power_w = -1; }, "devices[1].power_dbm", "> 0 W"},
        RuleCase{"DevicePositionNaN", [](Scenario& s) { s.devices[0].position_m.x = kNaN; }, "devices[0].position_m", "finite"},
        RuleCase{"StartSlotZero", [](Scenario& s) { s.devices[1].start_slot = 0; }, "devices[1].start_slot", ">= 1, got 0"},
        RuleCase{"EndBeforeStart", [](Scenario& s) { s.devices[0].start_slot = 9; s.devices[0].end_slot = 4; }, "devices[0].end_slot", ">= start_slot (9), got 4"},
        RuleCase{"EndAfterLastSlot", [](Scenario& s) { s.devices[2].end_slot = 31; }, "devices[2].end_slot", "<= slots (30), got 31"},
        RuleCase{"EmptyId", [](Scenario& s) { s.devices[1].id = ""; }, "devices[1].id", "non-empty"},
        RuleCase{"DuplicateId", [](Scenario& s) { s.devices[2].id = "d1"; }, "devices[2].id", "duplicate id \"d1\" (already used by devices[0])"},
        RuleCase{"NoDevices", [](Scenario& s) { s.devices.clear(); }, "devices", "at least 1 device"},
        // 29 slots of 0.5 s at 5 m/s reach 72.5 m; q_I -> q_F is 282.8 m.
        RuleCase{"UnreachableEnd", [](Scenario& s) { s.max_speed_mps = 5; }, "uav.end_m", "282.842712475 m from uav.start_m, but the UAV flies at most 72.5 m"}),
    [](const ::testing::TestParamInfo<RuleCase>& info) { return info.param.name; });

TEST(Validate, EndPointExactlyAtReachIsAccepted) {
  Scenario s = valid_scenario();
  // Put q_F exactly V * delta * (N - 1) = 725 m east of q_I.
  s.end_m = {s.start_m.x + s.max_speed_mps * s.slot_s * (s.slots - 1), s.start_m.y};
  EXPECT_TRUE(validate(s).empty()) << all_messages(validate(s));
  s.end_m.x += 0.01;
  EXPECT_TRUE(has_problem(validate(s), "uav.end_m", "unreachable"));
}

TEST(Validate, ReportsEveryProblemAtOnce) {
  Scenario s = valid_scenario();
  s.slot_s = -1;
  s.devices[0].data_bits = -1e6;
  s.devices[1].start_slot = 0;
  s.devices[2].id = "d2";
  const auto problems = validate(s);
  EXPECT_EQ(problems.size(), 4u) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "slot_s"));
  EXPECT_TRUE(has_problem(problems, "devices[0].data_mbit"));
  EXPECT_TRUE(has_problem(problems, "devices[1].start_slot"));
  EXPECT_TRUE(has_problem(problems, "devices[2].id", "duplicate"));
  try {
    require_valid(s);
    FAIL() << "require_valid accepted an invalid scenario";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems().size(), 4u);
    EXPECT_NE(std::string(e.what()).find("devices[0].data_mbit: must be > 0, got -1"), std::string::npos) << e.what();
  }
}

TEST(Validate, ZeroCacheAndZeroSelfInterferenceAreAllowed) {
  Scenario s = valid_scenario();
  s.cache_bits = 0;
  s.rsi = 0;
  s.rician_k = 0;
  EXPECT_TRUE(validate(s).empty()) << all_messages(validate(s));
}

// ---------------- Reading files ----------------

TEST(ScenarioJson, ReadsTheTinyExample) {
  const Scenario s = read_scenario(kTinyPath);
  EXPECT_EQ(s.name, "example-tiny");
  EXPECT_EQ(s.slots, 30);
  EXPECT_DOUBLE_EQ(s.slot_s, 0.5);
  EXPECT_DOUBLE_EQ(s.gateway_m.y, 500);
  EXPECT_DOUBLE_EQ(s.start_m.x, 500);
  EXPECT_DOUBLE_EQ(s.start_m.y, 200);
  EXPECT_DOUBLE_EQ(s.end_m.x, 300);
  EXPECT_NEAR(s.uav_power_w, std::pow(10.0, -1.2), 1e-15);  // 18 dBm
  EXPECT_DOUBLE_EQ(s.cache_bits, 1e9);
  EXPECT_DOUBLE_EQ(s.bandwidth_hz, 20e6);
  EXPECT_NEAR(s.noise_w / default_noise_w(20e6), 1.0, 1e-5);  // -100.9897 dBm, rounded in the file
  EXPECT_NEAR(s.ref_gain, 1e-3, 1e-18);
  EXPECT_NEAR(s.rsi, 1e-8, 1e-23);
  EXPECT_NEAR(s.rician_k, 10.0, 1e-12);
  ASSERT_EQ(s.num_devices(), 3);
  EXPECT_EQ(s.devices[0].id, "d1");
  EXPECT_DOUBLE_EQ(s.devices[0].position_m.x, 328.736);
  EXPECT_DOUBLE_EQ(s.devices[0].data_bits, 12.852e6);
  EXPECT_EQ(s.devices[0].start_slot, 5);
  EXPECT_EQ(s.devices[0].end_slot, 14);
  EXPECT_NEAR(s.devices[0].power_w, 0.01, 1e-15);
  EXPECT_TRUE(s.extra_json.empty());
}

TEST(ScenarioJson, ExampleFilesRoundTripToTheSameBytes) {
  for (const std::string& path : {kTinyPath, kPaperPath}) {
    SCOPED_TRACE(path);
    const std::string original = file_text(path);
    const std::string first = scenario_to_json_text(read_scenario(path));
    const std::string second = scenario_to_json_text(scenario_from_json_text(first));
    EXPECT_EQ(first, second);
    // The writer's layout is the examples' layout: writing the example back reproduces it.
    EXPECT_EQ(first, original);
  }
}

TEST(ScenarioJson, CodeBuiltScenarioRoundTripsToTheSameBytes) {
  Scenario s = valid_scenario();
  s.devices[0].data_bits = 12345678.9;                 // not a short Mbit value
  s.devices[1].power_w = dbm_to_watt(13.37);
  s.noise_w = 1.234567890123e-13;
  s.extra_json["note"] = R"({"z":1,"a":[1,2]})";
  const std::string first = scenario_to_json_text(s);
  const Scenario back = scenario_from_json_text(first);
  EXPECT_EQ(scenario_to_json_text(back), first);
  EXPECT_NEAR(back.devices[0].data_bits, s.devices[0].data_bits, 1e-3);
  EXPECT_NEAR(back.noise_w / s.noise_w, 1.0, 1e-11);
  EXPECT_EQ(back.extra_json.at("note"), R"({"z":1,"a":[1,2]})");  // key order kept
}

TEST(ScenarioJson, WriterIsDeterministicAndPrettyWithOneSpace) {
  const Scenario s = valid_scenario();
  const std::string text = scenario_to_json_text(s);
  EXPECT_EQ(text, scenario_to_json_text(s));
  EXPECT_EQ(text.rfind("{\n \"format\": \"uavrelay-scenario/1\",\n \"name\": \"test\",\n \"slots\": 30,", 0), 0u) << text;
  EXPECT_EQ(text.back(), '\n');
}

Json tiny_json() { return Json::parse(file_text(kTinyPath)); }

TEST(ScenarioJson, OptionalFieldsTakeTheirDefaults) {
  Json j = tiny_json();
  j["channel"].erase("noise_dbm");
  j["channel"].erase("rsi_db");
  j["channel"].erase("rician_k_db");
  j["channel"]["bandwidth_hz"] = 5e6;
  j["devices"][1].erase("power_dbm");
  j["devices"][2]["power_dbm"] = 15;
  const Scenario s = scenario_from_json_text(j.dump());
  EXPECT_DOUBLE_EQ(s.noise_w, default_noise_w(5e6));
  EXPECT_DOUBLE_EQ(s.rsi, db_to_linear(-80));
  EXPECT_DOUBLE_EQ(s.rician_k, db_to_linear(10));
  EXPECT_DOUBLE_EQ(s.devices[1].power_w, dbm_to_watt(10));
  EXPECT_DOUBLE_EQ(s.devices[2].power_w, dbm_to_watt(15));
}

TEST(ScenarioJson, UnknownFieldsIgnoredTopLevelOnesKept) {
  Json j = tiny_json();
  j["devices"][0]["colour"] = "red";                     // ignored
  j["uav"]["model"] = "quad";                            // ignored
  j["generator"] = Json::parse(R"({"preset":"x","seed":3})");
  j["comment"] = "hand-made";
  const Scenario s = scenario_from_json_text(j.dump());
  ASSERT_EQ(s.extra_json.size(), 2u);
  EXPECT_EQ(s.extra_json.at("generator"), R"({"preset":"x","seed":3})");
  EXPECT_EQ(s.extra_json.at("comment"), R"("hand-made")");
  const std::string written = scenario_to_json_text(s);
  EXPECT_NE(written.find("\"comment\": \"hand-made\""), std::string::npos);
  EXPECT_NE(written.find("\"preset\": \"x\""), std::string::npos);
  EXPECT_EQ(written.find("colour"), std::string::npos);
  EXPECT_EQ(scenario_to_json_text(scenario_from_json_text(written)), written);
}

TEST(ScenarioJson, NullDecibelsMeanZeroLinear) {
  Json j = tiny_json();
  j["channel"]["rsi_db"] = nullptr;
  const Scenario s = scenario_from_json_text(j.dump());
  EXPECT_EQ(s.rsi, 0.0);
  EXPECT_NE(scenario_to_json_text(s).find("\"rsi_db\": null"), std::string::npos);
}

TEST(ScenarioJson, IntegersMayBeWrittenWithPointZero) {
  Json j = tiny_json();
  j["slots"] = 30.0;
  EXPECT_EQ(scenario_from_json_text(j.dump()).slots, 30);
  j["slots"] = 30.5;
  EXPECT_TRUE(has_problem(problems_of_text(j.dump()), "slots", "expected an integer, got number 30.5"));
}

TEST(ScenarioJson, MissingFieldsAreNamed) {
  Json j = tiny_json();
  j.erase("slot_s");
  j["uav"].erase("cache_mbit");
  j["devices"][1].erase("data_mbit");
  const auto problems = problems_of_text(j.dump());
  EXPECT_TRUE(has_problem(problems, "slot_s", "missing")) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "uav.cache_mbit", "missing")) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "devices[1].data_mbit", "missing")) << all_messages(problems);
  EXPECT_EQ(problems.size(), 3u) << all_messages(problems);  // no knock-on "must be finite"
}

TEST(ScenarioJson, MissingSectionIsOneProblem) {
  Json j = tiny_json();
  j.erase("uav");
  const auto problems = problems_of_text(j.dump());
  ASSERT_EQ(problems.size(), 1u) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "uav", "missing"));
}

TEST(ScenarioJson, FormatTagIsRequiredAndChecked) {
  Json j = tiny_json();
  j["format"] = "uavrelay-scenario/2";
  EXPECT_TRUE(has_problem(problems_of_text(j.dump()), "format", "must be \"uavrelay-scenario/1\""));
  j.erase("format");
  EXPECT_TRUE(has_problem(problems_of_text(j.dump()), "format", "missing"));
}

TEST(ScenarioJson, StringWhereNumberBelongs) {
  Json j = tiny_json();
  j["devices"][0]["data_mbit"] = "abc";
  const auto problems = problems_of_text(j.dump());
  ASSERT_EQ(problems.size(), 1u) << all_messages(problems);
  EXPECT_EQ(problems[0].to_string(), "devices[0].data_mbit: expected a number, got string \"abc\"");
}

TEST(ScenarioJson, OtherWrongTypesAreNamed) {
  Json j = tiny_json();
  j["devices"][1]["id"] = 7;
  j["channel"]["bandwidth_hz"] = true;
  j["uav"] = Json::array({1, 2});
  j["devices"][2] = "d3";
  const auto problems = problems_of_text(j.dump());
  EXPECT_TRUE(has_problem(problems, "devices[1].id", "expected a string, got number 7")) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "channel.bandwidth_hz", "expected a number, got true")) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "uav", "expected an object")) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "devices[2]", "expected an object")) << all_messages(problems);
}

TEST(ScenarioJson, TopLevelMustBeAnObject) {
  EXPECT_TRUE(has_problem(problems_of_text("[1, 2]"), "", "expected a JSON object"));
}

TEST(ScenarioJson, TruncatedJsonGivesLineAndColumn) {
  const std::string text = file_text(kTinyPath);
  const auto problems = problems_of_text(text.substr(0, text.size() / 2));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].message.find("not valid JSON at line "), std::string::npos) << problems[0].message;
  EXPECT_NE(problems[0].message.find("column"), std::string::npos) << problems[0].message;
  EXPECT_NE(problems[0].message.find("truncated"), std::string::npos) << problems[0].message;
}

TEST(ScenarioJson, MalformedJsonNamesWhereItFailed) {
  std::string text = file_text(kTinyPath);
  const std::string field = "\"slot_s\": 0.5,";
  text.replace(text.find(field), field.size(), "\"slot_s\": 0.5");  // drop a comma (line 5)
  const auto problems = problems_of_text(text);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].message.find("line 6"), std::string::npos) << problems[0].to_string();
}

TEST(ScenarioJson, EmptyTextIsAnError) {
  const auto problems = problems_of_text("");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].message.find("not valid JSON"), std::string::npos);
}

std::string tiny_with(const std::string& from, const std::string& to) {
  std::string text = file_text(kTinyPath);
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(ScenarioJson, NaNAndInfinityAreNamedAsSuch) {
  for (const std::string literal : {"NaN", "nan", "Infinity", "-Infinity"}) {
    SCOPED_TRACE(literal);
    const auto problems = problems_of_text(tiny_with("\"data_mbit\": 12.852", "\"data_mbit\": " + literal));
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_EQ(problems[0].path, "devices[0].data_mbit") << problems[0].to_string();
    EXPECT_NE(problems[0].message.find("NaN and Infinity are not valid JSON"), std::string::npos)
        << problems[0].message;
  }
}

TEST(ScenarioJson, OverflowingNumberIsNamed) {
  const auto problems = problems_of_text(tiny_with("\"cache_mbit\": 1000.0", "\"cache_mbit\": 1e400"));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].path, "uav.cache_mbit") << problems[0].to_string();
  EXPECT_NE(problems[0].message.find("1e400 is out of range"), std::string::npos) << problems[0].message;
  EXPECT_NE(problems[0].message.find("line 22"), std::string::npos) << problems[0].message;
}

TEST(ScenarioJson, HugeButFiniteValueFailsValidation) {
  // 1e305 Mbit is a valid JSON number but 1e311 bits is not a finite double.
  const auto problems = problems_of_text(tiny_with("\"data_mbit\": 12.852", "\"data_mbit\": 1e305"));
  EXPECT_TRUE(has_problem(problems, "devices[0].data_mbit", "finite")) << all_messages(problems);
}

TEST(ScenarioJson, PositionsMustBeTwoNumbers) {
  Json j = tiny_json();
  j["gateway_m"] = Json::array({0, 500, 7});
  j["uav"]["start_m"] = "here";
  j["devices"][0]["position_m"] = Json::array({1, "a"});
  j["devices"][1]["position_m"] = Json::array({1});
  const auto problems = problems_of_text(j.dump());
  EXPECT_TRUE(has_problem(problems, "gateway_m", "array of 2 numbers")) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "uav.start_m", "got string \"here\"")) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "devices[0].position_m[1]", "expected a number")) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "devices[1].position_m", "an array of 1")) << all_messages(problems);
  EXPECT_EQ(problems.size(), 4u) << all_messages(problems);  // the reach check is skipped, not spurious
}

TEST(ScenarioJson, NegativeData) {
  Json j = tiny_json();
  j["devices"][2]["data_mbit"] = -5;
  const auto problems = problems_of_text(j.dump());
  ASSERT_EQ(problems.size(), 1u) << all_messages(problems);
  EXPECT_EQ(problems[0].to_string(), "devices[2].data_mbit: must be > 0, got -5");
}

TEST(ScenarioJson, DuplicateIds) {
  Json j = tiny_json();
  j["devices"][2]["id"] = "d1";
  EXPECT_TRUE(has_problem(problems_of_text(j.dump()), "devices[2].id", "duplicate id \"d1\""));
}

TEST(ScenarioJson, WindowsThatCannotFit) {
  Json j = tiny_json();
  j["devices"][0]["start_slot"] = 20;
  j["devices"][0]["end_slot"] = 10;
  j["devices"][1]["end_slot"] = 31;
  j["devices"][2]["start_slot"] = 0;
  const auto problems = problems_of_text(j.dump());
  EXPECT_TRUE(has_problem(problems, "devices[0].end_slot", ">= start_slot (20), got 10")) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "devices[1].end_slot", "<= slots (30), got 31")) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "devices[2].start_slot", ">= 1, got 0")) << all_messages(problems);
}

TEST(ScenarioJson, UnreachableEndPoint) {
  Json j = tiny_json();
  j["uav"]["max_speed_mps"] = 1;
  const auto problems = problems_of_text(j.dump());
  ASSERT_EQ(problems.size(), 1u) << all_messages(problems);
  EXPECT_EQ(problems[0].path, "uav.end_m");
  EXPECT_NE(problems[0].message.find("at most 14.5 m"), std::string::npos) << problems[0].message;
}

TEST(ScenarioJson, EmptyDeviceList) {
  Json j = tiny_json();
  j["devices"] = Json::array();
  EXPECT_TRUE(has_problem(problems_of_text(j.dump()), "devices", "at least 1 device"));
}

TEST(ScenarioJson, CollectsProblemsOfDifferentKinds) {
  Json j = tiny_json();
  j["devices"][0]["data_mbit"] = "abc";
  j.erase("slot_s");
  j["devices"][1]["data_mbit"] = -1;
  j["channel"]["pathloss_exponent"] = 0;
  const auto problems = problems_of_text(j.dump());
  EXPECT_EQ(problems.size(), 4u) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "devices[0].data_mbit", "expected a number"));
  EXPECT_TRUE(has_problem(problems, "slot_s", "missing"));
  EXPECT_TRUE(has_problem(problems, "devices[1].data_mbit", "> 0"));
  EXPECT_TRUE(has_problem(problems, "channel.pathloss_exponent", "> 0"));
}

TEST(ScenarioJson, MissingFileIsNamed) {
  const std::string path = "/nonexistent-dir/no-such-scenario.json";
  const auto problems = problems_of([&] { read_scenario(path); });
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].path, path);
  EXPECT_NE(problems[0].message.find("cannot open"), std::string::npos);
}

TEST(ScenarioJson, ParseErrorInFileNamesTheFile) {
  const std::string path = ::testing::TempDir() + "uavrelay-truncated-scenario.json";
  {
    std::ofstream out(path);
    out << "{\n \"format\": \"uavrelay-scenario/1\",\n \"slots\": ";
  }
  const auto problems = problems_of([&] { read_scenario(path); });
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].path, "slots");
  EXPECT_NE(problems[0].message.find("in " + path + " at line 3"), std::string::npos) << problems[0].message;
}

TEST(ScenarioJson, WriteAndReadAFile) {
  const std::string path = ::testing::TempDir() + "uavrelay-written-scenario.json";
  const Scenario s = valid_scenario();
  write_scenario(s, path);
  EXPECT_EQ(file_text(path), scenario_to_json_text(s));
  EXPECT_EQ(read_scenario(path).devices[2].id, "d3");
  // A write that fails is an I/O error, not bad input (issue 12).
  EXPECT_THROW(write_scenario(s, "/nonexistent-dir/x.json"), IoError);
}

}  // namespace
}  // namespace uavrelay
