// The upper bound of docs/BOUND.md: a MILP relaxation of the max-served problem (served
// indicators binary, every rate replaced by its best value over the region the UAV can reach
// in that slot), solved by COIN-OR CBC, and the LP relaxation of the throughput problem.
// Every ingredient only enlarges the set of feasible plans, so the optimum of the relaxation is
// at least what any plan that passes the evaluator achieves. Units: Mbit and Mbit per slot.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "bound/reach.hpp"
#include "lp/linear_program.hpp"
#include "uavrelay/bound.hpp"
#include "uavrelay/channel.hpp"

namespace uavrelay {

namespace {

using bound_detail::Disc;
using lp::LinearProgram;

// Twice the evaluator's relative tolerance (MODEL.md: 1e-6): every budget, cap and target is
// loosened by it, so that a plan the evaluator passes by its tolerance is still feasible here.
constexpr double kTolerance = 2e-6;
// The evaluator's end-point tolerance (m), and its smallest scales (1 m, 1 bit).
constexpr double kEndpointToleranceM = 1e-3;
constexpr double kMinBits = 1.0;
constexpr double kBitsPerMbit = 1e6;

// Everything the relaxation needs, computed once from the scenario.
struct Capacities {
  int num_devices = 0, num_slots = 0;
  std::vector<Windows> windows;
  // Mbit one slot can carry with the whole band (a = 1) at full power, no self-interference,
  // from the closest reachable point: uplink [k][i] (0-based slot i), downlink [i].
  std::vector<std::vector<double>> uplink_mbit;
  std::vector<double> downlink_mbit;  // already times (1 + tol) for sum_k a2 <= 1 + tol
  std::vector<double> data_mbit;      // S_k
  std::vector<double> needed_mbit;    // S_k less the evaluator's tolerance: what "served" needs
  // Figure 4's threshold as a minimum uplink share in each slot: a1[k][i] >= share. Empty
  // without a threshold.
  std::vector<std::vector<double>> threshold_share;
  double cache_mbit = 0;              // C plus the evaluator's tolerance
  std::vector<bool> servable;         // false: the preprocessing proves k is never served
  // FD self-interference ((R7) of docs/BOUND.md): levels P_0 = 0 < ... < P_L of the
  // downlink power in a slot, and per slot n and interval l = [P_l, P_l+1]: the downlink
  // Mbit at P_l+1 and, per device, the full-band uplink Mbit under interference phi P_l.
  std::vector<double> power_levels_w;
  std::vector<std::vector<double>> downlink_at_level_mbit;  // [i][l], l = 0..L-1 (at P_l+1)
  std::vector<std::vector<std::vector<double>>> uplink_at_level_mbit;  // [k][i][l] (at P_l)
};

// Ingredient 1: slot n lies within V delta (n - 1) of q_I and V delta (N - n) of q_F (each step
// with the evaluator's tolerance, each end with its end-point tolerance).
std::vector<std::pair<Disc, Disc>> reachable_regions(const Scenario& s) {
  const double step = s.max_speed_mps * s.slot_s + kTolerance * std::max(s.max_speed_mps * s.slot_s, 1.0);
  std::vector<std::pair<Disc, Disc>> regions;
  for (int i = 0; i < s.slots; ++i)
    regions.push_back({Disc{s.start_m, i * step + kEndpointToleranceM},
                       Disc{s.end_m, (s.slots - 1 - i) * step + kEndpointToleranceM}});
  return regions;
}

// Mbit per slot of a link with the whole band: delta B log2(1 + e^-gamma w0 P / (d^alpha sigma^2)),
// Lemma 1 with a = 1 and nu = sigma^2 (no self-interference: it only lowers the FD rate).
double full_band_mbit(const Scenario& s, double power_w, double ground_distance_m) {
  const double d2 = s.altitude_m * s.altitude_m + ground_distance_m * ground_distance_m;
  const double snr = link_snr(std::exp(-kEulerGamma), s.ref_gain, power_w, d2, s.pathloss_exponent, s.noise_w);
  return link_rate_bps(1.0, s.bandwidth_hz, snr) * s.slot_s / kBitsPerMbit;
}

// Mbit per slot of an uplink with the whole band under interference phi * P (W).
double uplink_mbit_under_interference(const Scenario& s, double power_w, double ground_distance_m,
                                      double interfering_w) {
  const double d2 = s.altitude_m * s.altitude_m + ground_distance_m * ground_distance_m;
  const double snr = link_snr(std::exp(-kEulerGamma), s.ref_gain, power_w, d2, s.pathloss_exponent,
                              s.noise_w + s.rsi * interfering_w);
  return link_rate_bps(1.0, s.bandwidth_hz, snr) * s.slot_s / kBitsPerMbit;
}

// Downlink power levels for the FD time-sharing rows: interference-to-noise ratios
// phi P / sigma^2 of 0 and 10^(j/2) (a grid fixed in absolute terms, so that more P_U only
// adds levels and never moves one), up to P_U (1 + tol).
std::vector<double> fd_power_levels(const Scenario& s) {
  std::vector<double> levels{0.0};
  const double top = s.uav_power_w * (1 + kTolerance);
  if (s.rsi <= 0) return {0.0, top};
  for (int j = -2; j <= 20; ++j) {
    const double p = std::pow(10.0, j / 2.0) * s.noise_w / s.rsi;
    if (p >= top) break;
    levels.push_back(p);
  }
  levels.push_back(top);
  return levels;
}

Capacities capacities(const Scenario& s, Duplex duplex) {
  Capacities c;
  const bool fd_interference = duplex == Duplex::FD && s.rsi > 0;
  if (fd_interference) c.power_levels_w = fd_power_levels(s);
  const int num_intervals = static_cast<int>(c.power_levels_w.size()) - 1;
  c.num_devices = s.num_devices();
  c.num_slots = s.slots;
  const auto regions = reachable_regions(s);
  c.downlink_mbit.resize(s.slots);
  for (int i = 0; i < s.slots; ++i) {
    const double d = bound_detail::distance_to_intersection(regions[i].first, regions[i].second, s.gateway_m);
    c.downlink_mbit[i] = full_band_mbit(s, s.uav_power_w * (1 + kTolerance), d) * (1 + kTolerance);
    if (fd_interference) {
      c.downlink_at_level_mbit.emplace_back();
      for (int l = 0; l < num_intervals; ++l)
        c.downlink_at_level_mbit[i].push_back(full_band_mbit(s, c.power_levels_w[l + 1], d) * (1 + kTolerance));
    }
  }
  c.cache_mbit = (s.cache_bits + kTolerance * std::max(s.cache_bits, kMinBits)) / kBitsPerMbit;
  if (s.rate_threshold_bps > 0) c.threshold_share.assign(c.num_devices, std::vector<double>(s.slots, 0.0));
  for (int k = 0; k < c.num_devices; ++k) {
    const Device& dev = s.devices[k];
    const Windows w = device_windows(s, k, duplex);
    c.windows.push_back(w);
    c.data_mbit.push_back(dev.data_bits / kBitsPerMbit);
    c.needed_mbit.push_back((dev.data_bits - kTolerance * std::max(dev.data_bits, kMinBits)) / kBitsPerMbit);
    std::vector<double> up(s.slots, 0.0);
    std::vector<std::vector<double>> up_levels(fd_interference ? s.slots : 0);
    double up_total = 0, down_total = 0;
    bool threshold_reachable = true;
    for (int n = w.uplink_first; n <= w.uplink_last; ++n) {
      const int i = n - 1;
      const double d = bound_detail::distance_to_intersection(regions[i].first, regions[i].second, dev.position_m);
      up[i] = full_band_mbit(s, dev.power_w * (1 + kTolerance), d);
      if (fd_interference)
        for (int l = 0; l < num_intervals; ++l)
          up_levels[i].push_back(
              uplink_mbit_under_interference(s, dev.power_w * (1 + kTolerance), d, c.power_levels_w[l]));
      up_total += up[i] * (1 + kTolerance);
      if (s.rate_threshold_bps > 0) {
        // r1 >= r_thresh (1 - tol) needs a1 >= that over the full-band rate (Figure 4).
        const double share = s.rate_threshold_bps * (1 - kTolerance) * s.slot_s / kBitsPerMbit / up[i];
        c.threshold_share[k][i] = share;
        if (share > 1 + kTolerance) threshold_reachable = false;
      }
    }
    for (int n = w.downlink_first; n <= w.downlink_last; ++n) down_total += c.downlink_mbit[n - 1];
    c.uplink_mbit.push_back(std::move(up));
    c.uplink_at_level_mbit.push_back(std::move(up_levels));
    // A served device holds all its bits at the end of its uplink window, before any can
    // leave (the downlink window starts after it): S_k <= C.
    c.servable.push_back(w.uplink_length() > 0 && w.downlink_length() > 0 && threshold_reachable &&
                         up_total >= c.needed_mbit[k] && down_total >= c.needed_mbit[k] &&
                         c.needed_mbit[k] <= c.cache_mbit);
  }
  return c;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// The bits of the relaxation: u[k][i] Mbit up and v[k][i] Mbit down per slot (increments of
// the capped sums U_k and D_k of MODEL.md), the cache running sum h[i], and optionally the
// uplink shares a1 (needed only for the rate threshold) and the served indicators z_k.
struct BitsModel {
  LinearProgram lp;
  std::vector<std::vector<int>> up, down;  // column of u[k][i], v[k][i], -1 outside the window
  std::vector<int> served;                 // column of z_k, -1 when not modelled
};

// Ingredients 1-4 (reach, shares, windows, cache) for the devices in `included`.
BitsModel bits_model(const Capacities& c, const std::vector<bool>& included) {
  BitsModel m;
  const int K = c.num_devices, N = c.num_slots;
  m.up.assign(K, std::vector<int>(N, -1));
  m.down.assign(K, std::vector<int>(N, -1));
  for (int k = 0; k < K; ++k) {
    if (!included[k]) continue;
    // A slot whose full-band uplink carries nothing (its rate underflows to 0 far away) gets no
    // column: u = 0 there, exactly, and no row divides by its capacity.
    for (int n = c.windows[k].uplink_first; n <= c.windows[k].uplink_last; ++n)
      if (c.uplink_mbit[k][n - 1] > 0)
        m.up[k][n - 1] = m.lp.add_column(0, std::min(c.data_mbit[k], c.uplink_mbit[k][n - 1] * (1 + kTolerance)), 0);
    for (int n = c.windows[k].downlink_first; n <= c.windows[k].downlink_last; ++n)
      m.down[k][n - 1] = m.lp.add_column(0, std::min(c.data_mbit[k], c.downlink_mbit[n - 1]), 0);
  }
  // Downlink: sum_k r2[k][n] <= B log2(1 + e^-gamma w0 P_U / (d0^alpha sigma^2)) per slot.
  for (int i = 0; i < N; ++i) {
    std::vector<std::pair<int, double>> row;
    for (int k = 0; k < K; ++k)
      if (m.down[k][i] >= 0) row.push_back({m.down[k][i], 1.0});
    m.lp.add_row(row, -kInf, c.downlink_mbit[i]);
  }
  // Cache, running sum: h[i] = h[i-1] + sum_k u[k][i] - sum_k v[k][i-1], 0 <= h[i] <= C
  // (MODEL.md: bits held in slot n, sum_k U_k[n] - D_k[n-1]).
  int previous = -1;
  for (int i = 0; i < N; ++i) {
    const int h = m.lp.add_column(0, c.cache_mbit, 0);
    std::vector<std::pair<int, double>> row{{h, 1.0}};
    if (previous >= 0) row.push_back({previous, -1.0});
    for (int k = 0; k < K; ++k) {
      if (m.up[k][i] >= 0) row.push_back({m.up[k][i], -1.0});
      if (i > 0 && m.down[k][i - 1] >= 0) row.push_back({m.down[k][i - 1], 1.0});
    }
    m.lp.add_row(row, 0, 0);
    previous = h;
  }
  // Causality: a device delivers no more than it collected, and collects at most S_k.
  for (int k = 0; k < K; ++k) {
    if (!included[k]) continue;
    std::vector<std::pair<int, double>> row, collected;
    for (int i = 0; i < N; ++i) {
      if (m.down[k][i] >= 0) row.push_back({m.down[k][i], 1.0});
      if (m.up[k][i] >= 0) { row.push_back({m.up[k][i], -1.0}); collected.push_back({m.up[k][i], 1.0}); }
    }
    m.lp.add_row(row, -kInf, 0);
    m.lp.add_row(collected, -kInf, c.data_mbit[k]);
  }
  return m;
}

// (R7) of docs/BOUND.md (FD): in slot n the useful downlink power P (of the devices whose downlink
// window holds n) interferes with every uplink of the slot (no device is in both windows in
// FD). With P in [P_l, P_l+1]: the downlinks carry at most F_l = downlink Mbit at P_l+1, and
// the uplinks need shares sum_k u_k / G_k(P_l) <= 1 + tol, which is at least
// m_l * sum_k u_k / G_k(0) with m_l = min_k G_k(0) / G_k(P_l) >= 1 (G_k: full-band Mbit, best
// point). Relaxed by time-sharing over the intervals (lambda_l >= 0, sum <= 1, the convex hull
// of the disjunction): sum_k u_k / G_k(0) = sum_l w_l, m_l w_l <= (1 + tol) lambda_l,
// sum_k v_k <= sum_l F_l lambda_l.
void add_fd_time_sharing(BitsModel& m, const Capacities& c, const std::vector<bool>& included) {
  const int num_intervals = static_cast<int>(c.power_levels_w.size()) - 1;
  if (num_intervals < 1) return;
  for (int i = 0; i < c.num_slots; ++i) {
    std::vector<std::pair<int, double>> uplink, downlink;
    std::vector<double> worst(num_intervals, INFINITY);
    double slot_data_mbit = 0;  // no slot delivers more than all the data of its devices
    for (int k = 0; k < c.num_devices; ++k) {
      if (!included[k]) continue;
      if (m.up[k][i] >= 0) {
        uplink.push_back({m.up[k][i], 1.0 / c.uplink_mbit[k][i]});
        for (int l = 0; l < num_intervals; ++l) {
          // G(0) / G(P_l); inf/inf is no information, so 1 (the loosest m).
          const double ratio = c.uplink_mbit[k][i] / c.uplink_at_level_mbit[k][i][l];
          worst[l] = std::min(worst[l], std::isnan(ratio) ? 1.0 : ratio);
        }
      }
      if (m.down[k][i] >= 0) {
        downlink.push_back({m.down[k][i], 1.0});
        slot_data_mbit += c.data_mbit[k];
      }
    }
    if (uplink.empty() || downlink.empty()) continue;  // no interference to trade in this slot
    std::vector<std::pair<int, double>> lambdas, levels;
    for (int l = 0; l < num_intervals; ++l) {
      const int lambda = m.lp.add_column(0, 1, 0);
      // m_l infinite: under interference P_l every uplink of the slot carries nothing, w_l = 0.
      const bool uplinks_silenced = !std::isfinite(worst[l]);
      const int w = m.lp.add_column(0, uplinks_silenced ? 0.0 : kInf, 0);
      lambdas.push_back({lambda, 1.0});
      levels.push_back({w, -1.0});
      // m_l shaved by 1e-9 relative for rounding: a smaller m only loosens the row.
      if (!uplinks_silenced)
        m.lp.add_row({{w, std::max(1.0, worst[l] * (1 - 1e-9))}, {lambda, -(1 + kTolerance)}}, -kInf, 0);
      // F_l capped by the slot's data (sum_k v <= sum_k S_k anyway), so it is never infinite.
      downlink.push_back({lambda, -std::min(c.downlink_at_level_mbit[i][l], slot_data_mbit * (1 + kTolerance))});
    }
    m.lp.add_row(lambdas, -kInf, 1);
    uplink.insert(uplink.end(), levels.begin(), levels.end());
    m.lp.add_row(uplink, -kInf, 0);
    m.lp.add_row(downlink, -kInf, 0);
  }
}

// Uplink shares: sum_k a1[k][n] <= 1 (+ tol) with u <= a1 * full-band Mbit. Without a
// threshold a1 is projected out (a1 = u / cap); with one, a1 is a column bounded below by
// threshold_share * z_k.
void add_uplink_shares(BitsModel& m, const Capacities& c, const std::vector<bool>& included, bool threshold) {
  const int K = c.num_devices, N = c.num_slots;
  for (int i = 0; i < N; ++i) {
    std::vector<std::pair<int, double>> row;
    for (int k = 0; k < K; ++k) {
      if (m.up[k][i] < 0 || !included[k]) continue;
      if (!threshold) {
        row.push_back({m.up[k][i], 1.0 / c.uplink_mbit[k][i]});
        continue;
      }
      const int a1 = m.lp.add_column(0, 1 + kTolerance, 0);
      // u <= a1 * capacity; an infinite capacity (no path loss left) caps nothing.
      if (std::isfinite(c.uplink_mbit[k][i])) m.lp.add_row({{m.up[k][i], 1.0}, {a1, -c.uplink_mbit[k][i]}}, -kInf, 0);
      m.lp.add_row({{a1, 1.0}, {m.served[k], -c.threshold_share[k][i]}}, 0, kInf);
      row.push_back({a1, 1.0});
    }
    m.lp.add_row(row, -kInf, 1 + kTolerance);
  }
  add_fd_time_sharing(m, c, included);
}

// The cardinality knapsack of the simple bound: the smallest S_k first, while they fit in the
// total downlink and uplink capacity (and, in HD, the cache: all is held at e_max).
int knapsack_bound(const Capacities& c, Duplex duplex) {
  std::vector<double> sizes;
  int first_downlink = c.num_slots + 1;
  for (int k = 0; k < c.num_devices; ++k) {
    if (!c.servable[k]) continue;
    sizes.push_back(std::max(0.0, c.needed_mbit[k]));
    first_downlink = std::min(first_downlink, c.windows[k].downlink_first);
  }
  double down = 0, up = 0;
  for (int n = first_downlink; n <= c.num_slots; ++n) down += c.downlink_mbit[n - 1];
  for (int i = 0; i < c.num_slots; ++i) {
    double best = 0;
    for (int k = 0; k < c.num_devices; ++k)
      if (c.servable[k] && c.windows[k].in_uplink(i + 1)) best = std::max(best, c.uplink_mbit[k][i]);
    up += best * (1 + kTolerance) * (1 + kTolerance);
  }
  double capacity = std::min(down, up);
  if (duplex == Duplex::HD) capacity = std::min(capacity, c.cache_mbit);
  std::sort(sizes.begin(), sizes.end());
  int count = 0;
  double used = 0;
  for (double size : sizes) {
    used += size;
    if (used > capacity * (1 + 1e-9)) break;
    ++count;
  }
  return count;
}

// Relative loosening of a bound computed as a plain sum (the simple throughput bound): the sum
// of K + N terms in double is exact up to (K + N) * 1.1e-16 relative, far below 1e-9 for any
// size the scenario limits allow (K N <= 2e7), so the rounded sum is never below the true one.
constexpr double kSumRoundingLoosening = 1e-9;

// sum_k min(S_k, what its windows could carry at best): the throughput bound without the LP,
// rounded outward (a plan delivering every bit, sum_k S_k summed in bits, must not exceed it).
double simple_throughput_bound(const Capacities& c) {
  double total = 0, all_downlink = 0;
  for (double d : c.downlink_mbit) all_downlink += d;
  for (int k = 0; k < c.num_devices; ++k) {
    double up = 0, down = 0;
    for (int n = c.windows[k].uplink_first; n <= c.windows[k].uplink_last; ++n)
      up += c.uplink_mbit[k][n - 1] * (1 + kTolerance);
    for (int n = c.windows[k].downlink_first; n <= c.windows[k].downlink_last; ++n) down += c.downlink_mbit[n - 1];
    total += std::min({c.data_mbit[k], up, down});
  }
  return std::min(total, all_downlink) * (1 + kSumRoundingLoosening);
}

}  // namespace

BoundResult bound(const Scenario& scenario, Duplex duplex, const BoundSettings& settings) {
  const auto started = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); };
  require_valid(scenario);
  const Capacities c = capacities(scenario, duplex);
  const int K = c.num_devices;
  BoundResult result;
  result.excluded_devices = static_cast<int>(std::count(c.servable.begin(), c.servable.end(), false));
  const int knapsack = knapsack_bound(c, duplex);

