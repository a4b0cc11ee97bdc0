// Fleet planning by a split (docs/ALGORITHM.md "Fleets"; the joint method starts from it in
// fleet_joint.cpp): the devices are split
// among the UAVs first, then each UAV's share is planned alone by the single-UAV solve() on
// its subscenario (its band, noise, cache, and the fleet's e_max in HD). The bands are
// orthogonal, so the only coupling left is the separation; a plan that breaks it is repaired
// by putting one UAV of the offending pair on its straight line. The fleet bound of
// docs/BOUND.md "Fleets" is here too.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include <nlohmann/json.hpp>

#include "bound/coupled_bound.hpp"
#include "fleet/fleet_joint.hpp"
#include "uavrelay/fleet.hpp"

namespace uavrelay {

namespace fleet_internal {

SolveStatus worse_status(SolveStatus a, SolveStatus b) {
  auto rank = [](SolveStatus s) {
    switch (s) {
      case SolveStatus::Optimal: return 0;
      case SolveStatus::Converged: return 1;
      default: return 2;
    }
  };
  return rank(b) > rank(a) ? b : a;
}

}  // namespace fleet_internal

using fleet_internal::worse_status;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const double vx = b.x - a.x, vy = b.y - a.y;
  const double length2 = vx * vx + vy * vy;
  double t = length2 > 0 ? ((p.x - a.x) * vx + (p.y - a.y) * vy) / length2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - (a.x + t * vx), p.y - (a.y + t * vy));
}

// Capacity-constrained assignment of points to centres: most decided point first (largest
// gap between its nearest and second-nearest centre), each to its nearest centre with room.
std::vector<int> assign_with_caps(const std::vector<std::vector<double>>& cost, const std::vector<int>& caps) {
  const std::size_t num_points = cost.size();
  const std::size_t num_centres = caps.size();
  std::vector<double> regret(num_points, 0.0);
  for (std::size_t k = 0; k < num_points; ++k) {
    std::vector<double> sorted = cost[k];
    std::sort(sorted.begin(), sorted.end());
    regret[k] = num_centres > 1 ? sorted[1] - sorted[0] : 0.0;
  }
  std::vector<std::size_t> order(num_points);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return regret[a] > regret[b]; });
  std::vector<int> room = caps, assignment(num_points, 0);
  for (std::size_t k : order) {
    int best = -1;
    for (std::size_t c = 0; c < num_centres; ++c)
      if (room[c] > 0 && (best < 0 || cost[k][c] < cost[k][best])) best = static_cast<int>(c);
    if (best < 0) best = 0;  // unreachable: the caps add up to at least the points
    assignment[k] = best;
    --room[best];
  }
  return assignment;
}

// A UAV's part of the fleet plan: what its single-UAV solve returned, for its devices.
struct UavPart {
  std::vector<int> devices;
  Plan plan;
  bool straight = false;
};

}  // namespace

const char* to_string(FleetMethod method) {
  switch (method) {
    case FleetMethod::Partitioned: return "partitioned";
    case FleetMethod::FixedTrajectory: return "fixed-trajectory";
    case FleetMethod::FixedResources: return "fixed-resources";
    case FleetMethod::Sca: return "sca";
  }
  return "partitioned";
}

FleetMethod fleet_method_from_string(const std::string& text) {
  if (text == "partitioned") return FleetMethod::Partitioned;
  if (text == "fixed-trajectory") return FleetMethod::FixedTrajectory;
  if (text == "fixed-resources") return FleetMethod::FixedResources;
  if (text == "sca") return FleetMethod::Sca;
  throw InputError({{"method", "must be \"sca\", \"partitioned\", \"fixed-trajectory\" or \"fixed-resources\" for a "
                               "fleet, got \"" + text + "\""}});
}

