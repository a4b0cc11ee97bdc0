// The polish after SCA (polish.hpp). Units inside: Mbit and Mbit per slot.
#include "sca/polish.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

#include "lp/linear_program.hpp"
#include "sca/budget.hpp"
#include "uavrelay/channel.hpp"

namespace uavrelay::sca {

namespace {

constexpr double kBitsPerMbit = 1e6;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Links that carry less than this per slot get no column.
constexpr double kNegligibleMbit = 1e-12;
// Time-shared MILP rounds at most: what the devices a split slot left short missed, times 1.5,
// is kept free in the next one.
constexpr int kRounds = 3;
constexpr double kRepairFactor = 1.5;
// Device orders tried per round in the packing (besides the index order), and their seed.
constexpr int kOrderTrials = 16;
constexpr std::uint64_t kOrderSeed = 26;
// The MILP's size limits, those of the bound's MILP: CBC's copies need a few hundred bytes per
// nonzero, and Clp's first LP runs at about this many nonzeros per second on a shared machine.
constexpr double kMaxNonzeros = 5e6;
constexpr double kNonzerosPerSecond = 5e4;

using Clock = std::chrono::steady_clock;

// The links of the fixed trajectory: every rate the MILP may use, and what each device needs.
struct Links {
  int K = 0, N = 0;
  std::vector<Windows> windows;
  std::vector<double> slot_power_w;                 // P[n], the downlink power total of slot n
  std::vector<double> downlink_snr;                 // to the gateway at P[n], whole band
  std::vector<double> downlink_mbit;                // F[n]: a whole slot at P[n]
  std::vector<std::vector<double>> uplink_mbit;     // [k][n]: whole band at P_k, interference phi P[n]
  std::vector<double> target_mbit;                  // T_k = S_k (1 + m_k): what "served" is planned for
  std::vector<double> threshold_mbit;               // per uplink slot of a served device (0 = none)
  std::vector<bool> has_windows;                    // both windows non-empty
  std::vector<bool> servable;                       // may be served on this trajectory
};

double uplink_slot_mbit(const Scenario& s, Duplex duplex, Vec2 q, int k, double interfering_w) {
  const Device& dev = s.devices[k];
  const double d2 = squared_link_distance(s.altitude_m, q, dev.position_m);
  const double nu = uplink_noise_plus_interference_w(duplex, s.rsi, interfering_w, s.noise_w);
  const double snr = link_snr(std::exp(-kEulerGamma), s.ref_gain, dev.power_w, d2, s.pathloss_exponent, nu);
  return link_rate_bps(1.0, s.bandwidth_hz, snr) * s.slot_s / kBitsPerMbit;
}

double downlink_snr_at(const Scenario& s, Vec2 q, double power_w) {
  const double d2 = squared_link_distance(s.altitude_m, q, s.gateway_m);
  return link_snr(std::exp(-kEulerGamma), s.ref_gain, power_w, d2, s.pathloss_exponent, s.noise_w);
}

Links fixed_trajectory_links(const Scenario& s, const Settings& settings, const Plan& plan) {
  Links c;
  c.K = s.num_devices();
  c.N = s.slots;
  const Duplex duplex = settings.duplex;
  std::vector<bool> slot_has_uplink(c.N, false);
  for (int k = 0; k < c.K; ++k) {
    c.windows.push_back(device_windows(s, k, duplex));
    const Windows& w = c.windows.back();
    c.has_windows.push_back(w.uplink_length() > 0 && w.downlink_length() > 0);
    if (c.has_windows.back())
      for (int n = w.uplink_first; n <= w.uplink_last; ++n) slot_has_uplink[n - 1] = true;
  }
  // FD: where an uplink hears the downlink, the plan's power total stays (the SCA traded the
  // two there); elsewhere the whole of P_U is free. HD: P_U everywhere.
  const bool interference = duplex == Duplex::FD && s.rsi > 0;
  for (int n = 0; n < c.N; ++n) {
    double power = s.uav_power_w;
    if (interference && slot_has_uplink[n]) {
      double total = 0;
      for (const DevicePlan& d : plan.devices) total += std::max(0.0, d.downlink_power_w[n]);
      power = std::min(power, total);
    }
    c.slot_power_w.push_back(power);
    c.downlink_snr.push_back(downlink_snr_at(s, plan.trajectory_m[n], power));
    c.downlink_mbit.push_back(link_rate_bps(1.0, s.bandwidth_hz, c.downlink_snr.back()) * s.slot_s / kBitsPerMbit);
  }
  const double cache_mbit = s.cache_bits / kBitsPerMbit;
  for (int k = 0; k < c.K; ++k) {
    const double data_mbit = s.devices[k].data_bits / kBitsPerMbit;
    // The margin only where the cache leaves room for it: a device whose S_k is the whole
    // cache is planned for exactly S_k (the evaluator's tolerance absorbs the rounding).
    const double margin = data_mbit * (1 + settings.served_margin) <= cache_mbit ? settings.served_margin : 0.0;
    c.target_mbit.push_back(data_mbit * (1 + margin));
    c.threshold_mbit.push_back(s.rate_threshold_bps * (1 + margin) * s.slot_s / kBitsPerMbit);
    std::vector<double> up(c.N, 0.0);
    bool threshold_reachable = true;
    const Windows& w = c.windows[k];
    for (int n = w.uplink_first; n <= w.uplink_last && c.has_windows[k]; ++n) {
      up[n - 1] = uplink_slot_mbit(s, duplex, plan.trajectory_m[n - 1], k, interference ? c.slot_power_w[n - 1] : 0.0);
      if (c.threshold_mbit[k] > up[n - 1]) threshold_reachable = false;
    }
    c.uplink_mbit.push_back(std::move(up));
    c.servable.push_back(c.has_windows[k] && threshold_reachable && s.devices[k].data_bits <= s.cache_bits);
  }
  return c;
}

// The MILP's answer: Mbit per link (0 where there is no column) and the served indicators.
struct LinkBits {
  bool ok = false;
  bool optimal = false;
  double objective = 0;  // served count (max-served) or Mbit (max-throughput), of the solution
  double best_bound = 0; // the MILP's proven bound on it (valid when ok)
  std::vector<std::vector<double>> up, down;
  std::vector<bool> served;
};

// max-served: maximize sum z_k; a served device collects and delivers exactly T_k, the others
// nothing. max-throughput: maximize sum_k min(S_k, delivered_k) with at least `min_served`
// served; partial devices deliver at most what they collect. Both: the shares of every slot, the
// downlink slots (time-shared, or `exclusive`), the cache of docs/MODEL.md as a running sum,
// and `reserve_mbit` of the downlink capacity left free in total.
LinkBits solve_milp(const Scenario& s, const Links& c, bool throughput, int min_served, bool exclusive,
                    double reserve_mbit, double time_limit_s) {
  const int K = c.K, N = c.N;
  // As the bound's MILP (src/bound/bound.cpp): attempted only if CBC can hold it and Clp's first
  // LP, which cannot be interrupted, fits the time left. Nonzeros per column, as added below:
  // u 4 (+1 with a threshold), v 5 (+3 exclusive), per device and slot a few.
  double nonzeros = 4.0 * N + 6.0 * K;
  for (int k = 0; k < K; ++k)
    if (throughput ? c.has_windows[k] : c.servable[k])
      nonzeros += 5.0 * c.windows[k].uplink_length() + (exclusive ? 8.0 : 5.0) * c.windows[k].downlink_length();
  if (nonzeros > kMaxNonzeros || nonzeros > kNonzerosPerSecond * time_limit_s) return {};
  lp::LinearProgram lp;
  std::vector<std::vector<int>> u(K, std::vector<int>(N, -1)), v(K, std::vector<int>(N, -1));
  std::vector<int> z(K, -1), w(K, -1);
  for (int k = 0; k < K; ++k) {
    const bool modelled = throughput ? c.has_windows[k] : c.servable[k];
    if (!modelled) continue;
    const double cap = c.target_mbit[k];
    const Windows& win = c.windows[k];
    for (int n = win.uplink_first; n <= win.uplink_last; ++n)
      if (c.uplink_mbit[k][n - 1] > kNegligibleMbit)
        u[k][n - 1] = lp.add_column(0, std::min(c.uplink_mbit[k][n - 1], c.target_mbit[k]), 0);
    for (int n = win.downlink_first; n <= win.downlink_last; ++n)
      if (c.downlink_mbit[n - 1] > kNegligibleMbit) v[k][n - 1] = lp.add_column(0, std::min(c.downlink_mbit[n - 1], cap), 0);
    if (c.servable[k]) z[k] = lp.add_column(0, 1, throughput ? 0.0 : -1.0, true);
    if (throughput) w[k] = lp.add_column(0, s.devices[k].data_bits / kBitsPerMbit, -1.0);
  }
  // Uplink shares a1 = u / (whole-band Mbit) and downlink slots of every slot: shared by time,
  // or (exclusive) each slot to one device at most, which the rate model carries exactly.
  for (int n = 0; n < N; ++n) {
    std::vector<std::pair<int, double>> up, down, owners;
    for (int k = 0; k < K; ++k) {
      if (u[k][n] >= 0) up.push_back({u[k][n], 1.0 / c.uplink_mbit[k][n]});
      if (v[k][n] < 0) continue;
      down.push_back({v[k][n], 1.0});
      if (exclusive) {
        const int owner = lp.add_column(0, 1, 0, true);
        lp.add_row({{v[k][n], 1.0}, {owner, -c.downlink_mbit[n]}}, -kInf, 0);
        owners.push_back({owner, 1.0});
      }
    }
    lp.add_row(up, -kInf, 1.0);
    lp.add_row(down, -kInf, c.downlink_mbit[n]);
    lp.add_row(owners, -kInf, 1.0);
  }
  // The reserve of earlier rounds: what the split slots lost, kept free in total.
  if (reserve_mbit > 0) {
    std::vector<std::pair<int, double>> all;
    double capacity = 0;
    for (int n = 0; n < N; ++n) {
      capacity += c.downlink_mbit[n];
      for (int k = 0; k < K; ++k)
        if (v[k][n] >= 0) all.push_back({v[k][n], 1.0});
    }
    lp.add_row(all, -kInf, std::max(0.0, capacity - reserve_mbit));
  }
  std::vector<std::pair<int, double>> count;
  for (int k = 0; k < K; ++k) {
    std::vector<std::pair<int, double>> collected, delivered, counted;
    for (int n = 0; n < N; ++n) {
      if (u[k][n] >= 0) collected.push_back({u[k][n], 1.0});
      if (v[k][n] >= 0) delivered.push_back({v[k][n], 1.0});
    }
    if (collected.empty() && delivered.empty()) continue;
    const double need = c.target_mbit[k];
    if (z[k] >= 0) {
      count.push_back({z[k], 1.0});
      // Served: T_k up (threshold in every uplink slot), T_k + r_k down.
      auto down_row = delivered;
      down_row.push_back({z[k], -need});
      lp.add_row(down_row, 0, throughput ? kInf : 0);
      if (c.threshold_mbit[k] > 0) {
        for (int n = c.windows[k].uplink_first; n <= c.windows[k].uplink_last; ++n) {
          if (u[k][n - 1] < 0) {  // nothing can be collected there: z_k = 0
            lp.add_row({{z[k], 1.0}}, 0, 0);
            break;
          }
          lp.add_row({{u[k][n - 1], 1.0}, {z[k], -c.threshold_mbit[k]}}, 0, kInf);
        }
      }
    }
    if (!throughput) {
      auto up_row = collected;
      up_row.push_back({z[k], -c.target_mbit[k]});
      lp.add_row(up_row, 0, 0);
      continue;
    }
    // Throughput: collect at most T_k, deliver at most what was collected, count at most S_k
    // (w's bound) of it.
    lp.add_row(collected, -kInf, c.target_mbit[k]);
    auto causal = delivered;
    for (const auto& [col, coef] : collected) causal.push_back({col, -coef});
    lp.add_row(causal, -kInf, 0);
    counted = delivered;
    for (auto& term : counted) term.second = -1.0;
    counted.push_back({w[k], 1.0});
    lp.add_row(counted, -kInf, 0);
  }
  if (throughput && min_served > 0) lp.add_row(count, min_served, kInf);
  // Cache, running sum: h[n] = h[n-1] + sum_k u[k][n] - sum_k v[k][n-1], 0 <= h[n] <= C.
  int previous = -1;
  for (int n = 0; n < N; ++n) {
    const int h = lp.add_column(0, s.cache_bits / kBitsPerMbit, 0);
    std::vector<std::pair<int, double>> row{{h, 1.0}};
    if (previous >= 0) row.push_back({previous, -1.0});
    for (int k = 0; k < K; ++k) {
      if (u[k][n] >= 0) row.push_back({u[k][n], -1.0});
      if (n > 0 && v[k][n - 1] >= 0) row.push_back({v[k][n - 1], 1.0});
    }
    lp.add_row(row, 0, 0);
    previous = h;
  }

  const auto outcome = lp.minimize(time_limit_s, /*integer_objective=*/!throughput);
  const std::vector<double>& x = outcome.proven_optimal && !outcome.solution.empty() ? outcome.solution
                                                                                      : outcome.incumbent_solution;
  LinkBits bits;
  if (x.empty()) return bits;
  bits.ok = true;
  bits.optimal = outcome.proven_optimal;
  bits.objective = outcome.has_incumbent ? -outcome.incumbent : -outcome.best_bound;
  // A served count is whole: the floor of the proven bound (loosened for CBC's tolerances).
  bits.best_bound = !outcome.usable_bound ? kInf
                    : throughput          ? -outcome.best_bound
                                          : std::floor(-outcome.best_bound + 1e-6);
  bits.up.assign(K, std::vector<double>(N, 0.0));
  bits.down.assign(K, std::vector<double>(N, 0.0));
  bits.served.assign(K, false);
  for (int k = 0; k < K; ++k) {
    if (z[k] >= 0) bits.served[k] = x[z[k]] > 0.5;
    for (int n = 0; n < N; ++n) {
      if (u[k][n] >= 0) bits.up[k][n] = std::max(0.0, x[u[k][n]]);
      if (v[k][n] >= 0) bits.down[k][n] = std::max(0.0, x[v[k][n]]);
    }
    // A device the MILP does not serve in max-served gets nothing (its bits would only fill
    // the cache and the bands).
    if (!throughput && !bits.served[k]) {
      std::fill(bits.up[k].begin(), bits.up[k].end(), 0.0);
      std::fill(bits.down[k].begin(), bits.down[k].end(), 0.0);
    }
  }
  return bits;
}

// Mbit a downlink share `share` at `power_w` carries in one slot at q.
double downlink_mbit(const Scenario& s, Vec2 q, double share, double power_w) {
  return link_rate_bps(share, s.bandwidth_hz, downlink_snr_at(s, q, power_w)) * s.slot_s / kBitsPerMbit;
}

struct Split {
  double share = 0, power_w = 0, mbit = 0;
};

// The part of a slot's rest (bandwidth `band`, power `power_w`) a device that needs `need` Mbit
// takes: all of it when that is not more than it needs, else the least bandwidth that carries
// `need` at the power (of a grid of fractions of the rest) that leaves the most for the next
// device. (The noise is that of the whole band, so splitting a slot loses; this keeps the loss
// small.)
Split split_slot(const Scenario& s, Vec2 q, double band, double power_w, double need) {
  Split all{band, power_w, downlink_mbit(s, q, band, power_w)};
  if (all.mbit <= need) return all;
  constexpr int kPowerGrid = 32;
  Split best = all;
  double best_rest = -1;
  for (int j = 1; j <= kPowerGrid; ++j) {
    const double p = power_w * j / kPowerGrid;
    const double per_share = downlink_mbit(s, q, 1.0, p);
    if (!(per_share > 0)) continue;
    // Rounded up so that the device gets at least `need`.
    const double share = std::min(band, need / per_share * (1 + 1e-12));
    if (downlink_mbit(s, q, share, p) < need) continue;
    const double rest = j == kPowerGrid ? 0.0 : downlink_mbit(s, q, band - share, power_w - p);
    if (rest > best_rest) {
      best_rest = rest;
      best = {share, p, downlink_mbit(s, q, share, p)};
    }
  }
  return best;
}

enum class Placement { Pack, InPlace };

// The plan of the MILP's bits. Pack: each device's downlink bits go into consecutive slots from
// the start of its window (served devices first, by window, then by `tie_break`), so that a
// slot is split only where one device ends and the next begins. InPlace: the MILP's own slots, a shared slot split in
// proportion (a2 = p2 / P[n] = the MILP's time share; it loses what splitting costs). A slot
// left to one device gets the whole P[n]. The uplink shares give exactly the MILP's bits under
// the interference the downlink really puts in the slot.
Plan plan_of_bits(const Scenario& s, const Links& c, const LinkBits& bits, const Plan& base, Placement placement,
                  const std::vector<double>& tie_break) {
  const int K = c.K, N = c.N;
  Plan plan = base;
  for (DevicePlan& d : plan.devices) {
    d.served = false;
    for (auto* series : {&d.uplink_bandwidth, &d.uplink_power_w, &d.downlink_bandwidth, &d.downlink_power_w})
      std::fill(series->begin(), series->end(), 0.0);
  }
  std::vector<int> users(N, 0);
  if (placement == Placement::Pack) {
    std::vector<int> order;
    for (int k = 0; k < K; ++k) order.push_back(k);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      if (bits.served[a] != bits.served[b]) return static_cast<bool>(bits.served[a]);
      if (c.windows[a].downlink_first != c.windows[b].downlink_first)
        return c.windows[a].downlink_first < c.windows[b].downlink_first;
      return tie_break[a] < tie_break[b];
    });
    // What is left of each slot: its bandwidth share and its power.
    std::vector<double> band_left(N, 1.0), power_left(c.slot_power_w);
    for (int k : order) {
      double need = 0;
      for (double mbit : bits.down[k]) need += mbit;
      const Windows& w = c.windows[k];
      for (int n = w.downlink_first; n <= w.downlink_last && need > 1e-12; ++n) {
        const int i = n - 1;
        if (band_left[i] <= 1e-12 || power_left[i] <= 0 || c.downlink_mbit[i] <= kNegligibleMbit) continue;
        const Split split = split_slot(s, plan.trajectory_m[i], band_left[i], power_left[i], need);
        plan.devices[k].downlink_bandwidth[i] = split.share;
        plan.devices[k].downlink_power_w[i] = split.power_w;
        need -= std::min(need, split.mbit);
        band_left[i] -= split.share;
        power_left[i] -= split.power_w;
        ++users[i];
      }
    }
  } else {
    for (int k = 0; k < K; ++k)
      for (int i = 0; i < N; ++i) {
        if (bits.down[k][i] <= 0 || c.downlink_mbit[i] <= kNegligibleMbit) continue;
        const double share = std::min(1.0, bits.down[k][i] / c.downlink_mbit[i]);
        plan.devices[k].downlink_bandwidth[i] = share;
        plan.devices[k].downlink_power_w[i] = share * c.slot_power_w[i];
        ++users[i];
      }
  }
  // One device in a slot: the slot's whole power (it carries more; in FD the uplinks were
  // planned under that interference).
  for (int k = 0; k < K; ++k)
    for (int i = 0; i < N; ++i)
      if (users[i] == 1 && plan.devices[k].downlink_bandwidth[i] > 0) plan.devices[k].downlink_power_w[i] = c.slot_power_w[i];
  // Uplink: a1 = u / (whole-band Mbit under the real interference), at P_k.
  for (int i = 0; i < N; ++i) {
    double interfering = 0;
    for (const DevicePlan& d : plan.devices) interfering += d.downlink_power_w[i];
    for (int k = 0; k < K; ++k) {
      if (bits.up[k][i] <= 0) continue;
      const double whole = uplink_slot_mbit(s, plan.duplex, plan.trajectory_m[i], k, interfering);
      if (!(whole > 0)) continue;
      plan.devices[k].uplink_bandwidth[i] = std::min(1.0, bits.up[k][i] / whole);
      plan.devices[k].uplink_power_w[i] = s.devices[k].power_w;
    }
  }
  return plan;
}

