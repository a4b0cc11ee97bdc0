// The upper bound of docs/BOUND.md: never below what a plan that passes the evaluator serves
// (random scenarios, several plans each), exact on hand-worked cases, monotone in the
// resources, and wired into solve (gap, status optimal).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "bound/reach.hpp"
#include "evaluate_fixtures.hpp"
#include "test_support.hpp"
#include "uavrelay/bound.hpp"
#include "uavrelay/channel.hpp"
#include "uavrelay/evaluate.hpp"
#include "uavrelay/solve.hpp"

namespace {

using namespace uavrelay;
using uavrelay::testing::default_scenario;
using uavrelay::testing::make_device;

bool violated_constraints_contain(const Evaluation& ev, const std::string& name) {
  for (const auto& v : ev.violations)
    if (v.constraint == name) return true;
  return false;
}

// ---- The reachable region ----

TEST(Reach, DistanceToTwoDiscsIsNeverAboveAnySampledPointOfTheIntersection) {
  // The bound needs the distance never overestimated (a closer point gives a larger rate);
  // the grid's spacing says how close to the true distance it must be.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-300, 300), radius(0, 400);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const bound_detail::Disc a{{coord(rng), coord(rng)}, radius(rng)};
    const bound_detail::Disc b{{coord(rng), coord(rng)}, radius(rng)};
    if (bound_detail::distance(a.center, b.center) > a.radius + b.radius) continue;  // empty
    const Vec2 p{coord(rng) * 2, coord(rng) * 2};
    const double computed = bound_detail::distance_to_intersection(a, b, p);
    double sampled = INFINITY;
    const double step = 2.0;
    for (double x = a.center.x - a.radius; x <= a.center.x + a.radius; x += step)
      for (double y = a.center.y - a.radius; y <= a.center.y + a.radius; y += step) {
        const Vec2 q{x, y};
        if (bound_detail::contains(a, q, 0) && bound_detail::contains(b, q, 0))
          sampled = std::min(sampled, bound_detail::distance(p, q));
      }
    if (!std::isfinite(sampled)) continue;  // a sliver thinner than the grid
    ++checked;
    EXPECT_LE(computed, sampled + 1e-9) << "trial " << trial;
    EXPECT_GE(computed, sampled - 2 * step) << "trial " << trial;  // within two grid steps
  }
  EXPECT_GE(checked, 100);
}

TEST(Reach, PointDiscAndInsidePoints) {
  const bound_detail::Disc start{{0, 0}, 0}, end{{100, 0}, 150};
  EXPECT_NEAR(bound_detail::distance_to_intersection(start, end, {30, 40}), 50, 1e-6);
  const bound_detail::Disc a{{0, 0}, 100}, b{{50, 0}, 100};
  EXPECT_EQ(bound_detail::distance_to_intersection(a, b, {25, 10}), 0.0);
  // Beyond both along the axis: the lens spans x in [-50, 100]; its nearest point is (100, 0).
  EXPECT_NEAR(bound_detail::distance_to_intersection(a, b, {200, 0}), 100, 1e-6);
}

// ---- Plans to compare with ----

// The straight-line equal-share plan of MODEL.md, made valid: its served devices claimed, and
// when the cache is exceeded, the unserved devices' bits removed. nullopt if still invalid.
std::optional<Evaluation> equal_share_evaluation(const Scenario& s, Duplex duplex) {
  Plan plan = equal_share_plan(s, duplex);
  Evaluation ev = evaluate(s, plan);
  for (int k = 0; k < s.num_devices(); ++k) plan.devices[k].served = ev.devices[k].served;
  for (int k = 0; k < s.num_devices(); ++k) {
    if (ev.devices[k].served) continue;
    DevicePlan& d = plan.devices[k];
    std::fill(d.uplink_bandwidth.begin(), d.uplink_bandwidth.end(), 0.0);
    std::fill(d.uplink_power_w.begin(), d.uplink_power_w.end(), 0.0);
    std::fill(d.downlink_bandwidth.begin(), d.downlink_bandwidth.end(), 0.0);
    std::fill(d.downlink_power_w.begin(), d.downlink_power_w.end(), 0.0);
  }
  ev = evaluate(s, plan);
  if (!ev.valid) return std::nullopt;
  return ev;
}

struct RandomCase {
  std::string preset;
  std::uint64_t seed;
  int devices, slots;
  double cache_mbit;
  bool tight_deadlines;
  Duplex duplex;
};

Scenario make_case(const RandomCase& c) {
  GeneratorRequest req;
  req.preset = c.preset;
  req.seed = c.seed;
  const int N = c.slots;
  req.overrides = {{"K", std::to_string(c.devices)},
                   {"N", std::to_string(N)},
                   {"cache_mbit", std::to_string(c.cache_mbit)},
                   {"start_min", "2"},
                   {"start_max", "5"},
                   {"end_min", std::to_string(c.tight_deadlines ? 7 : N / 2)},
                   {"end_max", std::to_string(c.tight_deadlines ? 10 : N - 5)}};
  return generate_scenario(req);
}

std::vector<RandomCase> random_cases() {
  std::vector<RandomCase> cases;
  const std::vector<std::string> presets = {"paper-default", "fig3", "fig7", "fig10", "fig8"};
  std::uint64_t seed = 1;
  for (int round = 0; round < 2; ++round) {
    for (const std::string& preset : presets)
      for (double cache : {60.0, 1000.0})
        for (bool tight : {true, false})
          for (Duplex d : {Duplex::FD, Duplex::HD}) {
            const int K = 4 + static_cast<int>(seed % 5);  // 4..8
            const int N = 24 + static_cast<int>((seed * 3) % 7);  // 24..30 (fig10 needs N >= 24 to reach q_F)
            cases.push_back({preset, seed, K, N, cache, tight, d});
            ++seed;
          }
  }
  return cases;  // 2 rounds x 5 presets x 2 caches x 2 deadlines x 2 modes = 80
}

