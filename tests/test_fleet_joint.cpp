// The joint fleet method (docs/ALGORITHM.md "Fleets"): the separation rows of the single-UAV
// subproblem (derivatives, inner approximation, which pairs and slots get rows), a re-plan
// beside another UAV keeps clear of it, and the joint plan is certified, keeps the separation
// and never serves fewer than the partitioned plan it starts from.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include "sca/formulation.hpp"
#include "sca/keep_out.hpp"
#include "test_support.hpp"
#include "uavrelay/fleet.hpp"

namespace uavrelay {
namespace {

using namespace uavrelay::sca;
using testing::make_device;

Scenario two_device_scenario(int slots) {
  Scenario s = testing::default_scenario(slots);
  s.end_m = {350, 100};
  s.devices.push_back(make_device("d1", {420, 300}, 8.0, 2, slots / 2));
  s.devices.push_back(make_device("d2", {150, 350}, 11.0, 3, slots / 2 + 1));
  return s;
}

// The straight line with nothing allocated: enough for the trajectory rows.
Iterate idle_point(const ScaledProblem& p, const Scenario& s) {
  Iterate x;
  for (const Vec2& q : straight_line(s)) x.q.push_back({q.x / p.altitude_m, q.y / p.altitude_m});
  const auto zeros = std::vector<std::vector<double>>(p.num_devices, std::vector<double>(p.num_slots, 0.0));
  x.a1 = x.a2 = x.p2 = x.r1 = x.r2 = zeros;
  x.lambda.assign(p.num_devices, 0.0);
  return x;
}

// The separation rows of a subproblem: value, Jacobian and slot per row.
struct SeparationRowsSink : Sink {
  std::map<int, double> value_of;
  std::map<int, std::map<int, double>> jacobian_of;
  std::map<int, int> slot_of;
  std::set<int> rows;
  void value(int row, double v) override { value_of[row] = v; }
  void jacobian(int row, int col, double v) override { jacobian_of[row][col] += v; }
  void row_label(int row, const char* family, int, int n) override {
    if (std::string(family) == "separation") {
      rows.insert(row);
      slot_of[row] = n;
    }
  }
};

TEST(SeparationRows, KeepOutsNeedAnAltitudeWithinTheSeparation) {
  const Scenario s = two_device_scenario(20);
  KeepOutRequest request;
  request.min_separation_m = 10;
  request.others.push_back({straight_line(s), s.altitude_m + 6});   // 6 m above: needs 8 m across
  request.others.push_back({straight_line(s), s.altitude_m - 10});  // 10 m below: always apart
  const std::vector<ScaledKeepOut> keep_outs = scale_keep_outs(request, s);
  ASSERT_EQ(keep_outs.size(), 1u);
  const double needed = 10 + kSeparationMargin_m;
  EXPECT_NEAR(keep_outs[0].clearance * s.altitude_m, std::sqrt(needed * needed - 36.0), 1e-12);
  request.min_separation_m = 0;  // off
  EXPECT_TRUE(scale_keep_outs(request, s).empty());
}

TEST(SeparationRows, MatchFiniteDifferencesAndAreInnerApproximations) {
  const Scenario s = two_device_scenario(20);
  ScaledProblem p = make_scaled_problem(s, Duplex::FD);
  KeepOutRequest request;
  request.min_separation_m = 25;
  // Another UAV 12 m beside the straight line (too close: the rows must push away), and one
  // 5 km away, out of reach in every slot (no rows).
  std::vector<Vec2> beside = straight_line(s), far = straight_line(s);
  for (Vec2& q : beside) q = {q.x + 12, q.y - 3};
  for (Vec2& q : far) q = {q.x + 5000, q.y + 5000};
  request.others.push_back({beside, s.altitude_m});
  request.others.push_back({far, s.altitude_m});
  p.keep_outs = scale_keep_outs(request, s);
  ASSERT_EQ(p.keep_outs.size(), 2u);
  const Iterate point = idle_point(p, s);
  SubproblemSpec spec;
  spec.active.assign(p.num_devices, true);
  spec.ratio_set.assign(p.num_devices, false);
  const ConvexSubproblem sub(p, spec, point);

  SeparationRowsSink at_start;
  sub.traverse(sub.starting_point().data(), at_start);
  // Every free slot (not the fixed first and last) of the near UAV, none of the far one.
  ASSERT_EQ(at_start.rows.size(), static_cast<std::size_t>(p.num_slots - 2));
  const ScaledKeepOut& near = p.keep_outs[0];
  for (int row : at_start.rows) {
    const int n = at_start.slot_of[row];
    ASSERT_EQ(at_start.jacobian_of[row].size(), 2u) << "a row in q~[n] only";
    // Exact at the expansion point: the row is c - |q~0 - p~| there.
    const double gap = std::hypot(point.q[n].x - near.position[n].x, point.q[n].y - near.position[n].y);
    EXPECT_NEAR(at_start.value_of[row], near.clearance - gap, 1e-12) << "slot " << n;
  }

  // Jacobian against central differences, at a point away from the expansion point.
  std::vector<double> x = sub.starting_point();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  for (double& v : x) v += jitter(rng);
  SeparationRowsSink here;
  sub.traverse(x.data(), here);
  const double h = 1e-6;
  for (int row : here.rows) {
    for (const auto& [col, derivative] : here.jacobian_of[row]) {
      std::vector<double> up = x, down = x;
      up[col] += h;
      down[col] -= h;
      SeparationRowsSink a, b;
      sub.traverse(up.data(), a);
      sub.traverse(down.data(), b);
      // The row is linear: central differences are exact up to rounding (values ~1e1).
      EXPECT_NEAR((a.value_of[row] - b.value_of[row]) / (2 * h), derivative, 1e-7) << "row " << row;
    }
  }

  // Inner approximation: every position meeting the row keeps the clearance (the true,
  // reverse-convex constraint), sampled around the other UAV in each slot.
  std::uniform_real_distribution<double> around(-3.0 * near.clearance, 3.0 * near.clearance);
  int met = 0;
  for (int row : here.rows) {
    const int n = here.slot_of[row];
    const auto& columns = here.jacobian_of[row];
    const int qx = columns.begin()->first, qy = std::next(columns.begin())->first;
    for (int trial = 0; trial < 300; ++trial) {
      std::vector<double> y = x;
      y[qx] = near.position[n].x + around(rng);
      y[qy] = near.position[n].y + around(rng);
      SeparationRowsSink r;
      sub.traverse(y.data(), r);
      if (r.value_of[row] > 0) continue;
      ++met;
      EXPECT_GE(std::hypot(y[qx] - near.position[n].x, y[qy] - near.position[n].y), near.clearance * (1 - 1e-12));
    }
  }
  EXPECT_GT(met, 100) << "the sample must reach the rows' feasible side";
}

double closest_approach_m(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  double closest = INFINITY;
  for (std::size_t n = 0; n < a.size(); ++n) closest = std::min(closest, std::hypot(a[n].x - b[n].x, a[n].y - b[n].y));
  return closest;
}

TEST(KeepingOut, AReplanKeepsClearOfAnotherUav) {
  // Another UAV at the same altitude hovers over the only device: alone, the UAV flies to
  // it; beside the other, it must stay 40 m away in every slot and still certify its plan.
  Scenario s = testing::default_scenario(40);
  s.devices.push_back(make_device("d1", {350, 300}, 30.0, 2, 25));
  KeepOutRequest request;
  request.min_separation_m = 40;
  request.others.push_back({std::vector<Vec2>(s.slots, s.devices[0].position_m), s.altitude_m});
  Settings settings;
  settings.compute_bound = false;
  const SolveResult alone = solve_keeping_out(s, settings, KeepOutRequest{});
  ASSERT_TRUE(has_certified_plan(alone.status)) << alone.message;
  ASSERT_LT(closest_approach_m(alone.plan.trajectory_m, request.others[0].trajectory_m), 40)
      << "alone the UAV must come near the device, or this test shows nothing";
  const SolveResult beside = solve_keeping_out(s, settings, request);
  ASSERT_TRUE(has_certified_plan(beside.status)) << beside.message;
  EXPECT_TRUE(evaluate(s, beside.plan).valid);
  EXPECT_GE(closest_approach_m(beside.plan.trajectory_m, request.others[0].trajectory_m), 40);
}

// K 14, N 36 over 900 m, UAVs at one altitude so that the separation rows matter.
FleetScenario small_drop(std::uint64_t seed, int num_uavs, int num_devices = 14, int num_slots = 36) {
  GeneratorRequest request;
  request.preset = "fleet";
  request.seed = seed;
  request.overrides = {{"K", std::to_string(num_devices)}, {"N", std::to_string(num_slots)},
                       {"M", std::to_string(num_uavs)},    {"area", "900"},
                       {"start_max", "10"},                {"end_min", "14"},
                       {"end_max", std::to_string(num_slots - 6)}, {"uav_altitude_step_m", "0"}};
  return generate_fleet_scenario(request);
}

void expect_certified_and_apart(const FleetScenario& fleet, const FleetSolveResult& r) {
  ASSERT_TRUE(has_certified_plan(r.status)) << r.message;
  const FleetEvaluation e = evaluate(fleet, r.plan);
  EXPECT_TRUE(e.valid) << r.message;
  EXPECT_EQ(e.served, r.evaluation.served);
  EXPECT_GE(e.min_separation_found_m, fleet.min_separation_m - 1e-3);
  EXPECT_EQ(r.plan.method, "sca");
}

TEST(FleetJoint, ServesAtLeastThePartitionedPlanFdAndHd) {
  for (const auto& [seed, num_uavs] : {std::pair<int, int>{1, 2}, {2, 3}}) {
    const FleetScenario fleet = small_drop(seed, num_uavs);
    for (Duplex duplex : {Duplex::FD, Duplex::HD}) {
      Settings settings;
      settings.duplex = duplex;
      const FleetSolveResult partitioned = solve_fleet(fleet, FleetMethod::Partitioned, settings);
      const FleetSolveResult joint = solve_fleet(fleet, FleetMethod::Sca, settings);
      SCOPED_TRACE("seed " + std::to_string(seed) + ", " + to_string(duplex));
      expect_certified_and_apart(fleet, joint);
      ASSERT_TRUE(has_certified_plan(partitioned.status));
      EXPECT_GE(joint.evaluation.served, partitioned.evaluation.served) << joint.message;
      EXPECT_LE(joint.evaluation.served, joint.upper_bound);
    }
  }
}

TEST(FleetJoint, MaxThroughputKeepsTheServedCountAndTheBitsAndARequiredCount) {
  const FleetScenario fleet = small_drop(2, 2, 8, 36);
  Settings settings;
  settings.duplex = Duplex::HD;
  settings.objective = Objective::MaxThroughput;
  settings.throughput_max_iterations = 30;  // cheap: the comparison holds at any iteration cap
  const FleetSolveResult partitioned = solve_fleet(fleet, FleetMethod::Partitioned, settings);
  const FleetSolveResult joint = solve_fleet(fleet, FleetMethod::Sca, settings);
  expect_certified_and_apart(fleet, joint);
  ASSERT_TRUE(has_certified_plan(partitioned.status));
  EXPECT_GE(joint.evaluation.served, partitioned.evaluation.served);
  if (joint.evaluation.served == partitioned.evaluation.served) {
    EXPECT_GE(joint.evaluation.total_throughput_bits, partitioned.evaluation.total_throughput_bits);
  }
  // A required served count the fleet cannot meet: no plan, unless fewer are allowed.
  settings.min_served = fleet.num_devices() + 1;
  const FleetSolveResult too_many = solve_fleet(fleet, FleetMethod::Sca, settings);
  EXPECT_EQ(too_many.status, SolveStatus::TooFewServed) << too_many.message;
  settings.allow_fewer = true;
  const FleetSolveResult fewer = solve_fleet(fleet, FleetMethod::Sca, settings);
  expect_certified_and_apart(fleet, fewer);
  EXPECT_NE(fewer.message.find("cannot serve"), std::string::npos) << fewer.message;
}

TEST(FleetJoint, HoldsATinyTimeLimit) {
  const FleetScenario fleet = small_drop(3, 3);
  Settings settings;
  settings.duplex = Duplex::HD;
  settings.time_limit_s = 0.3;
  const FleetSolveResult r = solve_fleet(fleet, FleetMethod::Sca, settings);
  // The limit holds within 10 % plus a second (docs/ALGORITHM.md "Time").
  EXPECT_LE(r.solve_s, 1.1 * settings.time_limit_s + 1.0);
  if (has_certified_plan(r.status)) expect_certified_and_apart(fleet, r);
}

}  // namespace
}  // namespace uavrelay

namespace uavrelay {
namespace {

TEST(FleetJoint, RefusesADeliveryTargetNamingTheField) {
  GeneratorRequest request;
  request.preset = "fleet";
  request.overrides = {{"K", "6"}, {"N", "36"}, {"M", "2"}, {"area", "600"}, {"end_min", "14"}, {"end_max", "30"}};
  const FleetScenario fleet = generate_fleet_scenario(request);
  Settings settings;
  settings.delivery_target = 0.9;
  try {
    solve_fleet(fleet, FleetMethod::Sca, settings);
    ADD_FAILURE() << "accepted a delivery target";
  } catch (const InputError& error) {
    ASSERT_FALSE(error.problems().empty());
    EXPECT_EQ(error.problems()[0].path, "delivery_target");
  }
}

}  // namespace
}  // namespace uavrelay