// The evaluator's verdict with the claims set to what it finds served.
Evaluation certify_claims(const Scenario& s, Plan& plan) {
  Evaluation ev = evaluate(s, plan);
  for (int k = 0; k < s.num_devices(); ++k) plan.devices[k].served = ev.devices[k].served;
  return evaluate(s, plan);
}

bool better(bool throughput, int min_served, const Evaluation& candidate, const Evaluation& best) {
  if (!candidate.valid) return false;
  if (throughput)
    return candidate.served >= min_served && candidate.total_throughput_bits > best.total_throughput_bits * (1 + 1e-9);
  if (candidate.served != best.served) return candidate.served > best.served;
  return candidate.total_throughput_bits > best.total_throughput_bits * (1 + 1e-9);
}

}  // namespace

PolishResult polish_resources(const Scenario& scenario, const Settings& settings, const Plan& plan,
                              const Evaluation& evaluation, int min_served, double time_limit_s) {
  const auto started = Clock::now();
  const auto left_s = [&] {
    return time_limit_s - std::chrono::duration<double>(Clock::now() - started).count();
  };
  const bool throughput = settings.objective == Objective::MaxThroughput;
  const int keep_served = std::max(min_served, evaluation.served);
  PolishResult result;
  result.plan = plan;
  result.evaluation = evaluation;
  const Links links = fixed_trajectory_links(scenario, settings, plan);
  std::ostringstream note;
  int rounds = 0;
  double milp_value = 0, milp_bound = kInf;
  // Keeps a candidate plan of `bits` when certified and better; returns its evaluation.
  const std::vector<double> index_order(links.K, 0.0);
  const auto try_plan = [&](const LinkBits& bits, Placement placement, const std::vector<double>& tie_break) {
    Plan candidate = plan_of_bits(scenario, links, bits, plan, placement, tie_break);
    Evaluation ev = certify_claims(scenario, candidate);
    if (better(throughput, keep_served, ev, result.evaluation)) {
      result.plan = std::move(candidate);
      result.evaluation = ev;
      result.improved = true;
    }
    return ev;
  };
  // Time-shared slots, packed; a split slot loses a little (more at a low SNR), and what the
  // devices packed last miss is kept free in the next round (the reserve).
  double reserve_mbit = 0;
  bool short_of_target = false;
  for (int round = 0; round < kRounds && left_s() > 0; ++round) {
    const LinkBits bits = solve_milp(scenario, links, throughput, keep_served, false, reserve_mbit, left_s());
    if (!bits.ok) break;
    // The first round's MILP (no reserve yet) is the model of the fixed trajectory itself.
    if (rounds++ == 0) {
      milp_value = bits.objective;
      milp_bound = bits.best_bound;
      result.milp_optimal = bits.optimal;
    }
    // The order of devices whose windows start together decides where the splits fall and so
    // what they cost: the index order, then random orders (a fixed seed), until one packs every
    // device the MILP serves.
    std::mt19937_64 order_rng(kOrderSeed);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    double shortfall_mbit = kInf;
    for (int trial = 0; trial <= kOrderTrials && left_s() > 0; ++trial) {
      std::vector<double> tie_break = index_order;
      if (trial > 0)
        for (double& key : tie_break) key = uniform(order_rng);
      const Evaluation ev = try_plan(bits, Placement::Pack, tie_break);
      if (!ev.valid) {  // the packing broke the cache (FD): the MILP's own slots
        try_plan(bits, Placement::InPlace, index_order);
        break;
      }
      double shortfall = 0;
      for (int k = 0; k < links.K; ++k)
        if (bits.served[k] && !ev.devices[k].served)
          shortfall += std::max(1e-9, links.target_mbit[k] - ev.devices[k].downlink_bits / kBitsPerMbit);
      shortfall_mbit = std::min(shortfall_mbit, shortfall);
      if (shortfall == 0) break;
    }
    short_of_target = shortfall_mbit > 0;
    if (!short_of_target) break;
    if (!std::isfinite(shortfall_mbit)) break;  // no valid packing to learn from
    reserve_mbit += kRepairFactor * shortfall_mbit;
  }
  // Still short: whole slots (a binary owner per downlink slot), which the rate model carries
  // exactly; the last slot of each device is partly unused instead of split.
  if (short_of_target && left_s() > time_share::kPolishMin_s) {
    const LinkBits bits = solve_milp(scenario, links, throughput, keep_served, true, 0.0, left_s());
    if (bits.ok) {
      ++rounds;
      try_plan(bits, Placement::InPlace, index_order);
    }
  }
  // Said only when it changed the plan (the message stays as it was otherwise).
  if (result.improved) {
    note << "polish (" << rounds << " MILP round" << (rounds == 1 ? "" : "s") << ", "
         << (result.milp_optimal ? "optimal" : "not proven optimal") << ", MILP " << milp_value;
    if (std::isfinite(milp_bound)) note << " of at most " << milp_bound;
    note << "): "
         << (throughput ? "total " + std::to_string(evaluation.total_throughput_bits / 1e6) + " -> " +
                              std::to_string(result.evaluation.total_throughput_bits / 1e6) + " Mbit"
                        : "served " + std::to_string(evaluation.served) + " -> " +
                              std::to_string(result.evaluation.served));
  }
  result.note = note.str();
  return result;
}

}  // namespace uavrelay::sca
