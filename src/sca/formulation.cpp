// The convex subproblem (P13) / (P21) and its derivatives. See formulation.hpp for units.
#include "sca/formulation.hpp"

#include "sca/bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace uavrelay::sca {

namespace {

// Expansion points keep p~0 >= this: at p~0 = 0 the bound (Xi_4 + Xi_5 - Xi_6) is flat zero
// and the link could never come back.
constexpr double kExpansionPowerFloor = 1e-8;

double squared(double v) { return v * v; }

// 1 + |q~ - w~|^2 = d^2 / H^2.
double distance_term(Vec2 q, Vec2 w) { return 1.0 + squared(q.x - w.x) + squared(q.y - w.y); }

// b of the balanced split a*Phi = ((b a + Phi/b)^2 - (b a - Phi/b)^2) / 4, clamped so that a
// point with a0 -> 0 or Phi0 -> 0 still gives a well-scaled bound.
double product_split_scale(bool balanced, double a0, double phi0) {
  if (!balanced) return 1.0;
  const double b = std::sqrt(std::max(phi0, 1e-3) / std::max(a0, 1e-4));
  return std::clamp(b, 1e-2, 1e3);
}

}  // namespace

double collect_cap(const ScaledProblem& p, int k, const SubproblemSpec& spec) {
  // S_k (1 + cap), or more when the rate threshold alone makes a served device send more.
  const double threshold_bits = p.rate_threshold_mbps * (1.0 + spec.served_margin) * p.slot_s *
                                p.windows[k].uplink_length();
  return std::max(p.data_mbit[k], threshold_bits) * (1.0 + spec.collect_cap_margin);
}

std::pair<double, double> cap_device_bits(const ScaledProblem& p, const SubproblemSpec& spec, int k, Iterate& x) {
  double collected = 0, delivered = 0;
  for (int n = 0; n < p.num_slots; ++n) {
    collected += p.slot_s * x.r1[k][n];
    delivered += p.slot_s * x.r2[k][n];
  }
  const double cap = collect_cap(p, k, spec);
  if (collected > cap) {
    for (double& r : x.r1[k]) r *= cap / collected;
    collected = cap;
  }
  if (delivered > collected) {
    for (double& r : x.r2[k]) r *= collected / std::max(delivered, 1e-300);
    delivered = collected;
  }
  return {collected, delivered};
}

ScaledProblem make_scaled_problem(const Scenario& s, Duplex duplex) {
  ScaledProblem p;
  p.num_devices = s.num_devices();
  p.num_slots = s.slots;
  p.duplex = duplex;
  p.altitude_m = s.altitude_m;
  p.pathloss_exponent = s.pathloss_exponent;
  p.bandwidth_mhz = s.bandwidth_hz / 1e6;
  p.slot_s = s.slot_s;
  p.cache_mbit = s.cache_bits / 1e6;
  const double h = s.altitude_m;
  p.max_step = s.max_speed_mps * s.slot_s / h;
  p.start = {s.start_m.x / h, s.start_m.y / h};
  p.end = {s.end_m.x / h, s.end_m.y / h};
  p.gateway = {s.gateway_m.x / h, s.gateway_m.y / h};
  const double planning_gain = std::exp(-kEulerGamma) * s.ref_gain;
  const double h_alpha_noise = std::pow(h, s.pathloss_exponent) * s.noise_w;
  for (int k = 0; k < p.num_devices; ++k) {
    const Device& d = s.devices[k];
    p.devices.push_back({d.position_m.x / h, d.position_m.y / h});
    p.data_mbit.push_back(d.data_bits / 1e6);
    p.uplink_snr_gain.push_back(planning_gain * d.power_w / h_alpha_noise);
    p.windows.push_back(device_windows(s, k, duplex));
  }
  p.downlink_snr_gain = planning_gain * s.uav_power_w / h_alpha_noise;
  p.interference_gain = duplex == Duplex::FD ? s.rsi * s.uav_power_w / s.noise_w : 0.0;
  p.rate_threshold_mbps = s.rate_threshold_bps / 1e6;
  return p;
}

