// The stages of one interior-point solve (initialize, termination, Newton direction with the
// barrier update, step lengths and line search) and run(), which strings them together.
#include "ipm/interior_point_state.hpp"

namespace uavrelay::ipm::detail {

// ---- Initialize: the start point, the row scaling, the symbolic analysis ----

const char* InteriorPoint::initialize(const std::vector<double>& x0, const IpmWarmStart* warm) {
  warm_ = warm != nullptr && static_cast<int>(warm->row_multipliers.size()) == shape_.num_rows &&
          static_cast<int>(warm->lower_bound_multipliers.size()) == shape_.num_variables &&
          static_cast<int>(warm->upper_bound_multipliers.size()) == shape_.num_variables;
  classify(x0);
  g_.assign(shape_.num_rows, 0.0);
  jac_.assign(shape_.jacobian_rows.size(), 0.0);
  hess_.assign(shape_.hessian_rows.size(), 0.0);
  y_.assign(mi_, 0.0);
  w_.assign(me_, 0.0);
  if (!evaluate(true)) return "the rows are not finite at the start";
  scale_rows();
  // The start of a huge program (the analysis takes seconds at K 5,000) stops between stages.
  if (must_stop() || !analyze()) {
    stopped_ = true;
    return "stopped before the first Newton step";
  }
  h_.assign(mi_, 0.0);
  e_.assign(me_, 0.0);
  rd_.assign(nf_, 0.0);
  rp_i_.assign(mi_, 0.0);
  slack_l_.assign(nf_, 1.0);
  slack_u_.assign(nf_, 1.0);
  rhs_.assign(dim_, 0.0);
  dx_.assign(nf_, 0.0);
  dzl_.assign(nf_, 0.0);
  dzu_.assign(nf_, 0.0);
  ds_.assign(mi_, 0.0);
  dy_.assign(mi_, 0.0);
  dw_.assign(me_, 0.0);
  // A centred start: every complementarity product equals initial_mu.
  const double mu0 = settings_.initial_mu;
  s_.assign(mi_, 0.0);
  zl_.assign(nf_, 0.0);
  zu_.assign(nf_, 0.0);
  residuals();
  for (int i = 0; i < mi_; ++i) {
    s_[i] = std::max(-h_[i], settings_.bound_push);
    y_[i] = mu0 / s_[i];
  }
  for (int f = 0; f < nf_; ++f) {
    if (has_lower_[f]) zl_[f] = mu0 / slack_l_[f];
    if (has_upper_[f]) zu_[f] = mu0 / slack_u_[f];
  }
  if (warm_) warm_multipliers(*warm);
  if (!evaluate(true)) return "the derivatives are not finite at the start";
  residuals();
  cs_.assign(mi_, 0.0);
  cl_.assign(nf_, 0.0);
  cu_.assign(nf_, 0.0);
  return nullptr;
}

// A warm start (a shifted start, as interior-point warm starts commonly are): the multipliers
// of the nearby solution, in this program's scaling, with every complementarity pair moved to
// within a factor warm_centrality of warm_mu. A row that was active (a large
// multiplier) gets the slack warm_mu / y rather than the push, so that its product is warm_mu
// without losing the multiplier; an inactive row keeps its slack and gets y = warm_mu / s.
void InteriorPoint::warm_multipliers(const IpmWarmStart& warm) {
  const double mu = settings_.warm_mu, band = settings_.warm_centrality, push = settings_.bound_push;
  auto centred = [&](double v, double slack) { return std::clamp(v, mu / (band * slack), band * mu / slack); };
  for (int i = 0; i < mi_; ++i) {
    const double lambda = warm.row_multipliers[ineq_[i].row];
    const double yw = std::isfinite(lambda) ? std::max(0.0, ineq_[i].sign * lambda) * cost_scale_ / ineq_[i].scale : 0.0;
    s_[i] = std::max(-h_[i], yw > 0 ? std::min(push, mu / yw) : push);
    y_[i] = centred(yw, s_[i]);
  }
  for (int e = 0; e < me_; ++e) {
    const double lambda = warm.row_multipliers[eq_[e].row];
    w_[e] = std::isfinite(lambda) ? lambda * cost_scale_ / eq_[e].scale : 0.0;
  }
  for (int f = 0; f < nf_; ++f) {
    const int j = var_of_free_[f];
    const double lo = warm.lower_bound_multipliers[j], up = warm.upper_bound_multipliers[j];
    if (has_lower_[f]) zl_[f] = centred(std::isfinite(lo) ? std::max(0.0, lo) * cost_scale_ : 0.0, slack_l_[f]);
    if (has_upper_[f]) zu_[f] = centred(std::isfinite(up) ? std::max(0.0, up) * cost_scale_ : 0.0, slack_u_[f]);
  }
}

// ---- Termination: converged, a limit, or diverging ----

bool InteriorPoint::terminated(int it, const IpmIteration& rec, double elapsed_s, const Loop& loop,
                               IpmResult& result) const {
  const double tol = settings_.tolerance;
  auto stop = [&](IpmStatus status, const char* message) {
    result.history.push_back(rec);
    result.status = status;
    if (message != nullptr) result.message = message;
    return true;
  };
  if (stop_requested()) return stop(IpmStatus::Interrupted, "stop requested");
  if (primal_residual_ <= tol && dual_residual_ <= tol && largest_complementarity() <= 10 * tol &&
      unscaled_violation(g_) <= settings_.feasibility_tolerance)
    return stop(IpmStatus::Solved, nullptr);
  const int max_iterations = warm_ ? std::min(settings_.max_iterations, settings_.warm_max_iterations) : settings_.max_iterations;
  if (it >= max_iterations) return stop(IpmStatus::IterationLimit, nullptr);
  // The limit holds before a step that would overrun it: the first step's cost is predicted
  // from the factor's operation count (at 5e8 flop/s, slower than this machine does it),
  // later ones from the slowest step so far.
  const double step_estimate = it == 0 ? 2.0 * ldl_.factor_flops() / 5e8 : loop.slowest_step;
  if (settings_.time_limit_s > 0 && elapsed_s + step_estimate > settings_.time_limit_s)
    return stop(IpmStatus::TimeLimit, nullptr);
  // Divergence tests: multipliers without bound while the rows stay violated (no feasible
  // point: a Farkas certificate in the limit), or an objective without bound (no minimum).
  // Not the size of x: a device 1e15 m away has zeta ~ 1e31 inside its bounds.
  if (rec.objective < loop.start_objective - 1e12 * (1 + std::abs(loop.start_objective)))
    return stop(IpmStatus::Unbounded, "the objective decreases without bound");
  if (it >= 20 && primal_residual_ > 1e-6 && std::max(inf_norm(y_), inf_norm(w_)) > 1e12)
    return stop(IpmStatus::Infeasible, "the multipliers grow without bound while the rows stay violated");
  return false;
}

// Stopped short of the tolerance (a limit, or a factorization that failed because the iterate
// is at the end of its path): the point is still a solution if it is close.
void InteriorPoint::accept_if_close(IpmResult& result) const {
  if (result.status == IpmStatus::Solved || result.status == IpmStatus::Infeasible ||
      result.status == IpmStatus::Unbounded)
    return;
  const double max_complementarity = largest_complementarity();
  const double acceptable = settings_.acceptable_tolerance;
  if (primal_residual_ <= acceptable && dual_residual_ <= acceptable && max_complementarity <= acceptable &&
      unscaled_violation(g_) <= acceptable) {
    result.message = std::string(to_string(result.status)) + "; the point is solved to the acceptable level";
    result.status = IpmStatus::SolvedAcceptable;
  }
}

// ---- Newton system: the direction to the complementarity target; returns sigma ----

// Mehrotra's predictor (affine scaling, sigma = 0), then the corrector to sigma mu with the
// second-order term; the barrier becomes sigma mu.
double InteriorPoint::predictor_corrector_direction(double mu, double& barrier) {
  for (int i = 0; i < mi_; ++i) cs_[i] = -s_[i] * y_[i];
  for (int f = 0; f < nf_; ++f) {
    cl_[f] = has_lower_[f] ? -slack_l_[f] * zl_[f] : 0.0;
    cu_[f] = has_upper_[f] ? -slack_u_[f] * zu_[f] : 0.0;
  }
  direction(cs_, cl_, cu_);
  double ap = step_to_boundary(s_, ds_, 1.0, 1.0), ad = step_to_boundary(y_, dy_, 1.0, 1.0);
  for (int f = 0; f < nf_; ++f) {
    if (has_lower_[f] && dx_[f] < 0) ap = std::min(ap, -slack_l_[f] / dx_[f]);
    if (has_upper_[f] && dx_[f] > 0) ap = std::min(ap, slack_u_[f] / dx_[f]);
  }
  ad = step_to_boundary(zl_, dzl_, 1.0, ad);
  ad = step_to_boundary(zu_, dzu_, 1.0, ad);
  double sum = 0;
  for (int i = 0; i < mi_; ++i) sum += (s_[i] + ap * ds_[i]) * (y_[i] + ad * dy_[i]);
  for (int f = 0; f < nf_; ++f) {
    if (has_lower_[f]) sum += (slack_l_[f] + ap * dx_[f]) * (zl_[f] + ad * dzl_[f]);
    if (has_upper_[f]) sum += (slack_u_[f] - ap * dx_[f]) * (zu_[f] + ad * dzu_[f]);
  }
  const double mu_aff = sum / complementarity_pairs_;
  const double sigma = std::clamp(std::pow(mu_aff / std::max(mu, 1e-300), 3.0), 0.0, 1.0);
  // Corrector: target sigma mu with Mehrotra's second-order term.
  dx_aff_ = dx_; ds_aff_ = ds_; dy_aff_ = dy_; dzl_aff_ = dzl_; dzu_aff_ = dzu_;
  const double target = sigma * mu;
  for (int i = 0; i < mi_; ++i) cs_[i] = target - s_[i] * y_[i] - ds_aff_[i] * dy_aff_[i];
  for (int f = 0; f < nf_; ++f) {
    cl_[f] = has_lower_[f] ? target - slack_l_[f] * zl_[f] - dx_aff_[f] * dzl_aff_[f] : 0.0;
    cu_[f] = has_upper_[f] ? target - slack_u_[f] * zu_[f] + dx_aff_[f] * dzu_aff_[f] : 0.0;
  }
  direction(cs_, cl_, cu_);
  barrier = target;
  return sigma;
}

// ---- Barrier update (monotone): mu decreases once its barrier problem is solved to
// barrier_accuracy * mu (Ipopt's rule) ----

void InteriorPoint::update_barrier(double& barrier) const {
  for (int update = 0; update < 5; ++update) {
    double centrality = 0;
    for (int i = 0; i < mi_; ++i) centrality = std::max(centrality, std::abs(s_[i] * y_[i] - barrier));
    for (int f = 0; f < nf_; ++f) {
      if (has_lower_[f]) centrality = std::max(centrality, std::abs(slack_l_[f] * zl_[f] - barrier));
      if (has_upper_[f]) centrality = std::max(centrality, std::abs(slack_u_[f] * zu_[f] - barrier));
    }
    const double barrier_error = std::max({primal_residual_, dual_residual_, centrality});
    if (barrier_error > settings_.barrier_accuracy * barrier || barrier <= settings_.tolerance / 10) break;
    barrier = std::max(settings_.tolerance / 10,
                       std::min(settings_.barrier_decrease * barrier, std::pow(barrier, settings_.barrier_power)));
  }
}

// Monotone: a Newton step on the barrier problem of the current (updated) mu.
double InteriorPoint::barrier_direction(double mu, double& barrier) {
  update_barrier(barrier);
  for (int i = 0; i < mi_; ++i) cs_[i] = barrier - s_[i] * y_[i];
  for (int f = 0; f < nf_; ++f) {
    cl_[f] = has_lower_[f] ? barrier - slack_l_[f] * zl_[f] : 0.0;
    cu_[f] = has_upper_[f] ? barrier - slack_u_[f] * zu_[f] : 0.0;
  }
  direction(cs_, cl_, cu_);
  return barrier / std::max(mu, 1e-300);
}

// ---- Step length: fraction to the boundary, then the primal line search ----

void InteriorPoint::step_lengths(double barrier, double& ap, double& ad) const {
  const double tau = std::max(settings_.step_to_boundary, 1.0 - barrier);
  ap = step_to_boundary(s_, ds_, tau, 1.0);
  for (int f = 0; f < nf_; ++f) {
    if (has_lower_[f] && dx_[f] < 0) ap = std::min(ap, -tau * slack_l_[f] / dx_[f]);
    if (has_upper_[f] && dx_[f] > 0) ap = std::min(ap, tau * slack_u_[f] / dx_[f]);
  }
  ad = step_to_boundary(y_, dy_, tau, 1.0);
  ad = step_to_boundary(zl_, dzl_, tau, ad);
  ad = step_to_boundary(zu_, dzu_, tau, ad);
  if (settings_.common_step) ap = ad = std::min(ap, ad);
}

// Primal step: back off while the rows are not finite (outside g's domain), then until the
// exact-penalty barrier merit decreases (Armijo), so that a step along a nearly flat direction
// cannot trade a tiny objective gain for a large violation of a nonlinear row. false: no
// finite point along the step (x and g restored).
bool InteriorPoint::line_search(double merit_barrier, double& penalty, double& ap) {
  x_trial_ = x_;
  g_saved_ = g_;
  double slope = 0;  // directional derivative of the barrier objective along (dx, ds)
  for (int f = 0; f < nf_; ++f) {
    double grad = cost_scale_ * shape_.cost[var_of_free_[f]];
    if (has_lower_[f]) grad -= merit_barrier / slack_l_[f];
    if (has_upper_[f]) grad += merit_barrier / slack_u_[f];
    slope += grad * dx_[f];
  }
  for (int i = 0; i < mi_; ++i) slope -= merit_barrier / s_[i] * ds_[i];
  double violation = 0;
  for (int i = 0; i < mi_; ++i) violation += std::abs(rp_i_[i]);
  for (int e = 0; e < me_; ++e) violation += std::abs(e_[e]);
  if (violation > 0) penalty = std::max(penalty, slope / (0.5 * violation) + 1e-3);
  const double merit_slope = slope - penalty * violation;
  auto merit = [&](double alpha, bool at_trial) {
    double value = 0;
    for (int f = 0; f < nf_; ++f) {
      const int j = var_of_free_[f];
      const double xj = at_trial ? x_[j] : x_trial_[j];
      value += cost_scale_ * shape_.cost[j] * xj;
      if (has_lower_[f]) value -= merit_barrier * std::log(xj - shape_.x_lower[j]);
      if (has_upper_[f]) value -= merit_barrier * std::log(shape_.x_upper[j] - xj);
    }
    const std::vector<double>& g = at_trial ? g_ : g_saved_;
    for (int i = 0; i < mi_; ++i) {
      const double si = s_[i] + alpha * ds_[i];
      value -= merit_barrier * std::log(si);
      value += penalty * std::abs(ineq_[i].sign * (g[ineq_[i].row] - ineq_[i].bound) * ineq_[i].scale + si);
    }
    for (int e = 0; e < me_; ++e) value += penalty * std::abs((g[eq_[e].row] - eq_[e].bound) * eq_[e].scale);
    return value;
  };
  const double merit0 = merit(0.0, false);
  bool finite = false;
  for (int backtrack = 0; backtrack < 40; ++backtrack) {
    if (backtrack > 0 && must_stop()) {  // each trial evaluates every row (0.2 s at K 5,000)
      stopped_ = true;
      x_ = x_trial_;
      g_ = g_saved_;
      return false;
    }
    for (int f = 0; f < nf_; ++f) x_[var_of_free_[f]] = x_trial_[var_of_free_[f]] + ap * dx_[f];
    if (!evaluate(false)) {
      ap *= 0.5;
      continue;
    }
    finite = true;
    if (!settings_.merit_line_search || merit_slope >= 0 || backtrack >= settings_.max_backtracks ||
        merit(ap, true) <= merit0 + 1e-4 * ap * merit_slope)
      break;
    ap *= 0.5;
  }
  if (!finite) {
    x_ = x_trial_;
    g_ = g_saved_;
  }
  return finite;
}

// The slacks and multipliers along the step (x moved in line_search).
void InteriorPoint::take_dual_step(double ap, double ad) {
  for (int i = 0; i < mi_; ++i) s_[i] += ap * ds_[i];
  for (int i = 0; i < mi_; ++i) y_[i] += ad * dy_[i];
  for (int e = 0; e < me_; ++e) w_[e] += ad * dw_[e];
  for (int f = 0; f < nf_; ++f) {
    zl_[f] += ad * dzl_[f];
    zu_[f] += ad * dzu_[f];
  }
}

// ---- The method: initialize; per step, test termination, factor the Newton system, find the
// direction (barrier update), the step lengths, and step ----

IpmResult InteriorPoint::run(const std::vector<double>& x0, const IpmWarmStart* warm) {
  const auto started = Clock::now();
  IpmResult result;
  started_ = started;
  if (const char* failure = initialize(x0, warm)) {
    result.status = !stopped_ ? IpmStatus::EvaluationFailure : stop_requested() ? IpmStatus::Interrupted : IpmStatus::TimeLimit;
    result.message = failure;
    fill_result(result);
    return result;
  }
  Loop loop;
  loop.regularization = settings_.regularization;
  loop.barrier = warm_ ? settings_.warm_mu : settings_.initial_mu;
  last_regularization_ = loop.regularization;
  result.status = IpmStatus::IterationLimit;
  auto step_started = Clock::now();
  for (int it = 0;; ++it) {
    if (it > 0) loop.slowest_step = std::max(loop.slowest_step, seconds_since(step_started));
    step_started = Clock::now();
    const double mu = mean_complementarity();
    IpmIteration rec;
    rec.iteration = it;
    for (int j = 0; j < shape_.num_variables; ++j) rec.objective += shape_.cost[j] * x_[j];
    rec.primal_residual = primal_residual_;
    rec.dual_residual = dual_residual_;
    rec.mu = mu;
    if (it == 0) loop.start_objective = rec.objective;
    if (terminated(it, rec, seconds_since(started), loop, result)) break;

    last_regularization_ = loop.regularization;
    // A stage stopped early (must_stop) leaves the iterate as it was: it is the result.
    auto stopped_in_step = [&] {
      result.history.push_back(rec);
      result.status = stop_requested() ? IpmStatus::Interrupted : IpmStatus::TimeLimit;
      result.message = stop_requested() ? "stop requested during a Newton step" : "time limit during a Newton step";
    };
    if (!factor(loop.regularization)) {
      if (stopped_) {
        stopped_in_step();
        break;
      }
      result.history.push_back(rec);
      result.status = IpmStatus::NumericalFailure;
      result.message = "the KKT matrix could not be factored";
      break;
    }
    last_regularization_ = loop.regularization;
    rec.regularization = loop.regularization;
    const double sigma = settings_.predictor_corrector && complementarity_pairs_ > 0
                             ? predictor_corrector_direction(mu, loop.barrier)
                             : barrier_direction(mu, loop.barrier);
    if (stopped_) {
      stopped_in_step();
      break;
    }
    rec.sigma = sigma;
    rec.linear_residual = linear_residual_;
    rec.regularized_pivots = regularized_pivots_;
    double ap = 0, ad = 0;
    step_lengths(loop.barrier, ap, ad);
    const double merit_barrier = settings_.predictor_corrector ? std::max(sigma * mu, 0.0) : loop.barrier;
    if (!line_search(merit_barrier, loop.penalty, ap)) {
      if (stopped_) {
        stopped_in_step();
        break;
      }
      result.history.push_back(rec);
      result.status = IpmStatus::EvaluationFailure;
      result.message = "the rows are not finite along the step";
      break;
    }
    take_dual_step(ap, ad);
    rec.step_primal = ap;
    rec.step_dual = ad;
    result.history.push_back(rec);
    loop.stalled = (ap < 1e-10 && ad < 1e-10) ? loop.stalled + 1 : 0;
    if (!evaluate(true)) {
      result.status = IpmStatus::EvaluationFailure;
      result.message = "the derivatives are not finite";
      break;
    }
    residuals();
    // A good step lets the regularization relax again.
    loop.regularization = std::max(settings_.regularization, loop.regularization / 10.0);
    if (loop.stalled >= 5) {
      result.status = IpmStatus::NumericalFailure;
      result.message = "the step length stays at zero";
      break;
    }
  }
  result.iterations = static_cast<int>(result.history.size()) - 1;
  accept_if_close(result);
  if (result.message.empty()) result.message = to_string(result.status);
  fill_result(result);
  result.seconds = seconds_since(started);
  return result;
}

}  // namespace uavrelay::ipm::detail
