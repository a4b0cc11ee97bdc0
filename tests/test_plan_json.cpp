// The plan file format: bytes that round-trip, values that come back exactly, and bad files
// that fail with the field's path down to one slot of one series.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "uavrelay/plan.hpp"

namespace uavrelay {
namespace {

using Json = nlohmann::ordered_json;

const std::string kTinyZeroPlan = std::string(UAVRELAY_SOURCE_DIR) + "/tests/fixtures/tiny-zero.plan.json";

std::string all_messages(const std::vector<InputProblem>& problems) {
  std::string text;
  for (const auto& p : problems) text += p.to_string() + "\n";
  return text;
}

bool has_problem(const std::vector<InputProblem>& problems, const std::string& path, const std::string& fragment = "") {
  for (const auto& p : problems)
    if (p.path == path && p.message.find(fragment) != std::string::npos) return true;
  return false;
}

std::vector<InputProblem> problems_of_text(const std::string& text) {
  try {
    plan_from_json_text(text);
  } catch (const InputError& e) {
    return e.problems();
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

// A plan with distinct, non-round values everywhere, so that any mix-up shows.
Plan make_plan(int slots, int num_devices) {
  Plan plan;
  plan.scenario = "made-in-code";
  plan.duplex = Duplex::HD;
  plan.objective = Objective::MaxThroughput;
  plan.method = "fixed-resources";
  for (int n = 0; n < slots; ++n) plan.trajectory_m.push_back({500.0 - n / 3.0, 200.0 - 7.1 * n});
  for (int k = 0; k < num_devices; ++k) {
    DevicePlan d;
    d.id = "dev" + std::to_string(k + 1);
    d.served = k % 2 == 0;
    for (int n = 0; n < slots; ++n) {
      d.uplink_bandwidth.push_back(1.0 / (k + n + 3));
      d.uplink_power_w.push_back(0.01 * n / (k + 1));
      d.downlink_bandwidth.push_back(n % 3 == 0 ? 0.0 : 0.25);
      d.downlink_power_w.push_back(1e-7 * (n + 1) * (k + 1));
    }
    plan.devices.push_back(d);
  }
  plan.summary = {1, 12.5, 13.0625, 0.84, 23, std::nullopt, std::nullopt, std::nullopt};
  return plan;
}

TEST(PlanJson, RoundTripGivesSameBytesAndSameValues) {
  Plan plan = make_plan(7, 3);
  plan.provenance_json = R"({"seed":7,"settings":{"zeta":1,"alpha":[1,2]},"status":"ok"})";
  const std::string first = plan_to_json_text(plan);
  const Plan back = plan_from_json_text(first);
  EXPECT_EQ(plan_to_json_text(back), first);

  EXPECT_EQ(back.scenario, plan.scenario);
  EXPECT_EQ(back.duplex, Duplex::HD);
  EXPECT_EQ(back.objective, Objective::MaxThroughput);
  EXPECT_EQ(back.method, "fixed-resources");
  ASSERT_EQ(back.trajectory_m.size(), 7u);
  for (std::size_t n = 0; n < 7; ++n) {
    EXPECT_EQ(back.trajectory_m[n].x, plan.trajectory_m[n].x);  // exact: no unit conversion
    EXPECT_EQ(back.trajectory_m[n].y, plan.trajectory_m[n].y);
  }
  ASSERT_EQ(back.devices.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(back.devices[k].id, plan.devices[k].id);
    EXPECT_EQ(back.devices[k].served, plan.devices[k].served);
    EXPECT_EQ(back.devices[k].uplink_bandwidth, plan.devices[k].uplink_bandwidth);
    EXPECT_EQ(back.devices[k].uplink_power_w, plan.devices[k].uplink_power_w);
    EXPECT_EQ(back.devices[k].downlink_bandwidth, plan.devices[k].downlink_bandwidth);
    EXPECT_EQ(back.devices[k].downlink_power_w, plan.devices[k].downlink_power_w);
  }
  EXPECT_EQ(back.summary.served, 1);
  EXPECT_EQ(back.summary.served_throughput_mbit, 12.5);
  EXPECT_EQ(back.summary.total_throughput_mbit, 13.0625);
  EXPECT_EQ(back.summary.solve_s, 0.84);
  EXPECT_EQ(back.summary.iterations, 23);
  EXPECT_EQ(back.provenance_json, plan.provenance_json);  // verbatim, key order kept
}

TEST(PlanJson, WriterLayout) {
  const Plan plan = make_plan(3, 1);
  const std::string text = plan_to_json_text(plan);
  EXPECT_EQ(text, plan_to_json_text(plan));
  EXPECT_EQ(text.rfind("{\n \"format\": \"uavrelay-plan/1\",\n \"scenario\": \"made-in-code\",\n \"duplex\": \"hd\",\n"
                       " \"objective\": \"max-throughput\",\n \"method\": \"fixed-resources\",\n \"trajectory_m\": [\n"
                       "  [500.0, 200.0],\n",
                       0),
            0u)
      << text;
  // Series on one line each.
  EXPECT_NE(text.find("   \"downlink_bandwidth\": [0.0, 0.25, 0.25],\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("provenance"), std::string::npos);  // empty provenance: not written
  EXPECT_EQ(text.back(), '\n');
}

TEST(PlanJson, SummaryAndProvenanceAreOptional) {
  Json j = Json::parse(plan_to_json_text(make_plan(4, 2)));
  j.erase("summary");
  const Plan back = plan_from_json_text(j.dump());
  EXPECT_EQ(back.summary.served, 0);
  EXPECT_EQ(back.summary.iterations, 0);
  EXPECT_TRUE(back.provenance_json.empty());
}

TEST(PlanJson, NullInASeriesIsNamedToTheSlot) {
  Json j = Json::parse(plan_to_json_text(make_plan(20, 3)));
  j["devices"][2]["uplink_power_w"][17] = nullptr;
  const auto problems = problems_of_text(j.dump());
  ASSERT_EQ(problems.size(), 1u) << all_messages(problems);
  EXPECT_EQ(problems[0].to_string(), "devices[2].uplink_power_w[17]: expected a number, got null");
}

TEST(PlanJson, WrongSeriesLengthIsNamed) {
  Json j = Json::parse(plan_to_json_text(make_plan(5, 2)));
  j["devices"][0]["downlink_bandwidth"].erase(4);
  const auto problems = problems_of_text(j.dump());
  ASSERT_EQ(problems.size(), 1u) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "devices[0].downlink_bandwidth", "expected 5 values")) << all_messages(problems);
}

TEST(PlanJson, MissingAndWrongFieldsAreNamed) {
  Json j = Json::parse(plan_to_json_text(make_plan(5, 2)));
  j.erase("duplex");
  j["objective"] = "max-fun";
  j["devices"][1]["served"] = "yes";
  j["devices"][0].erase("uplink_bandwidth");
  j["trajectory_m"][2] = Json::array({1.0});
  j["summary"]["iterations"] = "many";
  const auto problems = problems_of_text(j.dump());
  EXPECT_TRUE(has_problem(problems, "duplex", "missing")) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "objective", "\"max-served\" or \"max-throughput\", got \"max-fun\""))
      << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "devices[1].served", "expected true or false, got string \"yes\""))
      << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "devices[0].uplink_bandwidth", "missing")) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "trajectory_m[2]", "array of 2 numbers")) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "summary.iterations", "expected an integer")) << all_messages(problems);
  EXPECT_EQ(problems.size(), 6u) << all_messages(problems);
}