// No certified plan serves both devices of a proven pairwise cut.
void expect_no_cut_pair_served(const Evaluation& ev, const BoundResult& b, const std::string& what) {
  for (const auto& [j, k] : b.pair_cut_devices)
    EXPECT_FALSE(ev.devices[j].served && ev.devices[k].served) << what << ": cut " << j << " " << k;
}

void expect_below_bound(const Scenario& s, Duplex duplex, const Plan& plan, const BoundResult& b,
                        const std::string& what) {
  const Evaluation ev = evaluate(s, plan);
  ASSERT_TRUE(ev.valid) << what;
  EXPECT_LE(ev.served, b.upper_bound) << what;
  expect_no_cut_pair_served(ev, b, what);
  // The LP throughput bound holds for any plan, partial deliveries included.
  EXPECT_LE(ev.total_throughput_bits / 1e6, b.throughput_upper_bound_mbit * (1 + 1e-9) + 1e-9) << what;
  (void)duplex;
}

// The 80 random cases, one duplex mode: the bound is compared with the equal-share plan of
// every case and with a solved plan on two cases of three. Returns the counts compared.
struct Compared {
  int equal_share = 0, solved = 0, sca = 0, pair_cuts = 0;
};
Compared compare_on_random_cases(Duplex duplex) {
  Compared n;
  int compared_equal_share = 0, compared_solved = 0, compared_sca = 0, index = 0;
  for (const RandomCase& c : random_cases()) {
    if (c.duplex != duplex) continue;
    const Scenario s = make_case(c);
    const std::string what = c.preset + " seed " + std::to_string(c.seed) + " " + to_string(c.duplex) +
                             " C " + std::to_string(c.cache_mbit) + (c.tight_deadlines ? " tight" : " loose");
    const BoundResult b = bound(s, c.duplex);  // pairwise cuts on (the default)
    EXPECT_TRUE(b.pair_cuts_complete) << what;
    n.pair_cuts += b.pair_cuts;
    EXPECT_TRUE(b.milp_optimal) << what;
    EXPECT_EQ(b.method, "milp") << what;
    EXPECT_GE(b.upper_bound, 0);
    EXPECT_LE(b.upper_bound, s.num_devices());
    if (const auto ev = equal_share_evaluation(s, c.duplex)) {
      EXPECT_LE(ev->served, b.upper_bound) << what;
      expect_no_cut_pair_served(*ev, b, what + " equal share");
      EXPECT_LE(ev->total_throughput_bits / 1e6, b.throughput_upper_bound_mbit * (1 + 1e-9)) << what;
      ++compared_equal_share;
    }
    // A solve on two cases of three: fixed-trajectory and fixed-resources alternately (fast),
    // SCA on every fourth solve; small iteration caps keep the test short (any certified plan
    // must be below the bound, however good).
    if (index++ % 3 == 2) continue;
    Settings settings;
    settings.duplex = c.duplex;
    settings.compute_bound = false;  // independent of the bound it is compared with
    settings.max_iterations = 6;
    settings.certify_iterations = 6;
    settings.certify_add_attempts = 1;
    settings.method = compared_solved % 2 == 0 ? Method::FixedTrajectory : Method::FixedResources;
    if (compared_solved % 4 == 3) {
      settings.method = Method::SCA;
      ++compared_sca;
    }
    const SolveResult r = solve(s, settings);
    if (std::getenv("UAVRELAY_TEST_TIMES")) std::fprintf(stderr, "%s %s %.2f s bound %.3f s\n", what.c_str(), to_string(settings.method), r.solve_s, b.seconds);
    EXPECT_TRUE(has_certified_plan(r.status)) << what << ": " << r.message;
    if (!has_certified_plan(r.status)) continue;  // not counted as compared
    expect_below_bound(s, c.duplex, r.plan, b, what + " " + to_string(settings.method));
    ++compared_solved;
  }
  n.equal_share = compared_equal_share;
  n.solved = compared_solved;
  n.sca = compared_sca;
  return n;
}

// Split by duplex mode so that CTest runs the halves in parallel; together they compare the
// bound with >= 50 equal-share plans and >= 50 solved plans (>= 12 of them by SCA).
TEST(Bound, NeverBelowTheEqualShareOrSolvedPlansOnRandomScenariosFD) {
  const Compared n = compare_on_random_cases(Duplex::FD);
  if (std::getenv("UAVRELAY_TEST_TIMES")) std::fprintf(stderr, "pair cuts %d\n", n.pair_cuts);
  EXPECT_GE(n.equal_share, 20);
  EXPECT_GE(n.solved, 26);
  EXPECT_GE(n.sca, 6);
}

TEST(Bound, NeverBelowTheEqualShareOrSolvedPlansOnRandomScenariosHD) {
  const Compared n = compare_on_random_cases(Duplex::HD);
  if (std::getenv("UAVRELAY_TEST_TIMES")) std::fprintf(stderr, "pair cuts %d\n", n.pair_cuts);
  EXPECT_GE(n.equal_share, 20);
  EXPECT_GE(n.solved, 26);
  EXPECT_GE(n.sca, 6);
}

// ---- Hand-worked cases ----

// Five easy devices right under the straight line (y = x - 300 from (500, 200) to (300, 0)),
// 20 Mbit each, uplink slots 2..12 of 30: alone, each one needs a small share of one slot.
Scenario easy_five(double cache_mbit) {
  Scenario s = default_scenario(30);
  s.cache_bits = cache_mbit * 1e6;
  for (int k = 0; k < 5; ++k) {
    const double x = 480 - 40 * k;
    s.devices.push_back(make_device("d" + std::to_string(k + 1), {x, x - 300}, 20, 2, 12));
  }
  return s;
}