LinkState link_state(const ScaledProblem& p, const Iterate& x) {
  const int K = p.num_devices, N = p.num_slots;
  const double half_alpha = p.pathloss_exponent / 2.0;
  LinkState st;
  st.zeta_uplink.assign(K, std::vector<double>(N, 0.0));
  st.phi_uplink.assign(K, std::vector<double>(N, 0.0));
  st.phi_downlink.assign(K, std::vector<double>(N, 0.0));
  st.zeta_downlink.assign(N, 0.0);
  st.tau.assign(N, 1.0);
  for (int n = 0; n < N; ++n) {
    st.zeta_downlink[n] = std::pow(distance_term(x.q[n], p.gateway), half_alpha);
    double downlink_power = 0;
    for (int k = 0; k < K; ++k) downlink_power += x.p2[k][n];
    st.tau[n] = 1.0 + p.interference_gain * downlink_power;  // (P12:d), tight
  }
  for (int k = 0; k < K; ++k) {
    for (int n = 0; n < N; ++n) {
      if (p.in_uplink(k, n)) {
        // In its uplink window device k sends no downlink, so sum_{j != k} p2 = sum_j p2.
        const double zeta = std::pow(distance_term(x.q[n], p.devices[k]), half_alpha);
        st.zeta_uplink[k][n] = zeta;
        st.phi_uplink[k][n] = p.bandwidth_mhz * std::log2(1.0 + p.uplink_snr_gain[k] / (zeta * st.tau[n]));
      }
      if (p.in_downlink(k, n)) {
        st.phi_downlink[k][n] =
            p.bandwidth_mhz * std::log2(1.0 + p.downlink_snr_gain * x.p2[k][n] / st.zeta_downlink[n]);
      }
    }
  }
  return st;
}

int ConvexSubproblem::add_variable(double lower, double upper, double start) {
  x_lower_.push_back(lower);
  x_upper_.push_back(upper);
  start_.push_back(std::clamp(start, lower, upper));
  return num_variables_++;
}

ConvexSubproblem::ConvexSubproblem(const ScaledProblem& problem, const SubproblemSpec& spec,
                                   const Iterate& point)
    : problem_(problem), spec_(spec) {
  build_layout(point);
  build_objective();
  struct CountRows : Sink {
    int rows = 0;
    void row_bounds(int row, double, double, const char*) override { rows = std::max(rows, row + 1); }
  } counter;
  traverse(start_.data(), counter);
  num_constraints_ = counter.rows;
}

// Implied bounds (spec_.implied_bounds): bounds that cut off no optimal plan but give every
// variable a barrier term, so that a backend's steps stay in a compact region (measured in
// docs/ALGORITHM.md). The box holds the start, the end, the gateway, every device and the
// expansion point: projecting a trajectory onto a box that contains every node shortens
// every link and no step, so some optimal trajectory lies inside it.
ConvexSubproblem::LayoutBox ConvexSubproblem::layout_box(const Iterate& point) const {
  const ScaledProblem& p = problem_;
  LayoutBox box;
  box.implied = spec_.implied_bounds;
  box.low = p.start;
  box.high = p.start;
  auto widen = [&](Vec2 v) {
    box.low = {std::min(box.low.x, v.x), std::min(box.low.y, v.y)};
    box.high = {std::max(box.high.x, v.x), std::max(box.high.y, v.y)};
  };
  widen(p.end);
  widen(p.gateway);
  for (const Vec2& w : p.devices) widen(w);
  for (const Vec2& q : point.q) widen(q);
  // A detour around another UAV (separation_rows) may leave that hull by up to its clearance.
  double clearance = 0;
  for (const ScaledKeepOut& other : p.keep_outs) clearance = std::max(clearance, other.clearance);
  box.low = {box.low.x - clearance, box.low.y - clearance};
  box.high = {box.high.x + clearance, box.high.y + clearance};
  box.half_alpha = p.pathloss_exponent / 2.0;
  return box;
}

// Largest zeta = (1 + |q~ - w~|^2)^(alpha/2) for q in the box: the farthest corner.
double ConvexSubproblem::LayoutBox::zeta_max(Vec2 w) const {
  const double dx = std::max(std::abs(low.x - w.x), std::abs(high.x - w.x));
  const double dy = std::max(std::abs(low.y - w.y), std::abs(high.y - w.y));
  return implied ? std::pow(1.0 + dx * dx + dy * dy, half_alpha) * (1.0 + 1e-6) : kNoBound;
}

// The variables in a fixed order (the order is the variable numbering): trajectory, links,
// then lambda or the ratio, the useful bits and the running sums of the cache.
void ConvexSubproblem::build_layout(const Iterate& point) {
  lambda0_ = point.lambda;
  const LayoutBox box = layout_box(point);
  layout_trajectory(point, box);
  layout_links(point, box);
  layout_served(point);
  layout_separation(point);
}

