// The subproblem's Jacobian and Hessian (what the Ipopt adapter hands to Ipopt) against
// central finite differences, on small instances, for every formulation variant.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "sca/formulation.hpp"
#include "sca/ipm_adapter.hpp"
#include "sca/ipopt_adapter.hpp"
#include "sca/subproblem_solver.hpp"
#include "test_support.hpp"
#include "uavrelay/plan.hpp"

namespace {

using namespace uavrelay;
using namespace uavrelay::sca;

Scenario small_instance(int devices, int slots) {
  Scenario s = uavrelay::testing::default_scenario(slots);
  s.end_m = {350, 100};  // 180 m from the start: reachable in 9 steps of 25 m
  s.rate_threshold_bps = 0.3e6;  // exercise the (linear) rate-threshold rows too
  const Vec2 spots[] = {{420, 300}, {150, 350}, {260, 120}};
  for (int k = 0; k < devices; ++k)
    s.devices.push_back(uavrelay::testing::make_device("d" + std::to_string(k + 1), spots[k % 3], 8.0 + 3 * k,
                                                       2 + k, slots / 2 + k));
  return s;
}

// A point with every link in use: straight line, shares 1/K, rates half of a*Phi, lambda 0.3.
Iterate busy_point(const ScaledProblem& p, const Scenario& s) {
  const int K = p.num_devices, N = p.num_slots;
  Iterate x;
  for (const Vec2& q : straight_line(s)) x.q.push_back({q.x / p.altitude_m + 0.3, q.y / p.altitude_m - 0.2});
  auto zeros = [&] { return std::vector<std::vector<double>>(K, std::vector<double>(N, 0.0)); };
  x.a1 = zeros(); x.a2 = zeros(); x.p2 = zeros(); x.r1 = zeros(); x.r2 = zeros();
  for (int k = 0; k < K; ++k)
    for (int n = 0; n < N; ++n) {
      if (p.in_uplink(k, n)) x.a1[k][n] = 1.0 / K;
      if (p.in_downlink(k, n)) { x.a2[k][n] = 1.0 / K; x.p2[k][n] = 0.7 / K; }
    }
  const LinkState st = link_state(p, x);
  for (int k = 0; k < K; ++k)
    for (int n = 0; n < N; ++n) {
      x.r1[k][n] = 0.5 * x.a1[k][n] * st.phi_uplink[k][n];
      x.r2[k][n] = 0.5 * x.a2[k][n] * st.phi_downlink[k][n];
    }
  x.lambda.assign(K, 0.3);
  x.ratio = 0.3;
  return x;
}

struct Rows : Sink {
  std::vector<double> g;
  std::map<std::pair<int, int>, double> jac;   // (row, col)
  std::map<std::tuple<int, int, int>, double> hess;  // (row, i, j), i >= j
  void value(int row, double v) override {
    if (row >= static_cast<int>(g.size())) g.resize(row + 1);
    g[row] = v;
  }
  void jacobian(int row, int col, double v) override { jac[{row, col}] += v; }
  void hessian(int row, int i, int j, double v) override {
    ASSERT_GE(i, j) << "Hessian entries must be lower triangular";
    hess[{row, i, j}] += v;
  }
};

void check_derivatives(const ScaledProblem& p, const SubproblemSpec& spec, const Iterate& point) {
  ConvexSubproblem sub(p, spec, point);
  std::vector<double> xl, xu, gl, gu;
  sub.bounds(xl, xu, gl, gu);
  // A random point near the expansion point, strictly inside the variable bounds.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  std::vector<double> x = sub.starting_point();
  for (int i = 0; i < sub.num_variables(); ++i) {
    if (xl[i] == xu[i]) continue;
    x[i] += jitter(rng) * std::max(0.1, std::abs(x[i]));
    const double lo = xl[i] > -1e19 ? xl[i] + 1e-3 : -1e19, hi = xu[i] < 1e19 ? xu[i] - 1e-3 : 1e19;
    x[i] = std::clamp(x[i], lo, hi);
  }
  Rows at;
  sub.traverse(x.data(), at);
  ASSERT_EQ(static_cast<int>(at.g.size()), sub.num_constraints());

  // Jacobian: every column of every row by central differences (h relative 1e-6, error
  // O(h^2 f''') ~ 1e-10 relative; 1e-6 relative tolerance leaves room for rounding).
  std::map<std::pair<int, int>, double> fd_jac;
  std::map<std::tuple<int, int, int>, double> fd_hess;
  for (int col = 0; col < sub.num_variables(); ++col) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[col]));
    std::vector<double> up = x, down = x;
    up[col] += h;
    down[col] -= h;
    Rows ru, rd;
    sub.traverse(up.data(), ru);
    sub.traverse(down.data(), rd);
    for (int row = 0; row < sub.num_constraints(); ++row) {
      const double d = (ru.g[row] - rd.g[row]) / (2 * h);
      if (std::abs(d) > 1e-12) fd_jac[{row, col}] = d;
    }
    // Hessian column: differences of the analytic Jacobian.
    for (const auto& [key, v] : ru.jac) {
      const auto [row, j] = key;
      if (j > col) continue;
      const double d = (v - rd.jac[key]) / (2 * h);
      if (std::abs(d) > 1e-9) fd_hess[{row, col, j}] = d;  // i = col >= j
    }
  }
  for (const auto& [key, fd] : fd_jac) {
    const double an = at.jac.count(key) ? at.jac.at(key) : 0.0;
    ASSERT_NEAR(an, fd, 1e-6 * std::max(1.0, std::abs(fd)))
        << "Jacobian " << sub.row_name(key.first) << " col " << key.second;
  }
  for (const auto& [key, an] : at.jac) {
    const double fd = fd_jac.count(key) ? fd_jac.at(key) : 0.0;
    ASSERT_NEAR(an, fd, 1e-6 * std::max(1.0, std::abs(an)))
        << "Jacobian " << sub.row_name(key.first) << " col " << key.second;
  }
  // Hessian of every row: differences of a Jacobian computed in double precision, so the
  // tolerance is looser (1e-4 relative).
  for (const auto& [key, fd] : fd_hess) {
    const double an = at.hess.count(key) ? at.hess.at(key) : 0.0;
    ASSERT_NEAR(an, fd, 1e-4 * std::max(1.0, std::abs(fd)))
        << "Hessian " << sub.row_name(std::get<0>(key)) << " (" << std::get<1>(key) << "," << std::get<2>(key) << ")";
  }
  for (const auto& [key, an] : at.hess) {
    const double fd = fd_hess.count(key) ? fd_hess.at(key) : 0.0;
    ASSERT_NEAR(an, fd, 1e-4 * std::max(1.0, std::abs(an)))
        << "Hessian " << sub.row_name(std::get<0>(key)) << " (" << std::get<1>(key) << "," << std::get<2>(key) << ")";
  }
  // The adapter's merged structures cover every entry exactly once.
  const SparseStructure js = jacobian_structure(sub), hs = hessian_structure(sub);
  EXPECT_EQ(js.rows.size(), at.jac.size());
  for (std::size_t i = 0; i < hs.rows.size(); ++i) EXPECT_GE(hs.rows[i], hs.cols[i]);
}

