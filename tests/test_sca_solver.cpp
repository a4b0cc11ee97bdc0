// The max-served solver (Algorithms 1 and 2) end to end: monotone SCA (Proposition 1),
// answers that can be known, and every plan it returns passes the evaluator.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "test_support.hpp"
#include "uavrelay/channel.hpp"
#include "uavrelay/evaluate.hpp"
#include "uavrelay/solve.hpp"

namespace {

using namespace uavrelay;
using uavrelay::testing::default_scenario;
using uavrelay::testing::make_device;

Settings quiet_settings(Duplex duplex) {
  Settings s;
  s.duplex = duplex;
  return s;
}

// The certified plan is valid, its claims are true, and the result agrees with the evaluator.
void expect_certified(const Scenario& scenario, const SolveResult& r) {
  ASSERT_TRUE(has_certified_plan(r.status)) << to_string(r.status) << ": " << r.message;
  const Evaluation ev = evaluate(scenario, r.plan);
  EXPECT_TRUE(ev.valid) << (ev.violations.empty() ? "" : ev.violations.front().message);
  EXPECT_TRUE(ev.claims_true);
  EXPECT_EQ(ev.served, r.evaluation.served);
  int claimed = 0;
  for (const auto& d : r.plan.devices) claimed += d.served;
  EXPECT_EQ(claimed, ev.served);
}

TEST(MaxServed, PenalizedObjectiveNeverDecreasesWithFixedPenalty) {
  // Proposition 1: with mu fixed, F(Psi^(j+1)) >= F(Psi^(j)). The only slack is the
  // tightening of lambda to what the returned bits support, of the order of Ipopt's
  // feasibility tolerance (1e-7), so 1e-6 relative.
  Scenario s = default_scenario(16);
  s.end_m = {350, 100};
  s.devices = {make_device("d1", {450, 250}, 30, 2, 8), make_device("d2", {200, 300}, 25, 3, 9),
               make_device("d3", {300, 100}, 35, 2, 10)};
  for (Duplex d : {Duplex::FD, Duplex::HD}) {
    Settings settings = quiet_settings(d);
    settings.relaxation_iterations = 0;
    settings.penalty_initial = settings.penalty_max = 2.0;
    settings.penalty_growth = 1.0;
    settings.max_iterations = 10;
    settings.objective_tolerance = 1e-9;  // do not stop early: test many iterations
    const SolveResult r = solve(s, settings);
    expect_certified(s, r);
    double previous = -1e300;
    int checked = 0;
    for (const auto& it : r.history) {
      if (it.phase != "penalty") continue;
      EXPECT_GE(it.objective, previous - 1e-6 * std::max(1.0, std::abs(previous))) << "iteration " << it.iteration;
      previous = it.objective;
      ++checked;
    }
    EXPECT_GE(checked, 2);
  }
}

TEST(MaxServed, OneEasyDeviceIsServed) {
  Scenario s = default_scenario(30);
  s.devices = {make_device("easy", {450, 150}, 5, 2, 10)};
  for (Duplex d : {Duplex::FD, Duplex::HD}) {
    const SolveResult r = solve(s, quiet_settings(d));
    expect_certified(s, r);
    EXPECT_EQ(r.evaluation.served, 1) << to_string(d);
    EXPECT_TRUE(r.plan.devices[0].served);
  }
}

TEST(MaxServed, DeviceEndingInTheLastSlotIsNeverServedInFullDuplex) {
  // e_k = N leaves no FD downlink window: it can never be delivered.
  Scenario s = default_scenario(30);
  s.devices = {make_device("late", {450, 150}, 2, 2, 30), make_device("easy", {420, 160}, 5, 2, 10)};
  const SolveResult r = solve(s, quiet_settings(Duplex::FD));
  expect_certified(s, r);
  EXPECT_FALSE(r.plan.devices[0].served);
  EXPECT_TRUE(r.plan.devices[1].served);
  EXPECT_EQ(r.evaluation.devices[0].downlink_bits, 0.0);
}

TEST(MaxServed, DeviceWithFarTooMuchDataIsNotServed) {
  // 1e5 Mbit in 9 slots of 0.5 s would need 22 Gbit/s over a 20 MHz band.
  Scenario s = default_scenario(30);
  s.devices = {make_device("huge", {450, 150}, 1e5, 2, 10), make_device("easy", {420, 160}, 5, 2, 10)};
  for (Duplex d : {Duplex::FD, Duplex::HD}) {
    const SolveResult r = solve(s, quiet_settings(d));
    expect_certified(s, r);
    EXPECT_FALSE(r.plan.devices[0].served);
    EXPECT_TRUE(r.plan.devices[1].served);
  }
}

TEST(MaxServed, ZeroCacheServesNobody) {
  Scenario s = default_scenario(30);
  s.cache_bits = 0;
  s.devices = {make_device("a", {450, 150}, 5, 2, 10), make_device("b", {420, 160}, 5, 2, 10)};
  for (Duplex d : {Duplex::FD, Duplex::HD}) {
    const SolveResult r = solve(s, quiet_settings(d));
    expect_certified(s, r);
    EXPECT_EQ(r.evaluation.served, 0);
    EXPECT_LE(r.evaluation.max_cache_bits, 1e-6);
  }
}

TEST(MaxServed, EveryPlanPassesTheEvaluatorOnRandomScenarios) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    GeneratorRequest req;
    req.preset = "paper-default";
    req.seed = seed;
    req.overrides = {{"K", "4"}, {"N", "24"}, {"start_max", "6"}, {"end_min", "9"}, {"end_max", "18"}};
    const Scenario s = generate_scenario(req);
    for (Duplex d : {Duplex::FD, Duplex::HD}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " " + to_string(d));
      const SolveResult r = solve(s, quiet_settings(d));
      expect_certified(s, r);
      EXPECT_EQ(r.plan.duplex, d);
    }
  }
}

