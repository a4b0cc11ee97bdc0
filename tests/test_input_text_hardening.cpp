// Text input that used to be taken silently (issue 21): a key given twice in one JSON object
// (the last one won) and ids or names with control characters (they broke the text reports).
// The command-line cases are in tests/cli_hardening.cmake.
#include <gtest/gtest.h>

#include <string>

#include "test_support.hpp"
#include "uavrelay/experiment.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"

namespace {

using namespace uavrelay;

Scenario tiny() {
  Scenario s = uavrelay::testing::default_scenario(30);
  s.devices = {uavrelay::testing::make_device("a", {450, 150}, 5, 2, 10),
               uavrelay::testing::make_device("b", {300, 250}, 5, 3, 12)};
  return s;
}

// The one problem of parsing `text` with `parse`, as "path: message".
template <typename Parse>
std::string only_problem(Parse parse, const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    if (e.problems().size() != 1) return "problems: " + std::to_string(e.problems().size()) + ": " + e.what();
    return e.problems()[0].to_string();
  }
  return "accepted";
}

std::string replace_once(std::string text, const std::string& what, const std::string& with) {
  const std::size_t at = text.find(what);
  EXPECT_NE(at, std::string::npos) << what;
  return at == std::string::npos ? text : text.replace(at, what.size(), with);
}

TEST(DuplicateKeys, AreRefusedNamingTheKeyPathInScenarios) {
  const std::string text = scenario_to_json_text(tiny());
  const auto parse = [](const std::string& t) { return scenario_from_json_text(t); };
  EXPECT_EQ(only_problem(parse, text), "accepted");
  EXPECT_EQ(only_problem(parse, replace_once(text, "\"slots\": 30", "\"slots\": 2, \"slots\": 30"))
                .rfind("slots: the same key appears twice in one object", 0), 0u);
  EXPECT_EQ(only_problem(parse, replace_once(text, "\"id\": \"b\"", "\"id\": \"b\", \"id\": \"c\""))
                .rfind("devices[1].id: the same key appears twice in one object", 0), 0u);
  // The same key in two different objects is fine: keys are per object.
  EXPECT_EQ(only_problem(parse, replace_once(text, "\"id\": \"b\"", "\"id\": \"b\", \"z\": {\"id\": 1}"))
                .find("twice"), std::string::npos);
}

TEST(DuplicateKeys, AreRefusedInPlansAndExperiments) {
  Plan plan = equal_share_plan(tiny(), Duplex::FD);
  const std::string text = plan_to_json_text(plan);
  const auto parse_plan = [](const std::string& t) { return plan_from_json_text(t); };
  EXPECT_EQ(only_problem(parse_plan, text), "accepted");
  EXPECT_EQ(only_problem(parse_plan, replace_once(text, "\"method\"", "\"method\": \"x\", \"method\""))
                .rfind("method: the same key appears twice", 0), 0u);
  const std::string experiment = R"({"format": "uavrelay-experiment/1", "figure": "t", "preset": "paper-default",
    "set": {"K": 3, "K": 4}, "curves": [{"name": "a"}], "methods": ["sca"], "duplex": ["fd"], "seeds": 1})";
  const auto parse_experiment = [](const std::string& t) { return experiment_from_json_text(t); };
  EXPECT_EQ(only_problem(parse_experiment, experiment).rfind("set.K: the same key appears twice", 0), 0u);
}

TEST(ControlCharacters, InIdsAndNamesAreRefusedAtValidation) {
  for (const std::string& bad : {std::string("d\n1"), std::string("d\0" "1", 3), std::string("d\t1"),
                                std::string("d\x1b[31m"), std::string("d\x7f")}) {
    Scenario s = tiny();
    s.devices[1].id = bad;
    const auto problems = validate(s);
    ASSERT_EQ(problems.size(), 1u) << problems.size();
    EXPECT_EQ(problems[0].path, "devices[1].id");
    EXPECT_EQ(problems[0].message.rfind("must not contain control characters (U+00", 0), 0u) << problems[0].message;
    s.devices[1].id = "b";
    s.name = bad;
    ASSERT_EQ(validate(s).size(), 1u);
    EXPECT_EQ(validate(s)[0].path, "name");
  }
  Scenario s = tiny();
  s.devices[1].id = "b\xc3\xa9 \xe2\x86\x92";  // UTF-8 letters and spaces are fine
  EXPECT_TRUE(validate(s).empty());
}

TEST(ControlCharacters, InPlanIdsAndExperimentCurvesAreRefusedByTheReaders) {
  const std::string text = plan_to_json_text(equal_share_plan(tiny(), Duplex::FD));
  const auto parse_plan = [](const std::string& t) { return plan_from_json_text(t); };
  EXPECT_EQ(only_problem(parse_plan, replace_once(text, "\"id\": \"a\"", "\"id\": \"a\\u0000\"")),
            "devices[0].id: must not contain control characters (U+0000 at byte 1)");
  const std::string experiment = R"({"format": "uavrelay-experiment/1", "figure": "t", "preset": "paper-default",
    "curves": [{"name": "a\nb", "label": "ok"}], "methods": ["sca"], "duplex": ["fd"], "seeds": 1})";
  const auto parse_experiment = [](const std::string& t) { return experiment_from_json_text(t); };
  EXPECT_EQ(only_problem(parse_experiment, experiment),
            "curves[0].name: must not contain control characters (U+000A at byte 1)");
}

TEST(ExperimentLimits, RunCountsAreCountedWithoutListingAndCapped) {
  const std::string text = R"({"format": "uavrelay-experiment/1", "figure": "t", "preset": "paper-default",
    "x": {"param": "K", "values": [3, 4]}, "curves": [{"name": "a"}, {"name": "b", "methods": ["sca"]}],
    "methods": ["sca", "fixed-trajectory"], "duplex": ["fd", "hd"], "seeds": 5})";
  Experiment e = experiment_from_json_text(text);
  // x 2 * (curve a: 2 methods + curve b: 1) * duplex 2 * seeds 5 = 60.
  EXPECT_EQ(count_runs(e), 60u);
  EXPECT_EQ(count_runs(e), enumerate_runs(e).size());
  EXPECT_TRUE(too_many_runs_problem(e).empty());
  // Without an x axis there is one point.
  const Experiment one_point = experiment_from_json_text(R"({"format": "uavrelay-experiment/1", "figure": "t",
    "preset": "paper-default", "methods": ["sca"], "duplex": ["fd", "hd"], "seeds": 3})");
  EXPECT_EQ(count_runs(one_point), 6u);
  EXPECT_EQ(count_runs(one_point), enumerate_runs(one_point).size());
  set_seed_count(e, 8334);  // 12 runs per seed: 100008 > 100000
  EXPECT_EQ(too_many_runs_problem(e),
            "8334 seeds make 100008 runs (12 per seed); an experiment has at most 100000 runs, so at most 8333 seeds "
            "of this one");
}

}  // namespace