void ConvexSubproblem::layout_trajectory(const Iterate& point, const LayoutBox& box) {
  const ScaledProblem& p = problem_;
  const int N = p.num_slots;
  const bool implied = box.implied;
  // Trajectory: endpoints (P1:j) fixed; the whole line fixed for BFD1/BHD1.
  q_x_.assign(N, -1);
  q_y_.assign(N, -1);
  for (int n = 0; n < N; ++n) {
    Vec2 q = point.q[n];
    if (n == 0) q = p.start;
    if (n == N - 1) q = p.end;
    const bool fixed = spec_.trajectory_fixed || n == 0 || n == N - 1;
    const Vec2 low = implied ? box.low : Vec2{-kNoBound, -kNoBound};
    const Vec2 high = implied ? box.high : Vec2{kNoBound, kNoBound};
    q_x_[n] = add_variable(fixed ? q.x : low.x, fixed ? q.x : high.x, q.x);
    q_y_[n] = add_variable(fixed ? q.y : low.y, fixed ? q.y : high.y, q.y);
  }
}

void ConvexSubproblem::layout_links(const Iterate& point, const LayoutBox& box) {
  const ScaledProblem& p = problem_;
  const int K = p.num_devices, N = p.num_slots;
  const LinkState st = link_state(p, point);
  const bool implied = box.implied;
  auto zeta_max = [&](Vec2 w) { return box.zeta_max(w); };
  std::vector<bool> any_uplink(N, false), any_downlink(N, false);
  for (int k = 0; k < K; ++k) {
    if (!spec_.active[k]) continue;
    for (int n = 0; n < N; ++n) {
      if (p.in_uplink(k, n)) any_uplink[n] = true;
      if (p.in_downlink(k, n)) any_downlink[n] = true;
    }
  }
  zeta_downlink_.assign(N, -1);
  tau_.assign(N, -1);
  for (int n = 0; n < N; ++n) {
    if (any_downlink[n]) zeta_downlink_[n] = add_variable(1.0, zeta_max(p.gateway), st.zeta_downlink[n]);
    // tau <= 1 + g * sum p~ <= 1 + g by (P1:m).
    if (p.duplex == Duplex::FD && any_uplink[n] && any_downlink[n] && p.interference_gain > 0)
      tau_[n] = add_variable(1.0, implied ? (1.0 + p.interference_gain) * (1.0 + 1e-6) : kNoBound, st.tau[n]);
  }

  uplink_.assign(K, std::vector<UplinkVars>(N));
  downlink_.assign(K, std::vector<DownlinkVars>(N));
  uplink_expansion_.assign(K, std::vector<UplinkExpansion>(N));
  downlink_expansion_.assign(K, std::vector<DownlinkExpansion>(N));
  for (int k = 0; k < K; ++k) {
    if (!spec_.active[k]) continue;
    for (int n = 0; n < N; ++n) {
      if (p.in_uplink(k, n)) {
        UplinkVars& v = uplink_[k][n];
        const double a0 = point.a1[k][n];
        v.a = spec_.resources_fixed ? add_variable(a0, a0, a0) : add_variable(0.0, 1.0, a0);
        v.zeta = add_variable(1.0, zeta_max(p.devices[k]), st.zeta_uplink[k][n]);
        // 0 <= Phi1 <= its value at zeta = tau = 1 (no link is better); r1 <= a1 Phi1 <= that.
        const double phi_max = p.bandwidth_mhz * std::log2(1.0 + p.uplink_snr_gain[k]) * (1.0 + 1e-6);
        v.phi = add_variable(implied ? 0.0 : -kNoBound, implied ? phi_max : kNoBound, st.phi_uplink[k][n]);
        v.r = add_variable(0.0, implied ? phi_max : kNoBound, point.r1[k][n]);
        const double phi0 = st.phi_uplink[k][n];
        uplink_expansion_[k][n] = {st.zeta_uplink[k][n], st.tau[n], phi0, a0,
                                   product_split_scale(spec_.balanced_product_split, a0, phi0)};
      }
      if (p.in_downlink(k, n)) {
        DownlinkVars& v = downlink_[k][n];
        const double a0 = point.a2[k][n];
        // The variable is the amplitude s = sqrt(p~): sqrt(p) of (Xi_5) becomes linear and the
        // curvature p^(-3/2) near p = 0 (which stalls Ipopt) disappears; p~ = s^2.
        const double p0 = std::max(point.p2[k][n], kExpansionPowerFloor);
        const double s0 = std::sqrt(point.p2[k][n]);
        v.a = spec_.resources_fixed ? add_variable(a0, a0, a0) : add_variable(0.0, 1.0, a0);
        v.p = spec_.resources_fixed ? add_variable(s0, s0, s0) : add_variable(0.0, 1.0, s0);
        // 0 <= Phi2 <= its value at zeta = 1, p~ = 1; r2 <= a2 Phi2 <= that.
        const double phi_max = p.bandwidth_mhz * std::log2(1.0 + p.downlink_snr_gain) * (1.0 + 1e-6);
        v.phi = add_variable(implied ? 0.0 : -kNoBound, implied ? phi_max : kNoBound, st.phi_downlink[k][n]);
        v.r = add_variable(0.0, implied ? phi_max : kNoBound, point.r2[k][n]);
        const double phi0 = st.phi_downlink[k][n];
        downlink_expansion_[k][n] = {p0, st.zeta_downlink[n], phi0, a0,
                                     product_split_scale(spec_.balanced_product_split, a0, phi0)};
      }
    }
  }
}

