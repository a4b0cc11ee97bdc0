// Settings::delivery_target (include/uavrelay/robust.hpp): the Wilson bound, the certificate,
// the margin loop end to end on a small Rayleigh scenario, and the errors of the settings.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "experiments/results.hpp"
#include "test_support.hpp"
#include "uavrelay/channel.hpp"
#include "uavrelay/evaluate.hpp"
#include "uavrelay/experiment.hpp"
#include "uavrelay/robust.hpp"

namespace {

using namespace uavrelay;
using uavrelay::testing::default_scenario;
using uavrelay::testing::make_device;

// Three devices under Rayleigh fading (the hardest case, docs/SIMULATE.md). "hard" may send in
// slot 1 only, when the UAV is at q_I right above it, and holds 90 % of what the whole band at
// full power carries there under the planning rate: no plan can give it more, and under
// Rayleigh fading it is delivered only if |h|^2 >= ~0.28, i.e. with probability ~0.76. The two
// others have long windows and little data: a margin can make them safe.
Scenario small_rayleigh_scenario() {
  Scenario s = default_scenario(30);
  s.rician_k = 0;
  const double snr = std::exp(-kEulerGamma) * s.ref_gain * dbm_to_watt(10) /
                     (std::pow(s.altitude_m, s.pathloss_exponent) * s.noise_w);
  const double most_bits = s.slot_s * s.bandwidth_hz * std::log2(1 + snr);
  s.devices = {make_device("hard", s.start_m, 0.9 * most_bits / 1e6, 1, 1),
               make_device("easy1", {420, 160}, 10, 2, 12), make_device("easy2", {360, 90}, 8, 5, 16)};
  return s;
}

Settings robust_settings(double target) {
  Settings s;
  s.delivery_target = target;
  return s;
}

// One robust solve at P = 0.9, shared by the tests that only read it (each solve costs a few
// solver runs and simulations).
const SolveResult& robust_result() {
  static const SolveResult result = solve(small_rayleigh_scenario(), robust_settings(0.9));
  return result;
}

int device_index(const Plan& plan, const std::string& id) {
  for (std::size_t k = 0; k < plan.devices.size(); ++k)
    if (plan.devices[k].id == id) return static_cast<int>(k);
  return -1;
}

TEST(DeliveryTarget, WilsonLowerBoundMatchesPublishedValues) {
  // Wilson score interval, 95 %: 10 of 10 gives [0.7225, 1], 0 of 10 gives [0, 0.3085], 5 of 10
  // gives [0.2366, 0.7634] (Brown, Cai and DasGupta 2001, Table; Newcombe 1998). 4 digits.
  EXPECT_NEAR(wilson_lower_bound(10, 10), 0.7225, 1e-4);
  EXPECT_NEAR(wilson_lower_bound(0, 10), 0.0, 1e-12);
  EXPECT_NEAR(wilson_lower_bound(5, 10), 0.2366, 1e-4);
  // More trials, tighter: 9500 of 10,000 is just below 0.95 by 1.96 standard errors (0.0022).
  EXPECT_NEAR(wilson_lower_bound(9500, 10000), 0.95 - 1.96 * std::sqrt(0.95 * 0.05 / 1e4), 2e-4);
  EXPECT_LT(wilson_lower_bound(9500, 10000), 0.95);
}

TEST(DeliveryTarget, DeviceWhoseGuaranteeCannotBeMetIsNotCounted) {
  const Scenario scenario = small_rayleigh_scenario();
  const SolveResult& r = robust_result();
  ASSERT_TRUE(has_certified_plan(r.status)) << r.message;
  const Evaluation ev = evaluate(scenario, r.plan);
  EXPECT_TRUE(ev.valid);
  EXPECT_TRUE(ev.claims_true);
  EXPECT_DOUBLE_EQ(r.plan.delivery_target, 0.9);
  const int hard = device_index(r.plan, "hard");
  ASSERT_GE(hard, 0);
  ASSERT_TRUE(r.plan.devices[hard].delivery);
  EXPECT_FALSE(r.plan.devices[hard].delivery->guaranteed);
  EXPECT_LT(r.plan.devices[hard].delivery->lower_bound, 0.9);
  // The easy devices are guaranteed; the count is exactly the devices marked guaranteed.
  int marked = 0;
  for (const DevicePlan& d : r.plan.devices) {
    ASSERT_TRUE(d.delivery) << d.id;
    marked += d.delivery->guaranteed;
    if (d.delivery->guaranteed) {
      EXPECT_TRUE(d.served) << d.id;
      EXPECT_GE(d.delivery->lower_bound, 0.9) << d.id;
    }
  }
  ASSERT_TRUE(r.plan.summary.guaranteed);
  EXPECT_EQ(*r.plan.summary.guaranteed, marked);
  EXPECT_EQ(marked, 2);
  // Nothing is proven optimal for the guaranteed count here: the bound allows 3 served.
  EXPECT_NE(r.status, SolveStatus::Optimal);
}

TEST(DeliveryTarget, GuaranteedDevicesAreDeliveredInAnIndependentSimulation) {
  const Scenario scenario = small_rayleigh_scenario();
  const SolveResult& r = robust_result();
  ASSERT_TRUE(has_certified_plan(r.status)) << r.message;
  SimulationOptions other;
  other.trials = 10000;
  other.seed = 987654321;  // not the certificate's seed (1)
  const SimulationResult sim = simulate(scenario, r.plan, other);
  // A device truly delivered with probability >= 0.9 shows below 0.9 - 3 standard errors
  // (0.003 each) in 10,000 trials with probability 0.13 %.
  const double floor = 0.9 - 3 * std::sqrt(0.9 * 0.1 / other.trials);
  int checked = 0;
  for (std::size_t k = 0; k < r.plan.devices.size(); ++k) {
    if (!r.plan.devices[k].delivery->guaranteed) continue;
    ++checked;
    EXPECT_GE(sim.devices[k].delivery_probability, floor) << r.plan.devices[k].id;
  }
  EXPECT_GE(checked, 1);
}

TEST(DeliveryTarget, NeverGuaranteesFewerThanTheNominalPlan) {
  const Scenario scenario = small_rayleigh_scenario();
  const SolveResult& r = robust_result();
  Plan nominal = solve(scenario, Settings{}).plan;
  certify_delivery(scenario, nominal, 0.9, robust_settings(0.9));
  ASSERT_TRUE(nominal.summary.guaranteed && r.plan.summary.guaranteed);
  EXPECT_GE(*r.plan.summary.guaranteed, *nominal.summary.guaranteed);
  // Under Rayleigh fading the nominal plan, made for the mean, guarantees strictly fewer here.
  EXPECT_LT(*nominal.summary.guaranteed, *r.plan.summary.guaranteed);
}

TEST(DeliveryTarget, TargetCloseToZeroGivesTheNominalPlan) {
  const Scenario scenario = small_rayleigh_scenario();
  const SolveResult nominal = solve(scenario, Settings{});
  const SolveResult near_zero = solve(scenario, robust_settings(1e-6));
  ASSERT_TRUE(has_certified_plan(nominal.status) && has_certified_plan(near_zero.status));
  // Every served device is delivered in far more than 1e-6 of the trials: no margin is raised,
  // and the plan is the nominal one, link for link.
  ASSERT_EQ(near_zero.plan.devices.size(), nominal.plan.devices.size());
  for (std::size_t k = 0; k < nominal.plan.devices.size(); ++k) {
    EXPECT_EQ(near_zero.plan.devices[k].served, nominal.plan.devices[k].served);
    EXPECT_EQ(near_zero.plan.devices[k].uplink_bandwidth, nominal.plan.devices[k].uplink_bandwidth);
    EXPECT_EQ(near_zero.plan.devices[k].downlink_power_w, nominal.plan.devices[k].downlink_power_w);
  }
  EXPECT_EQ(*near_zero.plan.summary.guaranteed, nominal.evaluation.served);
  EXPECT_EQ(near_zero.evaluation.served, nominal.evaluation.served);
}

TEST(DeliveryTarget, EstimateIsReproducibleFromItsSeed) {
  const Scenario scenario = small_rayleigh_scenario();
  const Plan nominal = solve(scenario, Settings{}).plan;
  Settings settings = robust_settings(0.9);
  Plan a = nominal, b = nominal, c = nominal;
  certify_delivery(scenario, a, 0.9, settings);
  certify_delivery(scenario, b, 0.9, settings);
  EXPECT_EQ(plan_to_json_text(a), plan_to_json_text(b));
  // It is the simulation of docs/SIMULATE.md with that seed and trial count.
  SimulationOptions options;
  options.trials = settings.delivery_trials;
  options.seed = static_cast<std::uint64_t>(settings.delivery_seed);
  const SimulationResult sim = simulate(scenario, nominal, options);
  for (std::size_t k = 0; k < a.devices.size(); ++k)
    EXPECT_EQ(a.devices[k].delivery->probability, sim.devices[k].delivery_probability);
  // Another seed gives another sample.
  settings.delivery_seed = 2;
  certify_delivery(scenario, c, 0.9, settings);
  bool differs = false;
  for (std::size_t k = 0; k < a.devices.size(); ++k)
    differs |= a.devices[k].delivery->probability != c.devices[k].delivery->probability;
  EXPECT_TRUE(differs);
}

TEST(DeliveryTarget, BadValuesOfTheSettingsAreErrorsNamingTheField) {
  auto first_problem_path = [](const Settings& s) {
    try {
      require_valid(s);
    } catch (const InputError& e) {
      return e.problems().front().path;
    }
    return std::string("(accepted)");
  };
  for (const char* text : {"-0.1", "1", "1.5"}) {
    Settings s;
    apply_setting(s, "delivery_target", text);
    EXPECT_EQ(first_problem_path(s), "delivery_target") << text;
  }
  for (const char* text : {"nan", "abc", "", "0.9x", "inf"}) {
    Settings s;
    try {
      apply_setting(s, "delivery_target", text);
      ADD_FAILURE() << "accepted \"" << text << "\"";
    } catch (const InputError& e) {
      EXPECT_EQ(e.problems().front().path, "delivery_target") << text;
    }
  }
  Settings nan_target;
  nan_target.delivery_target = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(first_problem_path(nan_target), "delivery_target");
  // The solve refuses it with the same name (one error channel, solve.hpp).
  try {
    (void)solve(small_rayleigh_scenario(), nan_target);
    ADD_FAILURE() << "solve accepted a NaN delivery_target";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems().front().path, "delivery_target");
  }
  Settings few_trials;
  apply_setting(few_trials, "delivery_trials", "100");  // a Wilson bound over 100 trials is too loose
  EXPECT_EQ(first_problem_path(few_trials), "delivery_trials");
  Settings bad_loop;
  EXPECT_THROW(apply_setting(bad_loop, "delivery_loop_fading", "sometimes"), InputError);
  Settings ok;
  apply_setting(ok, "delivery_target", "0.95");
  apply_setting(ok, "delivery_loop_fading", "rayleigh");
  EXPECT_EQ(first_problem_path(ok), "(accepted)");
}