struct Variant {
  const char* name;
  Duplex duplex;
  Goal goal;
  bool trajectory_fixed, resources_fixed, balanced, running_sum;
};

class SubproblemDerivatives : public ::testing::TestWithParam<Variant> {};

// The subproblem of a variant on the 3-device instance (every device active and in the set).
SubproblemSpec variant_spec(const Variant& v) {
  SubproblemSpec spec;
  spec.goal = v.goal;
  spec.mu = 2.5;
  spec.active.assign(3, true);
  spec.ratio_set.assign(3, true);
  spec.throughput_weight = v.goal == Goal::MinRatio ? 1.0 : 0.0;
  spec.min_served = 1;
  spec.trajectory_fixed = v.trajectory_fixed;
  spec.resources_fixed = v.resources_fixed;
  spec.conservative_cache = v.resources_fixed;
  spec.balanced_product_split = v.balanced;
  spec.running_sum_cache = v.running_sum;
  return spec;
}

TEST_P(SubproblemDerivatives, MatchCentralFiniteDifferences) {
  const Variant v = GetParam();
  const Scenario s = small_instance(3, 10);
  const ScaledProblem p = make_scaled_problem(s, v.duplex);
  const SubproblemSpec spec = variant_spec(v);
  check_derivatives(p, spec, busy_point(p, s));
}