void ConvexSubproblem::layout_served(const Iterate& point) {
  const ScaledProblem& p = problem_;
  const int K = p.num_devices, N = p.num_slots;
  lambda_.assign(K, -1);
  if (spec_.goal == Goal::MinRatio) {
    ratio_ = add_variable(0.0, 1.0, point.ratio);
  } else {
    for (int k = 0; k < K; ++k)
      if (spec_.active[k]) lambda_[k] = add_variable(0.0, 1.0, point.lambda[k]);
  }

  // Throughput objectives count u_k <= min(Y_k, S_k) (MODEL.md: a device has S_k bits).
  useful_.assign(K, -1);
  const bool counts_throughput = spec_.goal == Goal::ThroughputPenalized ||
                                 (spec_.goal == Goal::MinRatio && spec_.throughput_weight > 0);
  for (int k = 0; k < K && counts_throughput; ++k) {
    if (!spec_.active[k]) continue;
    double delivered = 0;
    for (int n = 0; n < N; ++n) delivered += p.slot_s * point.r2[k][n];
    useful_[k] = add_variable(0.0, p.data_mbit[k], std::min(delivered, p.data_mbit[k]));
  }

  hold_.assign(N, -1);
  if (spec_.running_sum_cache) {
    // Start value: the modeled cache held at the point (its own running sum).
    double held = 0;
    for (int n = 0; n < N; ++n) {
      for (int k = 0; k < K; ++k) {
        if (!spec_.active[k]) continue;
        if (spec_.conservative_cache) {
          if (n + 1 == p.windows[k].uplink_first)
            held += p.data_mbit[k] * (spec_.goal == Goal::ServedPenalized ? point.lambda[k] : 1.0);
        } else if (p.in_uplink(k, n)) {
          held += p.slot_s * point.r1[k][n];
        }
        if (n > 0 && p.in_downlink(k, n - 1)) held -= p.slot_s * point.r2[k][n - 1];
      }
      hold_[n] = add_variable(-kNoBound, p.cache_mbit, held);
    }
  }
}

// The rows of separation_rows: one per keep-out and free slot that this UAV can come near.
// Slot n (0-based) lies within n steps of the start and N-1-n steps of the end, so a keep-out
// farther than that plus its clearance from either point can never be approached in slot n
// and needs no row. The tangent's normal is the unit vector from the keep-out to the
// expansion point; where the two coincide, any unit vector gives a valid (inner) row, and
// the normal of the other UAV's path is taken.
void ConvexSubproblem::layout_separation(const Iterate& point) {
  const ScaledProblem& p = problem_;
  const int N = p.num_slots;
  separation_.clear();
  if (spec_.trajectory_fixed) return;
  for (std::size_t j = 0; j < p.keep_outs.size(); ++j) {
    const ScaledKeepOut& other = p.keep_outs[j];
    for (int n = 1; n + 1 < N; ++n) {
      const Vec2 o = other.position[n];
      const double to_start = std::hypot(o.x - p.start.x, o.y - p.start.y);
      const double to_end = std::hypot(o.x - p.end.x, o.y - p.end.y);
      if (to_start > n * p.max_step + other.clearance || to_end > (N - 1 - n) * p.max_step + other.clearance) continue;
      const double dx = point.q[n].x - o.x, dy = point.q[n].y - o.y, length = std::hypot(dx, dy);
      Vec2 normal{1.0, 0.0};
      if (length > 1e-12) {
        normal = {dx / length, dy / length};
      } else {
        const double mx = other.position[n + 1].x - other.position[n - 1].x;
        const double my = other.position[n + 1].y - other.position[n - 1].y, moved = std::hypot(mx, my);
        if (moved > 1e-12) normal = {-my / moved, mx / moved};
      }
      separation_.push_back({n, static_cast<int>(j), normal});
    }
  }
}