TEST(DeliveryTarget, PlanFileRoundTripsTheCertificateAndOldPlansStillRead) {
  const SolveResult& r = robust_result();
  const std::string text = plan_to_json_text(r.plan);
  const Plan back = plan_from_json_text(text);
  EXPECT_EQ(plan_to_json_text(back), text);
  EXPECT_DOUBLE_EQ(back.delivery_target, 0.9);
  for (std::size_t k = 0; k < back.devices.size(); ++k) {
    ASSERT_TRUE(back.devices[k].delivery);
    EXPECT_EQ(back.devices[k].delivery->probability, r.plan.devices[k].delivery->probability);
    EXPECT_EQ(back.devices[k].delivery->lower_bound, r.plan.devices[k].delivery->lower_bound);
    EXPECT_EQ(back.devices[k].delivery->guaranteed, r.plan.devices[k].delivery->guaranteed);
  }
  EXPECT_EQ(back.summary.guaranteed, r.plan.summary.guaranteed);
  // The trial count and the seed are in the provenance the CLI, the sweep and Python write.
  const std::string provenance = solve_provenance_json_text("test", robust_settings(0.9), r);
  EXPECT_NE(provenance.find("\"delivery\":{\"target\":0.9,"), std::string::npos) << provenance;
  EXPECT_NE(provenance.find("\"trials\":10000,\"seed\":1,"), std::string::npos) << provenance;
  // A plan without a certificate writes none of the new keys, and reads back without one.
  Plan plain = r.plan;
  plain.delivery_target = 0;
  for (DevicePlan& d : plain.devices) d.delivery.reset();
  plain.summary.guaranteed.reset();
  plain.summary.expected_delivered_devices.reset();
  plain.summary.expected_delivered_mbit.reset();
  plain.provenance_json.clear();
  const std::string plain_text = plan_to_json_text(plain);
  EXPECT_EQ(plain_text.find("delivery"), std::string::npos);
  const Plan plain_back = plan_from_json_text(plain_text);
  EXPECT_EQ(plain_back.delivery_target, 0);
  EXPECT_FALSE(plain_back.devices[0].delivery);
  // Bad certificate fields are named.
  auto problem_path = [](const std::string& bad) {
    try {
      (void)plan_from_json_text(bad);
    } catch (const InputError& e) {
      return e.problems().front().path;
    }
    return std::string("(accepted)");
  };
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  EXPECT_EQ(problem_path(replace("\"delivery_target\": 0.9", "\"delivery_target\": 1.5")), "delivery_target");
  EXPECT_EQ(problem_path(replace("\"delivery_probability\": ", "\"delivery_probability\": 2")),
            "devices[0].delivery_probability");
  EXPECT_EQ(problem_path(replace("\"delivery_guaranteed\": ", "\"delivery_guaranteed\": 1, \"x\": ")),
            "devices[0].delivery_guaranteed");
}

