// The approximating functions of the inner approximation (Lemmas 2-3, Appendix C, (36), (46))
// against the true functions: on the right side of them at random points, equal with equal
// gradient at the expansion point. Plus Lemma 1 by quadrature for Rayleigh fading.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "sca/bounds.hpp"
#include "uavrelay/channel.hpp"

namespace {

using namespace uavrelay::sca::bounds;

// Uniform in [lo, hi] on a log scale: the bounds must hold over many orders of magnitude.
double log_uniform(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  return std::exp(u(rng));
}

// Central difference of f along coordinate i at x (step relative to |x_i|).
double partial(const std::function<double(const std::vector<double>&)>& f, std::vector<double> x, int i) {
  const double h = 1e-6 * std::abs(x[i]);  // relative: the coordinates span 1e-4..1e5
  x[i] += h;
  const double up = f(x);
  x[i] -= 2 * h;
  return (up - f(x)) / (2 * h);
}

// Checks bound(x; x0) against truth(x): `below` = bound <= truth everywhere; equality and
// equal gradients at x = x0.
void check_bound(const char* name, const std::function<double(const std::vector<double>&)>& truth,
                 const std::function<double(const std::vector<double>&, const std::vector<double>&)>& bound,
                 bool below, int dims, double lo, double hi,
                 const std::function<double(const std::vector<double>&)>& term_scale) {
  std::mt19937_64 rng(12345);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<double> x0(dims), x(dims);
    for (int i = 0; i < dims; ++i) {
      x0[i] = log_uniform(rng, lo, hi);
      // Points near and far from the expansion point.
      x[i] = trial % 2 ? log_uniform(rng, lo, hi) : x0[i] * log_uniform(rng, 0.5, 2.0);
    }
    const double t = truth(x), b = bound(x, x0);
    // Rounding only: the bounds add and cancel terms as large as term_scale(x0) (e.g. x0/z0 in
    // Lemma 2), so double precision gives ~1e-16 of that; 1e-13 of it is the slack.
    const double slack = 1e-13 * std::max({1.0, std::abs(t), std::abs(b), term_scale(x0)});
    if (below) {
      ASSERT_LE(b, t + slack) << name << " trial " << trial;
    } else {
      ASSERT_GE(b, t - slack) << name << " trial " << trial;
    }
    // Tight at the expansion point.
    const double t0 = truth(x0), b0 = bound(x0, x0);
    ASSERT_NEAR(b0, t0, 1e-13 * std::max({1.0, std::abs(t0), term_scale(x0)})) << name << " trial " << trial;
    // Same gradient there: central differences, error O(h^2) ~ 1e-12 relative, so 1e-6 is ample.
    if (trial % 10 == 0) {
      for (int i = 0; i < dims; ++i) {
        const double gt = partial(truth, x0, i);
        const double gb = partial([&](const std::vector<double>& y) { return bound(y, x0); }, x0, i);
        // Central differences: truncation O(h^2) plus rounding of the bound's large terms,
        // ~1e-16 * term_scale / h with h = 1e-6 |x0_i|.
        const double rounding = 1e-13 * std::max(1.0, term_scale(x0)) / (1e-6 * std::abs(x0[i]));
        ASSERT_NEAR(gb, gt, 1e-6 * std::max(1.0, std::abs(gt)) + rounding) << name << " d/dx" << i << " trial " << trial;
      }
    }
  }
}

TEST(ScaBounds, SqrtProductUpperIsAboveAndTight) {
  check_bound("sqrt_product_upper", [](const auto& v) { return std::sqrt(v[0] * v[1]); },
              [](const auto& v, const auto& v0) { return sqrt_product_upper(v[0], v[1], v0[0], v0[1]); }, false, 2,
              1e-3, 1e3,
              [](const auto& v0) { return v0[0] + v0[1]; });
}