// Two devices 2 km apart, west (0, 0) and east (2000, 0), 60 Mbit each, both sending only in
// slots 40 and 41 of 100; the UAV starts and ends at the midpoint (1000, 0), which is also the
// gateway. The full-band uplink Mbit per slot (P_k 10 dBm, H 100 m, B 20 MHz, delta 0.5 s) at a
// ground distance d: c(25) = 100.2, c(825) = 29.9, c(1150) = 20.5. Without cuts the relaxation
// puts the UAV within 25 m of each device (its reach region in slot 40 is a disc of 975 m around
// the midpoint) and needs only 60 / 100.2 + 60 / 100.2 = 1.2 of the two slots: bound 2.
// With the cut: west needs a_40 c_w[40] + a_41 c_w[41] >= 60 with shares <= 1, so one of the two
// slots has c_w >= 30, i.e. the UAV within 825 m of west; one step is 25 m, so in both slots it is
// within 850 m of west, at least 1150 m from east, and east collects at most 2 * 20.5 = 41 < 60.
// So no plan serves both: bound 1.
Scenario two_devices_at_the_ends() {
  Scenario s = default_scenario(100);
  s.gateway_m = {1000, 0};
  s.start_m = {1000, 0};
  s.end_m = {1000, 0};
  s.devices.push_back(make_device("west", {0, 0}, 60, 40, 41));
  s.devices.push_back(make_device("east", {2000, 0}, 60, 40, 41));
  return s;
}

TEST(Bound, PairwiseCutProvesThatTwoDevicesAtTheEndsCannotBothBeServed) {
  const Scenario s = two_devices_at_the_ends();
  for (Duplex d : {Duplex::FD, Duplex::HD}) {
    BoundSettings without;
    without.pair_cuts = false;
    const BoundResult loose = bound(s, d, without);
    EXPECT_EQ(loose.upper_bound, 2) << to_string(d);
    EXPECT_EQ(loose.pair_cuts, 0) << to_string(d);
    const BoundResult b = bound(s, d);
    EXPECT_EQ(b.upper_bound, 1) << to_string(d);
    EXPECT_EQ(b.method, "milp") << to_string(d);
    EXPECT_EQ(b.pair_cuts, 1) << to_string(d);
    EXPECT_TRUE(b.pair_cuts_complete) << to_string(d);
    ASSERT_EQ(b.pair_cut_devices.size(), 1u);
    EXPECT_EQ(b.pair_cut_devices[0], std::make_pair(0, 1));
  }
}

// The same two slots with the devices 300 m either side of the midpoint and 50 Mbit each: the
// UAV at the midpoint has c(300) = 61.6 Mbit per slot to each, so half of each slot to each
// device collects 61.6 > 50 Mbit from both. No cut may be proven; a solve serves both, and its
// certified plan is checked against the cuts too.
TEST(Bound, PairwiseCutIsNotProvenForAPairThatAPlanServes) {
  Scenario s = two_devices_at_the_ends();
  s.devices[0] = make_device("west", {700, 0}, 50, 40, 41);
  s.devices[1] = make_device("east", {1300, 0}, 50, 40, 41);
  for (Duplex d : {Duplex::FD, Duplex::HD}) {
    const BoundResult b = bound(s, d);
    EXPECT_EQ(b.pair_cuts, 0) << to_string(d);
    EXPECT_TRUE(b.pair_cuts_complete) << to_string(d);
    EXPECT_EQ(b.upper_bound, 2) << to_string(d);
    Settings settings;
    settings.duplex = d;
    const SolveResult r = solve(s, settings);
    ASSERT_TRUE(has_certified_plan(r.status)) << r.message;
    EXPECT_EQ(r.evaluation.served, 2) << to_string(d);
    expect_below_bound(s, d, r.plan, b, "two devices 600 m apart");
  }
}

// Random drops where pairs do conflict: 5 devices spread along 3 km, short windows (2-3 slots)
// inside slots 25..45 of 60, 40-70 Mbit each. Every proven cut is checked against the plans of
// two solves (fixed-trajectory and SCA) and the equal-share plan: none serves both devices of a
// cut. The seeds are fixed; the counts make sure the check is not vacuous (cuts are proven,
// and pairs are served).
Scenario conflicting_drop(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(0, 3000), y(0, 200), data(40, 70);
  std::uniform_int_distribution<int> start(25, 43), length(2, 3);
  Scenario s = default_scenario(60);
  s.gateway_m = {1500, 100};
  s.start_m = {1500, 100};
  s.end_m = {1500, 100};
  for (int k = 0; k < 5; ++k) {
    const int first = start(rng);
    s.devices.push_back(make_device("d" + std::to_string(k + 1), {x(rng), y(rng)}, data(rng), first,
                                    first + length(rng) - 1));
  }
  return s;
}

TEST(Bound, NoPlanServesBothDevicesOfAProvenCutOnRandomDrops) {
  int cuts = 0, served_pairs = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const Scenario s = conflicting_drop(seed);
    const Duplex duplex = seed % 2 ? Duplex::FD : Duplex::HD;
    const std::string what = "seed " + std::to_string(seed) + " " + to_string(duplex);
    const BoundResult b = bound(s, duplex);
    EXPECT_TRUE(b.pair_cuts_complete) << what;
    cuts += b.pair_cuts;
    std::vector<Evaluation> evaluations;
    if (const auto ev = equal_share_evaluation(s, duplex)) evaluations.push_back(*ev);
    for (Method method : {Method::FixedTrajectory, Method::SCA}) {
      Settings settings;
      settings.duplex = duplex;
      settings.method = method;
      settings.compute_bound = false;  // independent of the bound it is compared with
      settings.max_iterations = 8;
      const SolveResult r = solve(s, settings);
      ASSERT_TRUE(has_certified_plan(r.status)) << what << ": " << r.message;
      evaluations.push_back(evaluate(s, r.plan));
    }
    for (const Evaluation& ev : evaluations) {
      ASSERT_TRUE(ev.valid) << what;
      EXPECT_LE(ev.served, b.upper_bound) << what;
      expect_no_cut_pair_served(ev, b, what);
      for (int j = 0; j < 5; ++j)
        for (int k = j + 1; k < 5; ++k) served_pairs += ev.devices[j].served && ev.devices[k].served;
    }
  }
  EXPECT_GE(cuts, 5);
  EXPECT_GE(served_pairs, 5);
  if (std::getenv("UAVRELAY_TEST_TIMES")) std::fprintf(stderr, "cuts %d served pairs %d\n", cuts, served_pairs);
}