TEST(DeliveryTarget, UniformMarginYardstickPlansEveryDeviceAlike) {
  const Scenario scenario = small_rayleigh_scenario();
  Settings settings = robust_settings(0.9);
  settings.delivery_robust = false;
  settings.delivery_uniform_margin = 0.3;
  const SolveResult r = solve(scenario, settings);
  ASSERT_TRUE(has_certified_plan(r.status)) << r.message;
  EXPECT_TRUE(evaluate(scenario, r.plan).valid);
  // The plan is the one solved with every size 1.3 times larger: every device it serves gets
  // at least 1.3 S_k planned bits both ways (the evaluator's numbers, with its 1e-6 tolerance).
  const Evaluation ev = evaluate(scenario, r.plan);
  int served = 0;
  for (std::size_t k = 0; k < scenario.devices.size(); ++k) {
    if (!ev.devices[k].served) continue;
    ++served;
    EXPECT_GE(ev.devices[k].uplink_bits, 1.3 * scenario.devices[k].data_bits * (1 - 1e-6)) << k;
    EXPECT_GE(ev.devices[k].downlink_bits, 1.3 * scenario.devices[k].data_bits * (1 - 1e-6)) << k;
  }
  EXPECT_GE(served, 1);
  EXPECT_NE(r.delivery_json.find("\"margins\":[0.3,0.3,0.3]"), std::string::npos) << r.delivery_json;
  // With the margin loop the margins are the loop's: a uniform one is refused, by name.
  settings.delivery_robust = true;
  try {
    (void)solve(scenario, settings);
    ADD_FAILURE() << "accepted a uniform margin with the margin loop";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems().front().path, "delivery_uniform_margin");
  }
}

