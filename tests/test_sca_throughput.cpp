// Max-throughput (Algorithms 3 and 4) and the benchmark schemes of paper Section V
// (fixed trajectory BFD1/BHD1, fixed resources BFD2/BHD2), end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "test_support.hpp"
#include "uavrelay/channel.hpp"
#include "uavrelay/evaluate.hpp"
#include "uavrelay/solve.hpp"

namespace {

using namespace uavrelay;
using uavrelay::testing::default_scenario;
using uavrelay::testing::make_device;

Scenario small_random(std::uint64_t seed, const char* data_min = "20", const char* data_max = "60") {
  GeneratorRequest req;
  req.preset = "paper-default";
  req.seed = seed;
  req.overrides = {{"K", "4"}, {"N", "24"}, {"start_max", "6"}, {"end_min", "9"}, {"end_max", "18"},
                   {"data_min_mbit", data_min}, {"data_max_mbit", data_max}};
  return generate_scenario(req);
}

SolveResult run(const Scenario& s, Duplex d, Objective o, Method m, int min_served = -1) {
  Settings settings;
  settings.duplex = d;
  settings.objective = o;
  settings.method = m;
  settings.min_served = min_served;
  return solve(s, settings);
}

void expect_valid(const Scenario& s, const SolveResult& r) {
  ASSERT_TRUE(has_certified_plan(r.status)) << to_string(r.status) << ": " << r.message;
  const Evaluation ev = evaluate(s, r.plan);
  EXPECT_TRUE(ev.valid) << (ev.violations.empty() ? "" : ev.violations.front().message);
  EXPECT_TRUE(ev.claims_true);
}

TEST(MaxThroughput, ServesAtLeastTheMaxServedCountAndDeliversAtLeastItsStart) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Scenario s = small_random(seed);
    for (Duplex d : {Duplex::FD, Duplex::HD}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " " + to_string(d));
      const SolveResult served = run(s, d, Objective::MaxServed, Method::SCA);
      const SolveResult tp = run(s, d, Objective::MaxThroughput, Method::SCA);
      expect_valid(s, served);
      expect_valid(s, tp);
      EXPECT_EQ(tp.plan.objective, Objective::MaxThroughput);
      EXPECT_EQ(tp.min_served, served.evaluation.served);  // default N = the max-served count
      EXPECT_GE(tp.evaluation.served, tp.min_served);
      // "At least its start": 1e-9 relative absorbs rounding in the bit sums.
      EXPECT_GE(tp.evaluation.total_throughput_bits, tp.start_total_throughput_mbit * 1e6 * (1 - 1e-9));
      EXPECT_GE(tp.evaluation.total_throughput_bits, served.evaluation.total_throughput_bits * (1 - 1e-9));
    }
  }
}

TEST(MaxThroughput, PartialDeliveriesRaiseTheTotalWhenNotEveryoneCanBeServed) {
  // Heavy data: not every device fits, so the throughput phase has partial bits to win.
  double start_total = 0, final_total = 0;
  int phases = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Scenario s = small_random(seed, "150", "300");
    Settings settings;
    settings.objective = Objective::MaxThroughput;
    settings.max_iterations = 20;  // enough to see the gain; convergence is slow (first order)
    settings.throughput_max_iterations = 20;
    const SolveResult tp = solve(s, settings);
    expect_valid(s, tp);
    EXPECT_GE(tp.evaluation.served, tp.min_served);
    for (const auto& it : tp.history) phases += it.phase == "throughput";
    start_total += tp.start_total_throughput_mbit;
    final_total += tp.evaluation.total_throughput_bits / 1e6;
  }
  EXPECT_GT(phases, 0);
  // Strictly more in sum: partial deliveries count (docs/MODEL.md total throughput).
  EXPECT_GT(final_total, start_total * 1.01);
}

