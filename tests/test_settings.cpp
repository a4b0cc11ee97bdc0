// The settings table (issue 12, "the house"): one row per Settings field drives apply_setting,
// Settings::validate, the provenance JSON and the --list-settings text.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "uavrelay/solve.hpp"

namespace {

using namespace uavrelay;

TEST(SettingsTable, EveryRowReadsItsOwnDefaultBack) {
  const std::string defaults = settings_to_json_text(Settings{});
  for (const SettingInfo& row : settings_table()) {
    Settings s;
    ASSERT_NO_THROW(apply_setting(s, row.name, row.default_text)) << row.name << " = " << row.default_text;
    EXPECT_EQ(settings_to_json_text(s), defaults) << row.name;
    EXPECT_FALSE(row.description.empty()) << row.name;
    EXPECT_FALSE(row.type.empty()) << row.name;
  }
}

TEST(SettingsTable, ProvenanceRecordsEveryFieldOfTheTable) {
  Settings s;
  s.penalty_growth = 1.7;
  s.warm_start = true;
  s.ipopt_mu_strategy = "adaptive";
  s.duplex = Duplex::HD;
  s.ipopt_options = "mu_init=0.01";
  const auto json = nlohmann::json::parse(settings_to_json_text(s));
  const auto table = settings_table();
  ASSERT_EQ(json.size(), table.size());
  for (const SettingInfo& row : table) EXPECT_TRUE(json.contains(row.name)) << row.name;
  // 28 fields today (13 were recorded before the table); the lead's new fields add rows.
  EXPECT_GE(table.size(), 28u);
  EXPECT_EQ(json["penalty_growth"], 1.7);
  EXPECT_EQ(json["warm_start"], true);
  EXPECT_EQ(json["ipopt_mu_strategy"], "adaptive");
  EXPECT_EQ(json["duplex"], "hd");
  EXPECT_EQ(json["ipopt_options"], "mu_init=0.01");
}

// A range check lives in the table, so it holds for a struct filled in code, not only via --set.
TEST(SettingsTable, ValidateChecksEveryRangeOfTheTable) {
  Settings s;
  EXPECT_TRUE(s.validate().empty());
  s.ipopt_mu_strategy = "bogus";  // used to be checked only by its setter
  s.binary_tolerance = 0.5;       // open range (0, 0.5)
  s.ipopt_options = "no-equals-sign";
  s.penalty_initial = 20;         // above penalty_max = 10
  const auto bad = s.validate();
  ASSERT_EQ(bad.size(), 4u);
  EXPECT_EQ(bad[0], "binary_tolerance: must be in (0, 0.5), got 0.5");
  EXPECT_EQ(bad[1], "ipopt_mu_strategy: must be monotone or adaptive, got \"bogus\"");
  EXPECT_EQ(bad[2].rfind("ipopt_options: expected name=value", 0), 0u) << bad[2];
  EXPECT_EQ(bad[3], "penalty_max: must be >= penalty_initial (20), got 10");
  try {
    require_valid(s);
    ADD_FAILURE() << "require_valid accepted bad settings";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 4u);
    EXPECT_EQ(e.problems()[0].path, "binary_tolerance");
  }
}

TEST(SettingsTable, ApplySettingNamesTheKey) {
  Settings s;
  try {
    apply_setting(s, "ipopt_options", "tol");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems().at(0).path, "ipopt_options");
  }
  apply_setting(s, "ipopt_options", "mu_init=1e-2,max_soc=0");
  EXPECT_EQ(s.ipopt_options, "mu_init=1e-2,max_soc=0");
  EXPECT_THROW(apply_setting(s, "duplex", "xd"), InputError);
  apply_setting(s, "duplex", "hd");
  EXPECT_EQ(s.duplex, Duplex::HD);
  EXPECT_THROW(apply_setting(s, "warm_start", "maybe"), InputError);
}

// Ipopt itself checks the names and values of ipopt_options, once, before any solve.
TEST(SettingsTable, IpoptOptionsAreCheckedByIpopt) {
  Settings s;
  s.ipopt_options = "mu_init=1e-2,max_soc=0,mu_strategy=adaptive,tol=1";
  EXPECT_TRUE(s.validate().empty()) << s.validate().front();
  s.ipopt_options = "mu_init=1e-2,no_such_option=3";
  ASSERT_EQ(s.validate().size(), 1u);
  EXPECT_EQ(s.validate()[0].rfind("ipopt_options: Ipopt rejects \"no_such_option=3\"", 0), 0u) << s.validate()[0];
  s.ipopt_options = "mu_strategy=sideways";
  EXPECT_EQ(s.validate().size(), 1u);
}

TEST(SettingsTable, ListTextHasOneLinePerSetting) {
  const std::string text = settings_list_text();
  std::size_t lines = 0;
  for (char c : text) lines += c == '\n';
  EXPECT_EQ(lines, settings_table().size() + 1);  // a header line
  EXPECT_NE(text.find("ipopt_options"), std::string::npos);
}

}  // namespace

TEST(SettingsBuilder, AppliesTheProblemThenEveryNameValueInOrder) {
  SettingsRequest request;
  request.duplex = Duplex::HD;
  request.objective = Objective::MaxThroughput;
  request.method = Method::FixedTrajectory;
  request.min_served = 4;
  request.time_limit_s = 30;
  request.set = {{"ipm_max_iterations", "50"}, {"backend", "ipopt"}, {"ipm_max_iterations", "60"}};
  const Settings s = build_settings(request);
  EXPECT_EQ(s.duplex, Duplex::HD);
  EXPECT_EQ(s.objective, Objective::MaxThroughput);
  EXPECT_EQ(s.method, Method::FixedTrajectory);
  EXPECT_EQ(s.min_served, 4);
  EXPECT_EQ(s.time_limit_s, 30.0);
  EXPECT_EQ(s.backend, Backend::Ipopt);
  EXPECT_EQ(s.ipm_max_iterations, 60);  // the later pair wins, as repeated --set does
  // A name=value pair may also override a problem field, as `--set duplex=fd` does.
  request.set = {{"duplex", "fd"}};
  EXPECT_EQ(build_settings(request).duplex, Duplex::FD);
  request.set = {{"no_such_setting", "1"}};
  try {
    build_settings(request);
    FAIL() << "an unknown setting must throw";
  } catch (const InputError& e) {
    ASSERT_FALSE(e.problems().empty());
    EXPECT_EQ(e.problems().front().path, "no_such_setting");
  }
}
