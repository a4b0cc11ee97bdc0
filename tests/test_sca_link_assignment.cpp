// The link assignment of the max-throughput phase (src/sca/link_assignment.hpp): its point must
// be one the subproblem accepts as an expansion point (every budget, rate, cap and the cache
// hold exactly), keep the devices it is told to keep, and beat the equal shares it starts from.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "sca/formulation.hpp"
#include "sca/link_assignment.hpp"
#include "uavrelay/scenario.hpp"

namespace {

using namespace uavrelay;
using namespace uavrelay::sca;

// Heavy data on a short mission: not everyone fits, so the downlink slots are contended.
Scenario contended(std::uint64_t seed) {
  GeneratorRequest req;
  req.preset = "paper-default";
  req.seed = seed;
  req.overrides = {{"K", "6"}, {"N", "30"}, {"start_max", "6"}, {"end_min", "9"}, {"end_max", "18"},
                   {"data_min_mbit", "60"}, {"data_max_mbit", "200"}};
  return generate_scenario(req);
}

SubproblemSpec throughput_spec(const ScaledProblem& p) {
  SubproblemSpec spec;
  spec.goal = Goal::ThroughputPenalized;
  spec.active.assign(p.num_devices, false);
  for (int k = 0; k < p.num_devices; ++k)
    spec.active[k] = p.windows[k].uplink_length() > 0 && p.windows[k].downlink_length() > 0;
  spec.ratio_set.assign(p.num_devices, false);
  return spec;
}

// The straight line with equal shares and the exact rates they give (r = a Phi).
Iterate equal_shares(const Scenario& s, const ScaledProblem& p, const SubproblemSpec& spec) {
  const int K = p.num_devices, N = p.num_slots;
  Iterate x;
  for (const Vec2& q : straight_line(s)) x.q.push_back({q.x / p.altitude_m, q.y / p.altitude_m});
  auto zeros = [&] { return std::vector<std::vector<double>>(K, std::vector<double>(N, 0.0)); };
  x.a1 = zeros(); x.a2 = zeros(); x.p2 = zeros(); x.r1 = zeros(); x.r2 = zeros();
  x.lambda.assign(K, 0.0);
  for (int k = 0; k < K; ++k)
    for (int n = 0; n < N; ++n) {
      if (!spec.active[k]) continue;
      if (p.in_uplink(k, n)) x.a1[k][n] = 1.0 / K;
      if (p.in_downlink(k, n)) x.a2[k][n] = x.p2[k][n] = 1.0 / K;
    }
  const LinkState st = link_state(p, x);
  for (int k = 0; k < K; ++k) {
    for (int n = 0; n < N; ++n) {
      x.r1[k][n] = x.a1[k][n] * st.phi_uplink[k][n];
      x.r2[k][n] = x.a2[k][n] * st.phi_downlink[k][n];
    }
    cap_device_bits(p, spec, k, x);
  }
  return x;
}

double delivered(const ScaledProblem& p, const Iterate& x, int k) {
  return p.slot_s * std::accumulate(x.r2[k].begin(), x.r2[k].end(), 0.0);
}
double counted_total(const ScaledProblem& p, const Iterate& x) {
  double total = 0;
  for (int k = 0; k < p.num_devices; ++k) total += std::min(p.data_mbit[k], delivered(p, x, k));
  return total;
}

// Every row the subproblem needs at its expansion point, exactly (1e-9 relative: the sums
// of a few dozen terms).
void expect_exact(const ScaledProblem& p, const SubproblemSpec& spec, const Iterate& x) {
  const int K = p.num_devices, N = p.num_slots;
  constexpr double tol = 1e-9;
  const LinkState st = link_state(p, x);
  for (int n = 0; n < N; ++n) {
    double up = 0, down = 0, power = 0;
    for (int k = 0; k < K; ++k) {
      up += x.a1[k][n];
      down += x.a2[k][n];
      power += x.p2[k][n];
      EXPECT_GE(x.a1[k][n], 0.0);
      EXPECT_GE(x.a2[k][n], 0.0);
      EXPECT_GE(x.p2[k][n], 0.0);
      EXPECT_LE(x.r1[k][n], x.a1[k][n] * st.phi_uplink[k][n] * (1 + tol) + 1e-12) << k << "," << n;
      EXPECT_LE(x.r2[k][n], x.a2[k][n] * st.phi_downlink[k][n] * (1 + tol) + 1e-12) << k << "," << n;
      if (!p.in_uplink(k, n)) {
        EXPECT_EQ(x.r1[k][n], 0.0);
      }
      if (!p.in_downlink(k, n)) {
        EXPECT_EQ(x.r2[k][n], 0.0);
      }
    }
    EXPECT_LE(up, 1 + tol) << "slot " << n;
    EXPECT_LE(down, 1 + tol) << "slot " << n;
    EXPECT_LE(power, 1 + tol) << "slot " << n;
  }
  double collected_all = 0, delivered_before = 0;
  for (int n = 0; n < N; ++n) {
    double now = 0;
    for (int k = 0; k < K; ++k) {
      collected_all += p.slot_s * x.r1[k][n];
      now += p.slot_s * x.r2[k][n];
    }
    EXPECT_LE(collected_all - delivered_before, p.cache_mbit * (1 + tol)) << "cache, slot " << n;
    delivered_before += now;
  }
  for (int k = 0; k < K; ++k) {
    const double collected = p.slot_s * std::accumulate(x.r1[k].begin(), x.r1[k].end(), 0.0);
    EXPECT_LE(collected, collect_cap(p, k, spec) * (1 + tol));
    EXPECT_LE(delivered(p, x, k), collected * (1 + tol) + 1e-12) << "device " << k;
  }
}

TEST(LinkAssignment, GivesAnExactPointThatBeatsTheEqualShares) {
  for (Duplex duplex : {Duplex::FD, Duplex::HD}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE(std::string(to_string(duplex)) + " seed " + std::to_string(seed));
      const Scenario s = contended(seed);
      const ScaledProblem p = make_scaled_problem(s, duplex);
      const SubproblemSpec spec = throughput_spec(p);
      const Iterate start = equal_shares(s, p, spec);
      const LinkAssignment a = assign_links(p, spec, start, std::vector<bool>(p.num_devices, false), 10.0);
      ASSERT_TRUE(a.ok);
      expect_exact(p, spec, a.point);
      EXPECT_EQ(a.point.q.size(), start.q.size());
      for (std::size_t n = 0; n < start.q.size(); ++n) {
        EXPECT_EQ(a.point.q[n].x, start.q[n].x);  // the trajectory is not the assignment's
        EXPECT_EQ(a.point.q[n].y, start.q[n].y);
      }
      // Strictly better than equal shares on contended slots (measured: 1.28-1.78x here), and
      // never above the LP, whose time-shared slots carry at least any split of them. The
      // traces (1e-4 of a slot each) are paid for by the other shares of their slot.
      EXPECT_GT(counted_total(p, a.point), 1.05 * counted_total(p, start));
      EXPECT_LE(counted_total(p, a.point), a.lp_mbit * (1 + 1e-9));
    }
  }
}