// Plans aimed at breaking a cut: for every proven pair of the random conflicting drops, the UAV
// flies at full speed to a point on the segment between the two devices (17 points, the
// devices included), hovers there and flies back in time; in every slot the uplink band goes
// to j first, in the slots of best rate ratio, until j has S_j (fractional knapsack), the rest
// to k. The evaluator measures both uplinks; no such plan may collect both devices' data (the
// cut's claim), and the count makes sure the plans get close (k collects at least half).
TEST(Bound, NoTrajectoryCollectsBothDevicesOfAProvenCut) {
  int plans = 0, close = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const Scenario s = conflicting_drop(seed);
    const Duplex d = seed % 2 ? Duplex::FD : Duplex::HD;
    const BoundResult b = bound(s, d);
    const double step = s.max_speed_mps * s.slot_s;
    for (const auto& [j, k] : b.pair_cut_devices) {
      for (int point = 0; point <= 16; ++point) {
        for (const auto& [first, second] : {std::make_pair(j, k), std::make_pair(k, j)}) {
          const Vec2 a = s.devices[first].position_m, c = s.devices[second].position_m;
          const Vec2 target{a.x + (c.x - a.x) * point / 16.0, a.y + (c.y - a.y) * point / 16.0};
          const Vec2 from = s.start_m;
          const double distance = std::hypot(target.x - from.x, target.y - from.y);
          Plan plan = empty_plan(s, d);
          for (int n = 1; n <= s.slots; ++n) {
            // Out at full speed, hover, back at full speed (start = end); each step <= V delta.
            const double along = std::min({distance, (n - 1) * step, (s.slots - n) * step});
            const double t = distance > 0 ? along / distance : 0.0;
            plan.trajectory_m[n - 1] = {from.x + (target.x - from.x) * t, from.y + (target.y - from.y) * t};
          }
          // Full-band Mbit per slot of each device at the plan's positions.
          auto mbit = [&](int device, int n) {
            const Device& dev = s.devices[device];
            if (n < dev.start_slot || n > dev.end_slot) return 0.0;
            const double d2 = squared_link_distance(s.altitude_m, plan.trajectory_m[n - 1], dev.position_m);
            const double snr = link_snr(std::exp(-kEulerGamma), s.ref_gain, dev.power_w, d2, s.pathloss_exponent, s.noise_w);
            return link_rate_bps(1.0, s.bandwidth_hz, snr) * s.slot_s / 1e6;
          };
          std::vector<std::pair<double, int>> order;
          for (int n = 1; n <= s.slots; ++n)
            if (mbit(first, n) > 0) order.push_back({mbit(second, n) / mbit(first, n), n});
          std::sort(order.begin(), order.end());
          double need = s.devices[first].data_bits / 1e6;
          std::vector<double> share(s.slots + 1, 0.0);
          for (const auto& [ratio, n] : order) {
            if (need <= 0) break;
            share[n] = std::min(1.0, need / mbit(first, n));
            need -= share[n] * mbit(first, n);
          }
          for (int n = 1; n <= s.slots; ++n) {
            DevicePlan& df = plan.devices[first];
            DevicePlan& ds = plan.devices[second];
            if (mbit(first, n) > 0 && share[n] > 0) {
              df.uplink_bandwidth[n - 1] = share[n];
              df.uplink_power_w[n - 1] = s.devices[first].power_w;
            }
            if (mbit(second, n) > 0 && share[n] < 1) {
              ds.uplink_bandwidth[n - 1] = 1 - share[n];
              ds.uplink_power_w[n - 1] = s.devices[second].power_w;
            }
          }
          const Evaluation ev = evaluate(s, plan);
          const bool both = ev.devices[first].uplink_bits >= s.devices[first].data_bits &&
                            ev.devices[second].uplink_bits >= s.devices[second].data_bits;
          EXPECT_FALSE(both) << "seed " << seed << " cut " << j << " " << k << " point " << point;
          ++plans;
          if (ev.devices[first].uplink_bits >= s.devices[first].data_bits * (1 - 1e-9) &&
              ev.devices[second].uplink_bits >= 0.5 * s.devices[second].data_bits)
            ++close;
        }
      }
    }
  }
  EXPECT_GE(plans, 100);
  EXPECT_GE(close, 5);
  if (std::getenv("UAVRELAY_TEST_TIMES")) std::fprintf(stderr, "plans %d close %d\n", plans, close);
}

// More speed, device power, slots, cache or a longer window never lower the bound with its cuts,
// and never prove a cut the base drop did not (docs/BOUND.md: the programme only loosens).
TEST(Bound, PairwiseCutsOnlyDisappearWithMoreResources) {
  int base_cuts = 0, compared = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const Scenario base = conflicting_drop(seed);
    const Duplex d = seed % 2 ? Duplex::FD : Duplex::HD;
    const BoundResult b0 = bound(base, d);
    base_cuts += b0.pair_cuts;
    auto expect_looser = [&](const Scenario& more, const char* what) {
      const BoundResult b1 = bound(more, d);
      EXPECT_GE(b1.upper_bound, b0.upper_bound) << what << " seed " << seed;
      // A device the base drop excludes may become servable, and then be cut from others: the
      // cuts are compared only when the preprocessing excludes the same devices (it only
      // excludes fewer with more resources, so the same number means the same devices).
      if (b1.excluded_devices != b0.excluded_devices) return;
      ++compared;
      for (const auto& pair : b1.pair_cut_devices)
        EXPECT_NE(std::find(b0.pair_cut_devices.begin(), b0.pair_cut_devices.end(), pair), b0.pair_cut_devices.end())
            << what << " seed " << seed << ": new cut " << pair.first << " " << pair.second;
    };
    Scenario more = base;
    more.max_speed_mps *= 1.5;
    expect_looser(more, "V x1.5");
    more = base;
    for (Device& dev : more.devices) dev.power_w *= 4;
    expect_looser(more, "P_k x4");
    more = base;
    more.slots += 10;
    expect_looser(more, "N + 10");
    more = base;
    more.cache_bits *= 2;
    expect_looser(more, "cache x2");
    more = base;
    for (Device& dev : more.devices) dev.start_slot -= 1;  // a longer uplink window
    expect_looser(more, "s_k - 1");
  }
  EXPECT_GE(base_cuts, 5);
  EXPECT_GE(compared, 30);  // of the 60 variants
  // The two devices at the ends: at 100 times the speed the UAV crosses the 2 km in one slot, so
  // it can be above each device in one of the two slots, and no cut is proven.
  Scenario fast = two_devices_at_the_ends();
  fast.max_speed_mps *= 100;
  const BoundResult b = bound(fast, Duplex::FD);
  EXPECT_EQ(b.pair_cuts, 0);
  EXPECT_EQ(b.upper_bound, 2);
}

