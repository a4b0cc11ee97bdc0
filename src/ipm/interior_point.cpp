// The primal-dual interior-point method of interior_point.hpp.
//
// Internally every row becomes scaled inequalities h_i(x) = sign_i (g_r(x) - b_i) d_i <= 0
// with slacks s_i >= 0 (h + s = 0) and multipliers y_i >= 0, or scaled equalities
// E_e(x) = (g_r(x) - b_e) d_e = 0 with free multipliers w_e; the bounds of the free variables
// carry multipliers z_L, z_U >= 0. The perturbed KKT conditions solved by Newton's method are
//   c d_f + J_h^T y + J_E^T w - z_L + z_U = 0,   h + s = 0,   E = 0,
//   S y = sigma mu,   (x - x_L) z_L = sigma mu,   (x_U - x) z_U = sigma mu.
#include "ipm/interior_point.hpp"

#include "ipm/interior_point_state.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace uavrelay::ipm {

const char* to_string(IpmStatus status) {
  switch (status) {
    case IpmStatus::Solved: return "Solved";
    case IpmStatus::SolvedAcceptable: return "Solved_To_Acceptable_Level";
    case IpmStatus::IterationLimit: return "Iteration_Limit";
    case IpmStatus::TimeLimit: return "Time_Limit";
    case IpmStatus::Interrupted: return "Interrupted";
    case IpmStatus::Infeasible: return "Infeasible";
    case IpmStatus::Unbounded: return "Unbounded";
    case IpmStatus::NumericalFailure: return "Numerical_Failure";
    case IpmStatus::EvaluationFailure: return "Evaluation_Failure";
  }
  return "?";
}
namespace detail {

void InteriorPoint::classify(const std::vector<double>& x0) {
  const int n = shape_.num_variables;
  free_of_var_.assign(n, -1);
  var_of_free_.clear();
  x_.assign(n, 0.0);
  for (int j = 0; j < n; ++j) {
    const double lo = shape_.x_lower[j], hi = shape_.x_upper[j];
    double v = j < static_cast<int>(x0.size()) && std::isfinite(x0[j]) ? x0[j] : 0.0;
    if (finite_bound(lo) && finite_bound(hi) && hi - lo <= 1e-14 * std::max(1.0, std::abs(lo))) {
      x_[j] = lo;  // fixed: eliminated
      continue;
    }
    free_of_var_[j] = static_cast<int>(var_of_free_.size());
    var_of_free_.push_back(j);
    const bool l = finite_bound(lo), u = finite_bound(hi);
    if (l) v = std::max(v, lo);
    if (u) v = std::min(v, hi);
    // Ipopt's push: p = min(kappa max(1, |bound|), kappa (hi - lo)).
    const double k = settings_.bound_push;
    const double width = l && u ? hi - lo : std::numeric_limits<double>::infinity();
    if (l) v = std::max(v, lo + std::min(k * std::max(1.0, std::abs(lo)), k * width));
    if (u) v = std::min(v, hi - std::min(k * std::max(1.0, std::abs(hi)), k * width));
    x_[j] = v;
  }
  nf_ = static_cast<int>(var_of_free_.size());
  has_lower_.assign(nf_, 0);
  has_upper_.assign(nf_, 0);
  for (int f = 0; f < nf_; ++f) {
    has_lower_[f] = finite_bound(shape_.x_lower[var_of_free_[f]]);
    has_upper_[f] = finite_bound(shape_.x_upper[var_of_free_[f]]);
  }
  ineq_.clear();
  eq_.clear();
  for (int r = 0; r < shape_.num_rows; ++r) {
    const double lo = shape_.row_lower[r], hi = shape_.row_upper[r];
    const bool l = finite_bound(lo), u = finite_bound(hi);
    if (l && u && hi - lo <= 1e-14 * std::max(1.0, std::abs(lo))) {
      eq_.push_back({r, lo, 1.0});
      continue;
    }
    if (u) ineq_.push_back({r, 1.0, hi, 1.0});
    if (l) ineq_.push_back({r, -1.0, lo, 1.0});
  }
  mi_ = static_cast<int>(ineq_.size());
  me_ = static_cast<int>(eq_.size());
  dim_ = nf_ + mi_ + me_;
  complementarity_pairs_ = mi_;
  for (int f = 0; f < nf_; ++f) complementarity_pairs_ += has_lower_[f] + has_upper_[f];
}

// Row d_i = min(1, max_row_gradient / max_j |dg_i/dx_j|) at the start, as Ipopt's
// gradient-based scaling; the objective likewise.
void InteriorPoint::scale_rows() {
  std::vector<double> largest(shape_.num_rows, 0.0);
  for (std::size_t e = 0; e < shape_.jacobian_rows.size(); ++e)
    if (free_of_var_[shape_.jacobian_cols[e]] >= 0)
      largest[shape_.jacobian_rows[e]] = std::max(largest[shape_.jacobian_rows[e]], std::abs(jac_[e]));
  auto scale_of = [&](double m) { return m > settings_.max_row_gradient ? settings_.max_row_gradient / m : 1.0; };
  for (Inequality& q : ineq_) q.scale = scale_of(largest[q.row]);
  for (Equality& q : eq_) q.scale = scale_of(largest[q.row]);
  double c_max = 0;
  for (int f = 0; f < nf_; ++f) c_max = std::max(c_max, std::abs(shape_.cost[var_of_free_[f]]));
  cost_scale_ = scale_of(c_max);
}

// The KKT pattern (upper triangle, variables first, then inequalities, then equalities) and
// the place of every Hessian and Jacobian value in it.
bool InteriorPoint::must_stop() const {
  return stop_requested() || (settings_.time_limit_s > 0 && seconds_since(started_) > settings_.time_limit_s);
}

bool InteriorPoint::analyze() {
  const auto started = Clock::now();
  std::vector<int> rows, cols;
  const std::size_t nh = shape_.hessian_rows.size();
  std::vector<int> hess_entry(nh, -1);
  for (std::size_t h = 0; h < nh; ++h) {
    const int a = free_of_var_[shape_.hessian_rows[h]], b = free_of_var_[shape_.hessian_cols[h]];
    if (a < 0 || b < 0) continue;
    hess_entry[h] = static_cast<int>(rows.size());
    rows.push_back(std::min(a, b));
    cols.push_back(std::max(a, b));
  }
  // Rows of g -> their scaled inequality copies (at most two) and equality.
  std::vector<int> first_ineq(shape_.num_rows, -1), second_ineq(shape_.num_rows, -1), equality(shape_.num_rows, -1);
  for (int i = 0; i < mi_; ++i) (first_ineq[ineq_[i].row] < 0 ? first_ineq : second_ineq)[ineq_[i].row] = i;
  for (int e = 0; e < me_; ++e) equality[eq_[e].row] = e;
  jac_uses_.clear();
  std::vector<int> use_entry;
  for (std::size_t e = 0; e < shape_.jacobian_rows.size(); ++e) {
    const int r = shape_.jacobian_rows[e], f = free_of_var_[shape_.jacobian_cols[e]];
    if (f < 0) continue;
    auto use = [&](int constraint, double factor) {
      jac_uses_.push_back({static_cast<int>(e), f, constraint, factor, -1});
      use_entry.push_back(static_cast<int>(rows.size()));
      rows.push_back(f);
      cols.push_back(nf_ + constraint);
    };
    if (first_ineq[r] >= 0) use(first_ineq[r], ineq_[first_ineq[r]].sign * ineq_[first_ineq[r]].scale);
    if (second_ineq[r] >= 0) use(second_ineq[r], ineq_[second_ineq[r]].sign * ineq_[second_ineq[r]].scale);
    if (equality[r] >= 0) use(mi_ + equality[r], eq_[equality[r]].scale);
  }
  if (must_stop() || !ldl_.analyze(dim_, rows, cols)) {
    analyze_s_ += seconds_since(started);
    return false;
  }
  hess_slot_.assign(nh, -1);
  for (std::size_t h = 0; h < nh; ++h)
    if (hess_entry[h] >= 0) hess_slot_[h] = ldl_.slot_of_entry()[hess_entry[h]];
  for (std::size_t u = 0; u < jac_uses_.size(); ++u) jac_uses_[u].slot = ldl_.slot_of_entry()[use_entry[u]];
  kkt_.assign(ldl_.num_slots(), 0.0);
  std::vector<int> signs(dim_, -1);
  std::fill(signs.begin(), signs.begin() + nf_, 1);
  ldl_.set_pivot_signs(signs);
  analyze_s_ += seconds_since(started);
  return true;
}

bool InteriorPoint::evaluate(bool with_derivatives) {
  const auto started = Clock::now();
  bool ok;
  if (with_derivatives) {
    row_weights_.assign(shape_.num_rows, 0.0);
    for (int i = 0; i < mi_; ++i) row_weights_[ineq_[i].row] += ineq_[i].sign * ineq_[i].scale * y_[i];
    for (int e = 0; e < me_; ++e) row_weights_[eq_[e].row] += eq_[e].scale * w_[e];
    ok = program_.derivatives(x_.data(), row_weights_.data(), g_.data(), jac_.data(), hess_.data());
  } else {
    ok = program_.rows(x_.data(), g_.data());
  }
  evaluate_s_ += seconds_since(started);
  return ok;
}

// h, E, the bound slacks, the dual residual and their norms at x_ (g_, jac_ evaluated).
void InteriorPoint::residuals() {
  for (int i = 0; i < mi_; ++i) h_[i] = ineq_[i].sign * (g_[ineq_[i].row] - ineq_[i].bound) * ineq_[i].scale;
  for (int e = 0; e < me_; ++e) e_[e] = (g_[eq_[e].row] - eq_[e].bound) * eq_[e].scale;
  for (int f = 0; f < nf_; ++f) {
    const int j = var_of_free_[f];
    slack_l_[f] = has_lower_[f] ? x_[j] - shape_.x_lower[j] : 1.0;
    slack_u_[f] = has_upper_[f] ? shape_.x_upper[j] - x_[j] : 1.0;
    rd_[f] = cost_scale_ * shape_.cost[j] - zl_[f] + zu_[f];
  }
  for (const JacobianUse& u : jac_uses_)
    rd_[u.free_var] += u.factor * jac_[u.entry] * (u.constraint < mi_ ? y_[u.constraint] : w_[u.constraint - mi_]);
  primal_residual_ = 0;
  for (int i = 0; i < mi_; ++i) {
    rp_i_[i] = h_[i] + s_[i];
    primal_residual_ = std::max(primal_residual_, std::abs(rp_i_[i]));
  }
  primal_residual_ = std::max(primal_residual_, inf_norm(e_));
  // Dual residual relative to the multipliers' size (Ipopt's s_d with s_max = 100).
  double multiplier_sum = 0;
  for (double v : y_) multiplier_sum += std::abs(v);
  for (double v : w_) multiplier_sum += std::abs(v);
  for (int f = 0; f < nf_; ++f) multiplier_sum += std::abs(zl_[f]) + std::abs(zu_[f]);
  const double count = std::max(1, mi_ + me_ + 2 * nf_);
  const double sd = std::max(100.0, multiplier_sum / count) / 100.0;
  dual_residual_ = inf_norm(rd_) / sd;
}

double InteriorPoint::largest_complementarity() const {
  double m = 0;
  for (int i = 0; i < mi_; ++i) m = std::max(m, s_[i] * y_[i]);
  for (int f = 0; f < nf_; ++f) {
    if (has_lower_[f]) m = std::max(m, slack_l_[f] * zl_[f]);
    if (has_upper_[f]) m = std::max(m, slack_u_[f] * zu_[f]);
  }
  return m;
}

double InteriorPoint::mean_complementarity() const {
  if (complementarity_pairs_ == 0) return 0;
  double sum = 0;
  for (int i = 0; i < mi_; ++i) sum += s_[i] * y_[i];
  for (int f = 0; f < nf_; ++f) {
    if (has_lower_[f]) sum += slack_l_[f] * zl_[f];
    if (has_upper_[f]) sum += slack_u_[f] * zu_[f];
  }
  return sum / complementarity_pairs_;
}

// Assembles [[H + Sigma + dw, J^T], [J, -(S/Y) - dc]] and factors it; raises the
// regularization until the factorization succeeds.
bool InteriorPoint::factor(double& regularization) {
  const auto started = Clock::now();
  dual_regularization_ = settings_.regularization;
  for (int attempt = 0; attempt < 8; ++attempt) {
    std::fill(kkt_.begin(), kkt_.end(), 0.0);
    for (std::size_t h = 0; h < hess_slot_.size(); ++h)
      if (hess_slot_[h] >= 0) kkt_[hess_slot_[h]] += hess_[h];
    for (const JacobianUse& u : jac_uses_) kkt_[u.slot] += u.factor * jac_[u.entry];
    for (int f = 0; f < nf_; ++f) {
      double sigma = regularization;
      if (has_lower_[f]) sigma += zl_[f] / slack_l_[f];
      if (has_upper_[f]) sigma += zu_[f] / slack_u_[f];
      kkt_[ldl_.diagonal_slot(f)] += sigma;
    }
    for (int i = 0; i < mi_; ++i) kkt_[ldl_.diagonal_slot(nf_ + i)] -= s_[i] / y_[i] + dual_regularization_;
    for (int e = 0; e < me_; ++e) kkt_[ldl_.diagonal_slot(nf_ + mi_ + e)] -= dual_regularization_;
    // The program is convex and every y >= 0, so the matrix is quasi-definite in exact
    // arithmetic: pivots of the wrong sign or nearly zero are rounding, replaced by the
    // factorization's dynamic regularization and corrected by the refinement in direction().
    int replaced = 0;
    if (ldl_.factor(kkt_, settings_.dynamic_threshold, settings_.dynamic_pivot, replaced)) {
      regularized_pivots_ = replaced;
      factor_s_ += seconds_since(started);
      return true;
    }
    if (ldl_.stopped()) {
      stopped_ = true;
      break;
    }
    regularization = std::max(regularization * 100.0, 1e-8);
    dual_regularization_ *= 10.0;
  }
  factor_s_ += seconds_since(started);
  return false;
}

void InteriorPoint::direction(const std::vector<double>& cs, const std::vector<double>& cl,
                              const std::vector<double>& cu) {
  const auto started = Clock::now();
  for (int f = 0; f < nf_; ++f) {
    double v = -rd_[f];
    if (has_lower_[f]) v += cl[f] / slack_l_[f];
    if (has_upper_[f]) v -= cu[f] / slack_u_[f];
    rhs_[f] = v;
  }
  for (int i = 0; i < mi_; ++i) rhs_[nf_ + i] = -rp_i_[i] - cs[i] / y_[i];
  for (int e = 0; e < me_; ++e) rhs_[nf_ + mi_ + e] = -e_[e];
  // Solve with the regularized factor, refine against the matrix without the static terms;
  // keep the best solution seen (refinement can diverge on a nearly singular matrix).
  // Work vectors kept between calls (dimension 10^5-10^6 at K 100-5,000).
  std::vector<double>& sol = refine_solution_;
  std::vector<double>& residual = refine_residual_;
  std::vector<double>& product = refine_product_;
  std::vector<double>& best = refine_best_;
  sol = rhs_;
  residual.resize(dim_);
  product.resize(dim_);
  ldl_.solve(sol.data());
  const double rhs_norm = std::max(inf_norm(rhs_), 1e-300);
  double best_residual = std::numeric_limits<double>::infinity();
  for (int step = 0;; ++step) {
    ldl_.multiply(kkt_, sol.data(), product.data());
    // kkt_ holds +regularization on the variables' diagonal and -dual_regularization_ on the
    // rows': the unregularized product removes them.
    for (int f = 0; f < nf_; ++f) product[f] -= last_regularization_ * sol[f];
    for (int r = nf_; r < dim_; ++r) product[r] += dual_regularization_ * sol[r];
    double worst = 0;
    for (int k = 0; k < dim_; ++k) {
      residual[k] = rhs_[k] - product[k];
      worst = std::max(worst, std::abs(residual[k]));
    }
    if (worst < best_residual) {
      best_residual = worst;
      best = sol;
    } else {
      break;  // diverging: keep the best
    }
    if (worst <= 1e-14 * rhs_norm || step >= settings_.refinement_steps) break;
    if (must_stop()) {  // run() takes no step with this direction
      stopped_ = true;
      break;
    }
    ldl_.solve(residual.data());
    for (int k = 0; k < dim_; ++k) sol[k] += residual[k];
  }
  sol.swap(best);
  linear_residual_ = best_residual / rhs_norm;
  for (int f = 0; f < nf_; ++f) dx_[f] = sol[f];
  for (int i = 0; i < mi_; ++i) dy_[i] = sol[nf_ + i];
  for (int e = 0; e < me_; ++e) dw_[e] = sol[nf_ + mi_ + e];
  // ds = -r_I - J_h dx; dz from the linearized complementarity.
  for (int i = 0; i < mi_; ++i) ds_[i] = -rp_i_[i];
  for (const JacobianUse& u : jac_uses_)
    if (u.constraint < mi_) ds_[u.constraint] -= u.factor * jac_[u.entry] * dx_[u.free_var];
  for (int f = 0; f < nf_; ++f) {
    dzl_[f] = has_lower_[f] ? (cl[f] - zl_[f] * dx_[f]) / slack_l_[f] : 0.0;
    dzu_[f] = has_upper_[f] ? (cu[f] + zu_[f] * dx_[f]) / slack_u_[f] : 0.0;
  }
  factor_s_ += seconds_since(started);
}

double InteriorPoint::unscaled_violation(const std::vector<double>& g) const {
  double worst = 0;
  for (int r = 0; r < shape_.num_rows; ++r) {
    if (finite_bound(shape_.row_upper[r])) worst = std::max(worst, g[r] - shape_.row_upper[r]);
    if (finite_bound(shape_.row_lower[r])) worst = std::max(worst, shape_.row_lower[r] - g[r]);
  }
  return worst;
}

void InteriorPoint::fill_result(IpmResult& result) const {
  const int n = shape_.num_variables;
  result.x = x_;
  result.row_multipliers.assign(shape_.num_rows, 0.0);
  for (int i = 0; i < mi_; ++i)
    result.row_multipliers[ineq_[i].row] += ineq_[i].sign * ineq_[i].scale * y_[i] / cost_scale_;
  for (int e = 0; e < me_; ++e) result.row_multipliers[eq_[e].row] += eq_[e].scale * w_[e] / cost_scale_;
  result.lower_bound_multipliers.assign(n, 0.0);
  result.upper_bound_multipliers.assign(n, 0.0);
  // A failed start returns before the bound multipliers exist: they stay 0.
  for (int f = 0; f < nf_ && static_cast<int>(zl_.size()) == nf_ && static_cast<int>(zu_.size()) == nf_; ++f) {
    result.lower_bound_multipliers[var_of_free_[f]] = zl_[f] / cost_scale_;
    result.upper_bound_multipliers[var_of_free_[f]] = zu_[f] / cost_scale_;
  }
  double objective = 0;
  for (int j = 0; j < n; ++j) objective += shape_.cost[j] * x_[j];
  result.objective = objective;
  result.row_residuals.assign(shape_.num_rows, 0.0);
  for (int i = 0; i < mi_ && static_cast<int>(rp_i_.size()) == mi_; ++i)
    result.row_residuals[ineq_[i].row] = std::max(result.row_residuals[ineq_[i].row], std::abs(rp_i_[i]) / ineq_[i].scale);
  for (int e = 0; e < me_ && static_cast<int>(e_.size()) == me_; ++e)
    result.row_residuals[eq_[e].row] = std::max(result.row_residuals[eq_[e].row], std::abs(e_[e]) / eq_[e].scale);
  result.max_violation = unscaled_violation(g_);
  result.kkt_dimension = dim_;
  result.kkt_nonzeros = ldl_.num_slots();
  result.factor_nonzeros = ldl_.factor_nonzeros();
  result.analyze_s = analyze_s_;
  result.factor_s = factor_s_;
  result.evaluate_s = evaluate_s_;
}

}  // namespace detail

IpmResult solve(const ConvexProgram& program, const std::vector<double>& x0, const IpmSettings& settings,
                const IpmWarmStart* warm) {
  detail::InteriorPoint solver(program, settings);
  return solver.run(x0, warm);
}

}  // namespace uavrelay::ipm
