#include "sca/link_assignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "lp/linear_program.hpp"

namespace uavrelay::sca {

namespace {

// a2 and p2 of a device left out of a downlink slot, so that its link can come back. At the
// expansion power floor (1e-8, formulation.cpp) the interior-point method stalled on the
// first subproblem (Fig. 11 seed 1, 5 MHz, HD: 400 Newton steps, step sizes 4e-3, worst rows
// the downlink Phi bounds); at 1e-6 and 1e-4 it solves in 45-50. The traces deliver bits too.
constexpr double kTrace = 1e-4;
// Served devices are asked for this much more than S_k (1 + margin) in the LP, so that the
// traces and the rounding stay on the right side of the certification's test.
constexpr double kKeepSlack = 1e-6;
// Links that carry less than this per slot (Mbit) get no column.
constexpr double kNegligibleMbit = 1e-12;
// Rounds of the repair: a served device that the split slots left short asks for the
// shortfall (times 1.5) more in the next LP.
constexpr int kRepairRounds = 4;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A share s of a slot (a2 = s, p2 = s times the slot's power) carries s log2(1 + c s) times
// the slot's full-band bits per log2(1 + c), c the SNR of the slot's power over the whole
// band. The share in [lo, hi] with scale * s log2(1 + c s) = target (the left side grows
// with s): bisection, rounded up.
double share_carrying(double target, double scale, double c, double lo, double hi) {
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (scale * mid * std::log2(1.0 + c * mid) < target ? lo : hi) = mid;
  }
  return hi;
}

// The share s in [t, 1] of a split slot that carries the t-th part of what the whole slot
// carries, s log2(1 + c s) = t log2(1 + c): the device loses nothing by the split.
double lossless_share(double t, double c) {
  if (t <= 0) return 0;
  if (t >= 1) return 1;
  return share_carrying(t * std::log2(1.0 + c), 1.0, c, t, 1.0);
}

// What the LP needs of the point: the links of its trajectory at full band, per slot.
struct SlotCapacities {
  LinkState links;                  // of the point: phi_uplink under its interference
  std::vector<double> power;        // downlink power total per slot (scaled by P_U)
  std::vector<double> snr;          // of that power over the whole band, to the gateway
  std::vector<double> downlink_mbit;  // what a whole slot carries at that power
};

SlotCapacities slot_capacities(const ScaledProblem& p, const SubproblemSpec& spec, const Iterate& point) {
  const int K = p.num_devices, N = p.num_slots;
  SlotCapacities c;
  c.links = link_state(p, point);
  c.power.assign(N, 1.0);
  c.snr.assign(N, 0.0);
  c.downlink_mbit.assign(N, 0.0);
  for (int n = 0; n < N; ++n) {
    bool has_uplink = false;
    double total = 0;
    for (int k = 0; k < K; ++k) {
      has_uplink = has_uplink || (spec.active[k] && p.in_uplink(k, n));
      total += point.p2[k][n];
    }
    // FD: the power of a slot with uplinks interferes with them (their phi assumes it), so it
    // stays; elsewhere the whole of P_U is free.
    if (p.interference_gain > 0 && has_uplink) c.power[n] = std::min(1.0, total);
    c.snr[n] = p.downlink_snr_gain * c.power[n] / c.links.zeta_downlink[n];
    c.downlink_mbit[n] = p.slot_s * p.bandwidth_mhz * std::log2(1.0 + c.snr[n]);
  }
  return c;
}

// The LP's solution: Mbit per uplink and downlink (device, slot), -1 where there is no column.
struct LinkBits {
  bool ok = false;
  double objective_mbit = 0;
  std::vector<std::vector<double>> up, down;
};

// maximize sum_k w_k, w_k <= S_k, w_k <= Y_k, subject to the shares of every slot, the
// collection cap, Y_k <= X_k, the cache, and Y_k >= required[k].
LinkBits solve_link_lp(const ScaledProblem& p, const SubproblemSpec& spec, const SlotCapacities& c,
                       const std::vector<bool>& keep_served, const std::vector<double>& required,
                       double time_limit_s) {
  const int K = p.num_devices, N = p.num_slots;
  lp::LinearProgram lp;
  std::vector<std::vector<int>> u(K, std::vector<int>(N, -1)), v(K, std::vector<int>(N, -1));
  std::vector<int> w(K, -1), h(N, -1);
  const double threshold_mbit = p.rate_threshold_mbps * (1.0 + spec.served_margin) * (1.0 + kKeepSlack) * p.slot_s;
  for (int k = 0; k < K; ++k) {
    if (!spec.active[k]) continue;
    for (int n = 0; n < N; ++n) {
      if (p.in_uplink(k, n)) {
        const double cap = p.slot_s * c.links.phi_uplink[k][n];
        const double floor = keep_served[k] ? threshold_mbit : 0.0;
        if (floor > cap) return {};  // the rate threshold is out of reach on this trajectory
        if (cap > kNegligibleMbit) u[k][n] = lp.add_column(floor, cap, 0.0);
      }
      if (p.in_downlink(k, n) && c.downlink_mbit[n] > kNegligibleMbit)
        v[k][n] = lp.add_column(0.0, c.downlink_mbit[n], 0.0);
    }
    w[k] = lp.add_column(0.0, p.data_mbit[k], -1.0);
  }
  for (int n = 0; n < N; ++n) h[n] = lp.add_column(-kInf, p.cache_mbit, 0.0);

  // (P1:h) uplink shares: sum_k a1 <= 1 with a1 = u / (delta Phi1) at a1 = 1.
  for (int n = 0; n < N; ++n) {
    std::vector<std::pair<int, double>> terms;
    for (int k = 0; k < K; ++k)
      if (u[k][n] >= 0) terms.push_back({u[k][n], 1.0 / (p.slot_s * c.links.phi_uplink[k][n])});
    lp.add_row(terms, -kInf, 1.0);
  }
  // (P1:h)/(P1:m) downlink, time-shared: sum_k v <= what the whole slot carries.
  for (int n = 0; n < N; ++n) {
    std::vector<std::pair<int, double>> terms;
    for (int k = 0; k < K; ++k)
      if (v[k][n] >= 0) terms.push_back({v[k][n], 1.0});
    lp.add_row(terms, -kInf, c.downlink_mbit[n]);
  }
  // Per device: X_k <= the collection cap, Y_k <= X_k, w_k <= Y_k, Y_k >= what it must keep.
  for (int k = 0; k < K; ++k) {
    if (!spec.active[k]) continue;
    std::vector<std::pair<int, double>> up, down, delivered_minus_collected, counted{{w[k], 1.0}};
    for (int n = 0; n < N; ++n) {
      if (u[k][n] >= 0) {
        up.push_back({u[k][n], 1.0});
        delivered_minus_collected.push_back({u[k][n], -1.0});
      }
      if (v[k][n] >= 0) {
        down.push_back({v[k][n], 1.0});
        delivered_minus_collected.push_back({v[k][n], 1.0});
        counted.push_back({v[k][n], -1.0});
      }
    }
    lp.add_row(up, -kInf, collect_cap(p, k, spec));
    lp.add_row(delivered_minus_collected, -kInf, 0.0);
    lp.add_row(counted, -kInf, 0.0);
    if (required[k] > 0) {
      if (down.empty()) return {};
      lp.add_row(down, required[k], kInf);
    }
  }
  // (P13:g) the cache, running sums: h[n] = h[n-1] + sum_k u[k][n] - sum_k v[k][n-1] <= C.
  for (int n = 0; n < N; ++n) {
    std::vector<std::pair<int, double>> terms{{h[n], 1.0}};
    if (n > 0) terms.push_back({h[n - 1], -1.0});
    for (int k = 0; k < K; ++k) {
      if (u[k][n] >= 0) terms.push_back({u[k][n], -1.0});
      if (n > 0 && v[k][n - 1] >= 0) terms.push_back({v[k][n - 1], 1.0});
    }
    lp.add_row(terms, 0.0, 0.0);
  }

  const lp::LinearProgram::Outcome outcome = lp.minimize(time_limit_s);
  if (!outcome.proven_optimal || outcome.solution.empty()) return {};
  LinkBits bits;
  bits.ok = true;
  bits.up.assign(K, std::vector<double>(N, -1.0));
  bits.down.assign(K, std::vector<double>(N, -1.0));
  for (int k = 0; k < K; ++k) {
    if (w[k] >= 0) bits.objective_mbit += std::max(0.0, outcome.solution[w[k]]);
    for (int n = 0; n < N; ++n) {
      if (u[k][n] >= 0) bits.up[k][n] = std::max(0.0, outcome.solution[u[k][n]]);
      if (v[k][n] >= 0) bits.down[k][n] = std::max(0.0, outcome.solution[v[k][n]]);
    }
  }
  return bits;
}

// Downlink of one slot with one device: the share the LP gave it, at the slot's power (exact).
// A slot the LP shares is split so that the devices that must stay served lose nothing; the
// others share the rest (they lose what splitting a slot costs).
void split_slot(const SlotCapacities& c, const LinkBits& bits, const std::vector<bool>& keep_served, int n,
                Iterate& x) {
  const int K = static_cast<int>(bits.down.size());
  std::vector<std::pair<int, double>> kept, others;  // (device, share of the slot)
  for (int k = 0; k < K; ++k) {
    if (bits.down[k][n] <= 0) continue;
    const double share = bits.down[k][n] / c.downlink_mbit[n];
    if (share > 1e-9) (keep_served[k] ? kept : others).push_back({k, share});
  }
  if (kept.size() + others.size() == 1) {
    const auto [k, share] = kept.empty() ? others.front() : kept.front();
    x.a2[k][n] = std::min(1.0, share);
    x.p2[k][n] = c.power[n];
    return;
  }
  double used = 0;
  for (auto& entry : kept) {
    entry.second = lossless_share(entry.second, c.snr[n]);
    used += entry.second;
  }
  if (used > 1)
    for (auto& entry : kept) entry.second /= used;
  const double rest = std::max(0.0, 1.0 - used);
  double others_total = 0;
  for (const auto& entry : others) others_total += entry.second;
  for (auto& entry : others) entry.second = others_total > 0 ? rest * entry.second / others_total : 0.0;
  for (const auto* list : {&kept, &others})
    for (const auto& [k, share] : *list) {
      x.a2[k][n] = share;
      x.p2[k][n] = share * c.power[n];
    }
}

// Where a device's downlink bits go within its window matters to the LP only through the
// cache (the total delivered by each slot), so the bits of each device are packed into
// consecutive slots instead, from the start of its window: the devices to keep first, then
// the others into what is left. A device that ends in a slot takes the lossless share of it
// and the next one starts on the rest, so every device gets exactly its LP bits until its
// window runs out; what splitting costs falls on the last. The caller checks the cache.
void pack_slots(const ScaledProblem& p, const SubproblemSpec& spec, const SlotCapacities& c, const LinkBits& bits,
                const std::vector<bool>& keep_served, Iterate& x) {
  const int K = p.num_devices, N = p.num_slots;
  std::vector<int> order;
  for (int k = 0; k < K; ++k)
    if (spec.active[k]) order.push_back(k);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (keep_served[a] != keep_served[b]) return static_cast<bool>(keep_served[a]);
    return p.windows[a].downlink_first < p.windows[b].downlink_first;
  });
  std::vector<double> left(N, 1.0);  // the share of each slot not yet given (bandwidth and power alike)
  for (int k : order) {
    double need = 0;
    for (int m = 0; m < N; ++m) need += std::max(0.0, bits.down[k][m]);
    for (int n = 0; n < N && need > 1e-12; ++n) {
      if (!p.in_downlink(k, n) || left[n] <= 1e-12 || c.downlink_mbit[n] <= kNegligibleMbit) continue;
      // A share s of the slot carries full * s log2(1 + c s) Mbit.
      const double full = c.downlink_mbit[n] / std::log2(1.0 + c.snr[n]);
      const auto carries = [&](double s) { return full * s * std::log2(1.0 + c.snr[n] * s); };
      double share = left[n];
      if (need < carries(share)) share = share_carrying(need, full, c.snr[n], 0.0, share);
      x.a2[k][n] = share;
      x.p2[k][n] = share * c.power[n];
      need -= std::min(need, carries(share));
      left[n] -= share;
    }
  }
}