TEST(DeliveryTarget, TimeLimitCoversTheWholeLoop) {
  // K 40, N 100 takes several seconds per nominal solve here: with a 3 s limit the nominal
  // solve gets 40 % of it and the certificate a simulation. The result is certified, carries
  // its certificate, says how the loop ended, and holds the limit within the project's rule
  // (10 % plus a second).
  GeneratorRequest req;
  req.preset = "paper-default";
  req.seed = 1;
  req.overrides = {{"K", "40"}, {"N", "100"}, {"start_max", "21"}, {"end_min", "36"}, {"end_max", "71"},
                   {"rician_k_db", "0"}};
  const Scenario s = generate_scenario(req);
  Settings settings = robust_settings(0.9);
  settings.duplex = Duplex::HD;
  settings.time_limit_s = 3;
  const SolveResult r = solve(s, settings);
  ASSERT_TRUE(has_certified_plan(r.status)) << r.message;
  // Either the limit cut the loop (time-limit), or a cut-off solve still proved its plan at the
  // bound and the loop ended by its own rule within the limit; which one depends on the speed
  // of the machine (a faster one fits a second solve).
  const bool ended_by_itself = r.message.find("every device served reaches the aim") != std::string::npos;
  EXPECT_TRUE(r.status == SolveStatus::TimeLimit || (ended_by_itself && r.status == SolveStatus::Converged))
      << to_string(r.status) << ": " << r.message;
  EXPECT_TRUE(evaluate(s, r.plan).valid);
  EXPECT_GT(r.plan.delivery_target, 0);
  EXPECT_LE(r.solve_s, 1.1 * settings.time_limit_s + 1.0);
}

TEST(DeliveryTarget, SweepRowsCarryTheGuaranteedCount) {
  ResultRow row;
  row.figure = "robust";
  row.run_id = "r1";
  row.status = "converged";
  row.guaranteed = 17;
  row.expected_delivered_devices = 18.25;
  row.expected_delivered_mbit = 640.5;
  const auto rows = results_from_csv(results_to_csv({row}));
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].guaranteed, 17);
  EXPECT_EQ(rows[0].expected_delivered_devices, 18.25);
  const ResultRow back = result_from_json_text(result_to_json_text(row));
  EXPECT_EQ(back.expected_delivered_mbit, 640.5);
  // A row without a delivery target leaves the columns empty.
  ResultRow plain = row;
  plain.guaranteed.reset();
  EXPECT_FALSE(results_from_csv(results_to_csv({plain}))[0].guaranteed);
}

}  // namespace