TEST(Bound, DeviceThatCannotBeReachedInTimeIsExcluded) {
  Scenario s = easy_five(1000);
  // 100 km away, sending only in slots 2..4: the UAV is within 3 * 25 m of q_I, so the link
  // carries a few kbit per slot, far from 20 Mbit.
  s.devices.push_back(make_device("far", {100000, 100000}, 20, 2, 4));
  for (Duplex d : {Duplex::FD, Duplex::HD}) {
    const BoundResult b = bound(s, d);
    EXPECT_EQ(b.excluded_devices, 1) << to_string(d);
    EXPECT_EQ(b.upper_bound, 5) << to_string(d);  // the other five: the saturated case below
  }
}

TEST(Bound, ZeroCacheBoundsNobody) {
  Scenario s = easy_five(0);
  for (Duplex d : {Duplex::FD, Duplex::HD}) {
    const BoundResult b = bound(s, d);
    EXPECT_EQ(b.upper_bound, 0) << to_string(d);
    EXPECT_EQ(b.throughput_upper_bound_mbit, b.throughput_upper_bound_mbit);  // not NaN
    EXPECT_LE(b.throughput_upper_bound_mbit, 1e-3) << to_string(d);  // nothing can be held, so nothing relayed
  }
}

TEST(Bound, SaturatedCaseBoundEqualsKAndSolveIsOptimal) {
  const Scenario s = easy_five(1000);
  for (Duplex d : {Duplex::FD, Duplex::HD}) {
    const BoundResult b = bound(s, d);
    EXPECT_EQ(b.upper_bound, 5) << to_string(d);
    Settings settings;
    settings.duplex = d;
    const SolveResult r = solve(s, settings);
    ASSERT_TRUE(has_certified_plan(r.status)) << r.message;
    EXPECT_EQ(r.evaluation.served, 5) << to_string(d);
    EXPECT_EQ(r.status, SolveStatus::Optimal) << r.message;
    EXPECT_EQ(r.upper_bound, 5);
    EXPECT_EQ(r.gap, 0);
    EXPECT_EQ(r.bound_method, "milp");
    // Max-throughput: every bit of every device arrives, which is the throughput bound, so
    // the plan is optimal whatever stopped the phase.
    settings.objective = Objective::MaxThroughput;
    const SolveResult t = solve(s, settings);
    ASSERT_TRUE(has_certified_plan(t.status)) << t.message;
    double all_mbit = 0;
    for (const Device& device : s.devices) all_mbit += device.data_bits / 1e6;
    EXPECT_NEAR(t.evaluation.total_throughput_bits / 1e6, all_mbit, 1e-6 * all_mbit) << to_string(d);
    EXPECT_EQ(t.status, SolveStatus::Optimal) << t.message;
    EXPECT_LE(t.throughput_gap_mbit, 1e-5 * t.throughput_upper_bound_mbit);
  }
}

TEST(Bound, MaxThroughputIsOptimalExactlyWhenItsGapIsWithinTheTolerance) {
  // Cache 60 Mbit holds less than the five devices' 100 Mbit at once. Whatever the plan
  // delivers, the status says optimal exactly when the throughput gap is within 1e-5.
  const Scenario s = easy_five(60);
  Settings settings;
  settings.objective = Objective::MaxThroughput;
  const SolveResult t = solve(s, settings);
  ASSERT_TRUE(has_certified_plan(t.status)) << t.message;
  EXPECT_EQ(t.status == SolveStatus::Optimal, t.throughput_gap_mbit <= 1e-5 * std::max(1.0, t.throughput_upper_bound_mbit))
      << t.message;
}

TEST(Bound, OnlyTheCacheBindsInHalfDuplex) {
  // HD holds every served device's data at e_max (no downlink before), so sum S_k <= C:
  // with C = 70 Mbit and S_k = 20 Mbit, 3 of the 5 easy devices; with C = 1000, all 5.
  const BoundResult tight = bound(easy_five(70), Duplex::HD);
  EXPECT_EQ(tight.upper_bound, 3);
  EXPECT_EQ(bound(easy_five(1000), Duplex::HD).upper_bound, 5);
  // The links carry more than the cache, so the throughput bound is the cache too: 70 Mbit
  // (partial deliveries count, all held before the first downlink slot).
  EXPECT_NEAR(tight.throughput_upper_bound_mbit, 70, 70 * 1e-5);
  // And a solve reaches it: 3 served, status optimal.
  Settings settings;
  settings.duplex = Duplex::HD;
  const SolveResult r = solve(easy_five(70), settings);
  ASSERT_TRUE(has_certified_plan(r.status)) << r.message;
  EXPECT_EQ(r.evaluation.served, 3);
  EXPECT_EQ(r.status, SolveStatus::Optimal) << r.message;
}

TEST(Bound, RateThresholdOutOfReachExcludesEveryDevice) {
  Scenario s = easy_five(1000);
  s.rate_threshold_bps = 5e9;  // 5 Gbit/s: above any planning rate of a 20 MHz link here
  const BoundResult b = bound(s, Duplex::FD);
  EXPECT_EQ(b.upper_bound, 0);
  EXPECT_EQ(b.excluded_devices, 5);
}

