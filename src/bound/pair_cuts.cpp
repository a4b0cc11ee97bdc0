// Pairwise cuts (docs/BOUND.md, "Pairwise cuts"). Units: Mbit, metres, 0-based slot indices
// inside, 1-based in PairCutDevice.
#include "bound/pair_cuts.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "bound/reach.hpp"
#include "evaluate/tolerance.hpp"
#include "uavrelay/channel.hpp"

namespace uavrelay::bound_detail {

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
// A rate too large for the arithmetic below (no path loss left) is replaced by this: the data
// caps then decide, exactly as an infinite rate would.
constexpr double kHugeRate = 1e300;

// Max over shares of Y in a slot where only k (c_j = 0) or both devices may send, from bucket
// i of X to bucket i2 >= i: X moves from ((i-1) b, i b] to ((i2-1) b, i2 b], so it grew by more
// than (i2 - i - 1) b, which needs a share a_j >= (i2 - i - 1) b / c_j and leaves k at most
// (T - a_j) c_k. Buckets i2 = i and i2 = i + 1 need no share (rounded outward).
void slot_gain(const double* before, double* after, int top, double bucket, double c_j, double c_k, double T,
               std::deque<int>& window) {
  const double full_k = T * c_k;
  if (!(c_j > 0)) {
    for (int i = 0; i <= top; ++i) after[i] = before[i] + full_k;
    return;
  }
  // after[i2] = max over i in [i2 - 1 - w, i2 - 1] of before[i] + full_k - (i2 - i - 1) beta, with
  // beta = b c_k / c_j and w = floor(T c_j / b), and before[i2] + full_k.
  const double beta = bucket * c_k / c_j;
  // 1e-12 more, so that rounding never forbids a move a full share makes exactly.
  const double reach = std::floor(T * c_j / bucket * (1 + 1e-12));
  const int w = reach >= top ? top : static_cast<int>(reach);
  window.clear();
  for (int i2 = 0; i2 <= top; ++i2) {
    double best = before[i2] + full_k;
    const int i = i2 - 1;  // the newest candidate of the window
    if (i >= 0) {
      const double key = before[i] + i * beta;
      while (!window.empty() && before[window.back()] + window.back() * beta <= key) window.pop_back();
      window.push_back(i);
      while (window.front() < i2 - 1 - w) window.pop_front();
      const int from = window.front();
      best = std::max(best, before[from] + full_k - (i2 - from - 1) * beta);
    }
    after[i2] = best;
  }
}

}  // namespace

struct PairCutProver::PairTables {
  int first = 0, last = -1;  // 0-based slot span of the two windows
  int cells = 0, reach = 0;  // cells of the axis [0, L]; cells one step can cross
  double cells_to_k = 0;     // L / h
  // Per slot of the span: the allowed cells [lo, hi]; whether j and k may send; the grid index
  // of the distance from each device to the region the UAV can reach.
  std::vector<int> lo, hi, reach_j, reach_k;
  std::vector<char> in_j, in_k;
  const std::vector<double>* table_j = nullptr;  // rate by distance index
  const std::vector<double>* table_k = nullptr;
  double needed_j = 0, needed_k = 0;

  static double lookup(const std::vector<double>& table, int m) {
    return table[std::min(m, static_cast<int>(table.size()) - 1)];
  }
  // Rates in cell c of slot s: at the cell's smallest distance to 0 (j) or L (k), as grid
  // indices rounded down, and never closer than the reachable region; 0 outside the window.
  double rate_j(int s, int c) const { return in_j[s] ? lookup(*table_j, std::max(c, reach_j[s])) : 0.0; }
  double rate_k(int s, int c) const {
    if (!in_k[s]) return 0.0;
    const int to_k = std::max(0, static_cast<int>(std::floor(cells_to_k - c - 1 - 1e-9)));
    return lookup(*table_k, std::max(to_k, reach_k[s]));
  }
};