TEST(Benchmarks, FixedTrajectoryFollowsTheStraightLineExactly) {
  const Scenario s = small_random(2);
  for (Duplex d : {Duplex::FD, Duplex::HD}) {
    for (Objective o : {Objective::MaxServed, Objective::MaxThroughput}) {
      const SolveResult r = run(s, d, o, Method::FixedTrajectory);
      expect_valid(s, r);
      EXPECT_EQ(r.plan.method, "fixed-trajectory");
      const std::vector<Vec2> line = straight_line(s);
      for (int n = 0; n < s.slots; ++n) {
        // The trajectory is fixed by equal bounds, so it comes back to rounding (1e-9 m).
        EXPECT_NEAR(r.plan.trajectory_m[n].x, line[n].x, 1e-9);
        EXPECT_NEAR(r.plan.trajectory_m[n].y, line[n].y, 1e-9);
      }
    }
  }
}

TEST(Benchmarks, FixedResourcesCarryExactlyTheEqualShares) {
  const Scenario s = small_random(3);
  const int K = s.num_devices();
  for (Duplex d : {Duplex::FD, Duplex::HD}) {
    for (Objective o : {Objective::MaxServed, Objective::MaxThroughput}) {
      const SolveResult r = run(s, d, o, Method::FixedResources);
      expect_valid(s, r);
      EXPECT_EQ(r.plan.method, "fixed-resources");
      for (int k = 0; k < K; ++k) {
        const Windows w = device_windows(s, k, d);
        const DevicePlan& dp = r.plan.devices[k];
        for (int n = 1; n <= s.slots; ++n) {
          const bool up = dp.served && w.in_uplink(n), down = dp.served && w.in_downlink(n);
          // Exact shares: the fixed values travel through Ipopt as parameters; 1e-12 is rounding.
          EXPECT_NEAR(dp.uplink_bandwidth[n - 1], up ? 1.0 / K : 0.0, 1e-12);
          EXPECT_NEAR(dp.uplink_power_w[n - 1], up ? s.devices[k].power_w : 0.0, 1e-15);
          EXPECT_NEAR(dp.downlink_bandwidth[n - 1], down ? 1.0 / K : 0.0, 1e-12);
          EXPECT_NEAR(dp.downlink_power_w[n - 1], down ? s.uav_power_w / K : 0.0, 1e-15);
        }
      }
    }
  }
}

TEST(Benchmarks, ScaServesAtLeastAsManyAsEitherBenchmarkAndThroughputBeatsServed) {
  int sca = 0, fixed_trajectory = 0, fixed_resources = 0;
  double served_total = 0, throughput_total = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Scenario s = small_random(seed + 10);
    const SolveResult a = run(s, Duplex::FD, Objective::MaxServed, Method::SCA);
    const SolveResult b = run(s, Duplex::FD, Objective::MaxServed, Method::FixedTrajectory);
    const SolveResult c = run(s, Duplex::FD, Objective::MaxServed, Method::FixedResources);
    const SolveResult t = run(s, Duplex::FD, Objective::MaxThroughput, Method::SCA);
    for (const SolveResult* r : {&a, &b, &c, &t}) expect_valid(s, *r);
    sca += a.evaluation.served;
    fixed_trajectory += b.evaluation.served;
    fixed_resources += c.evaluation.served;
    served_total += a.evaluation.total_throughput_bits;
    throughput_total += t.evaluation.total_throughput_bits;
  }
  EXPECT_GE(sca, fixed_trajectory);
  EXPECT_GE(sca, fixed_resources);
  EXPECT_GE(throughput_total, served_total * (1 - 1e-9));
}