std::vector<int> partition_devices(const FleetScenario& fleet) {
  const auto& devices = fleet.common.devices;
  const std::size_t num_devices = devices.size();
  const int num_uavs = fleet.num_uavs();
  if (num_uavs <= 1 || num_devices == 0) return std::vector<int>(num_devices, 0);

  // Caps: each UAV at most its share of the band, in devices (rounded up).
  double total_band = 0;
  for (const FleetUav& uav : fleet.uavs) total_band += uav.bandwidth_hz;
  std::vector<int> caps(num_uavs);
  for (int m = 0; m < num_uavs; ++m)
    caps[m] = static_cast<int>(std::ceil(static_cast<double>(num_devices) * fleet.uavs[m].bandwidth_hz / total_band - 1e-9));
  while (std::accumulate(caps.begin(), caps.end(), 0) < static_cast<int>(num_devices)) ++caps[0];

  // Seeds: the devices at evenly spaced ranks of their angle around the devices' centroid,
  // so that the clusters start as sectors of the area.
  Vec2 centroid;
  for (const Device& d : devices) centroid.x += d.position_m.x, centroid.y += d.position_m.y;
  centroid.x /= num_devices, centroid.y /= num_devices;
  std::vector<std::size_t> by_angle(num_devices);
  std::iota(by_angle.begin(), by_angle.end(), 0);
  auto angle = [&](std::size_t k) {
    return std::atan2(devices[k].position_m.y - centroid.y, devices[k].position_m.x - centroid.x);
  };
  std::stable_sort(by_angle.begin(), by_angle.end(), [&](std::size_t a, std::size_t b) { return angle(a) < angle(b); });
  std::vector<Vec2> centres(num_uavs);
  for (int c = 0; c < num_uavs; ++c)
    centres[c] = devices[by_angle[static_cast<std::size_t>((c + 0.5) * num_devices / num_uavs)]].position_m;

  // Balanced k-means (Lloyd steps with the capacity-constrained assignment); the caps here are
  // equal counts, the band caps apply when clusters are given to UAVs below.
  std::vector<int> equal_caps(num_uavs, static_cast<int>((num_devices + num_uavs - 1) / num_uavs));
  std::vector<int> cluster(num_devices, 0);
  std::vector<std::vector<double>> cost(num_devices, std::vector<double>(num_uavs));
  for (int iteration = 0; iteration < 25; ++iteration) {
    for (std::size_t k = 0; k < num_devices; ++k)
      for (int c = 0; c < num_uavs; ++c)
        cost[k][c] = std::hypot(devices[k].position_m.x - centres[c].x, devices[k].position_m.y - centres[c].y);
    const std::vector<int> next = assign_with_caps(cost, equal_caps);
    const bool moved = next != cluster || iteration == 0;
    cluster = next;
    std::vector<Vec2> sum(num_uavs);
    std::vector<int> count(num_uavs, 0);
    for (std::size_t k = 0; k < num_devices; ++k) {
      sum[cluster[k]].x += devices[k].position_m.x;
      sum[cluster[k]].y += devices[k].position_m.y;
      ++count[cluster[k]];
    }
    for (int c = 0; c < num_uavs; ++c)
      if (count[c] > 0) centres[c] = {sum[c].x / count[c], sum[c].y / count[c]};
    if (!moved) break;
  }

  // Clusters to UAVs: cluster centres to the nearest UAV path (segment q_I^m -> q_F^m), most
  // decided first; then every device to its cluster's UAV, within the band caps (a device
  // beyond a cap goes to the UAV whose path is nearest with room).
  std::vector<std::vector<double>> centre_cost(num_uavs, std::vector<double>(num_uavs));
  for (int c = 0; c < num_uavs; ++c)
    for (int m = 0; m < num_uavs; ++m)
      centre_cost[c][m] = distance_to_segment(centres[c], fleet.uavs[m].start_m, fleet.uavs[m].end_m);
  const std::vector<int> uav_of_cluster = assign_with_caps(centre_cost, std::vector<int>(num_uavs, 1));
  std::vector<std::vector<double>> device_cost(num_devices, std::vector<double>(num_uavs));
  for (std::size_t k = 0; k < num_devices; ++k)
    for (int m = 0; m < num_uavs; ++m)
      device_cost[k][m] = (uav_of_cluster[cluster[k]] == m ? 0.0 : 1e12) +
                          distance_to_segment(devices[k].position_m, fleet.uavs[m].start_m, fleet.uavs[m].end_m);
  return assign_with_caps(device_cost, caps);
}