PairCutProver::PairCutProver(const Scenario& scenario, std::vector<PairCutDevice> devices, double tolerance,
                             double cell_m)
    : scenario_(scenario), devices_(std::move(devices)), tolerance_(tolerance), cell_m_(cell_m) {
  const double v_delta = scenario.max_speed_mps * scenario.slot_s;
  step_m_ = v_delta + tolerance * std::max(v_delta, 1.0);
  // The largest distance that matters: between two devices (the axis is clamped to [0, L]).
  double max_x = -INFINITY, min_x = INFINITY, max_y = -INFINITY, min_y = INFINITY;
  for (const PairCutDevice& d : devices_) {
    max_x = std::max(max_x, d.position_m.x);
    min_x = std::min(min_x, d.position_m.x);
    max_y = std::max(max_y, d.position_m.y);
    min_y = std::min(min_y, d.position_m.y);
  }
  const double span = devices_.empty() ? 0.0 : std::hypot(max_x - min_x, max_y - min_y);
  const int max_index = static_cast<int>(std::ceil(span / cell_m_)) + 2;
  const double gain = std::exp(-kEulerGamma);
  const double endpoint = evaluator_tolerance::kEndpointM;
  for (const PairCutDevice& d : devices_) {
    std::vector<double> table(max_index + 1);
    for (int m = 0; m <= max_index; ++m) {
      const double ground = m * cell_m_;
      const double d2 = scenario.altitude_m * scenario.altitude_m + ground * ground;
      const double snr = link_snr(gain, scenario.ref_gain, d.power_w, d2, scenario.pathloss_exponent, scenario.noise_w);
      const double mbit = link_rate_bps(1.0, scenario.bandwidth_hz, snr) * scenario.slot_s / 1e6;
      table[m] = std::isfinite(mbit) ? std::min(mbit, kHugeRate) : kHugeRate;
    }
    rate_by_distance_.push_back(std::move(table));
    std::vector<int> reach(scenario.slots, 0);
    for (int n = d.uplink_first; n <= d.uplink_last; ++n) {
      const int i = n - 1;
      const Disc from_start{scenario.start_m, i * step_m_ + endpoint};
      const Disc to_end{scenario.end_m, (scenario.slots - 1 - i) * step_m_ + endpoint};
      const double dhat = distance_to_intersection(from_start, to_end, d.position_m);
      // floor: index * h never exceeds the distance, so the tabled rate is never below the rate there.
      reach[i] = std::clamp(static_cast<int>(std::floor(dhat / cell_m_)), 0, max_index);
    }
    reach_distance_index_.push_back(std::move(reach));
  }
}

PairCutProver::PairTables PairCutProver::tables(int j, int k) const {
  PairTables t;
  const PairCutDevice& dj = devices_[j];
  const PairCutDevice& dk = devices_[k];
  t.needed_j = dj.needed_mbit;
  t.needed_k = dk.needed_mbit;
  const bool has_j = dj.uplink_last >= dj.uplink_first, has_k = dk.uplink_last >= dk.uplink_first;
  if (!has_j && !has_k) return t;
  t.first = std::min(has_j ? dj.uplink_first : dk.uplink_first, has_k ? dk.uplink_first : dj.uplink_first) - 1;
  t.last = std::max(has_j ? dj.uplink_last : dk.uplink_last, has_k ? dk.uplink_last : dj.uplink_last) - 1;
  // The axis from w_j (s = 0) to w_k (s = L). Projection on it is 1-Lipschitz, and so is the
  // clamp to [0, L]; the clamped s is no farther from 0 or L than the UAV is from w_j or w_k.
  const Vec2 delta{dk.position_m.x - dj.position_m.x, dk.position_m.y - dj.position_m.y};
  const double L = std::hypot(delta.x, delta.y);
  const Vec2 e = L > 0 ? Vec2{delta.x / L, delta.y / L} : Vec2{1.0, 0.0};
  t.cells = std::max(1, static_cast<int>(std::ceil(L / cell_m_)));
  // Cells a and b (|a - b| >= 1) are at least (|a - b| - 1) h apart: one step crosses up to
  // floor(step / h) + 1 cells.
  t.reach = static_cast<int>(std::floor(step_m_ / cell_m_ * (1 + 1e-12))) + 1;
  auto project = [&](Vec2 p) { return (p.x - dj.position_m.x) * e.x + (p.y - dj.position_m.y) * e.y; };
  const double start = project(scenario_.start_m), end = project(scenario_.end_m);
  const double endpoint = evaluator_tolerance::kEndpointM;
  const double slack = 1e-9 * (1 + L + std::abs(start) + std::abs(end) + scenario_.slots * step_m_);
  const int span = t.last - t.first + 1;
  t.lo.resize(span);
  t.hi.resize(span);
  t.reach_j.assign(span, 0);
  t.reach_k.assign(span, 0);
  t.in_j.assign(span, 0);
  t.in_k.assign(span, 0);
  t.table_j = &rate_by_distance_[j];
  t.table_k = &rate_by_distance_[k];
  t.cells_to_k = L / cell_m_;
  for (int s = 0; s < span; ++s) {
    const int i = t.first + s;
    // Reach, projected: |s - start| <= i step + endpoint and |s - end| <= (N-1-i) step + endpoint.
    const double r_start = i * step_m_ + endpoint, r_end = (scenario_.slots - 1 - i) * step_m_ + endpoint;
    double lo = std::max(start - r_start, end - r_end) - slack;
    double hi = std::min(start + r_start, end + r_end) + slack;
    lo = std::clamp(lo, 0.0, L);
    hi = std::clamp(hi, 0.0, L);
    if (lo > hi) std::swap(lo, hi);  // empty only by rounding: keep the loosest reading
    t.lo[s] = std::clamp(static_cast<int>(std::floor(lo / cell_m_)), 0, t.cells - 1);
    t.hi[s] = std::clamp(static_cast<int>(std::floor(hi / cell_m_)), 0, t.cells - 1);
    t.in_j[s] = dj.uplink_first <= i + 1 && i + 1 <= dj.uplink_last;
    t.in_k[s] = dk.uplink_first <= i + 1 && i + 1 <= dk.uplink_last;
    if (t.in_j[s]) t.reach_j[s] = reach_distance_index_[j][i];
    if (t.in_k[s]) t.reach_k[s] = reach_distance_index_[k][i];
  }
  return t;
}

