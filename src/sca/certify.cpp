// Certification: plan extraction, certify_once / certify, the floor (certify.hpp).
#include "sca/certify.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "sca/engine.hpp"
#include "sca/floor.hpp"
#include "uavrelay/channel.hpp"

namespace uavrelay::sca {

// The plan a point describes for the devices in `set` (others get nothing, except in
// max-throughput where `partial` devices keep what they deliver). Unless the resources are
// fixed, bandwidth is trimmed so that the true rates equal the modeled ones: the bits the
// plan really collects are then exactly those the cache bound counted.
Plan extract_plan(const Scenario& scenario, const Settings& settings, const ScaledProblem& p, const Iterate& x,
                  const std::vector<bool>& keep, const std::vector<bool>& claimed) {
  const int K = p.num_devices, N = p.num_slots;
  Plan plan = empty_plan(scenario, settings.duplex);
  plan.objective = settings.objective;
  plan.method = to_string(settings.method);
  for (int n = 0; n < N; ++n) plan.trajectory_m[n] = {x.q[n].x * p.altitude_m, x.q[n].y * p.altitude_m};
  const bool fixed = settings.method == Method::FixedResources;
  for (int k = 0; k < K; ++k) {
    DevicePlan& d = plan.devices[k];
    d.served = claimed[k];
    if (!keep[k]) continue;
    for (int n = 0; n < N; ++n) {
      if (p.in_uplink(k, n)) {
        d.uplink_bandwidth[n] = x.a1[k][n];
        d.uplink_power_w[n] = scenario.devices[k].power_w;
      }
      if (p.in_downlink(k, n)) {
        d.downlink_bandwidth[n] = x.a2[k][n];
        d.downlink_power_w[n] = x.p2[k][n] * scenario.uav_power_w;
      }
    }
  }
  if (fixed) return plan;
  // Downlink first (its power changes the uplink interference), then the uplink.
  PlanRates rates = plan_rates(scenario, plan);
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
  rates = plan_rates(scenario, plan);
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
  Plan plan = extract_plan(engine.scenario(), settings, p, x, keep, set);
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
                  const std::vector<bool>* forced_set) {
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

}  // namespace uavrelay::sca