TEST(ScaBounds, ProductUpperIsAboveAndTight) {
  check_bound("product_upper", [](const auto& v) { return v[0] * v[1]; },
              [](const auto& v, const auto& v0) { return product_upper(v[0], v[1], v0[0], v0[1]); }, false, 2, 1e-3,
              1e3, [](const auto& v0) { return v0[0] * v0[1]; });
}

TEST(ScaBounds, LogRatio3LowerIsBelowAndTight) {
  check_bound("log_ratio3_lower", [](const auto& v) { return std::log1p(v[0] / (v[1] * v[2])); },
              [](const auto& v, const auto& v0) {
                return log_ratio3_lower(v[0], v[1], v[2], v0[0], v0[1], v0[2]);
              },
              true, 3, 1e-2, 1e4, [](const auto& v0) { return v0[0] / (v0[1] * v0[2]); });
}

TEST(ScaBounds, LogRatio2LowerIsBelowAndTight) {
  check_bound("log_ratio2_lower", [](const auto& v) { return std::log1p(v[0] / v[1]); },
              [](const auto& v, const auto& v0) { return log_ratio2_lower(v[0], v[1], v0[0], v0[1]); }, true, 2, 1e-3,
              1e5, [](const auto& v0) { return v0[0] / v0[1]; });
}

TEST(ScaBounds, ProductLowerIsBelowAndTightForAnySplitScale) {
  for (double b : {1.0, 0.05, 3.0, 40.0}) {
    check_bound("product_lower", [](const auto& v) { return v[0] * v[1]; },
                [b](const auto& v, const auto& v0) { return product_lower(v[0], v[1], v0[0], v0[1], b); }, true, 2,
                1e-4, 1e3, [b](const auto& v0) { return std::pow(b * v0[0] + v0[1] / b, 2); });
  }
}

TEST(ScaBounds, BalancedSplitIsTighterNearTheExpansionPoint) {
  // With a0 = 0.05 and phi0 = 200 (typical), moving phi by 10 Mbit/s: the paper's split (b = 1)
  // loses (dphi)^2/4 = 25, the balanced one (b^2 = phi0/a0) loses 25 / b^2 = 0.00625.
  const double a0 = 0.05, phi0 = 200, phi = 210;
  const double exact = a0 * phi;
  const double paper = product_lower(a0, phi, a0, phi0, 1.0);
  const double balanced = product_lower(a0, phi, a0, phi0, std::sqrt(phi0 / a0));
  EXPECT_NEAR(exact - paper, 25.0, 1e-9);
  EXPECT_NEAR(exact - balanced, 25.0 * a0 / phi0, 1e-9);
}

TEST(ScaBounds, PenaltyLinearizationIsBelowTheConvexPenalty) {
  check_bound("penalty_lower", [](const auto& v) { return v[0] * (v[0] - 1.0); },
              [](const auto& v, const auto& v0) { return penalty_lower(v[0], v0[0]); }, true, 1, 1e-3, 1.0,
              [](const auto&) { return 1.0; });
}

TEST(ScaBounds, Lemma1HoldsForRayleighByQuadrature) {
  // E[log2(1 + c Z)], Z ~ Exp(1) (|h|^2 under Rayleigh), against the planning rate
  // log2(1 + e^-gamma c). Midpoint rule on z = -ln(u), u in (0, 1): 200000 points give an
  // error far below the gap (which is >= 1e-3 bit for these c).
  for (double c : {0.1, 1.0, 10.0, 1e3, 1e5}) {
    const int m = 200000;
    double mean = 0;
    for (int i = 0; i < m; ++i) {
      const double u = (i + 0.5) / m;
      mean += std::log2(1.0 + c * -std::log(u));
    }
    mean /= m;
    const double planning = std::log2(1.0 + std::exp(-uavrelay::kEulerGamma) * c);
    EXPECT_GT(mean, planning) << "c = " << c;
    // And the bound is not loose by more than Jensen's gap allows for log2(1 + e^x): < 1 bit.
    EXPECT_LT(mean - planning, 1.0) << "c = " << c;
  }
}

}  // namespace
