// The subproblem solvers behind one interface (sca/subproblem_solver.hpp) and the time budget
// (sca/budget.hpp), on their own: which attempts the backend policy makes, and the budget's
// deadlines.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "sca/budget.hpp"
#include "sca/formulation.hpp"
#include "sca/subproblem_solver.hpp"
#include "test_support.hpp"

namespace {

using namespace uavrelay;
using namespace uavrelay::sca;

Scenario three_devices(int slots) {
  Scenario s = uavrelay::testing::default_scenario(slots);
  s.end_m = {350, 100};
  const Vec2 spots[] = {{420, 300}, {150, 350}, {260, 120}};
  for (int k = 0; k < 3; ++k)
    s.devices.push_back(uavrelay::testing::make_device("d" + std::to_string(k + 1), spots[k], 8.0 + 3 * k, 2 + k,
                                                       slots / 2 + k));
  return s;
}

// The max-served start: the straight line, shares 1/K in the windows, no bits yet.
Iterate equal_shares(const ScaledProblem& p, const Scenario& s) {
  const int K = p.num_devices, N = p.num_slots;
  Iterate x;
  for (const Vec2& q : straight_line(s)) x.q.push_back({q.x / p.altitude_m, q.y / p.altitude_m});
  auto zeros = [&] { return std::vector<std::vector<double>>(K, std::vector<double>(N, 0.0)); };
  x.a1 = zeros(); x.a2 = zeros(); x.p2 = zeros(); x.r1 = zeros(); x.r2 = zeros();
  for (int k = 0; k < K; ++k)
    for (int n = 0; n < N; ++n) {
      if (p.in_uplink(k, n)) x.a1[k][n] = 1.0 / K;
      if (p.in_downlink(k, n)) { x.a2[k][n] = 1.0 / K; x.p2[k][n] = 1.0 / K; }
    }
  x.lambda.assign(K, 0.0);
  return x;
}

struct Fixture {
  Scenario scenario = three_devices(10);
  ScaledProblem problem = make_scaled_problem(scenario, Duplex::FD);
  SubproblemSpec spec;
  Fixture() {
    spec.active.assign(3, true);
    spec.ratio_set.assign(3, false);
    spec.goal = Goal::ServedPenalized;
  }
};

TEST(Budget, WithoutALimitOnlyTheStopFlagEndsIt) {
  std::atomic<bool> stop{false};
  const Budget budget(0, &stop);
  EXPECT_FALSE(budget.limited());
  EXPECT_FALSE(budget.expired());
  EXPECT_TRUE(std::isinf(budget.time_left()));
  EXPECT_EQ(budget.leaf_time_limit(), 0.0);  // 0 = no limit for the backend
  EXPECT_FALSE(budget.child(0.5).expired());
  stop = true;
  EXPECT_TRUE(budget.expired());
  EXPECT_TRUE(budget.child(0.5).expired());  // a child shares the stop flag
}

TEST(Budget, AChildEndsAtItsShareOfTheLimit) {
  const Budget budget(100.0);
  const Budget share = budget.child(time_share::kMaxServedBeforeThroughput);
  EXPECT_FALSE(share.expired());
  // 40 s of 100 s, less the few microseconds since the clock started.
  EXPECT_NEAR(share.time_left(), 40.0, 1.0);
  EXPECT_NEAR(budget.time_left(), 100.0, 1.0);
  EXPECT_TRUE(budget.child(0.0).expired());
  // A leaf is never handed less than the floor, even past the deadline.
  EXPECT_EQ(budget.child(0.0).leaf_time_limit(), time_share::kLeafMin_s);
}

TEST(SubproblemSolver, SettingsAreTranslatedIntoEachBackendsOptions) {
  Settings s;
  s.ipm_tolerance = 3e-9;
  s.ipm_max_iterations = 17;
  s.ipopt_tolerance = 2e-6;
  s.ipopt_max_iterations = 33;
  s.ipopt_mu_strategy = "adaptive";
  s.ipopt_bound_push = 0.25;
  s.warm_start = true;
  s.ipm_warm_mu = 2e-5;
  const ipm::IpmSettings ipm = interior_point_settings(s);
  EXPECT_EQ(ipm.tolerance, 3e-9);
  EXPECT_EQ(ipm.max_iterations, 17);
  EXPECT_EQ(ipm.warm_mu, 2e-5);
  const IpoptOptions ipopt = ipopt_options(s);
  EXPECT_EQ(ipopt.tolerance, 2e-6);
  EXPECT_EQ(ipopt.max_iterations, 33);
  EXPECT_EQ(ipopt.mu_strategy, "adaptive");
  EXPECT_EQ(ipopt.bound_push, 0.25);
  EXPECT_TRUE(ipopt.warm_start);
}

TEST(SubproblemSolver, InteriorPointBackendSolvesAndIpoptBackendAgrees) {
  Fixture f;
  const ConvexSubproblem sub(f.problem, f.spec, equal_shares(f.problem, f.scenario));
  const SubproblemRequest request(sub);
  Settings settings;
  const SubproblemSolution ours = make_subproblem_solver(settings)->solve(request, Budget{});
  ASSERT_TRUE(ours.usable()) << ours.status;
  EXPECT_EQ(ours.status.rfind("ipm:", 0), 0u) << ours.status;  // solved by the interior-point method itself
  settings.backend = Backend::Ipopt;
  const SubproblemSolution ref = make_subproblem_solver(settings)->solve(request, Budget{});
  ASSERT_TRUE(ref.usable()) << ref.status;
  // Both stop at a relative tolerance of about 1e-7..1e-8 on an objective of order 1.
  EXPECT_NEAR(ours.objective, ref.objective, 1e-5 * std::max(1.0, std::abs(ref.objective)));
}

// The interior-point warm start: the subproblem solved again from its own solution's
// multipliers takes fewer Newton steps to the same optimum; without ipm_warm_start, or with
// multipliers of another size, the request's warm point is not used; a warm solve that fails
// is repeated cold and the steps of both count.
TEST(SubproblemSolver, TheInteriorPointWarmStartIsUsedWhenAskedAndFallsBackCold) {
  Fixture f;
  const ConvexSubproblem sub(f.problem, f.spec, equal_shares(f.problem, f.scenario));
  Settings settings;
  const ipm::IpmSettings ipm = interior_point_settings(settings);
  SubproblemRequest request(sub);
  const SubproblemSolution cold = InteriorPointMethod(ipm).solve(request, Budget{});
  ASSERT_TRUE(cold.usable()) << cold.status;
  request.warm = &cold.solution;
  const SubproblemSolution warm = InteriorPointMethod(ipm, 0, true).solve(request, Budget{});
  ASSERT_TRUE(warm.usable()) << warm.status;
  EXPECT_LT(warm.iterations, cold.iterations);
  // Both stop at a relative tolerance of about 1e-8 on an objective of order 1.
  EXPECT_NEAR(warm.objective, cold.objective, 1e-6 * std::max(1.0, std::abs(cold.objective)));
  EXPECT_EQ(InteriorPointMethod(ipm).solve(request, Budget{}).iterations, cold.iterations);
  PrimalDual other_size = cold.solution;
  other_size.constraint_multipliers.pop_back();
  request.warm = &other_size;
  EXPECT_EQ(InteriorPointMethod(ipm, 0, true).solve(request, Budget{}).iterations, cold.iterations);
  // Three steps are too few for any start: the warm attempt, then the cold one and its retry.
  ipm::IpmSettings short_ipm = ipm;
  short_ipm.max_iterations = 3;
  short_ipm.acceptable_tolerance = 1e-30;
  request.warm = nullptr;
  const SubproblemSolution cold_short = InteriorPointMethod(short_ipm).solve(request, Budget{});
  request.warm = &cold.solution;
  const SubproblemSolution warm_short = InteriorPointMethod(short_ipm, 0, true).solve(request, Budget{});
  ASSERT_FALSE(warm_short.usable());
  EXPECT_EQ(warm_short.iterations, 3 + cold_short.iterations);
  EXPECT_EQ(warm_short.status, cold_short.status);
}

TEST(SubproblemSolver, AFeasibleStopGoesToIpoptOnlyWhenBelowItsExpansionPoint) {
  Fixture f;
  const ConvexSubproblem sub(f.problem, f.spec, equal_shares(f.problem, f.scenario));
  Settings settings;
  settings.ipm_max_iterations = 1;  // one Newton step from the (feasible) expansion point
  SubproblemRequest request(sub);
  const SubproblemSolution first = InteriorPointMethod(interior_point_settings(settings)).solve(request, Budget{});
  ASSERT_FALSE(first.usable());
  ASSERT_TRUE(is_feasible_stop(first)) << first.max_violation;
  // A feasible stop is the SCA's step: no Ipopt.
  const auto solver = make_subproblem_solver(settings);
  EXPECT_EQ(solver->solve(request, Budget{}).status, first.status);
  // Below its expansion point (max-throughput): Ipopt re-solves it, and its answer is kept.
  int asked = 0;
  request.rescue_worse_stops = true;
  request.worse_than_expansion = [&](const SubproblemSolution& s) {
    ++asked;
    return s.status.rfind("ipm:", 0) == 0;
  };
  const SubproblemSolution rescued = solver->solve(request, Budget{});
  EXPECT_TRUE(rescued.usable()) << rescued.status;
  EXPECT_NE(rescued.status.find("below its expansion point"), std::string::npos) << rescued.status;
  EXPECT_GT(rescued.iterations, first.iterations);  // every attempt's iterations count
  EXPECT_EQ(asked, 1);  // a usable Ipopt answer needs no comparison
  // Above ipopt_fallback_max_variables, or once the budget is spent, nothing goes to Ipopt.
  settings.ipopt_fallback_max_variables = 0;
  EXPECT_EQ(make_subproblem_solver(settings)->solve(request, Budget{}).status, first.status);
  // A stop already requested reaches the interior-point method too: it takes no step, and
  // nothing goes to Ipopt.
  std::atomic<bool> stop{true};
  EXPECT_EQ(solver->solve(request, Budget(0, &stop)).status, "ipm:Interrupted");
}

}  // namespace