void ConvexSubproblem::build_objective() {
  const ScaledProblem& p = problem_;
  objective_gradient_.assign(num_variables_, 0.0);
  objective_constant_ = 0;
  // Linearized penalty (46): P^(j)(lambda) = sum lambda (2 lambda0 - 1) - lambda0^2.
  auto add_penalty = [&](int k, double weight) {
    // mu * bounds::penalty_lower(lambda, l0) = mu (lambda (2 l0 - 1) - l0^2), negated.
    const double l0 = lambda0_[k];
    objective_gradient_[lambda_[k]] -= weight * spec_.mu * (2.0 * l0 - 1.0);
    objective_constant_ += weight * spec_.mu * l0 * l0;
  };
  for (int k = 0; k < p.num_devices; ++k) {
    if (!spec_.active[k]) continue;
    switch (spec_.goal) {
      case Goal::ServedPenalized:  // (P13:a)
        objective_gradient_[lambda_[k]] -= 1.0;
        add_penalty(k, 1.0);
        break;
      case Goal::ThroughputPenalized:  // (P2a:a): delivered bits, each device at most S_k
        objective_gradient_[useful_[k]] -= 1.0 / spec_.throughput_scale;
        add_penalty(k, 1.0);
        break;
      case Goal::MinRatio:
        if (useful_[k] >= 0) objective_gradient_[useful_[k]] -= spec_.throughput_weight / spec_.throughput_scale;
        break;
    }
  }
  if (spec_.goal == Goal::MinRatio) objective_gradient_[ratio_] = -spec_.ratio_weight;
}

double ConvexSubproblem::objective(const double* x) const {
  double f = objective_constant_;
  for (int i = 0; i < num_variables_; ++i) f += objective_gradient_[i] * x[i];
  return f;
}

void ConvexSubproblem::bounds(std::vector<double>& xl, std::vector<double>& xu, std::vector<double>& gl,
                              std::vector<double>& gu) const {
  xl = x_lower_;
  xu = x_upper_;
  struct BoundSink : Sink {
    std::vector<double>& lower;
    std::vector<double>& upper;
    BoundSink(std::vector<double>& l, std::vector<double>& u) : lower(l), upper(u) {}
    void row_bounds(int row, double l, double u, const char*) override {
      lower[row] = l;
      upper[row] = u;
    }
  } sink(gl, gu);
  gl.assign(num_constraints_, -kNoBound);
  gu.assign(num_constraints_, 0.0);
  traverse(start_.data(), sink);
}

Iterate ConvexSubproblem::to_iterate(const double* x) const {
  const ScaledProblem& p = problem_;
  const int K = p.num_devices, N = p.num_slots;
  Iterate it;
  it.q.resize(N);
  for (int n = 0; n < N; ++n) it.q[n] = {x[q_x_[n]], x[q_y_[n]]};
  auto zeros = [&] { return std::vector<std::vector<double>>(K, std::vector<double>(N, 0.0)); };
  it.a1 = zeros(); it.a2 = zeros(); it.p2 = zeros(); it.r1 = zeros(); it.r2 = zeros();
  it.lambda.assign(K, 0.0);
  for (int k = 0; k < K; ++k) {
    for (int n = 0; n < N; ++n) {
      if (uplink_[k][n].r >= 0) {
        it.a1[k][n] = x[uplink_[k][n].a];
        it.r1[k][n] = x[uplink_[k][n].r];
      }
      if (downlink_[k][n].r >= 0) {
        it.a2[k][n] = x[downlink_[k][n].a];
        it.p2[k][n] = x[downlink_[k][n].p] * x[downlink_[k][n].p];
        it.r2[k][n] = x[downlink_[k][n].r];
      }
    }
    if (lambda_[k] >= 0) it.lambda[k] = x[lambda_[k]];
  }
  if (ratio_ >= 0) it.ratio = x[ratio_];
  return it;
}

std::string ConvexSubproblem::row_name(int row) const {
  struct NameSink : Sink {
    int wanted;
    std::string name = "?";
    int k = -1, n = -1;
    void row_label(int r, const char* family, int device, int slot) override {
      if (r != wanted) return;
      name = family;
      k = device;
      n = slot;
    }
  } sink;
  sink.wanted = row;
  traverse(start_.data(), sink);
  // 1-based device and slot, as the paper numbers them.
  std::ostringstream out;
  out << sink.name;
  if (sink.k >= 0 && sink.n >= 0) out << "[k=" << sink.k + 1 << ",n=" << sink.n + 1 << "]";
  else if (sink.k >= 0) out << "[k=" << sink.k + 1 << "]";
  else if (sink.n >= 0) out << "[n=" << sink.n + 1 << "]";
  out << " (row " << row << ")";
  return out.str();
}

}  // namespace uavrelay::sca