TEST(PlanJson, FormatTagAndDuplexValues) {
  Json j = Json::parse(plan_to_json_text(make_plan(2, 1)));
  j["format"] = "uavrelay-scenario/1";
  j["duplex"] = "full";
  const auto problems = problems_of_text(j.dump());
  EXPECT_TRUE(has_problem(problems, "format", "must be \"uavrelay-plan/1\"")) << all_messages(problems);
  EXPECT_TRUE(has_problem(problems, "duplex", "got \"full\"")) << all_messages(problems);
}

TEST(PlanJson, ProvenanceMustBeAnObject) {
  Json j = Json::parse(plan_to_json_text(make_plan(2, 1)));
  j["provenance"] = "by hand";
  EXPECT_TRUE(has_problem(problems_of_text(j.dump()), "provenance", "expected an object"));
  Plan plan = make_plan(2, 1);
  plan.provenance_json = "[1, 2]";
  EXPECT_THROW(plan_to_json_text(plan), InputError);
}

TEST(PlanJson, TruncatedAndNonFiniteTextFails) {
  const std::string text = plan_to_json_text(make_plan(6, 2));
  auto problems = problems_of_text(text.substr(0, text.size() - 40));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].message.find("not valid JSON at line"), std::string::npos) << problems[0].message;

  std::string with_nan = text;
  const std::string series = "\"uplink_power_w\": [0.0, ";
  with_nan.replace(with_nan.find(series), series.size(), "\"uplink_power_w\": [NaN, ");
  problems = problems_of_text(with_nan);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].path, "devices[0].uplink_power_w[0]") << problems[0].to_string();
  EXPECT_NE(problems[0].message.find("NaN"), std::string::npos) << problems[0].message;
}

