// The joint fleet method (fleet_joint.hpp, docs/ALGORITHM.md "Fleets"): from the partitioned
// plan, Gauss-Seidel rounds over the UAVs. UAV m is re-planned by the single-UAV SCA with its
// own devices plus every device no UAV serves yet (those it could reach), beside the other
// UAVs' current trajectories (the separation rows of sca/keep_out.hpp), its SCA starting from
// its current plan; the re-plan is kept
// only when the fleet plan put together passes the fleet evaluator and serves more (or, in
// max-throughput, as many with more bits). Every accepted step is a certified fleet plan, so
// the result never serves fewer than the partitioned start.
#include "fleet/fleet_joint.hpp"

#include <algorithm>
#include <cmath>

#include "sca/budget.hpp"
#include "sca/keep_out.hpp"
#include "uavrelay/channel.hpp"

namespace uavrelay::fleet_internal {

namespace {

// Rounds at most without a time limit: each accepted round serves at least one more device,
// so K bounds them anyway; this keeps a hostile case from running K rounds of M solves.
constexpr int kMaxRounds = 8;
// The share of the time limit the partitioned start (its bound included) gets; the rounds
// run until the limit.
constexpr double kStartShare = 0.5;
// Relative throughput gain that counts as "more" in max-throughput (below it is noise).
constexpr double kThroughputGain = 1e-9;

// Max-served: more served. Max-throughput: more served up to the required count `required`
// (-1 = no count: every device counts), then more bits in total.
bool better(const FleetEvaluation& candidate, const FleetEvaluation& current, bool throughput, int required) {
  auto counted = [&](int served) { return throughput && required >= 0 ? std::min(served, required) : served; };
  if (counted(candidate.served) != counted(current.served)) return counted(candidate.served) > counted(current.served);
  return throughput &&
         candidate.total_throughput_bits > current.total_throughput_bits * (1.0 + kThroughputGain) + 1e-9;
}

// The plan with UAV m's part replaced by `replanned`, a plan of UAV m's subscenario over
// `candidates`: devices it gives any link to (or serves) become UAV m's; its own devices stay
// with it; the other candidates keep their UAV and entries.
FleetPlan with_replanned_uav(const FleetPlan& plan, int uav, const std::vector<int>& candidates, const Plan& replanned) {
  FleetPlan out = plan;
  out.uavs[uav].trajectory_m = replanned.trajectory_m;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const int k = candidates[i];
    const DevicePlan& d = replanned.devices[i];
    auto any = [](const std::vector<double>& v) {
      return std::any_of(v.begin(), v.end(), [](double x) { return x > 0; });
    };
    const bool used = d.served || any(d.uplink_bandwidth) || any(d.downlink_bandwidth) || any(d.downlink_power_w);
    if (used || plan.association[k] == uav) {
      out.association[k] = uav;
      out.devices[k] = d;
    }
  }
  return out;
}

}  // namespace

bool uav_can_collect(const FleetScenario& fleet, int uav, int device, Duplex duplex) {
  const Scenario sub = uav_subscenario(fleet, uav, {device});
  const Windows w = device_windows(sub, 0, duplex);
  if (w.uplink_length() <= 0 || w.downlink_length() <= 0) return false;
  const Device& d = sub.devices[0];
  const double step = sub.max_speed_mps * sub.slot_s;
  double bits = 0;
  for (int n = w.uplink_first; n <= w.uplink_last; ++n) {
    // Slot n (1-based) lies within (n - 1) steps of q_I and (N - n) steps of q_F.
    const double from_start = std::hypot(d.position_m.x - sub.start_m.x, d.position_m.y - sub.start_m.y) - (n - 1) * step;
    const double from_end = std::hypot(d.position_m.x - sub.end_m.x, d.position_m.y - sub.end_m.y) - (sub.slots - n) * step;
    const double ground = std::max({0.0, from_start, from_end});
    const double squared = sub.altitude_m * sub.altitude_m + ground * ground;
    const double snr = link_snr(std::exp(-kEulerGamma), sub.ref_gain, d.power_w, squared, sub.pathloss_exponent, sub.noise_w);
    bits += sub.slot_s * link_rate_bps(1.0, sub.bandwidth_hz, snr);
  }
  // A little slack: this is a filter, and rounding must never drop a device that just fits.
  return bits * (1.0 + 1e-6) >= d.data_bits;
}