TEST(MaxServed, FullDuplexServesAtLeastAsManyAsHalfDuplexOverSeeds) {
  // Paper default (K 20, N 70), seeds 1-3: summed served counts, FD >= HD.
  int fd = 0, hd = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    GeneratorRequest req;
    req.preset = "paper-default";
    req.seed = seed;
    const Scenario s = generate_scenario(req);
    // Iteration budgets (not a time limit) keep this test bounded and deterministic on a
    // loaded machine: a subproblem that hits the Ipopt budget ends the SCA at its last good,
    // certified point.
    Settings fd_settings = quiet_settings(Duplex::FD), hd_settings = quiet_settings(Duplex::HD);
    fd_settings.ipopt_max_iterations = hd_settings.ipopt_max_iterations = 400;
    fd_settings.max_iterations = hd_settings.max_iterations = 30;
    const SolveResult rf = solve(s, fd_settings);
    const SolveResult rh = solve(s, hd_settings);
    expect_certified(s, rf);
    expect_certified(s, rh);
    fd += rf.evaluation.served;
    hd += rh.evaluation.served;
  }
  EXPECT_GE(fd, hd);
}

TEST(MaxServed, SpeedVariantsReachTheSameAnswerAsTheReference) {
  // implied_bounds cuts off no optimum and convexified_hessian changes only Ipopt's path, so
  // on an instance with one clear answer (two easy devices and one with far too much data)
  // every combination certifies the same served set.
  Scenario s = default_scenario(30);
  s.devices = {make_device("easy1", {450, 150}, 20, 2, 12), make_device("easy2", {300, 350}, 25, 4, 14),
               make_device("huge", {100, 100}, 5000, 3, 14)};
  for (Duplex d : {Duplex::FD, Duplex::HD}) {
    for (bool bounds : {true, false}) {
      for (bool convexified : {true, false}) {
        Settings settings = quiet_settings(d);
        settings.implied_bounds = bounds;
        settings.convexified_hessian = convexified;
        const SolveResult r = solve(s, settings);
        expect_certified(s, r);
        const char* duplex = d == Duplex::FD ? "fd" : "hd";
        EXPECT_EQ(r.evaluation.served, 2) << duplex << " bounds " << bounds << " convexified " << convexified;
        EXPECT_TRUE(r.plan.devices[0].served && r.plan.devices[1].served)
            << duplex << " bounds " << bounds << " convexified " << convexified;
      }
    }
  }
}

TEST(MaxServed, TimeLimitStillGivesACertifiedPlan) {
  // K 40, N 100 takes several seconds here (ten SCA iterations of a 20k-variable subproblem);
  // with 0.3 s the solve stops on the limit (each subproblem backend is stopped by wall clock)
  // and still returns a plan the evaluator passes.
  GeneratorRequest req;
  req.preset = "paper-default";
  req.seed = 1;
  req.overrides = {{"K", "40"}, {"N", "100"}, {"start_max", "21"}, {"end_min", "36"}, {"end_max", "71"}};
  const Scenario s = generate_scenario(req);
  for (Backend backend : {Backend::InteriorPoint, Backend::Ipopt}) {
    Settings settings = quiet_settings(Duplex::HD);
    settings.backend = backend;
    settings.time_limit_s = 0.3;
    const SolveResult r = solve(s, settings);
    EXPECT_EQ(r.status, SolveStatus::TimeLimit) << to_string(backend) << ": " << r.message;
    expect_certified(s, r);
  }
}