// Smallest eigenvalue sign test of a small symmetric matrix: true when M + shift I has a
// Cholesky factor (M is then PSD up to `shift`).
bool positive_semidefinite(std::vector<std::vector<double>> m, double shift) {
  const std::size_t n = m.size();
  for (std::size_t i = 0; i < n; ++i) m[i][i] += shift;
  for (std::size_t j = 0; j < n; ++j) {
    double d = m[j][j];
    for (std::size_t k = 0; k < j; ++k) d -= m[j][k] * m[j][k];
    if (d <= 0) return false;
    m[j][j] = std::sqrt(d);
    for (std::size_t i = j + 1; i < n; ++i) {
      double v = m[i][j];
      for (std::size_t k = 0; k < j; ++k) v -= m[i][k] * m[j][k];
      m[i][j] = v / m[j][j];
    }
  }
  return true;
}

TEST_P(SubproblemDerivatives, EveryRowIsConvexOnItsFeasibleSide) {
  // The subproblem is convex: each row g <= u has a PSD Hessian (a row g >= l an NSD one)
  // wherever Ipopt may go inside the variable bounds. Checked at 20 random points spread over
  // the bounds (clamped to a box around the expansion point for unbounded variables).
  const Variant v = GetParam();
  const Scenario s = small_instance(3, 10);
  const ScaledProblem p = make_scaled_problem(s, v.duplex);
  const SubproblemSpec spec = variant_spec(v);
  ConvexSubproblem sub(p, spec, busy_point(p, s));
  std::vector<double> xl, xu, gl, gu;
  sub.bounds(xl, xu, gl, gu);
  struct HessianRows : Sink {
    std::map<int, std::map<std::pair<int, int>, double>> hess;  // row -> (i, j) -> value
    std::vector<double> lower, upper;
    void hessian(int row, int i, int j, double v) override { hess[row][{i, j}] += v; }
    void row_bounds(int row, double l, double u, const char*) override {
      if (row >= static_cast<int>(lower.size())) { lower.resize(row + 1); upper.resize(row + 1); }
      lower[row] = l;
      upper[row] = u;
    }
  };
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> x = sub.starting_point();
    for (int i = 0; i < sub.num_variables(); ++i) {
      const double lo = xl[i] > -1e19 ? xl[i] : x[i] - 5.0 * std::max(1.0, std::abs(x[i]));
      const double hi = xu[i] < 1e19 ? xu[i] : x[i] + 5.0 * std::max(1.0, std::abs(x[i]));
      // Strictly inside: square roots and powers need zeta, p > their lower bounds.
      x[i] = lo + (hi - lo) * (0.001 + 0.998 * unit(rng));
    }
    HessianRows h;
    sub.traverse(x.data(), h);
    for (const auto& [row, entries] : h.hess) {
      std::map<int, int> local;
      for (const auto& [ij, val] : entries) { local.emplace(ij.first, 0); local.emplace(ij.second, 0); }
      int next = 0;
      for (auto& [var, idx] : local) idx = next++;
      std::vector<std::vector<double>> m(next, std::vector<double>(next, 0.0));
      double scale = 0;
      for (const auto& [ij, val] : entries) {
        m[local[ij.first]][local[ij.second]] = val;
        m[local[ij.second]][local[ij.first]] = val;
        scale = std::max(scale, std::abs(val));
      }
      const bool upper_only = h.upper[row] < 1e19 && h.lower[row] <= -1e19;
      const bool lower_only = h.lower[row] > -1e19 && h.upper[row] >= 1e19;
      ASSERT_TRUE(upper_only || lower_only) << sub.row_name(row) << ": a nonlinear row must be one-sided";
      if (lower_only)
        for (auto& r : m) for (double& e : r) e = -e;
      // 1e-9 relative shift: rounding in Hessian entries of size `scale`.
      EXPECT_TRUE(positive_semidefinite(m, 1e-9 * std::max(1.0, scale)))
          << sub.row_name(row) << " is not convex on its feasible side (trial " << trial << ")";
    }
  }
}