namespace {

// min(K, sum_m b_m), the per-UAV bounds sharing settings.time_limit_s (docs/BOUND.md
// "Fleets"); the throughput likewise.
FleetBoundResult sum_of_uav_bounds(const FleetScenario& fleet, Duplex duplex, const BoundSettings& settings) {
  const auto start = Clock::now();
  FleetBoundResult result;
  const int num_uavs = fleet.num_uavs();
  long long served_sum = 0;
  double throughput_sum = 0;
  result.milp_optimal = true;
  for (int m = 0; m < num_uavs; ++m) {
    // What is left, shared by the UAVs left: one that ran over its share takes it from the next.
    BoundSettings each = settings;
    each.time_limit_s = std::max(1e-3, (settings.time_limit_s - seconds_since(start)) / (num_uavs - m));
    result.per_uav.push_back(bound(uav_subscenario(fleet, m, all_devices(fleet)), duplex, each));
    served_sum += result.per_uav.back().upper_bound;
    throughput_sum += result.per_uav.back().throughput_upper_bound_mbit;
    result.milp_optimal = result.milp_optimal && result.per_uav.back().milp_optimal;
  }
  // The sum of M > 1 doubles is rounded outward (one step up per addition covers the error).
  if (num_uavs > 1)
    for (int m = 1; m < num_uavs; ++m) throughput_sum = std::nextafter(throughput_sum, HUGE_VAL);
  const int num_devices = fleet.num_devices();
  result.upper_bound = static_cast<int>(std::min<long long>(num_devices, served_sum));
  result.method = served_sum > num_devices ? "device-count" : "sum-of-uavs";
  double total_data_mbit = 0;
  for (const Device& d : fleet.common.devices) total_data_mbit += d.data_bits / 1e6;
  total_data_mbit = std::nextafter(total_data_mbit, HUGE_VAL);
  result.throughput_upper_bound_mbit = num_uavs > 1 ? std::min(throughput_sum, total_data_mbit) : throughput_sum;
  result.seconds = seconds_since(start);
  return result;
}

// The coupled MILP (RF) within `time_limit_s`, into `result` where it is tighter (M > 1).
void tighten_with_coupled_bound(const FleetScenario& fleet, Duplex duplex, double time_limit_s, bool pair_cuts,
                                FleetBoundResult& result) {
  if (fleet.num_uavs() < 2 || !(time_limit_s > 0)) return;
  std::vector<Scenario> alone;
  for (int m = 0; m < fleet.num_uavs(); ++m) alone.push_back(uav_subscenario(fleet, m, all_devices(fleet)));
  const bound_internal::CoupledBound coupled = bound_internal::coupled_served_bound(alone, duplex, time_limit_s, pair_cuts);
  result.coupled_upper_bound = coupled.upper_bound;
  result.seconds += coupled.seconds;
  if (coupled.upper_bound >= 0 && coupled.upper_bound < result.upper_bound) {
    result.upper_bound = coupled.upper_bound;
    result.method = coupled.milp_optimal ? "coupled-milp" : "coupled-milp-time-limit";
    result.milp_optimal = coupled.milp_optimal;
  }
}

}  // namespace

FleetBoundResult fleet_bound(const FleetScenario& fleet, Duplex duplex, const BoundSettings& settings) {
  require_valid(fleet);
  // With M > 1 the per-UAV bounds get half the time and the coupled MILP what is left.
  const bool coupled = fleet.num_uavs() > 1;
  BoundSettings sums = settings;
  if (coupled) sums.time_limit_s = settings.time_limit_s / 2;
  FleetBoundResult result = sum_of_uav_bounds(fleet, duplex, sums);
  if (coupled)
    tighten_with_coupled_bound(fleet, duplex, settings.time_limit_s - result.seconds, settings.pair_cuts, result);
  return result;
}