TEST(LinkAssignment, DevicesToKeepGetTheirDataWithTheMargin) {
  for (Duplex duplex : {Duplex::FD, Duplex::HD}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE(std::string(to_string(duplex)) + " seed " + std::to_string(seed));
      const Scenario s = contended(seed);
      const ScaledProblem p = make_scaled_problem(s, duplex);
      SubproblemSpec spec = throughput_spec(p);
      const Iterate start = equal_shares(s, p, spec);
      // Keep the device with the least data that the LP can serve alone; then ask for it.
      std::vector<bool> keep(p.num_devices, false);
      int smallest = -1;
      for (int k = 0; k < p.num_devices; ++k)
        if (spec.active[k] && (smallest < 0 || p.data_mbit[k] < p.data_mbit[smallest])) smallest = k;
      ASSERT_GE(smallest, 0);
      keep[smallest] = true;
      const LinkAssignment a = assign_links(p, spec, start, keep, 10.0);
      if (!a.ok) continue;  // the device cannot be served on the straight line: nothing to check
      expect_exact(p, spec, a.point);
      EXPECT_GE(delivered(p, a.point, smallest), p.data_mbit[smallest] * (1 + spec.served_margin));
    }
  }
}

TEST(LinkAssignment, AnUnreachableDeviceToKeepGivesNoAssignment) {
  const Scenario s = contended(1);
  ScaledProblem p = make_scaled_problem(s, Duplex::HD);
  const SubproblemSpec spec = throughput_spec(p);
  const Iterate start = equal_shares(s, p, spec);
  // A device to keep with 1e6 Mbit, far more than all the slots carry: the LP is infeasible.
  std::vector<bool> keep(p.num_devices, false);
  const int k = static_cast<int>(std::find(spec.active.begin(), spec.active.end(), true) - spec.active.begin());
  ASSERT_LT(k, p.num_devices);
  keep[k] = true;
  p.data_mbit[k] = 1e6;
  EXPECT_FALSE(assign_links(p, spec, start, keep, 10.0).ok);
}

}  // namespace