TEST(PlanJson, ManyProblemsAreListedUpToALimit) {
  Json j = Json::parse(plan_to_json_text(make_plan(100, 4)));
  for (auto& device : j["devices"])
    for (auto& value : device["uplink_power_w"]) value = nullptr;
  const auto problems = problems_of_text(j.dump());
  ASSERT_GE(problems.size(), 2u);
  EXPECT_LE(problems.size(), 51u);
  EXPECT_NE(problems.back().message.find("more problems"), std::string::npos) << problems.back().message;
}

TEST(PlanJson, FilesReadAndWrite) {
  const std::string path = ::testing::TempDir() + "uavrelay-written.plan.json";
  const Plan plan = make_plan(4, 2);
  write_plan(plan, path);
  EXPECT_EQ(plan_to_json_text(read_plan(path)), plan_to_json_text(plan));
  try {
    read_plan("/nonexistent-dir/plan.json");
    FAIL() << "no error for a missing file";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].path, "/nonexistent-dir/plan.json");
  }
}

// The CLI tests use this fixture as the "good plan" for scenarios/example-tiny.json.
TEST(PlanJson, TinyZeroFixtureFitsTheTinyExample) {
  const Plan plan = read_plan(kTinyZeroPlan);
  const Scenario scenario = read_scenario(std::string(UAVRELAY_SOURCE_DIR) + "/scenarios/example-tiny.json");
  EXPECT_EQ(plan.scenario, scenario.name);
  ASSERT_EQ(static_cast<int>(plan.trajectory_m.size()), scenario.slots);
  EXPECT_EQ(plan.trajectory_m.front().x, scenario.start_m.x);
  EXPECT_EQ(plan.trajectory_m.front().y, scenario.start_m.y);
  EXPECT_EQ(plan.trajectory_m.back().x, scenario.end_m.x);
  EXPECT_EQ(plan.trajectory_m.back().y, scenario.end_m.y);
  for (std::size_t n = 1; n < plan.trajectory_m.size(); ++n) {
    const double step = std::hypot(plan.trajectory_m[n].x - plan.trajectory_m[n - 1].x,
                                   plan.trajectory_m[n].y - plan.trajectory_m[n - 1].y);
    EXPECT_LE(step, scenario.max_speed_mps * scenario.slot_s);
  }
  ASSERT_EQ(plan.devices.size(), scenario.devices.size());
  for (std::size_t k = 0; k < plan.devices.size(); ++k) {
    EXPECT_EQ(plan.devices[k].id, scenario.devices[k].id);
    EXPECT_FALSE(plan.devices[k].served);
    for (const auto* series : {&plan.devices[k].uplink_bandwidth, &plan.devices[k].uplink_power_w,
                               &plan.devices[k].downlink_bandwidth, &plan.devices[k].downlink_power_w}) {
      ASSERT_EQ(static_cast<int>(series->size()), scenario.slots);
      for (double v : *series) EXPECT_EQ(v, 0.0);
    }
  }
  // The committed bytes are what the writer produces.
  std::ifstream in(kTinyZeroPlan, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  EXPECT_EQ(bytes.str(), plan_to_json_text(plan));
}

}  // namespace
}  // namespace uavrelay
