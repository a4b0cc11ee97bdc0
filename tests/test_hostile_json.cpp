// Hostile JSON at the library level (issue 12): nesting depth, error floods and the size
// limits, for the scenario and plan readers (the CLI cases are in tests/cli_hostile.cmake).
#include <gtest/gtest.h>

#include <string>

#include "model/json_io.hpp"
#include "test_support.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"

namespace {

using namespace uavrelay;

std::string nested(std::size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

std::string tiny_text() {
  Scenario s = uavrelay::testing::default_scenario(30);
  s.devices = {uavrelay::testing::make_device("a", {450, 150}, 5, 2, 10)};
  return scenario_to_json_text(s);
}

std::string with_field(const std::string& text, const std::string& field) {
  const std::size_t brace = text.find('{');
  return text.substr(0, brace + 1) + field + "," + text.substr(brace + 1);
}

TEST(HostileJson, DeepNestingIsRefusedNamingTheFieldAndTheDepth) {
  for (std::size_t depth : {65u, 100000u}) {
    try {
      scenario_from_json_text(with_field(tiny_text(), "\"junk\": " + nested(depth)));
      ADD_FAILURE() << depth;
    } catch (const InputError& e) {
      ASSERT_EQ(e.problems().size(), 1u);
      EXPECT_EQ(e.problems()[0].path.rfind("junk[0]", 0), 0u) << e.problems()[0].path;
      EXPECT_NE(e.problems()[0].message.find("nested deeper than 64 levels"), std::string::npos);
    }
  }
  EXPECT_THROW(plan_from_json_text("{\"x\": " + nested(100000) + "}"), InputError);
}

TEST(HostileJson, NestingUpToTheLimitIsAccepted) {
  // The document is level 1, so the field may nest 63 more.
  const Scenario s = scenario_from_json_text(with_field(tiny_text(), "\"junk\": " + nested(63)));
  EXPECT_EQ(s.extra_json.count("junk"), 1u);
}

TEST(HostileJson, BracketsInsideStringsDoNotCount) {
  const Scenario s = scenario_from_json_text(with_field(tiny_text(), "\"junk\": \"" + std::string(1000, '[') + "\\\"\""));
  EXPECT_EQ(s.extra_json.count("junk"), 1u);
}

TEST(HostileJson, NonObjectDevicesAreReportedOnceEachAndCapped) {
  std::string devices = "[";
  for (int i = 0; i < 100; ++i) devices += i ? ",null" : "null";
  devices += "]";
  std::string text = tiny_text();
  const std::size_t at = text.find("\"devices\"");
  text = text.substr(0, at) + "\"devices\": " + devices + "}";
  try {
    scenario_from_json_text(text);
    FAIL();
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), json_io::kMaxListedProblems + 1);
    EXPECT_EQ(e.problems().back().message, "... and 50 more problems");
    for (std::size_t i = 0; i < json_io::kMaxListedProblems; ++i)
      EXPECT_EQ(e.problems()[i].message, "expected an object, got null") << i;
  }
}

TEST(HostileJson, FieldReaderCoversAroundAndInside) {
  json_io::FieldReader r;
  r.add("devices[3]", "expected an object");
  r.add("uav.start_m[1]", "expected a number");
  EXPECT_TRUE(r.covers("devices[3]"));
  EXPECT_TRUE(r.covers("devices[3].start_slot"));
  EXPECT_FALSE(r.covers("devices[30].start_slot"));
  EXPECT_FALSE(r.covers("devices[4]"));
  EXPECT_TRUE(r.covers("uav.start_m"));  // a coordinate inside it failed
  EXPECT_FALSE(r.covers("uav.end_m"));
  EXPECT_FALSE(r.covers("uav.start"));
}

TEST(HostileJson, SizeLimitsAndTheSmallestDataSize) {
  Scenario s = uavrelay::testing::default_scenario(30);
  s.devices = {uavrelay::testing::make_device("a", {450, 150}, 5, 2, 10)};
  EXPECT_TRUE(validate(s).empty());
  s.devices[0].data_bits = 0.5;  // below 1 bit: nothing sent would count as served
  ASSERT_EQ(validate(s).size(), 1u);
  EXPECT_EQ(validate(s)[0].path, "devices[0].data_mbit");
  s.devices[0].data_bits = kMinDataBits;
  EXPECT_TRUE(validate(s).empty());
  s.slots = kMaxSlots + 1;
  s.end_m = s.start_m;
  const auto problems = validate(s);
  ASSERT_FALSE(problems.empty());
  EXPECT_EQ(problems[0].path, "slots");
}

}  // namespace