// (P13:g) at a point, safe form: sum_k X_k[n] - Y_k[n-1] <= C in every slot.
bool cache_holds(const ScaledProblem& p, const Iterate& x) {
  double collected = 0, delivered_before = 0;
  for (int n = 0; n < p.num_slots; ++n) {
    double delivered_now = 0;
    for (int k = 0; k < p.num_devices; ++k) {
      collected += p.slot_s * x.r1[k][n];
      delivered_now += p.slot_s * x.r2[k][n];
    }
    if (collected - delivered_before > p.cache_mbit * (1.0 + 1e-9)) return false;
    delivered_before += delivered_now;
  }
  return true;
}

void finish_slots(const ScaledProblem& p, const SubproblemSpec& spec, Iterate& x);

// The point of the LP's bits: uplink shares exact, downlink slots split or packed, and traces
// for the devices left out of a slot.
Iterate round_to_point(const ScaledProblem& p, const SubproblemSpec& spec, const Iterate& point,
                       const SlotCapacities& c, const LinkBits& bits, const std::vector<bool>& keep_served) {
  const int K = p.num_devices, N = p.num_slots;
  Iterate x = point;
  for (int k = 0; k < K; ++k) {
    if (!spec.active[k]) continue;
    for (auto* row : {&x.a1[k], &x.a2[k], &x.p2[k], &x.r1[k], &x.r2[k]}) std::fill(row->begin(), row->end(), 0.0);
    x.lambda[k] = 1.0;  // tighten() lowers it to what the bits support
    for (int n = 0; n < N; ++n) {
      if (bits.up[k][n] < 0) continue;
      x.a1[k][n] = std::min(1.0, bits.up[k][n] / (p.slot_s * c.links.phi_uplink[k][n]));
      x.r1[k][n] = bits.up[k][n] / p.slot_s;
    }
  }
  pack_slots(p, spec, c, bits, keep_served, x);
  finish_slots(p, spec, x);
  if (!cache_holds(p, x)) {
    // Packing moved bits later than the LP had them, past what the cache holds: split the
    // LP's own slots instead.
    for (int k = 0; k < K; ++k)
      if (spec.active[k]) {
        std::fill(x.a2[k].begin(), x.a2[k].end(), 0.0);
        std::fill(x.p2[k].begin(), x.p2[k].end(), 0.0);
      }
    for (int n = 0; n < N; ++n) split_slot(c, bits, keep_served, n, x);
    finish_slots(p, spec, x);
  }
  return x;
}