TEST(MaxThroughput, TooManyRequiredGivesTooFewServedWithTheBestCount) {
  Scenario s = default_scenario(30);
  s.devices = {make_device("easy", {450, 150}, 5, 2, 10), make_device("huge", {420, 160}, 1e5, 2, 10)};
  // More than K.
  SolveResult r = run(s, Duplex::FD, Objective::MaxThroughput, Method::SCA, 3);
  EXPECT_EQ(r.status, SolveStatus::TooFewServed);
  EXPECT_NE(r.message.find("only 2"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("best found serves 1"), std::string::npos) << r.message;
  // More than can be served.
  r = run(s, Duplex::FD, Objective::MaxThroughput, Method::SCA, 2);
  EXPECT_EQ(r.status, SolveStatus::TooFewServed);
  EXPECT_NE(r.message.find("best found serves 1"), std::string::npos) << r.message;
  EXPECT_FALSE(has_certified_plan(r.status));
  // allow_fewer plans for the best count instead.
  Settings settings;
  settings.objective = Objective::MaxThroughput;
  settings.min_served = 2;
  settings.allow_fewer = true;
  r = solve(s, settings);
  expect_valid(s, r);
  EXPECT_EQ(r.evaluation.served, 1);
  EXPECT_EQ(r.min_served, 1);
}

}  // namespace

namespace {

// The interior-point backend (default) and the Ipopt reference certify the same served count on
// every objective and method; their throughputs agree to the SCA's stopping tolerance.
TEST(Backends, InteriorPointAndIpoptCertifyTheSameServedCount) {
  struct Case { Duplex duplex; Objective objective; Method method; };
  const Case cases[] = {
      {Duplex::FD, Objective::MaxServed, Method::SCA},
      {Duplex::HD, Objective::MaxServed, Method::SCA},
      {Duplex::FD, Objective::MaxThroughput, Method::SCA},
      {Duplex::HD, Objective::MaxServed, Method::FixedTrajectory},
      {Duplex::FD, Objective::MaxServed, Method::FixedResources},
  };
  // Data sizes 40-120 Mbit: not every device of 4 fits, so the served count is a real decision.
  const Scenario s = small_random(11, "40", "120");
  for (const Case& c : cases) {
    SolveResult by[2];
    for (int b = 0; b < 2; ++b) {
      Settings settings;
      settings.duplex = c.duplex;
      settings.objective = c.objective;
      settings.method = c.method;
      settings.backend = b == 0 ? Backend::InteriorPoint : Backend::Ipopt;
      by[b] = solve(s, settings);
      expect_valid(s, by[b]);
    }
    const std::string what = std::string(to_string(c.duplex)) + " " + to_string(c.objective) + " " + to_string(c.method);
    EXPECT_EQ(by[0].evaluation.served, by[1].evaluation.served) << what;
    if (c.objective == Objective::MaxThroughput) {
      // Both stop when the objective changes by < 1e-4 relative per iteration; 1 % covers
      // the different paths two solvers take to that point.
      EXPECT_NEAR(by[0].evaluation.total_throughput_bits, by[1].evaluation.total_throughput_bits,
                  1e-2 * by[1].evaluation.total_throughput_bits) << what;
    }
    // The interior-point backend solved its subproblems itself (no Ipopt fallback here).
    for (const auto& it : by[0].history) EXPECT_EQ(it.subproblem_status.rfind("ipm:", 0), 0u) << what << ": " << it.subproblem_status;
  }
}

}  // namespace

namespace {

// BFD2/BHD2 max-throughput: the certified max-served plan gives its unserved devices nothing,
// but the benchmark fixes every device's shares at 1/K; from zero shares the throughput
// subproblem had no feasible point and every such run ended subproblem-failed.
TEST(Benchmarks, FixedResourcesMaxThroughputFinishesCleanlyWhenSomeDevicesAreUnserved) {
  const Scenario s = small_random(11, "40", "120");
  for (Duplex d : {Duplex::FD, Duplex::HD}) {
    const SolveResult served = run(s, d, Objective::MaxServed, Method::FixedResources);
    expect_valid(s, served);
    ASSERT_LT(served.evaluation.served, s.num_devices()) << "the case needs an unserved device";
    const SolveResult r = run(s, d, Objective::MaxThroughput, Method::FixedResources);
    expect_valid(s, r);
    EXPECT_NE(r.status, SolveStatus::SubproblemFailed) << to_string(d) << ": " << r.message;
    EXPECT_GE(r.evaluation.served, served.evaluation.served);
  }
}

}  // namespace