  // ---- max-served: the MILP (ingredients 1-6) ----
  if (knapsack == 0) {
    // Nothing fits even the knapsack: the MILP's optimum is 0 as well.
    result.upper_bound = 0;
    result.method = "milp";
    result.milp_optimal = true;
  } else {
    BitsModel m = bits_model(c, c.servable);
    m.served.assign(K, -1);
    for (int k = 0; k < K; ++k) {
      if (!c.servable[k]) continue;
      m.served[k] = m.lp.add_column(0, 1, -1.0, true);  // minimize -sum z_k
      // A served device gets its whole S_k up and down (MODEL.md "served").
      std::vector<std::pair<int, double>> up_row{{m.served[k], -c.needed_mbit[k]}};
      std::vector<std::pair<int, double>> down_row{{m.served[k], -c.needed_mbit[k]}};
      std::vector<std::pair<int, double>> cap_row{{m.served[k], -c.data_mbit[k]}};
      for (int i = 0; i < c.num_slots; ++i) {
        if (m.up[k][i] >= 0) { up_row.push_back({m.up[k][i], 1.0}); cap_row.push_back({m.up[k][i], 1.0}); }
        if (m.down[k][i] >= 0) down_row.push_back({m.down[k][i], 1.0});
      }
      m.lp.add_row(up_row, 0, kInf);
      m.lp.add_row(down_row, 0, kInf);
      // Only a served device's bits are modelled: the others' only fill the cache and bands.
      m.lp.add_row(cap_row, -kInf, 0);
    }
    add_uplink_shares(m, c, c.servable, scenario.rate_threshold_bps > 0);
    const auto outcome = m.lp.minimize(settings.time_limit_s, /*integer_objective=*/true);
    if (outcome.usable_bound) {
      // The served count is a whole number: the floor of CBC's best bound (a little loosened
      // for its tolerances) is a bound; it is the MILP's optimum when a solution reaches it.
      const double milp = std::floor(-outcome.best_bound + 1e-6);
      result.upper_bound = std::clamp(static_cast<int>(std::max(0.0, std::min(milp, 1e9))), 0, knapsack);
      result.milp_optimal =
          outcome.has_incumbent && std::lround(-outcome.incumbent) >= static_cast<long>(result.upper_bound);
      result.method = result.milp_optimal ? "milp" : "milp-time-limit";
    } else {
      result.upper_bound = knapsack;
      result.method = "knapsack";
    }
  }

