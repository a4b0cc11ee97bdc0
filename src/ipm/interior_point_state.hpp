// The interior-point method's working state (class InteriorPoint) and its small helpers,
// shared by interior_point.cpp (setup, evaluation, the KKT system) and interior_point_run.cpp
// (the stages of one solve). Private to src/ipm/.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "ipm/interior_point.hpp"
#include "ipm/quasidefinite_ldl.hpp"

namespace uavrelay::ipm::detail {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
inline bool finite_bound(double v) { return std::abs(v) < kInfinity; }
inline double inf_norm(const std::vector<double>& v) {
  double m = 0;
  for (double e : v) m = std::max(m, std::abs(e));
  return m;
}

// Largest step in (0, 1] keeping v + alpha dv >= (1 - tau) v for every component.
inline double step_to_boundary(const std::vector<double>& v, const std::vector<double>& dv, double tau, double alpha) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (dv[i] < 0) alpha = std::min(alpha, -tau * v[i] / dv[i]);
  return alpha;
}

class InteriorPoint {
 public:
  InteriorPoint(const ConvexProgram& program, const IpmSettings& settings)
      : program_(program), shape_(program.shape()), settings_(settings) {
    ldl_.set_stop_check([this] { return must_stop(); });
  }

  IpmResult run(const std::vector<double>& x0, const IpmWarmStart* warm);

 private:
  struct Inequality { int row; double sign, bound, scale; };
  struct Equality { int row; double bound, scale; };
  // A Jacobian entry's coefficient in one scaled row of the KKT matrix.
  struct JacobianUse { int entry, free_var, constraint; double factor; int slot; };

  void classify(const std::vector<double>& x0);
  void scale_rows();
  bool analyze();  // false: stopped (must_stop)
  bool evaluate(bool with_derivatives);
  void residuals();
  bool factor(double& regularization);
  // Newton direction for complementarity targets cs (S y), cl (L z_L), cu (U z_U).
  void direction(const std::vector<double>& cs, const std::vector<double>& cl, const std::vector<double>& cu);
  double mean_complementarity() const;
  double largest_complementarity() const;
  double unscaled_violation(const std::vector<double>& g) const;
  void fill_result(IpmResult& result) const;
  // The caller's stop flag is set, or the time limit has passed: what the long stages (the
  // start, a factorization, the refinement, the line search) test between their parts.
  bool must_stop() const;
  bool stop_requested() const { return settings_.stop != nullptr && settings_.stop->load(std::memory_order_relaxed); }

  // The stages of run(), as Clarabel's solve() reads.
  // What carries over from one Newton step to the next.
  struct Loop {
    double regularization = 0;
    double barrier = 0;         // the barrier parameter mu of the monotone strategy
    double penalty = 1.0;       // the merit function's weight of the row residuals
    double start_objective = 0;
    double slowest_step = 0;    // seconds
    int stalled = 0;            // steps in a row of length ~0
  };
  const char* initialize(const std::vector<double>& x0, const IpmWarmStart* warm);  // nullptr, or why the start failed
  // The warm start's slacks and multipliers (h_, slack_l_, slack_u_ evaluated).
  void warm_multipliers(const IpmWarmStart& warm);
  bool terminated(int it, const IpmIteration& rec, double elapsed_s, const Loop& loop, IpmResult& result) const;
  double predictor_corrector_direction(double mu, double& barrier);
  void update_barrier(double& barrier) const;
  double barrier_direction(double mu, double& barrier);
  void step_lengths(double barrier, double& ap, double& ad) const;
  bool line_search(double merit_barrier, double& penalty, double& ap);
  void take_dual_step(double ap, double ad);
  void accept_if_close(IpmResult& result) const;

  const ConvexProgram& program_;
  const ProgramShape& shape_;
  const IpmSettings& settings_;
  int nf_ = 0, mi_ = 0, me_ = 0, dim_ = 0, complementarity_pairs_ = 0;
  std::vector<int> free_of_var_, var_of_free_;
  std::vector<Inequality> ineq_;
  std::vector<Equality> eq_;
  std::vector<JacobianUse> jac_uses_;
  std::vector<int> hess_slot_;
  std::vector<char> has_lower_, has_upper_;
  double cost_scale_ = 1;
  QuasiDefiniteLdl ldl_;
  std::vector<double> kkt_, rhs_;
  std::vector<double> refine_solution_, refine_residual_, refine_product_, refine_best_;  // direction()
  double dual_regularization_ = 0, last_regularization_ = 0, linear_residual_ = 0;
  int regularized_pivots_ = 0;
  // The iterate.
  std::vector<double> x_, s_, y_, w_, zl_, zu_;
  // Evaluations at x_ and the residuals.
  std::vector<double> g_, jac_, hess_, row_weights_, h_, e_, rd_, rp_i_, slack_l_, slack_u_;
  // The direction.
  std::vector<double> dx_, ds_, dy_, dw_, dzl_, dzu_;
  // Work space of the stages: complementarity targets, the predictor, the line search's start.
  std::vector<double> cs_, cl_, cu_, dx_aff_, ds_aff_, dy_aff_, dzl_aff_, dzu_aff_, x_trial_, g_saved_;
  double primal_residual_ = 0, dual_residual_ = 0;
  double evaluate_s_ = 0, factor_s_ = 0, analyze_s_ = 0;
  Clock::time_point started_ = Clock::now();
  bool stopped_ = false;  // a stage ended early by must_stop()
  bool warm_ = false;     // started from an IpmWarmStart
};

}  // namespace uavrelay::ipm::detail