TEST(MaxThroughput, LinkAssignmentIsUsedAndDeliversAtLeastTheStepsAlone) {
  // Heavy data, so the downlink slots are contended (docs/ALGORITHM.md, "Link assignment").
  double with_total = 0, without_total = 0;
  int assigned = 0, with_iterations = 0, without_iterations = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Scenario s = small_random(seed, "150", "300");
    for (Duplex d : {Duplex::FD, Duplex::HD}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " " + to_string(d));
      Settings settings;
      settings.duplex = d;
      settings.objective = Objective::MaxThroughput;
      settings.throughput_max_iterations = 80;  // as measured
      const SolveResult with = solve(s, settings);
      settings.throughput_assignment = false;
      const SolveResult without = solve(s, settings);
      expect_valid(s, with);
      expect_valid(s, without);
      EXPECT_GE(with.evaluation.served, with.min_served);
      for (const auto& it : with.history) {
        assigned += it.assigned;
        with_iterations += it.phase == "throughput";
      }
      for (const auto& it : without.history) {
        EXPECT_FALSE(it.assigned);
        without_iterations += it.phase == "throughput";
      }
      with_total += with.evaluation.total_throughput_bits / 1e6;
      without_total += without.evaluation.total_throughput_bits / 1e6;
      // Measured: higher in all six cases (+1 % to +15 %); the LP is a heuristic step, so
      // one case may end a little lower, not more than 2 %.
      EXPECT_GE(with.evaluation.total_throughput_bits, 0.98 * without.evaluation.total_throughput_bits);
    }
  }
  EXPECT_GT(assigned, 0);
  // Measured: 4391 against 4204 Mbit (3945 before rescue_worse_stops made the steps alone
  // monotone), and 224 throughput iterations against 403 (four of the six end on the limit
  // of 80 without the assignment, two with it).
  EXPECT_GT(with_total, 1.02 * without_total);
  EXPECT_LT(with_iterations, without_iterations);
}

namespace {

// A Newton-step budget of 30 makes the interior-point method stop early at feasible points,
// some of them below their expansion point (Fig. 11's drop at 5 MHz with K 10; measured:
// one such stop in the throughput phase). rescue_worse_stops hands those to Ipopt, so that no
// SCA step of the phase goes down: each throughput iteration ends at least where the
// previous one did (the assignment is taken only when it is higher), up to the convergence
// tolerance (1e-4 relative).
TEST(MaxThroughput, StopsBelowTheirExpansionPointAreRescuedAndThePhaseIsMonotone) {
  GeneratorRequest req;
  req.preset = "fig11";
  req.seed = 1;
  req.overrides = {{"K", "10"}, {"bandwidth_hz", "5e6"}};
  const Scenario s = generate_scenario(req);
  Settings settings;
  settings.duplex = Duplex::FD;
  settings.objective = Objective::MaxThroughput;
  settings.ipm_max_iterations = 30;
  // Cold subproblems: a warm start solves some of these within 30 steps, and the rescue needs
  // stops below their expansion point.
  settings.ipm_warm_start = false;
  const SolveResult r = solve(s, settings);
  expect_valid(s, r);
  int rescued = 0;
  double previous = -1;
  for (const IterationRecord& it : r.history) {
    if (it.phase != "throughput") continue;
    rescued += it.subproblem_status.find("below its expansion point") != std::string::npos;
    EXPECT_GE(it.objective, previous - 1e-4 * std::abs(previous)) << "iteration " << it.iteration;
    previous = it.objective;
  }
  EXPECT_GT(rescued, 0);
  // The history CSV quotes the statuses, which hold commas: every line has 16 fields.
  std::istringstream csv(history_to_csv(r.history));
  std::string line;
  while (std::getline(csv, line)) {
    int fields = 1;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      fields += c == ',' && !quoted;
    }
    EXPECT_EQ(fields, 16) << line;
  }
}

}  // namespace