TEST(MaxServed, StopFlagEndsTheSolveAfterTheCurrentIterationWithACertifiedPlan) {
  // The stop flag set from the progress callback of iteration 2: no further subproblem is
  // solved (certification then costs evaluator calls only), the status says so, and the plan
  // of the point reached is still certified.
  // 5 devices with 200-300 Mbit each in 40 slots: not all can be served, about 9 iterations.
  GeneratorRequest req;
  req.preset = "paper-default";
  req.overrides = {{"K", "5"}, {"data_min_mbit", "200"}, {"data_max_mbit", "300"}, {"N", "40"},
                   {"start_max", "20"}, {"end_min", "20"}, {"end_max", "30"}};
  const Scenario s = generate_scenario(req);
  std::atomic<bool> stop{false};
  const ProgressCallback progress = [&stop](const IterationRecord& record) {
    if (record.iteration == 2) stop = true;
  };
  const SolveResult full = solve(s, quiet_settings(Duplex::FD));
  ASSERT_GT(full.history.size(), 2u) << "the scenario must need more than 2 iterations";
  const SolveResult r = solve(s, quiet_settings(Duplex::FD), progress, nullptr, &stop);
  EXPECT_EQ(r.status, SolveStatus::Interrupted) << r.message;
  EXPECT_EQ(r.history.size(), 2u) << r.message;
  EXPECT_NE(r.message.find("stop requested"), std::string::npos) << r.message;
  EXPECT_STREQ(to_string(r.status), "interrupted");
  expect_certified(s, r);
}

TEST(MaxServed, ServedDevicesMeetTheRateThresholdInEveryUplinkSlot) {
  // Figure 4's r_thresh: with 3 Mbit/s per slot, every served device's uplink planning rate
  // is at least that in every slot of its window; the evaluator agrees.
  Scenario s = default_scenario(30);
  s.rate_threshold_bps = 3e6;
  s.devices = {make_device("a", {450, 150}, 8, 2, 10), make_device("b", {300, 350}, 8, 4, 12),
               make_device("c", {100, 100}, 8, 3, 14)};
  for (Duplex d : {Duplex::FD, Duplex::HD}) {
    const SolveResult r = solve(s, quiet_settings(d));
    expect_certified(s, r);
    ASSERT_GT(r.evaluation.served, 0) << r.message;
    const PlanRates rates = plan_rates(s, r.plan);
    for (int k = 0; k < s.num_devices(); ++k) {
      if (!r.plan.devices[k].served) continue;
      for (int n = s.devices[k].start_slot; n <= s.devices[k].end_slot; ++n)
        EXPECT_GE(rates.uplink_bps[k][n - 1], 3e6 * (1 - 1e-9)) << s.devices[k].id << " slot " << n;
    }
  }
}

TEST(MaxServed, BadSettingsAreRejectedWithTheFieldName) {
  Settings s;
  s.max_iterations = 0;
  s.penalty_growth = 0.5;
  const auto bad = s.validate();
  ASSERT_EQ(bad.size(), 2u);
  EXPECT_NE(bad[0].find("max_iterations"), std::string::npos);
  EXPECT_NE(bad[1].find("penalty_growth"), std::string::npos);
  Scenario sc = default_scenario(30);
  sc.devices = {make_device("a", {450, 150}, 5, 2, 10)};
  // One error channel (solve.hpp): bad settings throw InputError naming the field.
  try {
    (void)solve(sc, s);
    ADD_FAILURE() << "solve accepted bad settings";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 2u);
    EXPECT_EQ(e.problems()[0].path, "max_iterations");
    EXPECT_EQ(e.problems()[1].path, "penalty_growth");
  }
  EXPECT_THROW(apply_setting(s, "no_such_setting", "1"), InputError);
  EXPECT_THROW(apply_setting(s, "max_iterations", "ten"), InputError);
  apply_setting(s, "max_iterations", "12");
  EXPECT_EQ(s.max_iterations, 12);
}

}  // namespace
