// One SCA iteration and the pieces every phase shares (engine.hpp).
#include "sca/engine.hpp"

#include <algorithm>
#include <cmath>

#include "sca/link_assignment.hpp"
#include "uavrelay/channel.hpp"

namespace uavrelay::sca {

SubproblemSpec Engine::base_spec(const std::vector<bool>& active) const {
  SubproblemSpec spec;
  spec.active = active;
  spec.trajectory_fixed = settings_.method == Method::FixedTrajectory;
  spec.resources_fixed = settings_.method == Method::FixedResources;
  spec.conservative_cache = spec.resources_fixed;
  spec.balanced_product_split = settings_.balanced_product_split;
  spec.running_sum_cache = settings_.running_sum_cache;
  spec.implied_bounds = settings_.implied_bounds;
  spec.served_margin = settings_.served_margin;
  double total = 0;
  for (double s : problem_.data_mbit) total += s;
  spec.throughput_scale = std::max(1e-9, total / std::max(1, problem_.num_devices));
  spec.ratio_set.assign(problem_.num_devices, false);
  return spec;
}

Iterate Engine::initial_point(const std::vector<bool>& active) const {
  const int K = problem_.num_devices, N = problem_.num_slots;
  Iterate x;
  const bool given = keep_out_ != nullptr && !keep_out_->start_trajectory_m.empty();
  for (const Vec2& q : given ? keep_out_->start_trajectory_m : straight_line(scenario_))
    x.q.push_back({q.x / problem_.altitude_m, q.y / problem_.altitude_m});
  auto zeros = [&] { return std::vector<std::vector<double>>(K, std::vector<double>(N, 0.0)); };
  x.a1 = zeros(); x.a2 = zeros(); x.p2 = zeros(); x.r1 = zeros(); x.r2 = zeros();
  x.lambda.assign(K, 0.0);
  const double share = 1.0 / K;
  for (int k = 0; k < K; ++k) {
    if (!active[k]) continue;
    for (int n = 0; n < N; ++n) {
      if (problem_.in_uplink(k, n)) x.a1[k][n] = share;
      if (problem_.in_downlink(k, n)) { x.a2[k][n] = share; x.p2[k][n] = share; }
    }
  }
  return x;
}

Iterate Engine::point_from_plan(const Plan& plan) const {
  const int K = problem_.num_devices, N = problem_.num_slots;
  Iterate x = initial_point(std::vector<bool>(K, false));
  const PlanRates rates = plan_rates(scenario_, plan);
  for (int n = 0; n < N; ++n)
    x.q[n] = {plan.trajectory_m[n].x / problem_.altitude_m, plan.trajectory_m[n].y / problem_.altitude_m};
  for (int k = 0; k < K; ++k) {
    const DevicePlan& d = plan.devices[k];
    for (int n = 0; n < N; ++n) {
      if (problem_.in_uplink(k, n)) {
        x.a1[k][n] = d.uplink_bandwidth[n];
        x.r1[k][n] = rates.uplink_bps[k][n] / 1e6;
      }
      if (problem_.in_downlink(k, n)) {
        x.a2[k][n] = d.downlink_bandwidth[n];
        x.p2[k][n] = d.downlink_power_w[n] / scenario_.uav_power_w;
        x.r2[k][n] = rates.downlink_bps[k][n] / 1e6;
      }
    }
    x.lambda[k] = d.served ? 1.0 : 0.0;
  }
  x.ratio = 1.0;
  return x;
}

double Engine::delivered_mbit(const Iterate& x) const {
  double total = 0;
  for (int k = 0; k < problem_.num_devices; ++k)
    total += std::min(problem_.data_mbit[k], problem_.slot_s * sum_slots(x.r2[k]));
  return total;
}

double Engine::phase_objective(const SubproblemSpec& spec, const Iterate& x) const {
  double lambda_sum = 0, penalty = 0;
  for (double l : x.lambda) { lambda_sum += l; penalty += l * (l - 1.0); }
  switch (spec.goal) {
    case Goal::ServedPenalized: return lambda_sum + spec.mu * penalty;
    case Goal::ThroughputPenalized: return delivered_mbit(x) / spec.throughput_scale + spec.mu * penalty;
    case Goal::MinRatio:
      return spec.ratio_weight * x.ratio + spec.throughput_weight * delivered_mbit(x) / spec.throughput_scale;
  }
  return 0;
}

bool Engine::rescues_worse_stops(const SubproblemSpec& spec) const {
  const bool throughput = spec.goal == Goal::ThroughputPenalized ||
                          (spec.goal == Goal::MinRatio && spec.throughput_weight > 0);
  return throughput && settings_.rescue_worse_stops;
}

bool Engine::worse_than_expansion(const ConvexSubproblem& subproblem, const SubproblemSpec& spec, const Iterate& point,
                          const SubproblemSolution& stop) const {
  const double before = phase_objective(spec, point);
  const double after = phase_objective(spec, tighten(subproblem.to_iterate(stop.solution.x.data()), spec));
  return after < before - settings_.objective_tolerance * std::max(1.0, std::abs(before));
}

Engine::Step Engine::iterate(const SubproblemSpec& spec, const Iterate& point, const std::string& phase, PrimalDual* warm) {
  IterationRecord rec;
  rec.iteration = static_cast<int>(history_.size()) + 1;
  rec.phase = phase;
  rec.mu = spec.mu;
  Stopwatch watch;
  // Approximate: build the convex subproblem around the point.
  ConvexSubproblem subproblem(problem_, spec, point);
  rec.approximate_s = watch.seconds();
  // Solve: the backend policy is the solver's (subproblem_solver.cpp).
  SubproblemRequest request{subproblem};
  request.warm = warm;
  request.rescue_worse_stops = rescues_worse_stops(spec);
  request.worse_than_expansion = [&](const SubproblemSolution& stop) {
    return worse_than_expansion(subproblem, spec, point, stop);
  };
  Step step;
  step.solution = solver_->solve(request, phase_budget_);
  rec.solve_s = watch.seconds() - rec.approximate_s;
  rec.subproblem_status = step.solution.status;
  rec.subproblem_iterations = step.solution.iterations;
  rec.max_violation = step.solution.max_violation;
  subproblem_iterations_ += step.solution.iterations;
  // Evaluate: the new point, made exact, and its true objective. A subproblem stopped by its
  // iteration or time budget still gives a usable point when that point is feasible: any
  // feasible point of the inner approximation is feasible for the true problem, and the
  // tightening makes it exact (the objective may improve less than at the optimum).
  if (step.solution.usable() || is_feasible_stop(step.solution)) {
    step.next = tighten(subproblem.to_iterate(step.solution.solution.x.data()), spec);
    step.ok = true;
    if (warm != nullptr) *warm = step.solution.solution;
  } else {
    step.next = point;
  }
  for (double l : step.next.lambda) { rec.lambda_sum += l; rec.penalty += l * (l - 1.0); }
  rec.objective = phase_objective(spec, step.next);
  for (int k = 0; k < problem_.num_devices; ++k) {
    if (!spec.active[k]) continue;
    if (spec.goal == Goal::MinRatio) {
      const double delivered = problem_.slot_s * sum_slots(step.next.r2[k]);
      if (delivered >= problem_.data_mbit[k]) ++rec.served_rounded;
    } else if (step.next.lambda[k] >= 0.5) {
      ++rec.served_rounded;
    }
  }
  rec.evaluate_s = watch.seconds() - rec.approximate_s - rec.solve_s;
  rec.assign_s = pending_assign_s_;
  rec.assigned = pending_assigned_;
  pending_assign_s_ = 0;
  pending_assigned_ = false;
  rec.elapsed_s = elapsed();
  history_.push_back(rec);
  if (progress_) progress_(rec);
  return step;
}

bool Engine::assign_links(const SubproblemSpec& spec, const Iterate& point, const std::vector<bool>& keep,
                  Iterate& out) const {
  const double left = phase_budget_.limited() ? phase_budget_.time_left() : time_share::kLinkAssignmentCap_s;
  if (left <= 0) return false;
  LinkAssignment assignment =
      sca::assign_links(problem_, spec, point, keep, std::min(time_share::kLinkAssignmentCap_s, left));
  if (!assignment.ok) return false;
  out = tighten(std::move(assignment.point), spec);
  for (double& l : out.lambda)
    if (l < kRatioReached) l = 0.0;
  return true;
}

}  // namespace uavrelay::sca