namespace {

// The bound's share of a fleet solve: a fifth of the time limit at most, as solve() does.
BoundSettings fleet_bound_share(const Settings& settings) {
  BoundSettings bound_settings;
  if (settings.time_limit_s > 0)
    bound_settings.time_limit_s = std::min(bound_settings.time_limit_s, 0.2 * settings.time_limit_s);
  bound_settings.throughput = settings.objective == Objective::MaxThroughput;
  return bound_settings;
}

// The sum of the UAVs' bounds, before the planning, in the bound's share (docs/BOUND.md).
FleetBoundResult add_fleet_bound(const FleetScenario& fleet, const Settings& settings, FleetSolveResult& result) {
  const BoundSettings bound_settings = fleet_bound_share(settings);
  FleetBoundResult fleet_upper = sum_of_uav_bounds(fleet, settings.duplex, bound_settings);
  result.upper_bound = fleet_upper.upper_bound;
  if (bound_settings.throughput) result.throughput_upper_bound_mbit = fleet_upper.throughput_upper_bound_mbit;
  result.bound_s = fleet_upper.seconds;
  return fleet_upper;
}

// The coupled MILP after the planning, in what the sums left of the bound's share and of the
// time limit: it never takes time from the plan.
void add_coupled_fleet_bound(const FleetScenario& fleet, const Settings& settings, double time_left_s,
                             FleetBoundResult& fleet_upper, FleetSolveResult& result) {
  const BoundSettings share = fleet_bound_share(settings);
  double budget_s = share.time_limit_s - fleet_upper.seconds;
  if (settings.time_limit_s > 0) budget_s = std::min(budget_s, time_left_s);
  tighten_with_coupled_bound(fleet, settings.duplex, budget_s, share.pair_cuts, fleet_upper);
  result.upper_bound = fleet_upper.upper_bound;
  result.bound_s = fleet_upper.seconds;
}

// The UAV of a separation violation to re-plan on its straight line: of the pair, the one not
// yet straight (the one serving fewer; the later one on a tie); -1 when both are straight.
int uav_to_straighten(const FleetScenario& fleet, const FleetEvaluation& evaluation, const FleetViolation& separation,
                      const std::vector<UavPart>& parts) {
  int a = -1, b = -1;
  for (int m = 0; m < fleet.num_uavs(); ++m) {
    if (fleet.uavs[m].id == separation.uav) a = m;
    if (fleet.uavs[m].id == separation.other_uav) b = m;
  }
  int chosen = -1;
  if (!parts[a].straight && !parts[b].straight)
    chosen = evaluation.uavs[a].served < evaluation.uavs[b].served ? a : b;
  else if (!parts[a].straight)
    chosen = a;
  else if (!parts[b].straight)
    chosen = b;
  return chosen;
}

// The fleet plan of the UAVs' plans, each device's entries where the association puts it.
FleetPlan assemble_fleet_plan(const FleetScenario& fleet, FleetMethod method, const Settings& settings,
                              const std::vector<int>& association, const std::vector<UavPart>& parts) {
  FleetPlan plan = empty_fleet_plan(fleet, settings.duplex);
  plan.objective = settings.objective;
  plan.method = to_string(method);
  plan.association = association;
  for (int m = 0; m < fleet.num_uavs(); ++m) {
    plan.uavs[m].trajectory_m = parts[m].plan.trajectory_m;
    for (std::size_t i = 0; i < parts[m].devices.size(); ++i) {
      DevicePlan device = parts[m].plan.devices[i];
      plan.devices[parts[m].devices[i]] = std::move(device);
    }
  }
  return plan;
}

}  // namespace

namespace fleet_internal {

void finish_fleet_result(const FleetScenario& fleet, FleetMethod method, const Settings& settings,
                         const std::atomic<bool>* stop, SolveStatus status, const std::string& notes, FleetPlan plan,
                         FleetEvaluation evaluation, FleetSolveResult& result) {
  int iterations = 0;
  for (const SolveResult& r : result.per_uav) iterations += r.sca_iterations;
  plan.summary.served = evaluation.served;
  plan.summary.served_throughput_mbit = evaluation.served_throughput_bits / 1e6;
  plan.summary.total_throughput_mbit = evaluation.total_throughput_bits / 1e6;
  plan.summary.solve_s = result.solve_s;
  plan.summary.iterations = iterations;
  result.plan = std::move(plan);
  result.evaluation = std::move(evaluation);
  if (result.upper_bound >= 0) result.gap = result.upper_bound - result.evaluation.served;
  if (result.throughput_upper_bound_mbit >= 0)
    result.throughput_gap_mbit = result.throughput_upper_bound_mbit - result.evaluation.total_throughput_bits / 1e6;
  if (stop && stop->load()) status = worse_status(status, SolveStatus::Interrupted);
  if (settings.objective == Objective::MaxServed && result.gap == 0) status = SolveStatus::Optimal;
  // As solve(): max-throughput within 1e-5 (relative) of the throughput bound is optimal.
  if (settings.objective == Objective::MaxThroughput && result.throughput_upper_bound_mbit > 0 &&
      result.throughput_gap_mbit <= 1e-5 * result.throughput_upper_bound_mbit)
    status = SolveStatus::Optimal;
  result.status = status;
  result.message = std::string(to_string(method)) + ": " + std::to_string(result.evaluation.served) + " of " +
                   std::to_string(fleet.num_devices()) + " served by " + std::to_string(fleet.num_uavs()) + " UAVs";
  if (!result.straightened_uavs.empty()) {
    result.message += "; on their straight line for the separation:";
    for (const auto& id : result.straightened_uavs) result.message += " " + id;
  }
  if (!notes.empty()) result.message += ";" + notes;
}

}  // namespace fleet_internal