// Traces for the devices left out of a slot, the rates the allocation supports, and each
// device's caps (tighten() then enforces the budgets the traces may overshoot).
void finish_slots(const ScaledProblem& p, const SubproblemSpec& spec, Iterate& x) {
  const int K = p.num_devices, N = p.num_slots;
  for (int n = 0; n < N; ++n) {
    // The others give up what the traces take from the budgets (K * 1e-4 of the slot at most).
    int traces = 0;
    for (int k = 0; k < K; ++k) traces += spec.active[k] && p.in_downlink(k, n) && x.a2[k][n] <= 0;
    const double scale = 1.0 - traces * kTrace;
    for (int k = 0; k < K; ++k) {
      if (!spec.active[k] || !p.in_downlink(k, n)) continue;
      if (x.a2[k][n] <= 0) {
        x.a2[k][n] = kTrace;
        x.p2[k][n] = kTrace;
      } else {
        x.a2[k][n] *= scale;
        x.p2[k][n] *= scale;
      }
    }
  }
  // The rates the new allocation supports.
  const LinkState after = link_state(p, x);
  for (int k = 0; k < K; ++k) {
    if (!spec.active[k]) continue;
    for (int n = 0; n < N; ++n) {
      if (p.in_uplink(k, n)) x.r1[k][n] = std::min(x.r1[k][n], x.a1[k][n] * after.phi_uplink[k][n]);
      if (p.in_downlink(k, n)) x.r2[k][n] = x.a2[k][n] * after.phi_downlink[k][n];
    }
    // No more collected than the cap, no more delivered than collected (a trace of a device
    // that collected nothing carries nothing).
    cap_device_bits(p, spec, k, x);
  }
}

}  // namespace