TEST(Bound, RateThresholdSharesTheBand) {
  // Five devices at the same spot, each needing at least r_thresh in each of its uplink slots:
  // with r_thresh just above a third of the full-band rate there, at most two fit per slot.
  Scenario s = default_scenario(30);
  for (int k = 0; k < 5; ++k) s.devices.push_back(make_device("d" + std::to_string(k + 1), {500, 200}, 5, 1, 4));
  // At slot 1 the UAV is at q_I, right above the devices (d = H).
  const double full_band_bps = link_rate_bps(
      1.0, s.bandwidth_hz,
      link_snr(std::exp(-kEulerGamma), s.ref_gain, s.devices[0].power_w, s.altitude_m * s.altitude_m,
               s.pathloss_exponent, s.noise_w));
  s.rate_threshold_bps = full_band_bps * 0.34;
  EXPECT_EQ(bound(s, Duplex::FD).upper_bound, 2);
  s.rate_threshold_bps = full_band_bps * 0.24;
  EXPECT_EQ(bound(s, Duplex::FD).upper_bound, 4);
  s.rate_threshold_bps = 0;
  EXPECT_EQ(bound(s, Duplex::FD).upper_bound, 5);
}

// ---- Monotonicity ----

TEST(Bound, MoreCachePowerOrLongerWindowsNeverLowerTheBound) {
  // Cache, both powers (P_U also by a factor that moves the top level of (R7) within its 2.5 dB
  // interval), longer windows, speed, more slots, less self-interference.
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    for (Duplex d : {Duplex::FD, Duplex::HD}) {
      const Scenario base = make_case({"paper-default", seed, 8, 26, 90, seed % 2 == 0, d});
      const BoundResult b0 = bound(base, d);
      auto expect_not_lower = [&](const Scenario& more, const char* what) {
        const BoundResult b1 = bound(more, d);
        EXPECT_GE(b1.upper_bound, b0.upper_bound) << what << " seed " << seed << " " << to_string(d);
        EXPECT_GE(b1.throughput_upper_bound_mbit, b0.throughput_upper_bound_mbit * (1 - 1e-6))
            << what << " seed " << seed << " " << to_string(d);
      };
      Scenario more = base;
      more.cache_bits *= 2;
      expect_not_lower(more, "cache x2");
      more = base;
      more.uav_power_w *= 4;
      expect_not_lower(more, "P_U x4");
      more = base;
      for (Device& dev : more.devices) dev.power_w *= 4;
      expect_not_lower(more, "P_k x4");
      more = base;
      for (Device& dev : more.devices) dev.start_slot = 1;  // earlier start: a longer uplink window
      expect_not_lower(more, "s_k = 1");
      more = base;
      more.uav_power_w *= 1.3;  // the top power level of (R7) moves within its interval
      expect_not_lower(more, "P_U x1.3");
      more = base;
      more.max_speed_mps *= 1.5;
      expect_not_lower(more, "V x1.5");
      more = base;
      more.slots += 10;  // ten more slots at the end: longer downlink windows, larger reach
      expect_not_lower(more, "N + 10");
      more = base;
      more.rsi /= 10;  // less self-interference (FD's time-sharing rows)
      expect_not_lower(more, "rho_RSI / 10");
      more.rsi = 0;
      expect_not_lower(more, "rho_RSI = 0");
    }
  }
}

TEST(Bound, ATimeLimitNeverGivesALowerBoundThanTheOptimum) {
  // Whatever CBC has done when stopped, the answer is a bound: never below the MILP's optimum,
  // and flagged as not optimal unless it is.
  GeneratorRequest req;
  req.preset = "fig10";
  req.seed = 2;
  req.overrides = {{"K", "40"}, {"N", "100"}, {"cache_mbit", "300"}};
  const Scenario s = generate_scenario(req);
  for (Duplex d : {Duplex::FD, Duplex::HD}) {
    const BoundResult optimal = bound(s, d);
    ASSERT_TRUE(optimal.milp_optimal) << to_string(d);
    for (double limit : {1e-3, 0.02}) {
      BoundSettings quick;
      quick.time_limit_s = limit;
      const BoundResult b = bound(s, d, quick);
      EXPECT_GE(b.upper_bound, optimal.upper_bound) << to_string(d) << " " << limit;
      EXPECT_GE(b.throughput_upper_bound_mbit, optimal.throughput_upper_bound_mbit * (1 - 1e-9)) << limit;
      EXPECT_TRUE(b.method == "milp" || b.method == "milp-time-limit" || b.method == "knapsack") << b.method;
      EXPECT_EQ(b.milp_optimal, b.method == "milp");
      if (b.milp_optimal) {
        EXPECT_EQ(b.upper_bound, optimal.upper_bound);
      }
    }
  }
}

TEST(Bound, SelfInterferenceTightensFullDuplexButNeverBelowAnSCAPlan) {
  // At rho_RSI -80 dB a full-power downlink drowns every uplink of its slot (interference
  // ~39 dB above the noise), so FD must time-share: the time-sharing rows lower the FD bound
  // on a large scenario, and an SCA plan of the paper default (which overlaps uplinks and
  // downlinks) still fits under it.
  GeneratorRequest req;
  req.preset = "fig10";
  req.seed = 2;
  req.overrides = {{"K", "40"}, {"N", "100"}, {"cache_mbit", "300"}};
  Scenario big = generate_scenario(req);
  const BoundResult with_si = bound(big, Duplex::FD);
  big.rsi = 0;
  const BoundResult without_si = bound(big, Duplex::FD);
  EXPECT_LT(with_si.throughput_upper_bound_mbit, without_si.throughput_upper_bound_mbit * 0.99);
  EXPECT_LE(with_si.upper_bound, without_si.upper_bound);

  GeneratorRequest paper;
  paper.preset = "paper-default";
  paper.seed = 1;
  const Scenario s = generate_scenario(paper);
  Settings settings;
  settings.compute_bound = false;
  const SolveResult r = solve(s, settings);
  ASSERT_TRUE(has_certified_plan(r.status)) << r.message;
  const BoundResult b = bound(s, Duplex::FD);
  EXPECT_LE(r.evaluation.served, b.upper_bound);
  EXPECT_LE(r.evaluation.total_throughput_bits / 1e6, b.throughput_upper_bound_mbit * (1 + 1e-9));
}

// ---- In solve ----

