// The straight-line equal-share floor (floor.hpp).
#include "sca/floor.hpp"

#include "sca/budget.hpp"

#include <algorithm>
#include <numeric>

#include "uavrelay/channel.hpp"

namespace uavrelay::sca {

namespace {

// Rounds of "drop the weakest half and re-share", and evaluations per certification, at most:
// halving reaches one device in log2(K) <= 17 rounds, doubling cache drops all of K in 17
// evaluations; the caps only bound hostile cases.
constexpr int kMaxRounds = 40;
constexpr int kMaxCacheDrops = 64;

enum class ShareRule { OneOverK, PerSlot };

// The straight line; inside its windows every planned device gets its share of the band and
// of P_U (and sends at P_k); nothing for the others.
Plan share_plan(const Scenario& s, Duplex duplex, const std::vector<Windows>& windows,
                const std::vector<bool>& planned, ShareRule rule) {
  const int K = s.num_devices(), N = s.slots;
  std::vector<int> up_count(N + 1, 0), down_count(N + 1, 0);
  for (int k = 0; k < K; ++k)
    if (planned[k])
      for (int n = 1; n <= N; ++n) {
        up_count[n] += windows[k].in_uplink(n);
        down_count[n] += windows[k].in_downlink(n);
      }
  Plan plan = empty_plan(s, duplex);
  for (int k = 0; k < K; ++k) {
    if (!planned[k]) continue;
    DevicePlan& d = plan.devices[k];
    for (int n = 1; n <= N; ++n) {
      if (windows[k].in_uplink(n)) {
        d.uplink_bandwidth[n - 1] = rule == ShareRule::OneOverK ? 1.0 / K : 1.0 / up_count[n];
        d.uplink_power_w[n - 1] = s.devices[k].power_w;
      }
      if (windows[k].in_downlink(n)) {
        const double share = rule == ShareRule::OneOverK ? 1.0 / K : 1.0 / down_count[n];
        d.downlink_bandwidth[n - 1] = share;
        d.downlink_power_w[n - 1] = s.uav_power_w * share;
      }
    }
  }
  return plan;
}

// How close device k came to being served: the smaller of its uplink and downlink bits over S_k.
double progress(const Scenario& s, const Evaluation& ev, int k) {
  const DeviceEvaluation& d = ev.devices[k];
  return std::min(d.uplink_bits, d.downlink_bits) / s.devices[k].data_bits;
}

bool better(const FloorPlan& candidate, const FloorPlan& best) {
  if (!best.ok) return true;
  if (candidate.evaluation.served != best.evaluation.served)
    return candidate.evaluation.served > best.evaluation.served;
  return candidate.evaluation.total_throughput_bits > best.evaluation.total_throughput_bits;
}

// Certifies the claim "exactly `claimed` are served" for the plan that gives only them their
// shares of `base`; drops devices until the evaluator agrees (or gives up).
FloorPlan certify_claims(const Scenario& s, const Plan& base, std::vector<bool> claimed) {
  const int K = s.num_devices();
  FloorPlan out;
  int cache_drops = 1;  // doubles at each cache overflow: log2(K) evaluations at most
  for (int attempt = 0; attempt <= kMaxCacheDrops; ++attempt) {
    Plan plan = base;
    for (int k = 0; k < K; ++k) {
      plan.devices[k].served = claimed[k];
      if (!claimed[k]) {  // an unserved device gets nothing: less cache, less interference
        DevicePlan& d = plan.devices[k];
        std::fill(d.uplink_bandwidth.begin(), d.uplink_bandwidth.end(), 0.0);
        std::fill(d.uplink_power_w.begin(), d.uplink_power_w.end(), 0.0);
        std::fill(d.downlink_bandwidth.begin(), d.downlink_bandwidth.end(), 0.0);
        std::fill(d.downlink_power_w.begin(), d.downlink_power_w.end(), 0.0);
      }
    }
    Evaluation ev = evaluate(s, plan);
    if (ev.valid) {
      out.ok = true;
      out.plan = std::move(plan);
      out.evaluation = std::move(ev);
      return out;
    }
    std::vector<bool> next(K, false);
    for (int k = 0; k < K; ++k) next[k] = claimed[k] && ev.devices[k].served;
    if (next == claimed) {
      // The claims hold but something else does not (the cache): drop the largest devices,
      // twice as many as the last time.
      std::vector<int> by_size;
      for (int k = 0; k < K; ++k)
        if (claimed[k]) by_size.push_back(k);
      if (by_size.empty()) return out;  // nothing claimed and still invalid: no floor
      std::sort(by_size.begin(), by_size.end(),
                [&](int a, int b) { return s.devices[a].data_bits > s.devices[b].data_bits; });
      for (int i = 0; i < cache_drops && i < static_cast<int>(by_size.size()); ++i) next[by_size[i]] = false;
      cache_drops *= 2;
    }
    claimed = std::move(next);
  }
  return out;
}

FloorPlan floor_for_rule(const Scenario& s, Duplex duplex, const std::vector<Windows>& windows, ShareRule rule,
                         double time_left_s) {
  const Stopwatch clock;
  auto out_of_time = [&] { return clock.seconds() > time_left_s; };
  const int K = s.num_devices();
  std::vector<bool> planned(K);
  for (int k = 0; k < K; ++k) planned[k] = windows[k].uplink_length() > 0 && windows[k].downlink_length() > 0;
  FloorPlan best;
  for (int round = 0; round < kMaxRounds; ++round) {
    const Plan plan = share_plan(s, duplex, windows, planned, rule);
    const Evaluation ev = evaluate(s, plan);
    std::vector<bool> served(K, false);
    std::vector<int> unserved;
    for (int k = 0; k < K; ++k) {
      served[k] = planned[k] && ev.devices[k].served;
      if (planned[k] && !served[k]) unserved.push_back(k);
    }
    FloorPlan candidate = certify_claims(s, plan, served);
    if (candidate.ok && better(candidate, best)) best = std::move(candidate);
    // With 1/K shares dropping a device frees nothing for the others: one round is the rule.
    if (unserved.empty() || rule == ShareRule::OneOverK || out_of_time()) break;
    // Drop the weakest half of the unserved (at least one); the rest share what they freed.
    std::sort(unserved.begin(), unserved.end(),
              [&](int a, int b) { return progress(s, ev, a) < progress(s, ev, b); });
    const std::size_t drop = std::max<std::size_t>(1, unserved.size() / 2);
    for (std::size_t i = 0; i < drop; ++i) planned[unserved[i]] = false;
  }
  return best;
}

}  // namespace

FloorPlan straight_line_floor(const Scenario& scenario, Duplex duplex, double time_left_s, bool per_slot) {
  std::vector<Windows> windows;
  for (int k = 0; k < scenario.num_devices(); ++k) windows.push_back(device_windows(scenario, k, duplex));
  FloorPlan best = floor_for_rule(scenario, duplex, windows, ShareRule::OneOverK, time_left_s);
  if (!per_slot) return best;
  FloorPlan shared = floor_for_rule(scenario, duplex, windows, ShareRule::PerSlot, time_left_s);
  if (shared.ok && better(shared, best)) best = std::move(shared);
  return best;
}

}  // namespace uavrelay::sca