LinkAssignment assign_links(const ScaledProblem& p, const SubproblemSpec& spec, const Iterate& point,
                            const std::vector<bool>& keep_served, double time_limit_s) {
  const int K = p.num_devices;
  const SlotCapacities capacities = slot_capacities(p, spec, point);
  std::vector<double> required(K, 0.0), target(K, 0.0);
  for (int k = 0; k < K; ++k)
    if (keep_served[k] && spec.active[k]) target[k] = required[k] = p.data_mbit[k] * (1.0 + spec.served_margin) * (1.0 + kKeepSlack);

  LinkAssignment out;
  for (int round = 0; round <= kRepairRounds; ++round) {
    const LinkBits bits = solve_link_lp(p, spec, capacities, keep_served, required, time_limit_s);
    if (!bits.ok) break;
    out.ok = true;
    out.lp_mbit = bits.objective_mbit;
    out.point = round_to_point(p, spec, point, capacities, bits, keep_served);
    bool short_of_target = false;
    for (int k = 0; k < K; ++k) {
      if (target[k] <= 0) continue;
      const double delivered = p.slot_s * std::accumulate(out.point.r2[k].begin(), out.point.r2[k].end(), 0.0);
      if (delivered < target[k]) {
        required[k] += 1.5 * (target[k] - delivered);
        short_of_target = true;
      }
    }
    if (!short_of_target) break;
  }
  return out;
}

}  // namespace uavrelay::sca
