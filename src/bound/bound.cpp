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

#include "bound/coupled_bound.hpp"
#include "bound/pair_cuts.hpp"
#include "bound/reach.hpp"
#include "evaluate/tolerance.hpp"
#include <functional>

#include "lp/linear_program.hpp"
#include "uavrelay/bound.hpp"
#include "uavrelay/channel.hpp"

namespace uavrelay {

namespace {

using bound_detail::Disc;
using lp::LinearProgram;
using Clock = std::chrono::steady_clock;

// The bound's wall-clock limit and Ctrl-C, checked between devices while the capacities and the
// models are built (CBC and Clp check them themselves, lp::LinearProgram::minimize).
class Deadline {
 public:
  Deadline(Clock::time_point started, double limit_s) : started_(started), limit_s_(limit_s) {}
  double elapsed_s() const { return std::chrono::duration<double>(Clock::now() - started_).count(); }
  double left_s() const { return limit_s_ - elapsed_s(); }
  bool passed() const { return lp::InterruptScope::interrupted() || left_s() <= 0; }

 private:
  Clock::time_point started_;
  double limit_s_;
};

// Thrown while a model is built when the deadline passes: the bound falls back to the next
// simpler one.
struct OutOfTime {};
void check(const Deadline& deadline) {
  if (deadline.passed()) throw OutOfTime{};
}

// Before a model is built its size is estimated; it is attempted only if CBC can load it
// (memory: a few hundred bytes per nonzero in CBC's copies) and the time left allows Clp's
// first LP at this many nonzeros per second (measured: the root LP of K 5,000, N 70, FD,
// 1.5e6 nonzeros, takes 6-7 CPU s; Clp's start on it cannot be interrupted, and a shared
// machine gives a fraction of a core, hence the margin).
constexpr double kMaxNonzeros = 5e6;
constexpr double kNonzerosPerSecond = 5e4;

// Twice the evaluator's relative tolerance: every budget, cap and target is loosened by it, so
// that a plan the evaluator passes by its tolerance is still feasible here.
constexpr double kTolerance = 2 * evaluator_tolerance::kRelative;
// The evaluator's end-point tolerance (m), and its smallest scale of bits (1 bit).
constexpr double kEndpointToleranceM = evaluator_tolerance::kEndpointM;
constexpr double kMinBits = evaluator_tolerance::kMinBitsScale;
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
  // m_l[n] = min over the modelled devices k with n in UL_k (and a non-zero capacity) of
  // G_k[n](0) / G_k[n](P_l), for the served model (servable devices) and the throughput model
  // (devices with both windows); filled by add_fd_levels, only when a model is built.
  std::vector<double> power_levels_w;
  std::vector<std::vector<double>> downlink_at_level_mbit;  // [i][l], l = 0..L-1 (at P_l+1)
  std::vector<std::vector<double>> worst_ratio_servable, worst_ratio_all;  // [i][l]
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
// phi P / sigma^2 of 0 and 10^(j/4), every 2.5 dB from -10 dB (a grid fixed in absolute terms,
// so that more P_U only adds levels and never moves one), up to P_U (1 + tol). Any grid is
// valid (docs/BOUND.md, (R7)); this one refines the former 5 dB grid, so it is never looser.
constexpr int kLevelsPerDecade = 4;
std::vector<double> fd_power_levels(const Scenario& s) {
  std::vector<double> levels{0.0};
  const double top = s.uav_power_w * (1 + kTolerance);
  if (s.rsi <= 0) return {0.0, top};
  for (int j = -kLevelsPerDecade; j <= 10 * kLevelsPerDecade; ++j) {
    const double p = std::pow(10.0, static_cast<double>(j) / kLevelsPerDecade) * s.noise_w / s.rsi;
    if (p >= top) break;
    levels.push_back(p);
  }
  levels.push_back(top);
  return levels;
}

Capacities capacities(const Scenario& s, Duplex duplex, const Deadline& deadline) {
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
    check(deadline);
    const Device& dev = s.devices[k];
    const Windows w = device_windows(s, k, duplex);
    c.windows.push_back(w);
    c.data_mbit.push_back(dev.data_bits / kBitsPerMbit);
    c.needed_mbit.push_back((dev.data_bits - kTolerance * std::max(dev.data_bits, kMinBits)) / kBitsPerMbit);
    std::vector<double> up(s.slots, 0.0);
    double up_total = 0, down_total = 0;
    bool threshold_reachable = true;
    for (int n = w.uplink_first; n <= w.uplink_last; ++n) {
      const int i = n - 1;
      const double d = bound_detail::distance_to_intersection(regions[i].first, regions[i].second, dev.position_m);
      up[i] = full_band_mbit(s, dev.power_w * (1 + kTolerance), d);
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
    // A served device holds all its bits at the end of its uplink window, before any can
    // leave (the downlink window starts after it): S_k <= C.
    c.servable.push_back(w.uplink_length() > 0 && w.downlink_length() > 0 && threshold_reachable &&
                         up_total >= c.needed_mbit[k] && down_total >= c.needed_mbit[k] &&
                         c.needed_mbit[k] <= c.cache_mbit);
  }
  return c;
}

// The per-slot m_l[n] of (R7) for both models (Capacities::worst_ratio_*): K N L rates, so only
// computed when a model is built.
void add_fd_levels(Capacities& c, const Scenario& s, const Deadline& deadline) {
  const int num_intervals = static_cast<int>(c.power_levels_w.size()) - 1;
  if (num_intervals < 1) return;
  const auto regions = reachable_regions(s);
  c.worst_ratio_servable.assign(c.num_slots, std::vector<double>(num_intervals, INFINITY));
  c.worst_ratio_all = c.worst_ratio_servable;
  for (int k = 0; k < c.num_devices; ++k) {
    check(deadline);
    const Windows& w = c.windows[k];
    if (w.uplink_length() == 0 || w.downlink_length() == 0) continue;  // in neither model
    const Device& dev = s.devices[k];
    for (int n = w.uplink_first; n <= w.uplink_last; ++n) {
      const int i = n - 1;
      if (!(c.uplink_mbit[k][i] > 0)) continue;  // no column (bits_model)
      const double d = bound_detail::distance_to_intersection(regions[i].first, regions[i].second, dev.position_m);
      for (int l = 0; l < num_intervals; ++l) {
        // G(0) / G(P_l); inf/inf is no information, so 1 (the loosest m).
        const double ratio =
            c.uplink_mbit[k][i] / uplink_mbit_under_interference(s, dev.power_w * (1 + kTolerance), d, c.power_levels_w[l]);
        const double m = std::isnan(ratio) ? 1.0 : ratio;
        c.worst_ratio_all[i][l] = std::min(c.worst_ratio_all[i][l], m);
        if (c.servable[k]) c.worst_ratio_servable[i][l] = std::min(c.worst_ratio_servable[i][l], m);
      }
    }
  }
}

// Nonzeros of the model over the devices in `included` (bits_model, the served rows, the
// shares, (R7)), counted per column as the functions below add them.
double estimated_nonzeros(const Capacities& c, const std::vector<bool>& included, bool served, bool threshold) {
  double up = 0, down = 0, devices = 0;
  for (int k = 0; k < c.num_devices; ++k) {
    if (!included[k]) continue;
    up += c.windows[k].uplink_length();
    down += c.windows[k].downlink_length();
    ++devices;
  }
  const double levels = std::max(0.0, static_cast<double>(c.power_levels_w.size()) - 1);
  return up * (threshold ? 11 : 7) + down * 5 + devices * (served ? 3 : 0) + c.num_slots * (3 + 6 * levels);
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
BitsModel bits_model(const Capacities& c, const std::vector<bool>& included, const Deadline& deadline) {
  BitsModel m;
  const int K = c.num_devices, N = c.num_slots;
  m.up.assign(K, std::vector<int>(N, -1));
  m.down.assign(K, std::vector<int>(N, -1));
  for (int k = 0; k < K; ++k) {
    if (!included[k]) continue;
    check(deadline);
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
void add_fd_time_sharing(BitsModel& m, const Capacities& c, const std::vector<bool>& included,
                         const std::vector<std::vector<double>>& worst_ratio, const Deadline& deadline) {
  const int num_intervals = static_cast<int>(c.power_levels_w.size()) - 1;
  if (num_intervals < 1) return;
  for (int i = 0; i < c.num_slots; ++i) {
    check(deadline);
    std::vector<std::pair<int, double>> uplink, downlink;
    const std::vector<double>& worst = worst_ratio[i];
    double slot_data_mbit = 0;  // no slot delivers more than all the data of its devices
    for (int k = 0; k < c.num_devices; ++k) {
      if (!included[k]) continue;
      if (m.up[k][i] >= 0) uplink.push_back({m.up[k][i], 1.0 / c.uplink_mbit[k][i]});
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
void add_uplink_shares(BitsModel& m, const Capacities& c, const std::vector<bool>& included, bool threshold,
                       const std::vector<std::vector<double>>& worst_ratio, const Deadline& deadline) {
  const int K = c.num_devices, N = c.num_slots;
  for (int i = 0; i < N; ++i) {
    check(deadline);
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
  add_fd_time_sharing(m, c, included, worst_ratio, deadline);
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

// The bound when the time runs out before the capacities are known: every device that has
// both windows, and all the data (a plan delivers at most S_k of each device).
BoundResult trivial_bound(const Scenario& s, Duplex duplex) {
  BoundResult result;
  double all_mbit = 0;
  for (int k = 0; k < s.num_devices(); ++k) {
    const Windows w = device_windows(s, k, duplex);
    if (w.uplink_length() > 0 && w.downlink_length() > 0) ++result.upper_bound;
    else ++result.excluded_devices;
    all_mbit += s.devices[k].data_bits / kBitsPerMbit;
  }
  result.method = "trivial";
  result.throughput_method = "trivial";
  result.throughput_upper_bound_mbit = all_mbit * (1 + kSumRoundingLoosening);
  return result;
}

// The pairwise cuts' share of the time left when they start: the MILP keeps the rest.
constexpr double kPairCutTimeShare = 0.25;
// The grid of the pairwise programme: 256 cells across the devices' spread. It depends on the
// device positions only, so that more speed, slots, power or longer windows can only loosen the
// programme (docs/BOUND.md, "Pairwise cuts": the bound stays monotone).
constexpr double kCellsAcrossDevices = 256;

// Pairwise cuts z_j + z_k <= 1 (docs/BOUND.md, "Pairwise cuts") for every pair of servable
// devices that no trajectory lets the UAV collect both from. Each cut is valid alone, so when
// their time share runs out the cuts proven so far are kept (pair_cuts_complete false).
void add_pair_cuts(BitsModel& m, const Capacities& c, const Scenario& s, const Deadline& deadline,
                   BoundResult& result) {
  std::vector<int> index;
  std::vector<bound_detail::PairCutDevice> devices;
  double min_x = INFINITY, max_x = -INFINITY, min_y = INFINITY, max_y = -INFINITY;
  for (int k = 0; k < c.num_devices; ++k) {
    if (!c.servable[k] || m.served[k] < 0) continue;
    const Device& dev = s.devices[k];
    index.push_back(k);
    devices.push_back({dev.position_m, c.windows[k].uplink_first, c.windows[k].uplink_last, c.needed_mbit[k],
                       dev.power_w * (1 + kTolerance)});
    min_x = std::min(min_x, dev.position_m.x);
    max_x = std::max(max_x, dev.position_m.x);
    min_y = std::min(min_y, dev.position_m.y);
    max_y = std::max(max_y, dev.position_m.y);
  }
  if (devices.size() < 2) {
    result.pair_cuts_complete = true;
    return;
  }
  const double cell_m = std::max(std::hypot(max_x - min_x, max_y - min_y) / kCellsAcrossDevices, 1e-3);
  const Deadline cut_deadline(Clock::now(), kPairCutTimeShare * deadline.left_s());
  const bound_detail::PairCutProver prover(s, devices, kTolerance, cell_m);
  const int n = static_cast<int>(devices.size());
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (cut_deadline.passed() || deadline.passed()) return;
      if (!prover.conflict(a, b)) continue;
      m.lp.add_row({{m.served[index[a]], 1.0}, {m.served[index[b]], 1.0}}, -kInf, 1);
      ++result.pair_cuts;
      result.pair_cut_devices.push_back({index[a], index[b]});
    }
  }
  result.pair_cuts_complete = true;
}

// True when a model of `nonzeros` may be built and solved in the time left (kMaxNonzeros,
// kNonzerosPerSecond).
bool model_fits(double nonzeros, const Deadline& deadline) {
  return nonzeros <= kMaxNonzeros && nonzeros <= kNonzerosPerSecond * deadline.left_s();
}

// A served-count MILP's outcome (objective -sum z) as a bound: the served count is a whole
// number, so the floor of CBC's best bound (a little loosened for its tolerances) is one, at
// most `cap`; optimal when an incumbent reaches it.
struct ServedMilpBound {
  int upper_bound;
  bool optimal;
};
ServedMilpBound served_milp_bound(const LinearProgram::Outcome& outcome, int cap) {
  const double milp = std::floor(-outcome.best_bound + 1e-6);
  const int upper = std::clamp(static_cast<int>(std::max(0.0, std::min(milp, 1e9))), 0, cap);
  return {upper, outcome.has_incumbent && std::lround(-outcome.incumbent) >= static_cast<long>(upper)};
}

// The MILP (R) of docs/BOUND.md over the servable devices: ingredients 1-5 and the served
// indicators z_k (binary, objective -z_k), each served device with its whole S_k up and down.
BitsModel served_model(const Capacities& c, bool threshold, const Deadline& deadline) {
  const int K = c.num_devices;
  BitsModel m = bits_model(c, c.servable, deadline);
  m.served.assign(K, -1);
  for (int k = 0; k < K; ++k) {
    if (!c.servable[k]) continue;
    check(deadline);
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
  add_uplink_shares(m, c, c.servable, threshold, c.worst_ratio_servable, deadline);
  check(deadline);
  return m;
}

// max-served: the MILP (ingredients 1-6), or the knapsack when it cannot be built or solved in
// time. Fills upper_bound, method, milp_optimal.
void served_bound(const Capacities& c, const Scenario& scenario, Duplex duplex, const BoundSettings& settings,
                  const Deadline& deadline, BoundResult& result) {
  const int knapsack = knapsack_bound(c, duplex);
  result.upper_bound = knapsack;
  result.method = "knapsack";
  if (knapsack == 0) {
    // Nothing fits even the knapsack: the MILP's optimum is 0 as well.
    result.method = "milp";
    result.milp_optimal = true;
    return;
  }
  const bool threshold = scenario.rate_threshold_bps > 0;
  const double nonzeros = estimated_nonzeros(c, c.servable, true, threshold);
  if (!model_fits(nonzeros, deadline)) return;
  try {
    BitsModel m = served_model(c, threshold, deadline);
    if (settings.pair_cuts) add_pair_cuts(m, c, scenario, deadline, result);
    check(deadline);
    const auto outcome = m.lp.minimize(deadline.left_s(), /*integer_objective=*/true);
    if (!outcome.usable_bound) return;
    const ServedMilpBound milp = served_milp_bound(outcome, knapsack);
    result.upper_bound = milp.upper_bound;
    result.milp_optimal = milp.optimal;
    result.method = result.milp_optimal ? "milp" : "milp-time-limit";
  } catch (const OutOfTime&) {
    // The knapsack stands.
  }
}

// Throughput: the LP of the same ingredients, every device counting at most S_k, or the simple
// bound when it cannot be built or solved in time.
void throughput_bound(const Capacities& c, const Deadline& deadline, BoundResult& result) {
  const int K = c.num_devices;
  std::vector<bool> included(K);
  for (int k = 0; k < K; ++k) included[k] = c.windows[k].uplink_length() > 0 && c.windows[k].downlink_length() > 0;
  const double nonzeros = estimated_nonzeros(c, included, false, false);
  if (!model_fits(nonzeros, deadline)) return;
  try {
    BitsModel m = bits_model(c, included, deadline);
    for (int k = 0; k < K; ++k)
      for (int i = 0; i < c.num_slots; ++i)
        if (m.down[k][i] >= 0) m.lp.set_objective(m.down[k][i], -1.0);
    add_uplink_shares(m, c, included, false, c.worst_ratio_all, deadline);
    check(deadline);
    const auto outcome = m.lp.minimize(deadline.left_s());
    if (outcome.proven_optimal && outcome.usable_bound) {
      // Clp's optimum is exact up to its feasibility tolerance (1e-7 relative): loosened by 1e-6.
      const double lp = -outcome.best_bound * (1 + 1e-6) + 1e-6;
      result.throughput_upper_bound_mbit = std::max(0.0, std::min(result.throughput_upper_bound_mbit, lp));
      result.throughput_method = "lp";
    }
  } catch (const OutOfTime&) {
    // The simple bound stands.
  }
}

}  // namespace

BoundResult bound(const Scenario& scenario, Duplex duplex, const BoundSettings& settings) {
  const auto started = Clock::now();
  require_valid(scenario);
  // Ctrl-C from here on stops the bound's work at once and is passed on (InterruptScope).
  const lp::InterruptScope interrupt_scope;
  const Deadline deadline(started, settings.time_limit_s);
  BoundResult result;
  try {
    Capacities c = capacities(scenario, duplex, deadline);
    result.excluded_devices = static_cast<int>(std::count(c.servable.begin(), c.servable.end(), false));
    try {
      add_fd_levels(c, scenario, deadline);
    } catch (const OutOfTime&) {
      c.worst_ratio_servable.clear();  // no model can be built: the fallbacks below
    }
    result.throughput_upper_bound_mbit = simple_throughput_bound(c);
    result.throughput_method = "simple";
    const bool levels_ready = c.power_levels_w.size() < 2 || !c.worst_ratio_servable.empty();
    if (levels_ready) {
      served_bound(c, scenario, duplex, settings, deadline, result);
      if (settings.throughput) throughput_bound(c, deadline, result);
    } else {
      result.upper_bound = knapsack_bound(c, duplex);
      result.method = "knapsack";
    }
  } catch (const OutOfTime&) {
    result = trivial_bound(scenario, duplex);
  }
  result.interrupted = lp::InterruptScope::interrupted();
  result.seconds = std::chrono::duration<double>(Clock::now() - started).count();
  return result;
}

namespace bound_internal {

CoupledBound coupled_served_bound(const std::vector<Scenario>& per_uav, Duplex duplex, double time_limit_s,
                                  bool pair_cuts) {
  const auto started = Clock::now();
  const lp::InterruptScope interrupt_scope;
  const Deadline deadline(started, time_limit_s);
  CoupledBound result;
  const int K = per_uav.empty() ? 0 : per_uav.front().num_devices();
  try {
    LinearProgram coupled;
    // Measured on a K 80, M 4 model under load: with CBC's preprocessing and heuristics it
    // ended 13 s after an 11 s limit; without them on time, with the same bound.
    coupled.set_prompt_stop(true);
    // The served indicators z_k^m of device k, one per UAV whose relaxation can serve it.
    std::vector<std::vector<std::pair<int, double>>> indicators(K);
    double nonzeros = 0;
    for (const Scenario& s : per_uav) {
      Capacities c = capacities(s, duplex, deadline);
      add_fd_levels(c, s, deadline);
      // Nothing fits this UAV's knapsack: it serves no device, so it adds no indicator.
      if (knapsack_bound(c, duplex) == 0) continue;
      const bool threshold = s.rate_threshold_bps > 0;
      nonzeros += estimated_nonzeros(c, c.servable, true, threshold);
      if (!model_fits(nonzeros, deadline)) return result;
      BitsModel m = served_model(c, threshold, deadline);
      // The pairs this UAV cannot serve together (valid per UAV: z_j^m + z_k^m <= 1).
      BoundResult cuts_of_this_uav;
      if (pair_cuts) add_pair_cuts(m, c, s, deadline, cuts_of_this_uav);
      const int offset = coupled.append(m.lp);
      for (int k = 0; k < K; ++k)
        if (m.served[k] >= 0) indicators[k].push_back({offset + m.served[k], 1.0});
    }
    // (RF) of docs/BOUND.md: a device is associated with one UAV at most.
    for (int k = 0; k < K; ++k)
      if (indicators[k].size() > 1) coupled.add_row(indicators[k], -kInf, 1);
    check(deadline);
    if (coupled.num_columns() == 0) {
      result.upper_bound = 0;
      result.milp_optimal = true;
      return result;
    }
    const auto outcome = coupled.minimize(deadline.left_s(), /*integer_objective=*/true);
    if (outcome.usable_bound) {
      const ServedMilpBound milp = served_milp_bound(outcome, K);
      result.upper_bound = milp.upper_bound;
      result.milp_optimal = milp.optimal;
    }
  } catch (const OutOfTime&) {
    // No coupled bound: the caller's sum of the UAVs stands.
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - started).count();
  return result;
}

}  // namespace bound_internal

}  // namespace uavrelay