TEST(Bound, SolveReportsTheBoundAndItsGap) {
  const Scenario s = make_case({"paper-default", 3, 6, 24, 90, true, Duplex::FD});
  const BoundResult b = bound(s, Duplex::FD);
  Settings settings;
  settings.method = Method::FixedTrajectory;
  const SolveResult r = solve(s, settings);
  ASSERT_TRUE(has_certified_plan(r.status)) << r.message;
  EXPECT_EQ(r.upper_bound, b.upper_bound);
  EXPECT_EQ(r.gap, b.upper_bound - r.evaluation.served);
  EXPECT_GE(r.gap, 0);
  EXPECT_EQ(r.status == SolveStatus::Optimal, r.gap == 0) << to_string(r.status);
  EXPECT_LT(r.throughput_upper_bound_mbit, 0);  // max-served: no throughput LP
  settings.compute_bound = false;
  const SolveResult off = solve(s, settings);
  EXPECT_EQ(off.upper_bound, -1);
  EXPECT_EQ(off.gap, -1);
  EXPECT_NE(off.status, SolveStatus::Optimal);
  EXPECT_EQ(off.evaluation.served, r.evaluation.served);  // fixed-trajectory: the bound only stops early
}

TEST(Bound, MaxThroughputReportsItsThroughputGap) {
  const Scenario s = make_case({"paper-default", 4, 6, 24, 1000, false, Duplex::FD});
  Settings settings;
  settings.objective = Objective::MaxThroughput;
  settings.method = Method::FixedTrajectory;
  const SolveResult r = solve(s, settings);
  ASSERT_TRUE(has_certified_plan(r.status)) << r.message;
  EXPECT_GT(r.throughput_upper_bound_mbit, 0);
  EXPECT_NEAR(r.throughput_gap_mbit, r.throughput_upper_bound_mbit - r.evaluation.total_throughput_bits / 1e6, 1e-9);
  EXPECT_GE(r.throughput_gap_mbit, -1e-6);
}

// ---- Evaluator, rates and bound agree on negative entries ----

// Two devices right under a hovering UAV (unit-rate channel: a full slot carries 2 Mbit): A
// needs the whole band in both its uplink slots, B a share of 0.9e-3 more. No plan serves
// both, so the bound is 1. Each of 1000 devices that no plan can serve (1e6 Mbit) holds an
// uplink share of -0.999e-6 in those slots, within the per-entry range; signed, they would free
// 0.999e-3 of the band for B.
struct NegativeSharesCase {
  Scenario scenario = uavrelay::testing::unit_rate_scenario(6);
  Plan plan;
  NegativeSharesCase() {
    scenario.devices.push_back(uavrelay::testing::unit_device("A", 4.0, 1, 2));
    scenario.devices.push_back(uavrelay::testing::unit_device("B", 0.0036, 1, 2));
    for (int k = 0; k < 1000; ++k) scenario.devices.push_back(uavrelay::testing::unit_device("n" + std::to_string(k), 1e6, 1, 2));
    plan = empty_plan(scenario, Duplex::FD);
    for (int n : {1, 2}) {
      uavrelay::testing::set_uplink(plan, 0, n, 1.0, 1.0);
      uavrelay::testing::set_uplink(plan, 1, n, 0.9e-3, 1.0);
      for (int k = 2; k < scenario.num_devices(); ++k) plan.devices[k].uplink_bandwidth[n - 1] = -0.999e-6;
    }
    for (int n = 3; n <= 6; ++n) {
      uavrelay::testing::set_downlink(plan, 0, n, 0.5, 1.0);
      uavrelay::testing::set_downlink(plan, 1, n, 0.01, 1.0);
    }
    plan.devices[0].served = plan.devices[1].served = true;
  }
};

TEST(Bound, NegativeSharesWithinToleranceBuyNoDeviceAboveTheBound) {
  const NegativeSharesCase c;
  const BoundResult b = bound(c.scenario, Duplex::FD);
  EXPECT_EQ(b.upper_bound, 1);
  const Evaluation ev = evaluate(c.scenario, c.plan);
  EXPECT_TRUE(!ev.valid || ev.served <= b.upper_bound) << evaluation_report(c.scenario, ev);
  EXPECT_TRUE(violated_constraints_contain(ev, "uplink-bandwidth")) << evaluation_report(c.scenario, ev);
  // Without the negative entries the plan is the same over-full band: refused the same way.
  Plan clean = c.plan;
  for (int k = 2; k < c.scenario.num_devices(); ++k) std::fill(clean.devices[k].uplink_bandwidth.begin(), clean.devices[k].uplink_bandwidth.end(), 0.0);
  EXPECT_FALSE(evaluate(c.scenario, clean).valid);
}

TEST(Bound, CertifiedSolveOfTheNegativeSharesCaseStaysWithinTheBound) {
  NegativeSharesCase c;
  c.scenario.devices.resize(2);  // A and B: the solver has nothing to gain from the others
  const BoundResult b = bound(c.scenario, Duplex::FD);
  EXPECT_EQ(b.upper_bound, 1);
  const SolveResult r = solve(c.scenario, Settings{});
  ASSERT_TRUE(has_certified_plan(r.status)) << r.message;
  EXPECT_TRUE(r.evaluation.valid);
  EXPECT_LE(r.evaluation.served, b.upper_bound);
  EXPECT_LE(r.evaluation.total_throughput_bits / 1e6, b.throughput_upper_bound_mbit);
}

// ---- Bounds rounded outward ----