using fleet_internal::finish_fleet_result;

FleetSolveResult solve_fleet(const FleetScenario& fleet, FleetMethod method, const Settings& settings,
                             const ProgressCallback& progress, const std::atomic<bool>* stop) {
  require_valid(fleet);
  require_valid(settings);
  if (settings.method != Method::SCA)
    throw InputError({{"method", std::string("a fleet's method is given by FleetMethod; leave Settings::method at \"sca\"")}});
  if (method == FleetMethod::Sca) return fleet_internal::solve_fleet_joint(fleet, settings, progress, stop);
  if (settings.min_served >= 0 && fleet.num_uavs() > 1)
    throw InputError({{"min_served", std::string("is for one UAV or the joint method (sca): a split fleet's "
                                                 "max-throughput keeps each UAV's own max-served count (leave it at -1)")}});
  const auto start = Clock::now();
  FleetSolveResult result;
  const int num_uavs = fleet.num_uavs();
  const bool has_limit = settings.time_limit_s > 0;

  // The fleet bound first. With one UAV its own solve computes this very bound (its share is
  // every device).
  FleetBoundResult fleet_upper;
  if (settings.compute_bound && num_uavs > 1) fleet_upper = add_fleet_bound(fleet, settings, result);

  const std::vector<int> association = partition_devices(fleet);
  std::vector<UavPart> parts(num_uavs);
  for (std::size_t k = 0; k < association.size(); ++k) parts[association[k]].devices.push_back(static_cast<int>(k));
  result.per_uav.resize(num_uavs);

  auto time_left = [&]() { return settings.time_limit_s - seconds_since(start); };
  auto uav_settings = [&](int m, Method single_method) {
    Settings s = settings;
    s.method = single_method;
    if (has_limit) s.time_limit_s = std::max(1e-3, time_left() / (num_uavs - m));
    return s;
  };
  auto uav_progress = [&](int m) -> ProgressCallback {
    if (!progress) return {};
    const std::string prefix = fleet.uavs[m].id + "/";
    return [prefix, &progress](const IterationRecord& record) {
      IterationRecord tagged = record;
      tagged.phase = prefix + record.phase;
      progress(tagged);
    };
  };
  // A plan of UAV m on its straight line: fixed-trajectory, or equal shares for fixed-resources.
  auto plan_straight = [&](int m, const Scenario& sub, bool equal_shares, int slot_in_turn) {
    if (sub.devices.empty()) return empty_plan(sub, settings.duplex);
    if (equal_shares) {
      Plan plan = equal_share_plan(sub, settings.duplex);
      const Evaluation e = evaluate(sub, plan);
      for (std::size_t i = 0; i < plan.devices.size(); ++i) plan.devices[i].served = e.devices[i].served;
      return plan;
    }
    SolveResult r = solve(sub, uav_settings(slot_in_turn, Method::FixedTrajectory), uav_progress(m), nullptr, stop);
    Plan plan = has_certified_plan(r.status) ? r.plan : empty_plan(sub, settings.duplex);
    result.per_uav[m] = std::move(r);
    return plan;
  };

  const Method single_method = method == FleetMethod::Partitioned       ? Method::SCA
                               : method == FleetMethod::FixedTrajectory ? Method::FixedTrajectory
                                                                        : Method::FixedResources;
  SolveStatus status = SolveStatus::Converged;
  std::string notes;
  for (int m = 0; m < num_uavs; ++m) {
    const Scenario sub = uav_subscenario(fleet, m, parts[m].devices);
    if (parts[m].devices.empty()) {
      parts[m].plan = empty_plan(sub, settings.duplex);
      parts[m].straight = true;
      continue;
    }
    SolveResult r = solve(sub, uav_settings(m, single_method), uav_progress(m), nullptr, stop);
    if (has_certified_plan(r.status)) {
      parts[m].plan = r.plan;
      parts[m].straight = single_method == Method::FixedTrajectory;
      status = worse_status(status, r.status);
    } else {
      // Nothing certified for this share: the UAV flies its straight line and serves nobody.
      parts[m].plan = empty_plan(sub, settings.duplex);
      parts[m].straight = true;
      notes += " UAV " + fleet.uavs[m].id + ": " + to_string(r.status) + " (" + r.message + "), planned empty;";
      status = worse_status(status, SolveStatus::IterationLimit);
    }
    result.per_uav[m] = std::move(r);
  }

  auto assemble = [&]() { return assemble_fleet_plan(fleet, method, settings, association, parts); };

  FleetPlan plan = assemble();
  FleetEvaluation evaluation = evaluate(fleet, plan);
  // Separation repair: the UAV of the first offending pair that is not yet straight (the one
  // serving fewer; the later one on a tie) is re-planned on its straight line.
  for (int repair = 0; repair < num_uavs && !evaluation.valid; ++repair) {
    const auto separation = std::find_if(evaluation.violations.begin(), evaluation.violations.end(),
                                         [](const FleetViolation& v) { return v.constraint == "separation"; });
    if (separation == evaluation.violations.end()) break;
    const int chosen = uav_to_straighten(fleet, evaluation, *separation, parts);
    if (chosen < 0) break;  // both on their straight lines: nothing left to repair with
    const Scenario sub = uav_subscenario(fleet, chosen, parts[chosen].devices);
    parts[chosen].plan = plan_straight(chosen, sub, single_method == Method::FixedResources, num_uavs - 1);
    parts[chosen].straight = true;
    result.straightened_uavs.push_back(fleet.uavs[chosen].id);
    plan = assemble();
    evaluation = evaluate(fleet, plan);
  }

  // Not after a stop request: the caller wants the plan now.
  const bool stop_requested = stop != nullptr && stop->load();
  if (settings.compute_bound && num_uavs > 1 && evaluation.valid && !stop_requested)
    add_coupled_fleet_bound(fleet, settings, time_left(), fleet_upper, result);
  if (settings.compute_bound && num_uavs == 1 && result.per_uav[0].upper_bound >= 0) {
    result.upper_bound = result.per_uav[0].upper_bound;
    result.throughput_upper_bound_mbit = result.per_uav[0].throughput_upper_bound_mbit;
    result.bound_s = result.per_uav[0].bound_s;
  }
  result.solve_s = seconds_since(start);
  if (!evaluation.valid) {
    result.status = SolveStatus::CertificationFailed;
    result.message = "no fleet plan passed the evaluator (" + evaluation.violations.front().constraint + ": " +
                     evaluation.violations.front().message + ")";
    result.evaluation = std::move(evaluation);
    return result;
  }
  finish_fleet_result(fleet, method, settings, stop, status, notes, std::move(plan), std::move(evaluation), result);
  return result;
}

std::string fleet_provenance_json_text(const std::string& tool, FleetMethod method, const Settings& settings,
                                       const FleetSolveResult& result) {
  nlohmann::ordered_json j;
  j["tool"] = tool;
  j["method"] = to_string(method);
  j["status"] = to_string(result.status);
  j["message"] = result.message;
  j["upper_bound"] = result.upper_bound;
  j["gap"] = result.gap;
  if (result.throughput_upper_bound_mbit >= 0) {
    j["throughput_upper_bound_mbit"] = result.throughput_upper_bound_mbit;
    j["throughput_gap_mbit"] = result.throughput_gap_mbit;
  }
  j["straightened_uavs"] = result.straightened_uavs;
  nlohmann::ordered_json per_uav = nlohmann::ordered_json::array();
  for (const SolveResult& r : result.per_uav)
    per_uav.push_back({{"status", to_string(r.status)}, {"sca_iterations", r.sca_iterations}, {"solve_s", r.solve_s}});
  j["uavs"] = std::move(per_uav);
  j["settings"] = nlohmann::ordered_json::parse(settings_to_json_text(settings));
  return j.dump();
}

}  // namespace uavrelay