  // ---- throughput: the LP of the same ingredients, every device counting at most S_k ----
  result.throughput_upper_bound_mbit = simple_throughput_bound(c);
  result.throughput_method = "simple";
  if (settings.throughput) {
    std::vector<bool> included(K);
    for (int k = 0; k < K; ++k) included[k] = c.windows[k].uplink_length() > 0 && c.windows[k].downlink_length() > 0;
    BitsModel m = bits_model(c, included);
    for (int k = 0; k < K; ++k)
      for (int i = 0; i < c.num_slots; ++i)
        if (m.down[k][i] >= 0) m.lp.set_objective(m.down[k][i], -1.0);
    add_uplink_shares(m, c, included, false);
    const double left = std::max(0.01, settings.time_limit_s - elapsed());
    const auto outcome = m.lp.minimize(left);
    if (outcome.proven_optimal && outcome.usable_bound) {
      // Clp's optimum is exact up to its feasibility tolerance (1e-7 relative): loosened by 1e-6.
      const double lp = -outcome.best_bound * (1 + 1e-6) + 1e-6;
      result.throughput_upper_bound_mbit = std::max(0.0, std::min(result.throughput_upper_bound_mbit, lp));
      result.throughput_method = "lp";
    }
  }
  result.seconds = elapsed();
  return result;
}

}  // namespace uavrelay