TEST_P(SubproblemDerivatives, InteriorPointMatchesIpoptAndMeetsTheKktConditions) {
  // The interior-point backend and Ipopt solve the same convex subproblem to the same optimum,
  // and the interior-point answer satisfies the KKT conditions with its own multipliers:
  // c + J^T lambda - z_L + z_U = 0, lambda of a row g <= u is >= 0 and vanishes when the row is
  // slack, and x is feasible.
  const Variant v = GetParam();
  const Scenario s = small_instance(3, 10);
  const ScaledProblem p = make_scaled_problem(s, v.duplex);
  const SubproblemSpec spec = variant_spec(v);
  ConvexSubproblem sub(p, spec, busy_point(p, s));
  const SubproblemSolution ours = InteriorPointMethod(ipm::IpmSettings{}).solve(SubproblemRequest{sub}, Budget{});
  ASSERT_TRUE(ours.usable()) << ours.status;
  const SubproblemSolution ref = solve_with_ipopt(sub, IpoptOptions{});
  ASSERT_TRUE(ref.usable()) << ref.status;
  // Both stop at a relative tolerance of about 1e-7..1e-8 on objectives of order 1..10.
  EXPECT_NEAR(ours.objective, ref.objective, 1e-5 * std::max(1.0, std::abs(ref.objective)));
  EXPECT_LE(ours.max_violation, 1e-7);

  const std::vector<double>& x = ours.solution.x;
  const std::vector<double>& lambda = ours.solution.constraint_multipliers;
  std::vector<double> xl, xu, gl, gu, c;
  sub.bounds(xl, xu, gl, gu);
  sub.objective_gradient(c);
  struct Rows : Sink {
    std::vector<double> g;
    std::vector<std::tuple<int, int, double>> jac;
    void value(int row, double v) override {
      if (row >= static_cast<int>(g.size())) g.resize(row + 1);
      g[row] = v;
    }
    void jacobian(int row, int col, double v) override { jac.emplace_back(row, col, v); }
  } rows;
  sub.traverse(x.data(), rows);
  std::vector<double> stationarity = c;
  for (const auto& [row, col, value] : rows.jac) stationarity[col] += lambda[row] * value;
  double lambda_max = 1;
  for (double l : lambda) lambda_max = std::max(lambda_max, std::abs(l));
  for (int j = 0; j < sub.num_variables(); ++j) {
    if (xl[j] == xu[j]) continue;  // fixed: its multiplier is free
    stationarity[j] += -ours.solution.bound_lower_multipliers[j] + ours.solution.bound_upper_multipliers[j];
    // Relative to the multipliers' size: the solver's scaled dual tolerance is 1e-8.
    EXPECT_NEAR(stationarity[j], 0.0, 1e-5 * lambda_max) << "variable " << j;
  }
  for (int r = 0; r < sub.num_constraints(); ++r) {
    const bool upper_only = gu[r] < 1e19 && gl[r] <= -1e19;
    if (!upper_only) continue;
    EXPECT_GE(lambda[r], -1e-9) << sub.row_name(r);
    // Complementarity: lambda (u - g) ~ 0 (the solver stops at products of 1e-7).
    EXPECT_LE(lambda[r] * (gu[r] - rows.g[r]), 1e-5) << sub.row_name(r);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Variants, SubproblemDerivatives,
    ::testing::Values(Variant{"fd_served", Duplex::FD, Goal::ServedPenalized, false, false, true, true},
                      Variant{"hd_served", Duplex::HD, Goal::ServedPenalized, false, false, true, true},
                      Variant{"fd_paper_split_dense_cache", Duplex::FD, Goal::ServedPenalized, false, false, false, false},
                      Variant{"fd_ratio", Duplex::FD, Goal::MinRatio, false, false, true, true},
                      Variant{"hd_throughput", Duplex::HD, Goal::ThroughputPenalized, false, false, true, true},
                      Variant{"fd_throughput", Duplex::FD, Goal::ThroughputPenalized, false, false, true, false},
                      Variant{"fd_fixed_trajectory", Duplex::FD, Goal::ServedPenalized, true, false, true, true},
                      Variant{"fd_fixed_resources", Duplex::FD, Goal::ServedPenalized, false, true, true, true},
                      Variant{"hd_fixed_resources_ratio", Duplex::HD, Goal::MinRatio, false, true, true, false}),
    [](const ::testing::TestParamInfo<Variant>& info) { return info.param.name; });

TEST(Subproblem, ExpansionPointIsFeasibleAndEveryApproximationIsTightThere) {
  // At the expansion point the inner approximations equal the true functions (IA property
  // (ii)), so the rows whose slack is tight by construction evaluate to 0 and none is violated.
  const Scenario s = small_instance(3, 10);
  for (Duplex d : {Duplex::FD, Duplex::HD}) {
    const ScaledProblem p = make_scaled_problem(s, d);
    SubproblemSpec spec;
    spec.active.assign(3, true);
    spec.ratio_set.assign(3, true);
    // The solver's start: straight line, shares 1/K, no bits yet, lambda = 0.
    Iterate point = busy_point(p, s);
    const auto line = straight_line(s);
    for (int n = 0; n < p.num_slots; ++n) point.q[n] = {line[n].x / p.altitude_m, line[n].y / p.altitude_m};
    for (auto& row : point.r1) std::fill(row.begin(), row.end(), 0.0);
    for (auto& row : point.r2) std::fill(row.begin(), row.end(), 0.0);
    point.lambda.assign(3, 0.0);
    ConvexSubproblem sub(p, spec, point);
    std::vector<double> xl, xu, gl, gu;
    sub.bounds(xl, xu, gl, gu);
    struct Check : Sink {
      std::vector<double> g;
      std::vector<std::string> family;
      void value(int row, double v) override {
        if (row >= static_cast<int>(g.size())) g.resize(row + 1);
        g[row] = v;
      }
      void row_bounds(int row, double, double, const char* f) override {
        if (row >= static_cast<int>(family.size())) family.resize(row + 1);
        family[row] = f;
      }
    } c;
    sub.traverse(sub.starting_point().data(), c);
    for (int row = 0; row < sub.num_constraints(); ++row) {
      // 1e-9 absolute: the rows are O(1..1000) and computed in double precision.
      EXPECT_LE(c.g[row], gu[row] + 1e-9) << c.family[row];
      EXPECT_GE(c.g[row], gl[row] - 1e-9) << c.family[row];
      const std::string f = c.family[row];
      if (f == "distance" || f == "uplink-phi" || f == "downlink-phi" || f == "interference") {
        EXPECT_NEAR(c.g[row], 0.0, 1e-9 * std::max(1.0, std::abs(gu[row]))) << f << " row " << row << " not tight at the expansion point";
      }
    }
  }
}

TEST(Subproblem, RowNamesSayTheFamilyTheDeviceAndTheSlot) {
  // row_name is what a failing row is reported by: the family with the 1-based device and slot.
  const Scenario s = small_instance(3, 10);
  const ScaledProblem p = make_scaled_problem(s, Duplex::FD);
  SubproblemSpec spec;
  spec.active.assign(3, true);
  spec.ratio_set.assign(3, true);
  ConvexSubproblem sub(p, spec, busy_point(p, s));
  // Row 0 is device 1's first uplink slot: its distance row.
  const int first_uplink_slot = p.windows[0].uplink_first;
  EXPECT_EQ(sub.row_name(0), "distance[k=1,n=" + std::to_string(first_uplink_slot) + "] (row 0)");
  EXPECT_EQ(sub.row_name(1), "uplink-phi[k=1,n=" + std::to_string(first_uplink_slot) + "] (row 1)");
  bool speed = false, collect = false, cache = false;
  for (int r = 0; r < sub.num_constraints(); ++r) {
    const std::string name = sub.row_name(r);
    speed = speed || name.rfind("speed[n=", 0) == 0;
    collect = collect || name.rfind("collect-cap[k=", 0) == 0;
    cache = cache || name.rfind("cache-running-sum[n=", 0) == 0;
  }
  EXPECT_TRUE(speed && collect && cache);
}

}  // namespace
