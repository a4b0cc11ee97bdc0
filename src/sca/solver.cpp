// The outer loops: Algorithm 1 (FD) / 2 (HD) for max-served, Algorithm 3 / 4 for
// max-throughput, and the certification that turns the last SCA point into a plan the
// evaluator passes. Each iteration reads like the paper: approximate, solve, evaluate, test.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>

#include "sca/floor.hpp"
#include "sca/formulation.hpp"
#include "sca/subproblem_solver.hpp"
#include "sca/link_assignment.hpp"
#include "uavrelay/bound.hpp"
#include "uavrelay/channel.hpp"
#include "uavrelay/solve.hpp"

namespace uavrelay {

namespace {

using namespace sca;

constexpr double kRatioReached = 1.0 - 1e-9;

class Stopwatch {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

double sum_slots(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

// Everything one solve shares: the data, the clock, the history.
class Engine {
 public:
  Engine(const Scenario& scenario, const Settings& settings, const ProgressCallback& progress,
         const std::atomic<bool>* stop)
      : scenario_(scenario), settings_(settings), progress_(progress),
        problem_(make_scaled_problem(scenario, settings.duplex)), solver_(make_subproblem_solver(settings)),
        budget_(settings.time_limit_s, stop), phase_budget_(budget_) {
    for (int k = 0; k < problem_.num_devices; ++k)
      servable_.push_back(problem_.windows[k].uplink_length() > 0 && problem_.windows[k].downlink_length() > 0);
  }

  const ScaledProblem& problem() const { return problem_; }
  const std::vector<bool>& servable() const { return servable_; }
  std::vector<IterationRecord>& history() { return history_; }
  int ipopt_iterations() const { return ipopt_iterations_; }
  double elapsed() const { return budget_.elapsed(); }
  // The time limit is shared out between phases (budget.hpp, time_share): each phase stops at
  // its own deadline, a fraction of the limit, so that certification always has time left.
  void set_phase_share(double fraction) { phase_budget_ = budget_.child(fraction); }
  const Budget& budget() const { return budget_; }
  // A stop request (solve()'s `stop`) ends the solve the way the time limit does.
  bool stop_requested() const { return budget_.stop_requested(); }
  std::string stop_reason() const { return stop_requested() ? "stop requested" : "time limit reached"; }
  bool out_of_time() const { return phase_budget_.expired(); }
  // The upper bound on the served count (-1 = none): max-served stops once a binary point
  // reaches it, since no plan serves more.
  void set_served_target(int target) { served_target_ = target; }
  int served_target() const { return served_target_; }

  // What every subproblem of this solve shares: the method's fixed variables, the variants.
  SubproblemSpec base_spec(const std::vector<bool>& active) const {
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

  // Psi^(0): the straight line with the equal shares of docs/MODEL.md in every active device's
  // windows and no bits yet (r = 0, lambda = 0). It is feasible for (P13) by construction,
  // so (P13_1) is not needed to find a start (see docs/ALGORITHM.md).
  Iterate initial_point(const std::vector<bool>& active) const {
    const int K = problem_.num_devices, N = problem_.num_slots;
    Iterate x;
    for (const Vec2& q : straight_line(scenario_)) x.q.push_back({q.x / problem_.altitude_m, q.y / problem_.altitude_m});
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

  // The point a certified plan describes (for max-throughput starts).
  Iterate point_from_plan(const Plan& plan) const {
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

  // Brings a subproblem's solution back onto a point where every approximation is exact:
  // bounds and budgets clipped, rates no larger than the true a * Phi, bits consistent
  // (Y <= X), lambda and the ratio no larger than the bits support.
  Iterate tighten(Iterate x, const SubproblemSpec& spec) const {
    const ScaledProblem& p = problem_;
    const int K = p.num_devices, N = p.num_slots;
    x.q.front() = p.start;
    x.q.back() = p.end;
    for (int k = 0; k < K; ++k) {
      for (int n = 0; n < N; ++n) {
        const bool up = spec.active[k] && p.in_uplink(k, n), down = spec.active[k] && p.in_downlink(k, n);
        x.a1[k][n] = up ? std::clamp(x.a1[k][n], 0.0, 1.0) : 0.0;
        x.a2[k][n] = down ? std::clamp(x.a2[k][n], 0.0, 1.0) : 0.0;
        x.p2[k][n] = down ? std::clamp(x.p2[k][n], 0.0, 1.0) : 0.0;
        if (!up) x.r1[k][n] = 0;
        if (!down) x.r2[k][n] = 0;
      }
      if (!spec.active[k]) x.lambda[k] = 0;
    }
    for (int n = 0; n < N; ++n) {  // (P1:h), (P1:m) budgets, scaled back if Ipopt overshot
      double up = 0, down = 0, power = 0;
      for (int k = 0; k < K; ++k) { up += x.a1[k][n]; down += x.a2[k][n]; power += x.p2[k][n]; }
      for (int k = 0; k < K; ++k) {
        if (up > 1) x.a1[k][n] /= up;
        if (down > 1) x.a2[k][n] /= down;
        if (power > 1) x.p2[k][n] /= power;
      }
    }
    const LinkState st = link_state(p, x);
    double worst_ratio = 1.0;
    for (int k = 0; k < K; ++k) {
      if (!spec.active[k]) continue;
      for (int n = 0; n < N; ++n) {
        x.r1[k][n] = std::clamp(x.r1[k][n], 0.0, std::max(0.0, x.a1[k][n] * st.phi_uplink[k][n]));
        x.r2[k][n] = std::clamp(x.r2[k][n], 0.0, std::max(0.0, x.a2[k][n] * st.phi_downlink[k][n]));
      }
      const double delivered = cap_device_bits(p, spec, k, x).second;
      double supported = delivered / (p.data_mbit[k] * (1.0 + spec.served_margin));
      if (p.rate_threshold_mbps > 0)
        for (int n = 0; n < N; ++n)
          if (p.in_uplink(k, n))
            supported = std::min(supported, x.r1[k][n] / (p.rate_threshold_mbps * (1.0 + spec.served_margin)));
      x.lambda[k] = std::clamp(std::min(x.lambda[k], supported), 0.0, 1.0);
      if (spec.ratio_set.size() == static_cast<std::size_t>(K) && spec.ratio_set[k])
        worst_ratio = std::min(worst_ratio, supported);
    }
    x.ratio = std::clamp(std::min(x.ratio, worst_ratio), 0.0, 1.0);
    return x;
  }

  // The true objective of a goal at a point (no approximation), and sum_k Y_k.
  // Modeled delivered bits, each device counting at most S_k.
  double delivered_mbit(const Iterate& x) const {
    double total = 0;
    for (int k = 0; k < problem_.num_devices; ++k)
      total += std::min(problem_.data_mbit[k], problem_.slot_s * sum_slots(x.r2[k]));
    return total;
  }
  double phase_objective(const SubproblemSpec& spec, const Iterate& x) const {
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

  struct Step {
    bool ok = false;
    Iterate next;
    SubproblemSolution solution;
  };

  // Max-throughput subproblems (the throughput phase and its certification) whose feasible
  // interior-point stops below the expansion point are re-solved by Ipopt.
  bool rescues_worse_stops(const SubproblemSpec& spec) const {
    const bool throughput = spec.goal == Goal::ThroughputPenalized ||
                            (spec.goal == Goal::MinRatio && spec.throughput_weight > 0);
    return throughput && settings_.rescue_worse_stops;
  }
  // The true objective of the stop, made exact, is below that of the (exact) expansion point.
  bool worse_than_expansion(const ConvexSubproblem& subproblem, const SubproblemSpec& spec, const Iterate& point,
                            const SubproblemSolution& stop) const {
    const double before = phase_objective(spec, point);
    const double after = phase_objective(spec, tighten(subproblem.to_iterate(stop.solution.x.data()), spec));
    return after < before - settings_.objective_tolerance * std::max(1.0, std::abs(before));
  }

  // One SCA iteration: approximate at `point`, solve, evaluate; recorded and reported.
  Step iterate(const SubproblemSpec& spec, const Iterate& point, const std::string& phase, PrimalDual* warm) {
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
    rec.ipopt_iterations = step.solution.iterations;
    rec.max_violation = step.solution.max_violation;
    ipopt_iterations_ += step.solution.iterations;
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

  // The link assignment of the throughput phase (link_assignment.hpp) at the trajectory of
  // `point`, made exact, with every lambda binary (1 where the bits support it, else 0). The
  // devices of `keep` must stay served. false: the LP gave nothing.
  bool assign_links(const SubproblemSpec& spec, const Iterate& point, const std::vector<bool>& keep,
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
  // Time and outcome of the assignment before the next iteration (its record carries them).
  void record_assignment(double seconds, bool accepted) {
    pending_assign_s_ += seconds;
    pending_assigned_ = pending_assigned_ || accepted;
  }

  // The plan a point describes for the devices in `set` (others get nothing, except in
  // max-throughput where `partial` devices keep what they deliver). Unless the resources are
  // fixed, bandwidth is trimmed so that the true rates equal the modeled ones: the bits the
  // plan really collects are then exactly those the cache bound counted.
  Plan extract_plan(const Iterate& x, const std::vector<bool>& keep, const std::vector<bool>& claimed) const {
    const ScaledProblem& p = problem_;
    const int K = p.num_devices, N = p.num_slots;
    Plan plan = empty_plan(scenario_, settings_.duplex);
    plan.objective = settings_.objective;
    plan.method = to_string(settings_.method);
    for (int n = 0; n < N; ++n) plan.trajectory_m[n] = {x.q[n].x * p.altitude_m, x.q[n].y * p.altitude_m};
    const bool fixed = settings_.method == Method::FixedResources;
    for (int k = 0; k < K; ++k) {
      DevicePlan& d = plan.devices[k];
      d.served = claimed[k];
      if (!keep[k]) continue;
      for (int n = 0; n < N; ++n) {
        if (p.in_uplink(k, n)) {
          d.uplink_bandwidth[n] = x.a1[k][n];
          d.uplink_power_w[n] = scenario_.devices[k].power_w;
        }
        if (p.in_downlink(k, n)) {
          d.downlink_bandwidth[n] = x.a2[k][n];
          d.downlink_power_w[n] = x.p2[k][n] * scenario_.uav_power_w;
        }
      }
    }
    if (fixed) return plan;
    // Downlink first (its power changes the uplink interference), then the uplink.
    PlanRates rates = plan_rates(scenario_, plan);
    for (int k = 0; k < K; ++k) {
      if (!keep[k]) continue;
      for (int n = 0; n < N; ++n) {
        if (!p.in_downlink(k, n)) continue;
        const double want = x.r2[k][n] * 1e6, have = rates.downlink_bps[k][n];
        DevicePlan& d = plan.devices[k];
        if (want <= 0 || have <= 0) {
          d.downlink_bandwidth[n] = 0;
          d.downlink_power_w[n] = 0;
        } else {
          d.downlink_bandwidth[n] *= std::min(1.0, want / have);
        }
      }
    }
    rates = plan_rates(scenario_, plan);
    for (int k = 0; k < K; ++k) {
      if (!keep[k]) continue;
      for (int n = 0; n < N; ++n) {
        if (!p.in_uplink(k, n)) continue;
        const double want = x.r1[k][n] * 1e6, have = rates.uplink_bps[k][n];
        DevicePlan& d = plan.devices[k];
        if (want <= 0 || have <= 0) {
          d.uplink_bandwidth[n] = 0;
          d.uplink_power_w[n] = 0;
        } else {
          d.uplink_bandwidth[n] *= std::min(1.0, want / have);
        }
      }
    }
    return plan;
  }

  const Scenario& scenario() const { return scenario_; }
  const Settings& settings() const { return settings_; }

 private:
  const Scenario& scenario_;
  const Settings& settings_;
  const ProgressCallback& progress_;
  ScaledProblem problem_;
  std::unique_ptr<SubproblemSolver> solver_;  // the backend, its options translated once
  Budget budget_, phase_budget_;              // the whole solve's, the current phase's
  std::vector<bool> servable_;
  std::vector<IterationRecord> history_;
  int ipopt_iterations_ = 0;
  int served_target_ = -1;
  double pending_assign_s_ = 0;
  bool pending_assigned_ = false;
};

struct Certified {
  bool ok = false;
  Plan plan;
  Evaluation evaluation;
  Iterate point;
  std::string message;
};

// One certification attempt: fix the served set, re-solve (max-min of delivered/needed over
// the set, and in max-throughput also the delivered bits of everybody) until every device of
// the set gets S_k (1 + margin), then extract the plan and have the evaluator check it.
// `x` returns the last point reached (for choosing whom to drop).
Certified certify_once(Engine& engine, const Iterate& start, const std::vector<bool>& set, bool throughput,
                       Iterate& x) {
  const ScaledProblem& p = engine.problem();
  const int K = p.num_devices;
  const Settings& settings = engine.settings();
  const bool partial = throughput && settings.method != Method::FixedResources;
  const int wanted = static_cast<int>(std::count(set.begin(), set.end(), true));
  const std::vector<bool> active = partial ? engine.servable() : set;
  SubproblemSpec spec = engine.base_spec(active);
  spec.goal = Goal::MinRatio;
  spec.ratio_set = set;
  if (throughput) {
    double total = 0;
    for (double s : p.data_mbit) total += s;
    spec.throughput_weight = 1.0;
    spec.ratio_weight = 10.0 * total / spec.throughput_scale;  // serving the set comes first
  }
  x = start;
  x.ratio = 1.0;
  x = engine.tighten(x, spec);
  // A start that leaves a device of the set short (the throughput phase only needs
  // sum lambda >= N - 1/2) starts from the link assignment that serves the whole set instead,
  // when there is one: the max-min steps would close the gap slowly, as in the throughput phase.
  if (throughput && wanted > 0 && x.ratio < kRatioReached && settings.throughput_assignment &&
      settings.method != Method::FixedResources) {
    Iterate assigned;
    if (engine.assign_links(spec, x, set, assigned)) {
      assigned.ratio = 1.0;
      assigned = engine.tighten(assigned, spec);
      if (assigned.ratio > x.ratio) x = std::move(assigned);
    }
  }
  if (wanted > 0) {
    PrimalDual warm;
    double previous = -std::numeric_limits<double>::infinity();
    // Max-throughput: the best point that serves the whole set, in case a later step (a
    // subproblem stopped early) leaves the set short again.
    Iterate best;
    double best_objective = -std::numeric_limits<double>::infinity();
    auto remember = [&](double objective) {
      if (throughput && x.ratio >= kRatioReached && objective > best_objective) {
        best = x;
        best_objective = objective;
      }
    };
    remember(engine.phase_objective(spec, x));
    for (int it = 0; it < settings.certify_iterations && !engine.out_of_time(); ++it) {
      if (x.ratio >= kRatioReached && !throughput) break;
      const double ratio_before = x.ratio;
      Engine::Step step = engine.iterate(spec, x, "certify", &warm);
      if (!step.ok) break;
      x = step.next;
      const double objective = engine.phase_objective(spec, x);
      remember(objective);
      const double change = std::abs(objective - previous) / std::max(1.0, std::abs(objective));
      previous = objective;
      if (throughput && x.ratio >= kRatioReached && change < settings.objective_tolerance) break;
      // Give up when even the last iteration's gain, kept up to the iteration budget, would
      // not reach the target: SCA gains only shrink.
      const double gain = x.ratio - ratio_before;
      const int left = settings.certify_iterations - it - 1;
      if (x.ratio < kRatioReached && x.ratio + gain * left < kRatioReached) break;
    }
    if (!best.q.empty() && (x.ratio < kRatioReached || engine.phase_objective(spec, x) < best_objective))
      x = std::move(best);
  }
  Certified out;
  if (x.ratio < kRatioReached && wanted > 0) return out;
  const std::vector<bool> keep = partial ? engine.servable() : set;
  Plan plan = engine.extract_plan(x, keep, set);
  Evaluation ev = evaluate(engine.scenario(), plan);
  // Claims follow the evaluation (a partially served device may happen to be served too).
  bool set_served = true;
  for (int k = 0; k < K; ++k) {
    set_served = set_served && (!set[k] || ev.devices[k].served);
    plan.devices[k].served = ev.devices[k].served;
  }
  ev = evaluate(engine.scenario(), plan);
  if (!ev.valid || !set_served) {
    out.message = ev.violations.empty() ? "a device of the set is not served" : ev.violations.front().message;
    return out;
  }
  out.ok = true;
  out.plan = std::move(plan);
  out.evaluation = std::move(ev);
  out.point = x;
  return out;
}

// Certification of a rounded SCA point: the devices whose lambda is (nearly) 1 first,
// dropping the weakest until the evaluator passes the plan; then, one at a time in order of
// lambda, the devices the relaxation left fractional, each kept only if it can be certified.
Certified certify(Engine& engine, const Iterate& point, bool throughput, std::ostringstream& notes,
                  const std::vector<bool>* forced_set = nullptr) {
  const ScaledProblem& p = engine.problem();
  const int K = p.num_devices;
  const Settings& settings = engine.settings();
  const std::vector<bool>& servable = engine.servable();
  std::vector<bool> set(K, false);
  std::vector<int> maybe;
  for (int k = 0; k < K; ++k) {
    if (forced_set != nullptr) {
      set[k] = (*forced_set)[k];
    } else if (servable[k] && point.lambda[k] >= 1.0 - 10 * settings.binary_tolerance) {
      set[k] = true;
    } else if (servable[k] && point.lambda[k] >= 0.5) {
      maybe.push_back(k);
    }
  }
  std::sort(maybe.begin(), maybe.end(), [&](int a, int b) { return point.lambda[a] > point.lambda[b]; });

  Certified best;
  Iterate reached;
  while (true) {
    best = certify_once(engine, point, set, throughput, reached);
    if (best.ok) break;
    if (std::count(set.begin(), set.end(), true) == 0) {
      best.message = "no plan passed the evaluator, even with no device served: " + best.message;
      return best;
    }
    // Out of time: no more iterations will come, so drop at once every device of the set
    // that the point does not serve, instead of one per attempt.
    if (engine.out_of_time()) {
      int dropped = 0;
      for (int k = 0; k < K; ++k) {
        if (!set[k]) continue;
        if (p.slot_s * sum_slots(reached.r2[k]) < p.data_mbit[k] * (1.0 + settings.served_margin) * kRatioReached) {
          set[k] = false;
          ++dropped;
        }
      }
      if (dropped > 0) {
        notes << engine.stop_reason() << ": dropped " << dropped << " devices short of their data; ";
        continue;
      }
    }
    // Drop the weakest device of the set: the smallest share of its data delivered.
    int weakest = -1;
    double weakest_share = std::numeric_limits<double>::infinity();
    for (int k = 0; k < K; ++k) {
      if (!set[k]) continue;
      const double share = p.slot_s * sum_slots(reached.r2[k]) / p.data_mbit[k];
      if (share < weakest_share) { weakest_share = share; weakest = k; }
    }
    set[weakest] = false;
    notes << "dropped " << engine.scenario().devices[weakest].id << " (" << std::round(weakest_share * 1000) / 10
          << "% delivered); ";
  }
  int attempts = 0;
  for (int k : maybe) {
    if (attempts++ >= settings.certify_add_attempts || engine.out_of_time()) break;
    // Start from the certified point, with device k's resources from the relaxed point.
    Iterate start = best.point;
    start.a1[k] = point.a1[k];
    start.a2[k] = point.a2[k];
    start.p2[k] = point.p2[k];
    start.r1[k] = point.r1[k];
    start.r2[k] = point.r2[k];
    std::vector<bool> bigger = set;
    bigger[k] = true;
    Certified more = certify_once(engine, start, bigger, throughput, reached);
    if (more.ok) {
      set = bigger;
      best = std::move(more);
      notes << "added " << engine.scenario().devices[k].id << "; ";
    }
  }
  return best;
}

struct PhaseResult {
  SolveStatus status = SolveStatus::IterationLimit;
  std::string message;
  Iterate point;
};

// Algorithm 1 / 2: the penalized relaxation (P11) solved by SCA from Psi^(0).
PhaseResult max_served_loop(Engine& engine) {
  const Settings& settings = engine.settings();
  const std::vector<bool>& active = engine.servable();
  PhaseResult result;
  Iterate point = engine.initial_point(active);
  bool penalized = settings.relaxation_iterations == 0;
  double mu = penalized ? settings.penalty_initial : 0.0;
  double previous = -std::numeric_limits<double>::infinity();
  PrimalDual warm;
  int relax_iterations = 0;
  for (int it = 1; it <= settings.max_iterations; ++it) {
    if (engine.out_of_time()) {
      result.status = SolveStatus::TimeLimit;
      result.message = engine.stop_reason() + " after " + std::to_string(it - 1) + " SCA iterations";
      break;
    }
    SubproblemSpec spec = engine.base_spec(active);
    spec.goal = Goal::ServedPenalized;
    spec.mu = mu;
    Engine::Step step = engine.iterate(spec, point, penalized ? "penalty" : "relax", &warm);
    if (!step.ok) {
      result.status = engine.out_of_time() ? SolveStatus::TimeLimit : SolveStatus::SubproblemFailed;
      result.message = "subproblem: " + step.solution.status + " at SCA iteration " + std::to_string(it);
      break;
    }
    point = step.next;
    const double objective = engine.phase_objective(spec, point);
    const double change = std::abs(objective - previous) / std::max(1.0, std::abs(objective));
    previous = objective;
    bool binary = true;
    for (std::size_t k = 0; k < point.lambda.size(); ++k)
      if (active[k]) binary = binary && std::min(point.lambda[k], 1.0 - point.lambda[k]) < settings.binary_tolerance;
    // A binary point serving as many as the upper bound cannot be improved on (docs/BOUND.md).
    if (binary && engine.served_target() >= 0) {
      int rounded = 0;
      for (std::size_t k = 0; k < point.lambda.size(); ++k) rounded += active[k] && point.lambda[k] >= 0.5;
      if (rounded >= engine.served_target()) {
        result.status = SolveStatus::Converged;
        result.message = "reached the upper bound (" + std::to_string(rounded) + " served) after " +
                         std::to_string(it) + " SCA iterations";
        break;
      }
    }
    // A binary, stationary point needs no more penalty: the relaxation is tight there (Remark 1).
    if (binary && change < settings.objective_tolerance) {
      result.status = SolveStatus::Converged;
      result.message = "converged after " + std::to_string(it) + " SCA iterations";
      break;
    }
    if (!penalized) {
      ++relax_iterations;
      if (relax_iterations >= settings.relaxation_iterations || change < settings.objective_tolerance) {
        penalized = true;
        mu = settings.penalty_initial;
        previous = -std::numeric_limits<double>::infinity();
      }
      continue;
    }
    // Stationary at the final penalty but not binary: the penalty cannot make these devices
    // binary here (their bits are capped by the rest of the plan); certification rounds them.
    const bool schedule_done = mu >= settings.penalty_max || settings.penalty_growth == 1.0;
    if (schedule_done && change < settings.objective_tolerance) {
      int fractional = 0;
      for (std::size_t k = 0; k < point.lambda.size(); ++k)
        if (active[k] && std::min(point.lambda[k], 1.0 - point.lambda[k]) >= settings.binary_tolerance) ++fractional;
      result.status = SolveStatus::Converged;
      result.message = "converged after " + std::to_string(it) + " SCA iterations (" + std::to_string(fractional) +
                       " lambda fractional)";
      break;
    }
    mu = std::min(settings.penalty_max, mu * settings.penalty_growth);
  }
  if (result.message.empty()) result.message = "iteration limit (" + std::to_string(settings.max_iterations) + ") reached";
  result.point = point;
  return result;
}

// Algorithm 3 / 4 from a certified start: (P2a) / (P5) by SCA, then certification.
PhaseResult max_throughput_loop(Engine& engine, const Iterate& start, int min_served) {
  const Settings& settings = engine.settings();
  const std::vector<bool>& active = engine.servable();
  PhaseResult result;
  Iterate point = start;
  double previous = -std::numeric_limits<double>::infinity();
  PrimalDual warm;
  // With the resources fixed (BFD2/BHD2) there is nothing to assign.
  const bool assign = settings.throughput_assignment && settings.method != Method::FixedResources;
  for (int it = 1; it <= settings.throughput_max_iterations; ++it) {
    if (engine.out_of_time()) {
      result.status = SolveStatus::TimeLimit;
      result.message = engine.stop_reason() + " in the throughput phase";
      break;
    }
    SubproblemSpec spec = engine.base_spec(active);
    spec.goal = Goal::ThroughputPenalized;
    spec.mu = settings.penalty_initial;
    // Sum lambda >= N - 1/2: with lambda <= 1, "= N" would leave (P3:b) no interior when N
    // equals the number of servable devices; certification then requires the exact set.
    spec.min_served = std::max(0.0, min_served - 0.5);
    if (it == 1) {
      // BFD2/BHD2 fix every device's shares at 1/K (a, and p2 = P_U / K). A certified plan gives
      // its unserved devices nothing, and with their shares fixed at zero the downlink bound
      // (35) at zero power is negative while Phi >= 0: the subproblem had no feasible point
      // (every BFD2/BHD2 max-throughput run ended subproblem-failed). Partial deliveries count
      // here, so every servable device gets its equal shares back.
      if (settings.method == Method::FixedResources) {
        const Iterate shares = engine.initial_point(active);
        point.a1 = shares.a1;
        point.a2 = shares.a2;
        point.p2 = shares.p2;
      }
      point = engine.tighten(point, spec);
    }
    // Assign: the links of this trajectory as an LP with whole downlink slots; its point is the
    // expansion point when it is better for the true objective and keeps enough served.
    if (assign) {
      Stopwatch watch;
      Iterate assigned;
      bool accepted = false;
      std::vector<bool> keep(point.lambda.size(), false);  // the devices the point serves
      for (std::size_t k = 0; k < keep.size(); ++k) keep[k] = active[k] && point.lambda[k] >= 0.5;
      if (engine.assign_links(spec, point, keep, assigned)) {
        const double lambda_sum = std::accumulate(assigned.lambda.begin(), assigned.lambda.end(), 0.0);
        const double now = engine.phase_objective(spec, point);
        accepted = lambda_sum >= spec.min_served &&
                   engine.phase_objective(spec, assigned) > now + 1e-9 * std::max(1.0, std::abs(now));
        if (accepted) point = std::move(assigned);
      }
      engine.record_assignment(watch.seconds(), accepted);
    }
    Engine::Step step = engine.iterate(spec, point, "throughput", &warm);
    if (!step.ok) {
      result.status = engine.out_of_time() ? SolveStatus::TimeLimit : SolveStatus::SubproblemFailed;
      result.message = "subproblem: " + step.solution.status + " in the throughput phase";
      break;
    }
    point = step.next;
    const double objective = engine.phase_objective(spec, point);
    const double change = std::abs(objective - previous) / std::max(1.0, std::abs(objective));
    previous = objective;
    if (change < settings.objective_tolerance) {
      result.status = SolveStatus::Converged;
      result.message = "converged after " + std::to_string(it) + " throughput iterations";
      break;
    }
  }
  if (result.message.empty()) result.message = "iteration limit reached in the throughput phase";
  result.point = point;
  return result;
}

std::vector<bool> rounded_set(const Iterate& x, const std::vector<bool>& active) {
  std::vector<bool> set(x.lambda.size(), false);
  for (std::size_t k = 0; k < set.size(); ++k) set[k] = active[k] && x.lambda[k] >= 0.5;
  return set;
}

// The guarantee of floor.hpp: a certified SCA plan that serves fewer than the straight-line
// equal-share plan is replaced by it (the message says so); so is a failed certification.
void keep_above_floor(const Scenario& scenario, const Settings& settings, Certified& served,
                      std::ostringstream& notes, const Budget& budget) {
  // Within a time limit, the per-slot refinement gets what is left (the 1/K floor always runs).
  const double left = std::max(0.0, budget.child(time_share::kFloor).time_left());
  // fixed-resources (BFD2/BHD2) plans give every served device 1/K: only that rule is one.
  FloorPlan floor = straight_line_floor(scenario, settings.duplex, left, settings.method != Method::FixedResources);
  if (!floor.ok || (served.ok && floor.evaluation.served <= served.evaluation.served)) return;
  notes << "the " << to_string(settings.method) << " plan "
        << (served.ok ? "served " + std::to_string(served.evaluation.served) : std::string("was not certified"))
        << ", fewer than the straight-line equal-share floor: returned the floor (" << floor.evaluation.served
        << " served); ";
  served.ok = true;
  served.plan = std::move(floor.plan);
  served.plan.method = to_string(settings.method);
  served.evaluation = std::move(floor.evaluation);
}

void finish(SolveResult& result, Engine& engine, double seconds) {
  while (result.message.size() >= 2 && result.message.compare(result.message.size() - 2, 2, "; ") == 0)
    result.message.resize(result.message.size() - 2);
  if (engine.stop_requested() && has_certified_plan(result.status)) {
    result.status = SolveStatus::Interrupted;
    if (result.message.find("stop requested") == std::string::npos) result.message = "stop requested; " + result.message;
  }
  result.history = engine.history();
  result.sca_iterations = static_cast<int>(result.history.size());
  result.ipopt_iterations = engine.ipopt_iterations();
  result.solve_s = seconds;
  result.plan.summary.served = result.evaluation.served;
  result.plan.summary.served_throughput_mbit = result.evaluation.served_throughput_bits / 1e6;
  result.plan.summary.total_throughput_mbit = result.evaluation.total_throughput_bits / 1e6;
  result.plan.summary.solve_s = seconds;
  result.plan.summary.iterations = result.sca_iterations;
}

}  // namespace

namespace {

// solve() without the bound: the outer loops and certification, stopping max-served early at
// `served_target` (-1 = none).
SolveResult solve_to_target(const Scenario& scenario, const Settings& settings, const ProgressCallback& progress,
                            const Plan* start, const std::atomic<bool>* stop, int served_target) {
  SolveResult result;
  require_valid(settings);  // bad input of any kind: InputError (solve.hpp)
  require_valid(scenario);
  Engine engine(scenario, settings, progress, stop);
  engine.set_served_target(settings.objective == Objective::MaxServed ? served_target : -1);
  std::ostringstream notes;

  // ---- max-served (Algorithm 1 / 2), or the start of max-throughput ----
  Certified served;
  PhaseResult phase;
  if (settings.objective == Objective::MaxThroughput && start != nullptr) {
    check_plan_shape(scenario, *start);
    served.evaluation = evaluate(scenario, *start);
    if (!served.evaluation.valid)
      throw InputError({{"start", "the start plan does not pass the evaluator: " +
                                      (served.evaluation.violations.empty() ? std::string("?")
                                                                            : served.evaluation.violations.front().message)}});
    served.ok = true;
    served.plan = *start;
    served.point = engine.point_from_plan(*start);
    phase.status = SolveStatus::Converged;
    phase.message = "started from the given plan";
  } else {
    // Each phase within its share of the time limit (budget.hpp, time_share).
    const bool then_throughput = settings.objective == Objective::MaxThroughput;
    engine.set_phase_share(then_throughput ? time_share::kMaxServedBeforeThroughput : time_share::kMaxServed);
    phase = max_served_loop(engine);
    engine.set_phase_share(then_throughput ? time_share::kMaxServedCertificationBeforeThroughput
                                           : time_share::kMaxServedCertification);
    served = certify(engine, phase.point, false, notes);
    keep_above_floor(scenario, settings, served, notes, engine.budget());
    if (!served.ok) {
      result.status = SolveStatus::CertificationFailed;
      result.message = served.message + "; " + notes.str();
      finish(result, engine, engine.elapsed());
      return result;
    }
    served.point = engine.point_from_plan(served.plan);
  }

  if (settings.objective == Objective::MaxServed) {
    result.status = phase.status;
    result.message = phase.message + "; certified " + std::to_string(served.evaluation.served) + " served" +
                     (notes.str().empty() ? "" : "; " + notes.str());
    result.plan = std::move(served.plan);
    result.evaluation = std::move(served.evaluation);
    result.min_served = result.evaluation.served;
    finish(result, engine, engine.elapsed());
    return result;
  }

  // ---- max-throughput (Algorithm 3 / 4) ----
  const int found = served.evaluation.served;
  int required = settings.min_served >= 0 ? settings.min_served : found;
  result.start_total_throughput_mbit = served.evaluation.total_throughput_bits / 1e6;
  if (required > found) {
    std::ostringstream msg;
    msg << "cannot serve " << required << " devices"
        << (required > scenario.num_devices() ? " (the scenario has only " + std::to_string(scenario.num_devices()) + ")" : "")
        << "; the best found serves " << found;
    if (!settings.allow_fewer) {
      result.status = SolveStatus::TooFewServed;
      result.message = msg.str();
      result.min_served = required;
      finish(result, engine, engine.elapsed());
      return result;
    }
    notes << msg.str() << " (allow_fewer: planning for " << found << "); ";
    required = found;
  }
  result.min_served = required;
  double all_data_bits = 0;
  for (const Device& d : scenario.devices) all_data_bits += d.data_bits;
  if (served.evaluation.total_throughput_bits >= all_data_bits * (1.0 - 1e-9)) {
    // Every bit of every device already arrives: no plan can deliver more.
    result.status = phase.status;
    result.message = phase.message + "; the max-served start already delivers all data of every device";
    result.plan = std::move(served.plan);
    result.plan.objective = Objective::MaxThroughput;
    result.evaluation = evaluate(scenario, result.plan);
    finish(result, engine, engine.elapsed());
    return result;
  }
  engine.set_phase_share(time_share::kThroughput);
  PhaseResult throughput = max_throughput_loop(engine, served.point, required);
  engine.set_phase_share(time_share::kThroughputCertification);
  std::vector<bool> set = rounded_set(throughput.point, engine.servable());
  if (std::count(set.begin(), set.end(), true) < required) {
    set.assign(scenario.num_devices(), false);
    for (int k = 0; k < scenario.num_devices(); ++k) set[k] = served.evaluation.devices[k].served;
    notes << "throughput phase rounded to fewer than " << required << " served: kept the start's set; ";
  }
  Certified best = certify(engine, throughput.point, true, notes, &set);
  if (!best.ok || best.evaluation.served < required ||
      best.evaluation.total_throughput_bits < served.evaluation.total_throughput_bits) {
    notes << "the throughput plan was not better than its max-served start: kept the start; ";
    best = served;
  }
  best.plan.objective = Objective::MaxThroughput;
  best.evaluation = evaluate(scenario, best.plan);
  result.status = throughput.status;
  result.message = throughput.message + "; " + std::to_string(best.evaluation.served) + " served (at least " +
                   std::to_string(required) + "), total " +
                   std::to_string(best.evaluation.total_throughput_bits / 1e6) + " Mbit (start " +
                   std::to_string(result.start_total_throughput_mbit) + ")" +
                   (notes.str().empty() ? "" : "; " + notes.str());
  result.plan = std::move(best.plan);
  result.evaluation = std::move(best.evaluation);
  finish(result, engine, engine.elapsed());
  return result;
}

}  // namespace

// Max-throughput is optimal when the certified total is within this relative gap of the bound.
constexpr double kThroughputOptimalTolerance = 1e-5;

SolveResult solve(const Scenario& scenario, const Settings& settings, const ProgressCallback& progress,
                  const Plan* start, const std::atomic<bool>* stop) {
  if (!settings.compute_bound || !settings.validate().empty())
    return solve_to_target(scenario, settings, progress, start, stop, -1);
  require_valid(scenario);
  // The bound first: its share of the time limit (budget.hpp), and its time counts against it.
  BoundSettings bound_settings;
  if (settings.time_limit_s > 0)
    bound_settings.time_limit_s = std::min(bound_settings.time_limit_s, time_share::kBound * settings.time_limit_s);
  bound_settings.throughput = settings.objective == Objective::MaxThroughput;
  const BoundResult upper = bound(scenario, settings.duplex, bound_settings);
  Settings rest = settings;
  if (settings.time_limit_s > 0)
    rest.time_limit_s = std::max(time_share::kAfterBoundMin_s, settings.time_limit_s - upper.seconds);
  SolveResult result = solve_to_target(scenario, rest, progress, start, stop, upper.upper_bound);
  result.upper_bound = upper.upper_bound;
  result.bound_method = upper.method;
  result.bound_s = upper.seconds;
  result.solve_s += upper.seconds;
  result.plan.summary.solve_s = result.solve_s;
  if (has_certified_plan(result.status)) {
    result.gap = upper.upper_bound - result.evaluation.served;
    if (settings.objective == Objective::MaxServed && result.gap <= 0) {
      result.status = SolveStatus::Optimal;
      result.message += "; optimal: the certified plan serves the upper bound (" + upper.method + ")";
    }
  }
  if (settings.objective == Objective::MaxThroughput) {
    result.throughput_upper_bound_mbit = upper.throughput_upper_bound_mbit;
    if (has_certified_plan(result.status)) {
      result.throughput_gap_mbit = upper.throughput_upper_bound_mbit - result.evaluation.total_throughput_bits / 1e6;
      // No plan delivers more, so the phase's own stopping rule (or limit) no longer matters.
      // The bound carries the evaluator's tolerance allowance (2e-6 relative), hence 1e-5.
      if (result.throughput_gap_mbit <= kThroughputOptimalTolerance * std::max(1.0, upper.throughput_upper_bound_mbit)) {
        result.status = SolveStatus::Optimal;
        result.message += "; optimal: the certified plan delivers the throughput upper bound (" +
                          upper.throughput_method + ")";
      }
    }
  }
  return result;
}

}  // namespace uavrelay