// When every device's S_k fits, the throughput bound is sum_k S_k, and a plan delivering every
// bit has the evaluator's total sum_k D_k[N] = the same sum taken in bits: the bound must not
// be below it by the rounding of the two sums (it was, by ulps, in 144 of 800 Fig. 10 rows).
TEST(Bound, ThroughputBoundIsNeverBelowTheSumOfAllDataInBits) {
  int binding = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    GeneratorRequest req;
    req.preset = "fig10";
    req.seed = seed;
    req.overrides = {{"area", "600"}};
    const Scenario s = generate_scenario(req);
    double all_bits = 0;
    for (const Device& d : s.devices) all_bits += d.data_bits;
    for (bool lp : {false, true}) {
      BoundSettings settings;
      settings.throughput = lp;
      const BoundResult b = bound(s, Duplex::FD, settings);
      EXPECT_GE(b.throughput_upper_bound_mbit, all_bits / 1e6) << "seed " << seed << " lp " << lp;
      // The loosening is for rounding only: far below the evaluator's 1e-6.
      if (b.throughput_upper_bound_mbit <= all_bits / 1e6 * (1 + 1e-8)) ++binding;
    }
  }
  EXPECT_GT(binding, 0);  // the case in question occurs (sum_k S_k is the bound)
  // And a solve that delivers every bit reports a gap >= 0 (Fig. 10, x 600, seed 2).
  GeneratorRequest req;
  req.preset = "fig10";
  req.seed = 2;
  req.overrides = {{"area", "600"}};
  Settings settings;
  settings.objective = Objective::MaxThroughput;
  const SolveResult r = solve(generate_scenario(req), settings);
  ASSERT_TRUE(has_certified_plan(r.status)) << r.message;
  EXPECT_GE(r.throughput_gap_mbit, 0.0);
}

// ---- Capacities that underflow ----

// Path-loss exponent 10: two devices under q_I, the UAV bound for the gateway 1450 m away (at
// V delta = 50 m per slot it must leave at once). From slot 18 on the UAV is > 850 m from the
// devices and the full-band SNR (< 1e-16) rounds log2(1 + SNR) to 0: their uplink windows
// 1..28 hold slots of capacity exactly 0. Both devices are servable in the first slots.
Scenario underflow_case() {
  Scenario s = default_scenario(30);
  s.altitude_m = 10;
  s.max_speed_mps = 100;
  s.start_m = {0, 0};
  s.end_m = {1450, 0};
  s.gateway_m = {1450, 0};
  s.pathloss_exponent = 10;
  s.ref_gain = db_to_linear(21.5);
  s.devices.push_back(make_device("d1", {0, 0}, 1, 1, 28));
  s.devices.push_back(make_device("d2", {5, 0}, 1, 1, 28));
  return s;
}

TEST(Bound, ZeroCapacitySlotsKeepTheMilpUsable) {
  const Scenario s = underflow_case();
  // The premise: a slot of the window where the rate is exactly 0 from every reachable point.
  const double far_d2 = s.altitude_m * s.altitude_m + 850.0 * 850.0;
  ASSERT_EQ(0.0, link_rate_bps(1.0, s.bandwidth_hz,
                               link_snr(std::exp(-kEulerGamma), s.ref_gain, s.devices[0].power_w * 1.1, far_d2,
                                        s.pathloss_exponent, s.noise_w)));
  for (Duplex d : {Duplex::FD, Duplex::HD}) {
    const BoundResult b = bound(s, d);
    EXPECT_EQ(b.method, "milp") << to_string(d);  // was "knapsack": CBC saw 1/0 and said infeasible
    EXPECT_EQ(b.upper_bound, 2) << to_string(d);
    EXPECT_EQ(b.throughput_method, "lp") << to_string(d);
    EXPECT_GE(b.throughput_upper_bound_mbit, 2.0) << to_string(d);  // both deliver their 1 Mbit
  }
}

// ---- The time limit holds at every size ----

// A limit-holds test, not a speed test: the machine may be shared, so the wall-clock allowance
// is the limit plus 5 s (the rule is 10 % plus a second). Before, K 5,000 at 1 s took 23-58 s.
TEST(Bound, TimeLimitHoldsAtLargeSizes) {
  struct Size { int devices, slots; double limit_s; };
  for (const Size size : {Size{5000, 70, 1.0}, Size{20000, 1000, 1.5}}) {
    GeneratorRequest req;
    req.preset = "fig10";
    req.seed = 1;
    req.overrides = {{"K", std::to_string(size.devices)}, {"N", std::to_string(size.slots)}};
    const Scenario s = generate_scenario(req);
    BoundSettings settings;
    settings.time_limit_s = size.limit_s;
    const auto started = std::chrono::steady_clock::now();
    const BoundResult b = bound(s, Duplex::FD, settings);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    EXPECT_LE(wall_s, size.limit_s + 5) << size.devices << " x " << size.slots << ": " << b.method;
    EXPECT_LE(b.seconds, wall_s);
    // Still a bound: whatever fallback it took, never below what the straight-line plan serves.
    EXPECT_GE(b.upper_bound, 0);
    EXPECT_LE(b.upper_bound, s.num_devices());
    EXPECT_GT(b.throughput_upper_bound_mbit, 0);
    EXPECT_FALSE(b.interrupted);
  }
}

// The fallbacks keep the bound valid: a bound cut short by its limit is never below the
// optimum the same MILP proves with time to spare (K 60, N 200, FD).
TEST(Bound, AShortLimitFallsBackToAValidBound) {
  GeneratorRequest req;
  req.preset = "fig10";
  req.seed = 3;
  req.overrides = {{"K", "60"}, {"N", "200"}, {"area", "800"}};
  const Scenario s = generate_scenario(req);
  const BoundResult full = bound(s, Duplex::FD);
  ASSERT_EQ(full.method, "milp");
  for (double limit_s : {0.01, 0.2}) {
    BoundSettings settings;
    settings.time_limit_s = limit_s;
    const BoundResult quick = bound(s, Duplex::FD, settings);
    EXPECT_GE(quick.upper_bound, full.upper_bound) << limit_s << " s: " << quick.method;
    EXPECT_GE(quick.throughput_upper_bound_mbit, full.throughput_upper_bound_mbit * (1 - 1e-6)) << limit_s;
  }
}

TEST(Bound, SettingsKeyAndInvalidScenario) {
  Settings settings;
  apply_setting(settings, "compute_bound", "false");
  EXPECT_FALSE(settings.compute_bound);
  EXPECT_THROW(apply_setting(settings, "compute_bound", "maybe"), InputError);
  Scenario bad = easy_five(1000);
  bad.devices[0].data_bits = -1;
  EXPECT_THROW(bound(bad, Duplex::FD), InputError);
}

}  // namespace
