// The interior-point method (src/ipm) on programs whose answers are known by hand, and its
// sparse LDL^T on matrices whose solutions can be checked.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <functional>
#include <random>

#include "ipm/interior_point.hpp"
#include "ipm/quasidefinite_ldl.hpp"

namespace {

using namespace uavrelay::ipm;

// A program given by lambdas: rows(x) -> g, jacobian(x) -> values in pattern order, and the
// weighted Hessian sum_i w_i Hess g_i in pattern order.
struct LambdaProgram : ConvexProgram {
  ProgramShape s;
  std::function<void(const double*, double*)> g;
  std::function<void(const double*, double*)> jac;
  std::function<void(const double*, const double*, double*)> hess;
  const ProgramShape& shape() const override { return s; }
  bool rows(const double* x, double* out) const override {
    g(x, out);
    for (int i = 0; i < s.num_rows; ++i)
      if (!std::isfinite(out[i])) return false;
    return true;
  }
  bool derivatives(const double* x, const double* w, double* out, double* j, double* h) const override {
    g(x, out);
    jac(x, j);
    for (std::size_t e = 0; e < s.hessian_rows.size(); ++e) h[e] = 0;
    if (hess) hess(x, w, h);
    return true;
  }
};

constexpr double kInf = 1e20;

// min -x - y  s.t.  x^2 + y^2 <= 1: the optimum is x = y = 1/sqrt(2), objective -sqrt(2).
LambdaProgram disc_program() {
  LambdaProgram p;
  p.s.num_variables = 2;
  p.s.num_rows = 1;
  p.s.cost = {-1, -1};
  p.s.x_lower = {-kInf, -kInf};
  p.s.x_upper = {kInf, kInf};
  p.s.row_lower = {-kInf};
  p.s.row_upper = {1};
  p.s.jacobian_rows = {0, 0};
  p.s.jacobian_cols = {0, 1};
  p.s.hessian_rows = {0, 1};
  p.s.hessian_cols = {0, 1};
  p.g = [](const double* x, double* g) { g[0] = x[0] * x[0] + x[1] * x[1]; };
  p.jac = [](const double* x, double* j) { j[0] = 2 * x[0]; j[1] = 2 * x[1]; };
  p.hess = [](const double*, const double* w, double* h) { h[0] = 2 * w[0]; h[1] = 2 * w[0]; };
  return p;
}

TEST(InteriorPoint, DiscProgramReachesItsClosedFormOptimum) {
  const LambdaProgram p = disc_program();
  const IpmResult r = solve(p, {0.0, 0.0}, IpmSettings{});
  ASSERT_EQ(r.status, IpmStatus::Solved) << r.message;
  // Tolerance 1e-6: the solver stops at scaled residuals and complementarity of 1e-8.
  EXPECT_NEAR(r.x[0], 1 / std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(r.x[1], 1 / std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(r.objective, -std::sqrt(2.0), 1e-6);
  // KKT at the answer: c + lambda * grad g = 0 with lambda = 1/sqrt(2) >= 0.
  EXPECT_NEAR(r.row_multipliers[0], 1 / std::sqrt(2.0), 1e-5);
  EXPECT_LE(r.max_violation, 1e-8);
  EXPECT_GT(r.iterations, 0);
  EXPECT_EQ(static_cast<int>(r.history.size()), r.iterations + 1);
}

TEST(InteriorPoint, StartOutsideTheFeasibleSetStillConverges) {
  const LambdaProgram p = disc_program();
  const IpmResult r = solve(p, {5.0, -3.0}, IpmSettings{});
  ASSERT_EQ(r.status, IpmStatus::Solved) << r.message;
  EXPECT_NEAR(r.objective, -std::sqrt(2.0), 1e-6);
}

// min x1 + 2 x2 + 3 x3  s.t.  x1 + x2 + x3 = 1 (equality), 0.2 <= x2 + x3 <= 5 (two-sided),
// x >= 0, x3 fixed at 0.1: the optimum puts 0.1 on x2 (to reach 0.2) and 0.8 on x1.
TEST(InteriorPoint, LinearProgramWithEqualityTwoSidedRowAndFixedVariable) {
  LambdaProgram p;
  p.s.num_variables = 3;
  p.s.num_rows = 2;
  p.s.cost = {1, 2, 3};
  p.s.x_lower = {0, 0, 0.1};
  p.s.x_upper = {kInf, kInf, 0.1};
  p.s.row_lower = {1, 0.2};
  p.s.row_upper = {1, 5};
  p.s.jacobian_rows = {0, 0, 0, 1, 1};
  p.s.jacobian_cols = {0, 1, 2, 1, 2};
  p.g = [](const double* x, double* g) { g[0] = x[0] + x[1] + x[2]; g[1] = x[1] + x[2]; };
  p.jac = [](const double*, double* j) { for (int e = 0; e < 5; ++e) j[e] = 1; };
  const IpmResult r = solve(p, {0.3, 0.3, 0.3}, IpmSettings{});
  ASSERT_EQ(r.status, IpmStatus::Solved) << r.message;
  EXPECT_NEAR(r.x[0], 0.8, 1e-6);
  EXPECT_NEAR(r.x[1], 0.1, 1e-6);
  EXPECT_DOUBLE_EQ(r.x[2], 0.1);  // fixed: eliminated, never moved
  EXPECT_NEAR(r.objective, 0.8 + 0.2 + 0.3, 1e-6);
}

// min x  s.t.  ln(x) >= 0.5 (a concave row with a lower bound), x >= 1e-3 keeps ln defined:
// the optimum is x = e^0.5.
TEST(InteriorPoint, ConcaveRowWithALowerBound) {
  LambdaProgram p;
  p.s.num_variables = 1;
  p.s.num_rows = 1;
  p.s.cost = {1};
  p.s.x_lower = {1e-3};
  p.s.x_upper = {kInf};
  p.s.row_lower = {0.5};
  p.s.row_upper = {kInf};
  p.s.jacobian_rows = {0};
  p.s.jacobian_cols = {0};
  p.s.hessian_rows = {0};
  p.s.hessian_cols = {0};
  p.g = [](const double* x, double* g) { g[0] = std::log(x[0]); };
  p.jac = [](const double* x, double* j) { j[0] = 1 / x[0]; };
  p.hess = [](const double* x, const double* w, double* h) { h[0] = -w[0] / (x[0] * x[0]); };
  const IpmResult r = solve(p, {0.5}, IpmSettings{});
  ASSERT_EQ(r.status, IpmStatus::Solved) << r.message;
  EXPECT_NEAR(r.x[0], std::exp(0.5), 1e-6);
  // Ipopt's sign convention: the multiplier of an active lower row is <= 0.
  EXPECT_LT(r.row_multipliers[0], 0);
}

// x^2 + y^2 <= 1 and x + y >= 3 have no common point: the solver must not claim a solution.
TEST(InteriorPoint, InfeasibleProgramIsReportedAsSuch) {
  LambdaProgram p = disc_program();
  p.s.num_rows = 2;
  p.s.row_lower = {-kInf, 3};
  p.s.row_upper = {1, kInf};
  p.s.jacobian_rows = {0, 0, 1, 1};
  p.s.jacobian_cols = {0, 1, 0, 1};
  p.g = [](const double* x, double* g) { g[0] = x[0] * x[0] + x[1] * x[1]; g[1] = x[0] + x[1]; };
  p.jac = [](const double* x, double* j) { j[0] = 2 * x[0]; j[1] = 2 * x[1]; j[2] = 1; j[3] = 1; };
  const IpmResult r = solve(p, {0.0, 0.0}, IpmSettings{});
  EXPECT_EQ(r.status, IpmStatus::Infeasible) << to_string(r.status) << ": " << r.message;
  EXPECT_GT(r.max_violation, 1e-3);
}

// min -x - y  s.t.  x - y <= 1, x, y >= 0: the objective falls without bound along x = y.
TEST(InteriorPoint, UnboundedProgramIsReportedAsSuch) {
  LambdaProgram p;
  p.s.num_variables = 2;
  p.s.num_rows = 1;
  p.s.cost = {-1, -1};
  p.s.x_lower = {0, 0};
  p.s.x_upper = {kInf, kInf};
  p.s.row_lower = {-kInf};
  p.s.row_upper = {1};
  p.s.jacobian_rows = {0, 0};
  p.s.jacobian_cols = {0, 1};
  p.g = [](const double* x, double* g) { g[0] = x[0] - x[1]; };
  p.jac = [](const double*, double* j) { j[0] = 1; j[1] = -1; };
  IpmSettings settings;
  settings.max_iterations = 500;
  const IpmResult r = solve(p, {1.0, 1.0}, settings);
  EXPECT_EQ(r.status, IpmStatus::Unbounded) << to_string(r.status) << ": " << r.message;
}

TEST(InteriorPoint, IterationLimitIsReportedWithTheLastPoint) {
  const LambdaProgram p = disc_program();
  IpmSettings settings;
  settings.max_iterations = 2;
  settings.acceptable_tolerance = 1e-30;  // no early "acceptable" verdict
  const IpmResult r = solve(p, {0.0, 0.0}, settings);
  EXPECT_EQ(r.status, IpmStatus::IterationLimit);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(r.x.size(), 2u);
}

// The caller's stop flag ends the solve at the next check (here set during the third Newton
// step's evaluations) with status Interrupted and the last iterate; it used to be read only
// between SCA iterations, so one subproblem of minutes held Ctrl-C.
TEST(InteriorPoint, StopFlagEndsTheSolveWithinANewtonStep) {
  LambdaProgram p = disc_program();
  std::atomic<bool> stop{false};
  int evaluations = 0;
  const auto rows = p.g;
  p.g = [&](const double* x, double* g) {
    rows(x, g);
    if (++evaluations == 6) stop = true;
  };
  IpmSettings settings;
  settings.stop = &stop;
  const IpmResult r = solve(p, {0.0, 0.0}, settings);
  EXPECT_EQ(r.status, IpmStatus::Interrupted) << r.message;
  EXPECT_LE(r.iterations, 4);
  ASSERT_EQ(r.x.size(), 2u);
  EXPECT_TRUE(std::isfinite(r.x[0]) && std::isfinite(r.x[1]));
  // Set before the call: no Newton step at all.
  evaluations = 0;
  const IpmResult at_once = solve(p, {0.0, 0.0}, settings);
  EXPECT_EQ(at_once.status, IpmStatus::Interrupted);
  EXPECT_EQ(at_once.iterations, 0);
}

// Rows that cannot be evaluated at the start (NaN) end the solve at once with the reason, and
// the result is whole: it used to read the bound multipliers before they existed (a crash).
TEST(InteriorPoint, RowsNotFiniteAtTheStartIsAnEvaluationFailure) {
  // Like the model's programs, its derivatives() fails where the rows are not finite.
  struct NotFiniteProgram : LambdaProgram {
    bool derivatives(const double* x, const double* w, double* out, double* j, double* h) const override {
      LambdaProgram::derivatives(x, w, out, j, h);
      return std::isfinite(out[0]);
    }
  } p;
  static_cast<LambdaProgram&>(p) = disc_program();
  p.s.x_lower = {0, 0};
  p.g = [](const double*, double* g) { g[0] = std::nan(""); };
  const IpmResult r = solve(p, {0.5, 0.5}, IpmSettings{});
  EXPECT_EQ(r.status, IpmStatus::EvaluationFailure) << r.message;
  EXPECT_NE(r.message.find("not finite at the start"), std::string::npos) << r.message;
  ASSERT_EQ(r.lower_bound_multipliers.size(), 2u);
  EXPECT_EQ(r.lower_bound_multipliers[0], 0.0);
}

// The disc program with bounds 0 <= x, y <= 2 and the cost (-1, -w): its optimum is
// (1, w) / sqrt(1 + w^2), inside the box, with the row multiplier sqrt(1 + w^2) / 2.
LambdaProgram tilted_disc(double w) {
  LambdaProgram p = disc_program();
  p.s.cost = {-1, -w};
  p.s.x_lower = {0, 0};
  p.s.x_upper = {2, 2};
  return p;
}

// A warm start from the solution of a nearby program (what the SCA hands the next subproblem)
// reaches the new optimum in fewer Newton steps than the cold start from the same point.
TEST(InteriorPoint, WarmStartFromANearbySolutionTakesFewerSteps) {
  const IpmResult before = solve(tilted_disc(1.0), {0.5, 0.5}, IpmSettings{});
  ASSERT_EQ(before.status, IpmStatus::Solved) << before.message;
  const LambdaProgram next = tilted_disc(1.1);
  const IpmWarmStart warm{before.row_multipliers, before.lower_bound_multipliers, before.upper_bound_multipliers};
  const IpmResult cold = solve(next, before.x, IpmSettings{});
  const IpmResult warmed = solve(next, before.x, IpmSettings{}, &warm);
  ASSERT_EQ(cold.status, IpmStatus::Solved) << cold.message;
  ASSERT_EQ(warmed.status, IpmStatus::Solved) << warmed.message;
  const double norm = std::sqrt(1 + 1.1 * 1.1);
  // Tolerance 1e-6: both stop at scaled residuals and complementarity of 1e-8.
  EXPECT_NEAR(warmed.x[0], 1 / norm, 1e-6);
  EXPECT_NEAR(warmed.x[1], 1.1 / norm, 1e-6);
  EXPECT_NEAR(warmed.row_multipliers[0], norm / 2, 1e-5);
  EXPECT_LT(warmed.iterations, cold.iterations);
  // warm_max_iterations bounds a warm start only: the caller then solves cold.
  IpmSettings capped;
  capped.warm_max_iterations = 1;
  capped.acceptable_tolerance = 1e-30;  // no early "acceptable" verdict
  const IpmResult stopped = solve(next, before.x, capped, &warm);
  EXPECT_EQ(stopped.status, IpmStatus::IterationLimit);
  EXPECT_EQ(stopped.iterations, 1);
  EXPECT_EQ(solve(next, before.x, capped).iterations, cold.iterations);
}

// Multipliers of another program's size are no warm start: the solve is the cold one, step for
// step; non-finite multipliers count as zero and the solve still converges.
TEST(InteriorPoint, AWarmStartThatDoesNotFitIsIgnored) {
  const LambdaProgram p = tilted_disc(1.0);
  const IpmResult cold = solve(p, {0.5, 0.5}, IpmSettings{});
  const IpmWarmStart other_size{{1.0, 2.0}, {0.0, 0.0}, {0.0, 0.0}};
  const IpmResult ignored = solve(p, {0.5, 0.5}, IpmSettings{}, &other_size);
  ASSERT_EQ(ignored.status, IpmStatus::Solved) << ignored.message;
  EXPECT_EQ(ignored.iterations, cold.iterations);
  EXPECT_EQ(ignored.x, cold.x);
  const double nan = std::nan("");
  const IpmWarmStart not_finite{{nan}, {nan, 1.0}, {nan, nan}};
  const IpmResult from_nan = solve(p, {0.5, 0.5}, IpmSettings{}, &not_finite);
  ASSERT_EQ(from_nan.status, IpmStatus::Solved) << from_nan.message;
  EXPECT_NEAR(from_nan.objective, -std::sqrt(2.0), 1e-6);
}

// A random quasi-definite matrix [[A, B^T], [B, -C]] (A, C diagonally dominant positive):
// the factor solves it to rounding, and A x recomputes the right-hand side.
TEST(QuasiDefiniteLdl, SolvesARandomQuasiDefiniteSystem) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n1 = 40, n2 = 25, dim = n1 + n2;
  std::vector<int> rows, cols;
  std::vector<double> vals;
  for (int i = 0; i < dim; ++i) {
    rows.push_back(i);
    cols.push_back(i);
    vals.push_back(i < n1 ? 10.0 : -10.0);
  }
  for (int t = 0; t < 200; ++t) {
    const int i = static_cast<int>(rng() % dim), j = static_cast<int>(rng() % dim);
    rows.push_back(std::min(i, j));
    cols.push_back(std::max(i, j));
    // Off-diagonal entries inside a block stay small so that the blocks stay definite.
    const bool same_block = (i < n1) == (j < n1);
    vals.push_back(same_block ? 0.05 * u(rng) : u(rng));
  }
  QuasiDefiniteLdl ldl;
  ldl.analyze(dim, rows, cols);
  std::vector<double> slots(ldl.num_slots(), 0.0);
  for (std::size_t e = 0; e < vals.size(); ++e)
    slots[ldl.slot_of_entry()[e]] += vals[e];
  std::vector<int> signs(dim, 1);
  for (int i = n1; i < dim; ++i) signs[i] = -1;
  ldl.set_pivot_signs(signs);
  int replaced = -1;
  ASSERT_TRUE(ldl.factor(slots, 1e-13, 1e-8, replaced));
  EXPECT_EQ(replaced, 0);  // a well-conditioned quasi-definite matrix needs no help
  std::vector<double> x_true(dim), b(dim), x(dim), back(dim);
  for (double& v : x_true) v = u(rng);
  ldl.multiply(slots, x_true.data(), b.data());
  x = b;
  ldl.solve(x.data());
  for (int i = 0; i < dim; ++i) EXPECT_NEAR(x[i], x_true[i], 1e-10);
  ldl.multiply(slots, x.data(), back.data());
  for (int i = 0; i < dim; ++i) EXPECT_NEAR(back[i], b[i], 1e-10);
  EXPECT_GE(ldl.factor_nonzeros(), 0);
  // A stop check that says stop ends the factorization (and an analysis) early, and says so.
  ldl.set_stop_check([] { return true; });
  EXPECT_FALSE(ldl.factor(slots, 1e-13, 1e-8, replaced));
  EXPECT_TRUE(ldl.stopped());
  QuasiDefiniteLdl stopped;
  stopped.set_stop_check([] { return true; });
  EXPECT_FALSE(stopped.analyze(dim, rows, cols));
  EXPECT_TRUE(stopped.stopped());
}

}  // namespace