double PairCutProver::second_given_first(const PairTables& t, int buckets) const {
  if (t.last < t.first) return 0;
  if (!(t.needed_j > 0)) return kHugeRate;  // j needs nothing: no conflict to prove
  const double T = 1 + tolerance_;
  const int span = t.last - t.first + 1, top = buckets, width = top + 1;
  const double bucket = t.needed_j / buckets;
  // value[c * width + i]: the most k can have collected with the UAV in cell c and X in bucket i.
  std::vector<double> value(static_cast<size_t>(t.cells) * width, kNegInf), moved(value.size());
  for (int c = t.lo[0]; c <= t.hi[0]; ++c) value[static_cast<size_t>(c) * width] = 0;
  std::deque<int> window;
  std::vector<double> column(t.cells), scratch(width);
  for (int s = 0; s < span; ++s) {
    if (s > 0) {
      // Move: the best of the cells one step can come from, bucket by bucket.
      for (int i = 0; i < width; ++i) {
        for (int c = 0; c < t.cells; ++c) column[c] = value[static_cast<size_t>(c) * width + i];
        window.clear();
        int added = 0;
        for (int c = 0; c < t.cells; ++c) {
          for (; added < t.cells && added <= c + t.reach; ++added) {
            while (!window.empty() && column[window.back()] <= column[added]) window.pop_back();
            window.push_back(added);
          }
          while (window.front() < c - t.reach) window.pop_front();
          const bool allowed = c >= t.lo[s] && c <= t.hi[s];
          moved[static_cast<size_t>(c) * width + i] = allowed ? column[window.front()] : kNegInf;
        }
      }
      value.swap(moved);
    }
    for (int c = t.lo[s]; c <= t.hi[s]; ++c) {
      double* cell = &value[static_cast<size_t>(c) * width];
      std::copy(cell, cell + width, scratch.begin());
      slot_gain(scratch.data(), cell, top, bucket, t.rate_j(s, c), t.rate_k(s, c), T, window);
    }
  }
  double best = kNegInf;
  for (int c = 0; c < t.cells; ++c) best = std::max(best, value[static_cast<size_t>(c) * width + top]);
  return best;
}

// A quick look for a path along which both are collected (then the programme cannot prove a
// conflict, since that path is one of its own): per probe cell, the path that heads for it at
// full speed and stays there within the reachable cells, with the fractional knapsack of j's
// shares in the slots of best c_j / c_k.
bool PairCutProver::simple_path_serves_both(const PairTables& t) const {
  const double T = 1 + tolerance_;
  const int span = t.last - t.first + 1;
  constexpr int kProbes = 9;
  std::vector<int> path(span);
  std::vector<std::pair<double, int>> order;
  const double goal_j = t.needed_j * (1 + 1e-6);  // a margin over rounding in the sums
  for (int probe = 0; probe < kProbes; ++probe) {
    const int target = (t.cells - 1) * probe / (kProbes - 1);
    bool valid = true;
    for (int s = 0; s < span && valid; ++s) {
      const int lo = s == 0 ? t.lo[0] : std::max(t.lo[s], path[s - 1] - t.reach);
      const int hi = s == 0 ? t.hi[0] : std::min(t.hi[s], path[s - 1] + t.reach);
      valid = lo <= hi;
      path[s] = std::clamp(target, lo, std::max(lo, hi));
    }
    if (!valid) continue;
    order.clear();
    double y = 0, x = 0;
    for (int s = 0; s < span; ++s) {
      const int c = path[s];
      const double rate_j = t.rate_j(s, c), rate_k = t.rate_k(s, c);
      y += T * rate_k;
      if (rate_j > 0) order.push_back({rate_k / rate_j, s});
    }
    std::sort(order.begin(), order.end());
    for (const auto& [ratio, s] : order) {
      if (x >= goal_j) break;
      const double rate_j = t.rate_j(s, path[s]);
      const double a = std::min(T, (goal_j - x) / rate_j);
      x += a * rate_j;
      y -= a * t.rate_k(s, path[s]);
    }
    if (x >= t.needed_j && y >= t.needed_k * (1 + 1e-6)) return true;
  }
  return false;
}

double PairCutProver::second_given_first(int j, int k, int buckets) const {
  return second_given_first(tables(j, k), buckets);
}

bool PairCutProver::conflict(int j, int k) const {
  const PairTables t = tables(j, k);
  if (simple_path_serves_both(t)) return false;
  // The programme's value is a sum of at most N slot gains: 1e-9 relative covers its rounding.
  const double most_k = second_given_first(t, kBuckets);
  return most_k * (1 + 1e-9) + 1e-12 < t.needed_k;
}

}  // namespace uavrelay::bound_detail