FleetSolveResult solve_fleet_joint(const FleetScenario& fleet, const Settings& settings, const ProgressCallback& progress,
                                   const std::atomic<bool>* stop) {
  const int num_uavs = fleet.num_uavs();
  const int num_devices = fleet.num_devices();
  const sca::Budget budget(settings.time_limit_s, stop);
  const bool throughput = settings.objective == Objective::MaxThroughput;

  // The start: the partitioned plan (and the fleet bound), within its share of the limit.
  // The required served count of max-throughput is the fleet's; each UAV keeps its own.
  const int required = throughput ? settings.min_served : -1;
  if (num_uavs > 1 && settings.delivery_target > 0)
    throw InputError({{"delivery_target", std::string("is not available with the joint fleet method (sca); use "
                                                      "the method \"partitioned\", which plans each UAV's share for it")}});
  if (num_uavs > 1 && required > num_devices && !settings.allow_fewer) {
    FleetSolveResult refused;
    refused.status = SolveStatus::TooFewServed;
    refused.message = "cannot serve " + std::to_string(required) + " devices (the scenario has only " +
                      std::to_string(num_devices) + ")";
    return refused;
  }
  Settings start_settings = settings;
  if (num_uavs > 1) start_settings.min_served = -1;  // one UAV: solve() itself takes it
  if (budget.limited() && num_uavs > 1) start_settings.time_limit_s = kStartShare * settings.time_limit_s;
  FleetSolveResult result = solve_fleet(fleet, FleetMethod::Partitioned, start_settings, progress, stop);
  if (!has_certified_plan(result.status) || num_uavs == 1) {
    // One UAV already had every device: its plan is solve()'s (nothing to coordinate).
    result.plan.method = to_string(FleetMethod::Sca);
    if (has_certified_plan(result.status))
      finish_fleet_result(fleet, FleetMethod::Sca, settings, stop, result.status, "", std::move(result.plan),
                          std::move(result.evaluation), result);
    return result;
  }
  const SolveStatus start_status = result.status;
  const int start_served = result.evaluation.served;
  FleetPlan plan = result.plan;
  FleetEvaluation evaluation = result.evaluation;
  plan.method = to_string(FleetMethod::Sca);

  // Which UAV could collect which device at all (the candidates' filter), once.
  std::vector<std::vector<bool>> reachable(num_uavs, std::vector<bool>(num_devices));
  for (int m = 0; m < num_uavs; ++m)
    for (int k = 0; k < num_devices; ++k) reachable[m][k] = uav_can_collect(fleet, m, k, settings.duplex);

  // What each UAV's last re-plan was given: the re-plan is deterministic, so the same
  // candidates beside the same nearby trajectories would give the same (rejected) plan again.
  struct Inputs {
    std::vector<int> candidates;
    std::vector<std::vector<Vec2>> nearby;  // trajectories of the UAVs within d_sep in altitude
    bool operator==(const Inputs& o) const {
      if (candidates != o.candidates || nearby.size() != o.nearby.size()) return false;
      for (std::size_t j = 0; j < nearby.size(); ++j)
        if (!std::equal(nearby[j].begin(), nearby[j].end(), o.nearby[j].begin(), o.nearby[j].end(),
                        [](Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }))
          return false;
      return true;
    }
  };
  std::vector<Inputs> last_inputs(num_uavs);
  int rounds = 0, accepted = 0, record = 0;
  bool out_of_time = false;
  // Max-served at the bound already: no plan serves more.
  const bool at_bound = !throughput && result.upper_bound >= 0 && evaluation.served >= result.upper_bound;
  for (int round = 1; round <= kMaxRounds && !out_of_time && !at_bound; ++round) {
    ++rounds;
    bool gained = false;
    for (int m = 0; m < num_uavs; ++m) {
      if (budget.expired()) {
        out_of_time = true;
        break;
      }
      // Its own devices, then those nobody serves that it could reach, in scenario order.
      std::vector<int> candidates;
      int offered = 0;
      for (int k = 0; k < num_devices; ++k) {
        const bool own = plan.association[k] == m;
        const bool free = !evaluation.devices[k].served && reachable[m][k];
        if (own || free) candidates.push_back(k);
        offered += !own && free;
      }
      // Nothing new to serve: its plan stays, unless the partitioned plan put it on its straight
      // line for the separation (beside the others it may now fly an optimized path again).
      const bool straightened = std::find(result.straightened_uavs.begin(), result.straightened_uavs.end(),
                                          fleet.uavs[m].id) != result.straightened_uavs.end();
      if (offered == 0 && !(straightened && round == 1)) continue;
      Inputs inputs{candidates, {}};
      for (int j = 0; j < num_uavs; ++j)
        if (j != m && std::abs(fleet.uavs[j].altitude_m - fleet.uavs[m].altitude_m) < fleet.min_separation_m)
          inputs.nearby.push_back(plan.uavs[j].trajectory_m);
      if (round > 1 && inputs == last_inputs[m]) continue;
      last_inputs[m] = inputs;
      const Scenario sub = uav_subscenario(fleet, m, candidates);
      sca::KeepOutRequest request;
      request.min_separation_m = fleet.min_separation_m;
      for (int j = 0; j < num_uavs; ++j)
        if (j != m) request.others.push_back({plan.uavs[j].trajectory_m, fleet.uavs[j].altitude_m});
      request.start_trajectory_m = plan.uavs[m].trajectory_m;
      // Max-served starts from its current part, the devices new to it with nothing (their
      // entries, if any, are another UAV's links): the relaxation then starts at what the UAV
      // already serves (measured: from Psi^(0) the larger set often ends below it).
      Plan current = uav_subplan(plan, m, candidates);
      const Plan nothing = empty_plan(sub, settings.duplex);
      for (std::size_t i = 0; i < candidates.size(); ++i)
        if (plan.association[candidates[i]] != m) current.devices[i] = nothing.devices[i];
      // (It is the fleet evaluator's part of UAV m, so the single evaluator passes it; if it
      // ever did not, Psi^(0) on the current trajectory is the start.)
      if (evaluate(sub, current).valid) request.start_plan = &current;
      request.served_target = static_cast<int>(candidates.size());
      Settings s = settings;
      s.compute_bound = false;
      s.min_served = -1;
      // What is left, shared by the UAVs left in this round.
      if (budget.limited()) s.time_limit_s = std::max(1e-3, budget.time_left() / (num_uavs - m));
      ProgressCallback tagged;
      if (progress) {
        const std::string prefix = "joint" + std::to_string(round) + "/" + fleet.uavs[m].id + "/";
        tagged = [prefix, &progress](const IterationRecord& r) {
          IterationRecord t = r;
          t.phase = prefix + r.phase;
          progress(t);
        };
      }
      SolveResult replanned = sca::solve_keeping_out(sub, s, request, tagged, stop);
      std::string verdict;
      FleetEvaluation next_evaluation;
      if (!has_certified_plan(replanned.status)) {
        verdict = std::string("rejected: ") + to_string(replanned.status);
      } else {
        FleetPlan next = with_replanned_uav(plan, m, candidates, replanned.plan);
        next_evaluation = evaluate(fleet, next);
        if (!next_evaluation.valid) {
          verdict = "rejected: " + next_evaluation.violations.front().constraint;
        } else if (!better(next_evaluation, evaluation, throughput, required)) {
          verdict = "rejected: no gain";
        } else {
          verdict = "accepted";
          gained = true;
          ++accepted;
          plan = std::move(next);
          result.per_uav[m] = replanned;
          // It flies its re-planned path now, no longer its straight line.
          auto& straight = result.straightened_uavs;
          straight.erase(std::remove(straight.begin(), straight.end(), fleet.uavs[m].id), straight.end());
        }
      }
      if (progress) {
        // One line per re-plan: the round, the UAV, the fleet's served count before and after.
        IterationRecord line;
        line.iteration = ++record;
        line.phase = "joint-round";
        line.objective = evaluation.served;
        line.served_rounded = verdict == "accepted" ? next_evaluation.served : evaluation.served;
        line.subproblem_status = "round " + std::to_string(round) + " " + fleet.uavs[m].id + ": " +
                                 std::to_string(evaluation.served) + " -> " +
                                 std::to_string(verdict == "accepted" ? next_evaluation.served : evaluation.served) +
                                 " served (" + verdict + ", " + std::to_string(offered) + " offered)";
        line.elapsed_s = budget.elapsed();
        progress(line);
      }
      if (verdict == "accepted") evaluation = std::move(next_evaluation);
    }
    if (!gained) break;
  }

  std::string notes = at_bound ? " joint: the partitioned plan serves the bound, no rounds needed"
                               : " joint: " + std::to_string(rounds) + " rounds, " + std::to_string(accepted) +
                                     " re-plans accepted (partitioned served " + std::to_string(start_served) + ")";
  SolveStatus status = start_status;
  if (out_of_time && !budget.stop_requested()) {
    status = worse_status(status, SolveStatus::TimeLimit);
    notes += ", time limit reached";
  }
  result.solve_s = budget.elapsed();
  if (required > evaluation.served) {
    const std::string why = "cannot serve " + std::to_string(required) + " devices; the best found serves " +
                            std::to_string(evaluation.served);
    if (!settings.allow_fewer) {
      result.status = SolveStatus::TooFewServed;
      result.message = why;
      result.plan = std::move(plan);
      result.evaluation = std::move(evaluation);
      return result;
    }
    notes += "; " + why + " (allow_fewer)";
  }
  finish_fleet_result(fleet, FleetMethod::Sca, settings, stop, status, notes, std::move(plan), std::move(evaluation),
                      result);
  return result;
}

}  // namespace uavrelay::fleet_internal
