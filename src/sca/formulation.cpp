// The convex subproblem (P13) / (P21) and its derivatives. See formulation.hpp for units.
#include "sca/formulation.hpp"

#include "sca/bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace uavrelay::sca {

namespace {

constexpr double kInf = 2e19;          // Ipopt's "no bound" (nlp_upper_bound_inf is 1e19)
// Expansion points keep p~0 >= this: at p~0 = 0 the bound (Xi_4 + Xi_5 - Xi_6) is flat zero
// and the link could never come back.
constexpr double kExpansionPowerFloor = 1e-8;
constexpr double kLn2 = 0.69314718055993530942;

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

void ConvexSubproblem::build_layout(const Iterate& point) {
  const ScaledProblem& p = problem_;
  const int K = p.num_devices, N = p.num_slots;
  const LinkState st = link_state(p, point);
  lambda0_ = point.lambda;

  // Implied bounds (spec_.implied_bounds): bounds that cut off no optimal plan but give every
  // variable a barrier term, so that Ipopt's steps stay in a compact region (measured in
  // docs/ALGORITHM.md). The box holds the start, the end, the gateway, every device and the
  // expansion point: projecting a trajectory onto a box that contains every node shortens
  // every link and no step, so some optimal trajectory lies inside it.
  const bool implied = spec_.implied_bounds;
  Vec2 box_low = p.start, box_high = p.start;
  auto widen = [&](Vec2 v) {
    box_low = {std::min(box_low.x, v.x), std::min(box_low.y, v.y)};
    box_high = {std::max(box_high.x, v.x), std::max(box_high.y, v.y)};
  };
  widen(p.end);
  widen(p.gateway);
  for (const Vec2& w : p.devices) widen(w);
  for (const Vec2& q : point.q) widen(q);
  const double half_alpha = p.pathloss_exponent / 2.0;
  // Largest zeta = (1 + |q~ - w~|^2)^(alpha/2) for q in the box: the farthest corner.
  auto zeta_max = [&](Vec2 w) {
    const double dx = std::max(std::abs(box_low.x - w.x), std::abs(box_high.x - w.x));
    const double dy = std::max(std::abs(box_low.y - w.y), std::abs(box_high.y - w.y));
    return implied ? std::pow(1.0 + dx * dx + dy * dy, half_alpha) * (1.0 + 1e-6) : kInf;
  };

  // Trajectory: endpoints (P1:j) fixed; the whole line fixed for BFD1/BHD1.
  q_x_.assign(N, -1);
  q_y_.assign(N, -1);
  for (int n = 0; n < N; ++n) {
    Vec2 q = point.q[n];
    if (n == 0) q = p.start;
    if (n == N - 1) q = p.end;
    const bool fixed = spec_.trajectory_fixed || n == 0 || n == N - 1;
    const Vec2 low = implied ? box_low : Vec2{-kInf, -kInf};
    const Vec2 high = implied ? box_high : Vec2{kInf, kInf};
    q_x_[n] = add_variable(fixed ? q.x : low.x, fixed ? q.x : high.x, q.x);
    q_y_[n] = add_variable(fixed ? q.y : low.y, fixed ? q.y : high.y, q.y);
  }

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
      tau_[n] = add_variable(1.0, implied ? (1.0 + p.interference_gain) * (1.0 + 1e-6) : kInf, st.tau[n]);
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
        v.phi = add_variable(implied ? 0.0 : -kInf, implied ? phi_max : kInf, st.phi_uplink[k][n]);
        v.r = add_variable(0.0, implied ? phi_max : kInf, point.r1[k][n]);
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
        v.phi = add_variable(implied ? 0.0 : -kInf, implied ? phi_max : kInf, st.phi_downlink[k][n]);
        v.r = add_variable(0.0, implied ? phi_max : kInf, point.r2[k][n]);
        const double phi0 = st.phi_downlink[k][n];
        downlink_expansion_[k][n] = {p0, st.zeta_downlink[n], phi0, a0,
                                     product_split_scale(spec_.balanced_product_split, a0, phi0)};
      }
    }
  }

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
      hold_[n] = add_variable(-kInf, p.cache_mbit, held);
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
  gl.assign(num_constraints_, -kInf);
  gu.assign(num_constraints_, 0.0);
  traverse(start_.data(), sink);
}

// Where traverse() is: the row counter, the (device, slot) of the rows being written (for
// row_name) and the sink.
struct ConvexSubproblem::RowWriter {
  Sink& sink;
  int row = 0;
  int k = -1, n = -1;  // 0-based; -1 = not per device / per slot
  void at(int device, int slot) { k = device; n = slot; }
  // The current row's value and derivatives, then its bounds (which ends the row).
  void value(double v) { sink.value(row, v); }
  void jacobian(int col, double v) { sink.jacobian(row, col, v); }
  void hessian(int i, int j, double v) { sink.hessian(row, i, j, v); }
  void end(double upper, const char* family, double lower = -kInf) {
    sink.row_bounds(row, lower, upper, family);
    sink.row_label(row, family, k, n);
    ++row;
  }
};

// (P12:c): 1 + |q~ - w~|^2 - zeta^(2/alpha) <= 0, convex because 2/alpha <= 1.
void ConvexSubproblem::distance_row(const double* x, RowWriter& w, int qx, int qy, int zeta, Vec2 node) const {
  const ScaledProblem& p = problem_;
  const double e = 2.0 / p.pathloss_exponent;  // zeta^(2/alpha) in (P12:c)

  const double dx = x[qx] - node.x, dy = x[qy] - node.y, z = x[zeta];
  w.value(1.0 + dx * dx + dy * dy - std::pow(z, e));
  w.jacobian(qx, 2.0 * dx);
  w.jacobian(qy, 2.0 * dy);
  w.jacobian(zeta, -e * std::pow(z, e - 1.0));
  w.hessian(qx, qx, 2.0);
  w.hessian(qy, qy, 2.0);
  w.hessian(zeta, zeta, -e * (e - 1.0) * std::pow(z, e - 2.0));
  w.end(0, "distance");
}

// (36)/(44): r <= a*Phi inner bound; with a fixed, a*Phi is linear and exact.
void ConvexSubproblem::product_row(const double* x, RowWriter& w, int r, int a, int phi, double a0, double phi0, double beta) const {

  if (spec_.resources_fixed) {
    w.value(x[r] - a0 * x[phi]);
    w.jacobian(r, 1.0);
    w.jacobian(phi, -a0);
    w.end(0, "rate-product");
    return;
  }
  const double u0 = beta * a0, v0 = phi0 / beta;
  const double diff = beta * x[a] - x[phi] / beta;
  const double bound = bounds::product_lower(x[a], x[phi], a0, phi0, beta);
  w.value(x[r] - bound);
  w.jacobian(r, 1.0);
  w.jacobian(a, -(0.5 * (u0 + v0) * beta - 0.5 * diff * beta));
  w.jacobian(phi, -(0.5 * (u0 + v0) / beta + 0.5 * diff / beta));
  w.hessian(a, a, 0.5 * beta * beta);
  w.hessian(phi, phi, 0.5 / (beta * beta));
  w.hessian(std::max(a, phi), std::min(a, phi), -0.5);
  w.end(0, "rate-product");
}

// One uplink (device k, slot n): distance (P12:c), spectral rate (34), rate product (36).
void ConvexSubproblem::uplink_rows(const double* x, RowWriter& w, int k, int n) const {
  const ScaledProblem& p = problem_;
  const double b_ln = p.bandwidth_mhz / kLn2;  // Phi = (B / ln 2) ln(1 + snr)
  w.at(k, n);
  const UplinkVars& v = uplink_[k][n];
  if (v.r < 0) return;
  const UplinkExpansion& ex = uplink_expansion_[k][n];
  distance_row(x, w, q_x_[n], q_y_[n], v.zeta, p.devices[k]);
  // (34), Lemma 2 / Appendix C with p1 = P_k fixed: Phi1 <= B (Xi1 + Xi2 - Xi3).
  const double x0 = p.uplink_snr_gain[k];
  if (tau_[n] >= 0) {
    const double y0 = ex.zeta0, z0 = ex.tau0, yz0 = y0 * z0;
    const double s0 = x0 / yz0, k1 = s0 / (x0 + yz0);
    const double y = x[v.zeta], z = x[tau_[n]];
    // (Lemma2_5) with x = x0 fixed, the product zeta*tau bounded by (B1).
    const double lower = bounds::log_ratio3_lower(x0, y, z, x0, y0, z0);
    w.value(x[v.phi] - b_ln * lower);
    w.jacobian(v.phi, 1.0);
    w.jacobian(v.zeta, b_ln * k1 * (z0 / y0) * y);
    w.jacobian(tau_[n], b_ln * k1 * (y0 / z0) * z);
    w.hessian(v.zeta, v.zeta, b_ln * k1 * z0 / y0);
    w.hessian(tau_[n], tau_[n], b_ln * k1 * y0 / z0);
  } else {
    // No interference possible in this slot (HD, or no downlink): (Lemma2_6) with x fixed,
    // the tangent of the convex ln(1 + x0 / (zeta tau_c)) in zeta.
    const double tau_c = ex.tau0, z0 = ex.zeta0 * tau_c, s0 = x0 / z0;
    const double lower = bounds::log_ratio2_lower(x0, x[v.zeta] * tau_c, x0, z0);
    w.value(x[v.phi] - b_ln * lower);
    w.jacobian(v.phi, 1.0);
    w.jacobian(v.zeta, b_ln * s0 * tau_c / (x0 + z0));
  }
  w.end(0, "uplink-phi");
  product_row(x, w, v.r, v.a, v.phi, ex.a0, ex.phi0, ex.beta);
}

// One downlink (device k, slot n): spectral rate (35), rate product (44).
void ConvexSubproblem::downlink_rows(const double* x, RowWriter& w, int k, int n) const {
  const ScaledProblem& p = problem_;
  const double b_ln = p.bandwidth_mhz / kLn2;  // Phi = (B / ln 2) ln(1 + snr)
  w.at(k, n);
  const DownlinkVars& v = downlink_[k][n];
  if (v.r < 0) return;
  const DownlinkExpansion& ex = downlink_expansion_[k][n];
  // (35), (Lemma2_6) with x = g p~ = g s^2, z = zeta: Phi2 <= B (Xi4 + Xi5 - Xi6), where
  // Xi5 = 2 sqrt(x0 x) / z0 = 2 g sqrt(p~0) s / z0 is linear in the amplitude s.
  const double g = p.downlink_snr_gain;
  const double x0 = g * ex.p0, z0 = ex.zeta0;
  const double amp = x[v.p], zeta = x[zeta_downlink_[n]];
  const double xi6 = x0 / (z0 * (x0 + z0));
  const double lower = bounds::log_ratio2_lower(g * amp * amp, zeta, x0, z0);
  w.value(x[v.phi] - b_ln * lower);
  w.jacobian(v.phi, 1.0);
  w.jacobian(v.p, -b_ln * (2.0 * g * std::sqrt(ex.p0) / z0 - 2.0 * xi6 * g * amp));
  w.jacobian(zeta_downlink_[n], b_ln * xi6);
  w.hessian(v.p, v.p, 2.0 * b_ln * xi6 * g);
  w.end(0, "downlink-phi");
  product_row(x, w, v.r, v.a, v.phi, ex.a0, ex.phi0, ex.beta);
}

// (P12:c) for the gateway link of every slot.
void ConvexSubproblem::gateway_distance_rows(const double* x, RowWriter& w) const {
  const ScaledProblem& p = problem_;
  const int N = p.num_slots;
  for (int n = 0; n < N; ++n) {
    w.at(-1, n);
    if (zeta_downlink_[n] >= 0) distance_row(x, w, q_x_[n], q_y_[n], zeta_downlink_[n], p.gateway);
  }
}

// (P12:d): 1 + phi P_U / sigma^2 * sum_k s_k[n]^2 <= tau[n].
void ConvexSubproblem::interference_rows(const double* x, RowWriter& w) const {
  const ScaledProblem& p = problem_;
  const int K = p.num_devices, N = p.num_slots;
  for (int n = 0; n < N; ++n) {
    if (tau_[n] < 0) continue;
    w.at(-1, n);
    double v = 1.0 - x[tau_[n]];
    for (int k = 0; k < K; ++k) {
      const int s = downlink_[k][n].p;
      if (s >= 0) v += p.interference_gain * x[s] * x[s];
    }
    w.value(v);
    for (int k = 0; k < K; ++k) {
      const int s = downlink_[k][n].p;
      if (s < 0) continue;
      w.jacobian(s, 2.0 * p.interference_gain * x[s]);
      w.hessian(s, s, 2.0 * p.interference_gain);
    }
    w.jacobian(tau_[n], -1.0);
    w.end(0, "interference");
  }
}

// (P1:h) bandwidth and (P1:m) UAV power per slot.
void ConvexSubproblem::bandwidth_power_rows(const double* x, RowWriter& w) const {
  const ScaledProblem& p = problem_;
  const int K = p.num_devices, N = p.num_slots;
  if (!spec_.resources_fixed) {
    for (int n = 0; n < N; ++n) {
      w.at(-1, n);
      auto sum_row = [&](auto index_of) {
        double v = 0;
        for (int k = 0; k < K; ++k) if (index_of(k) >= 0) v += x[index_of(k)];
        w.value(v);
        for (int k = 0; k < K; ++k) if (index_of(k) >= 0) w.jacobian(index_of(k), 1.0);
        w.end(1.0, "bandwidth-or-power");
      };
      bool up = false, down = false;
      for (int k = 0; k < K; ++k) {
        up = up || uplink_[k][n].a >= 0;
        down = down || downlink_[k][n].a >= 0;
      }
      if (up) sum_row([&](int k) { return uplink_[k][n].a; });
      if (down) {
        sum_row([&](int k) { return downlink_[k][n].a; });
        double power = 0;  // sum_k s_k^2 <= 1
        for (int k = 0; k < K; ++k) {
          const int s = downlink_[k][n].p;
          if (s >= 0) power += x[s] * x[s];
        }
        w.value(power);
        for (int k = 0; k < K; ++k) {
          const int s = downlink_[k][n].p;
          if (s < 0) continue;
          w.jacobian(s, 2.0 * x[s]);
          w.hessian(s, s, 2.0);
        }
        w.end(1.0, "uav-power");
      }
    }
  }
}

// (P1:k) speed: |q~[n] - q~[n-1]|^2 <= (V delta / H)^2.
void ConvexSubproblem::speed_rows(const double* x, RowWriter& w) const {
  const ScaledProblem& p = problem_;
  const int N = p.num_slots;
  if (!spec_.trajectory_fixed) {
    for (int n = 1; n < N; ++n) {
      w.at(-1, n);
      // Written relative to the step, |dq~|^2 / step^2 <= 1 - 1e-6, so that Ipopt's absolute
      // feasibility tolerance is a relative one and the evaluator's 1e-6 is never reached.
      const double weight = 1.0 / (p.max_step * p.max_step);
      const double dx = x[q_x_[n]] - x[q_x_[n - 1]], dy = x[q_y_[n]] - x[q_y_[n - 1]];
      w.value(weight * (dx * dx + dy * dy));
      w.jacobian(q_x_[n], 2.0 * weight * dx);
      w.jacobian(q_x_[n - 1], -2.0 * weight * dx);
      w.jacobian(q_y_[n], 2.0 * weight * dy);
      w.jacobian(q_y_[n - 1], -2.0 * weight * dy);
      w.hessian(q_x_[n], q_x_[n], 2.0 * weight);
      w.hessian(q_x_[n - 1], q_x_[n - 1], 2.0 * weight);
      w.hessian(q_x_[n], q_x_[n - 1], -2.0 * weight);
      w.hessian(q_y_[n], q_y_[n], 2.0 * weight);
      w.hessian(q_y_[n - 1], q_y_[n - 1], 2.0 * weight);
      w.hessian(q_y_[n], q_y_[n - 1], -2.0 * weight);
      w.end(1.0 - 1e-6, "speed");
    }
  }
}

// Per device: X_k = delta sum r1 <= S_k (1 + cap): collecting more than S_k is useless, and
// the bound keeps Ipopt from wandering (without it, 53 -> 320 Ipopt iterations on the
// Fig. 3 start); the cap leaves room above the served level S_k (1 + margin).
// Y_k = delta sum r2 <= X_k (deliver no more than collected); u_k <= Y_k; served (P13:e).
void ConvexSubproblem::device_data_rows(const double* x, RowWriter& w) const {
  const ScaledProblem& p = problem_;
  const int K = p.num_devices, N = p.num_slots;
  const double d = p.slot_s;
  for (int k = 0; k < K; ++k) {
    if (!spec_.active[k]) continue;
    w.at(k, -1);
    double collected = 0, delivered = 0;
    for (int n = 0; n < N; ++n) {
      if (uplink_[k][n].r >= 0) collected += d * x[uplink_[k][n].r];
      if (downlink_[k][n].r >= 0) delivered += d * x[downlink_[k][n].r];
    }
    w.value(collected);
    for (int n = 0; n < N; ++n) if (uplink_[k][n].r >= 0) w.jacobian(uplink_[k][n].r, d);
    w.end(collect_cap(p, k, spec_), "collect-cap");
    w.value(delivered - collected);
    for (int n = 0; n < N; ++n) {
      if (uplink_[k][n].r >= 0) w.jacobian(uplink_[k][n].r, -d);
      if (downlink_[k][n].r >= 0) w.jacobian(downlink_[k][n].r, d);
    }
    w.end(0, "deliver-le-collect");
    if (useful_[k] >= 0) {
      w.value(x[useful_[k]] - delivered);
      w.jacobian(useful_[k], 1.0);
      for (int n = 0; n < N; ++n) if (downlink_[k][n].r >= 0) w.jacobian(downlink_[k][n].r, -d);
      w.end(0, "useful-bits");
    }
    // (P13:e): lambda_k S_k (1 + margin) <= Y_k (X_k >= Y_k then holds too).
    if (spec_.goal != Goal::MinRatio || spec_.ratio_set[k]) {
      const double need = p.data_mbit[k] * (1.0 + spec_.served_margin);
      const int served_var = spec_.goal == Goal::MinRatio ? ratio_ : lambda_[k];
      w.value(need * x[served_var] - delivered);
      w.jacobian(served_var, need);
      for (int n = 0; n < N; ++n) if (downlink_[k][n].r >= 0) w.jacobian(downlink_[k][n].r, -d);
      w.end(0, "served");
      // Figure 4's threshold: lambda_k r_thresh (1 + margin) <= r1[k][n] in every uplink slot.
      if (p.rate_threshold_mbps > 0) {
        const double floor_rate = p.rate_threshold_mbps * (1.0 + spec_.served_margin);
        for (int n = 0; n < N; ++n) {
          if (uplink_[k][n].r < 0) continue;
          w.at(k, n);
          w.value(floor_rate * x[served_var] - x[uplink_[k][n].r]);
          w.jacobian(served_var, floor_rate);
          w.jacobian(uplink_[k][n].r, -1.0);
          w.end(0, "rate-threshold");
        }
      }
    }
  }
}

// (P13:g), safe form of MODEL.md: held[n] = sum_k X_k[n] - Y_k[n-1] <= C. With Y_k <= X_k
// and uplink bits trimmed to the modeled ones this bounds the bits really held. The
// conservative variant counts S_k from the first uplink slot on instead of X_k[n].
void ConvexSubproblem::cache_rows(const double* x, RowWriter& w) const {
  const ScaledProblem& p = problem_;
  const int K = p.num_devices, N = p.num_slots;
  const double d = p.slot_s;
  auto uplink_inflow = [&](int k, int n, auto emit) {  // modeled bits entering the cache in slot n
    if (spec_.conservative_cache) {
      if (n + 1 != p.windows[k].uplink_first) return;
      if (spec_.goal == Goal::ServedPenalized) emit(lambda_[k], p.data_mbit[k], true);
      else emit(-1, p.data_mbit[k], false);
    } else if (uplink_[k][n].r >= 0) {
      emit(uplink_[k][n].r, d, true);
    }
  };
  if (spec_.running_sum_cache) {
    for (int n = 0; n < N; ++n) {
      w.at(-1, n);
      // hold[n] - hold[n-1] - inflow[n] + delta sum_k r2[k][n-1] = 0
      double v = x[hold_[n]] - (n > 0 ? x[hold_[n - 1]] : 0.0);
      for (int k = 0; k < K; ++k) {
        if (!spec_.active[k]) continue;
        uplink_inflow(k, n, [&](int var, double coef, bool is_var) { v -= is_var ? coef * x[var] : coef; });
        if (n > 0 && downlink_[k][n - 1].r >= 0) v += d * x[downlink_[k][n - 1].r];
      }
      w.value(v);
      w.jacobian(hold_[n], 1.0);
      if (n > 0) w.jacobian(hold_[n - 1], -1.0);
      for (int k = 0; k < K; ++k) {
        if (!spec_.active[k]) continue;
        uplink_inflow(k, n, [&](int var, double coef, bool is_var) { if (is_var) w.jacobian(var, -coef); });
        if (n > 0 && downlink_[k][n - 1].r >= 0) w.jacobian(downlink_[k][n - 1].r, d);
      }
      w.end(0, "cache-running-sum", 0.0);
    }
  } else {
    for (int n = 0; n < N; ++n) {
      w.at(-1, n);
      double v = 0;
      for (int k = 0; k < K; ++k) {
        if (!spec_.active[k]) continue;
        for (int l = 0; l <= n; ++l)
          uplink_inflow(k, l, [&](int var, double coef, bool is_var) { v += is_var ? coef * x[var] : coef; });
        for (int l = 0; l < n; ++l) if (downlink_[k][l].r >= 0) v -= d * x[downlink_[k][l].r];
      }
      w.value(v);
      for (int k = 0; k < K; ++k) {
        if (!spec_.active[k]) continue;
        for (int l = 0; l <= n; ++l)
          uplink_inflow(k, l, [&](int var, double coef, bool is_var) { if (is_var) w.jacobian(var, coef); });
        for (int l = 0; l < n; ++l) if (downlink_[k][l].r >= 0) w.jacobian(downlink_[k][l].r, -d);
      }
      w.end(p.cache_mbit, "cache");
    }
  }
}

// (P3:b): sum lambda >= lambda_thresh, written -sum lambda <= -lambda_thresh.
void ConvexSubproblem::min_served_row(const double* x, RowWriter& w) const {
  const ScaledProblem& p = problem_;
  const int K = p.num_devices;
  if (spec_.goal == Goal::ThroughputPenalized) {
    w.at(-1, -1);
    double v = 0;
    for (int k = 0; k < K; ++k) if (lambda_[k] >= 0) v -= x[lambda_[k]];
    w.value(v);
    for (int k = 0; k < K; ++k) if (lambda_[k] >= 0) w.jacobian(lambda_[k], -1.0);
    w.end(-spec_.min_served, "min-served");
  }
}

// Every row, in a fixed order (the order is the row numbering): per device its uplinks then its
// downlinks, the gateway distances, interference, bandwidth and power, speed, the data rows of
// every device, the cache, and the min-served row.
void ConvexSubproblem::traverse(const double* x, Sink& sink) const {
  const ScaledProblem& p = problem_;
  RowWriter w{sink};
  for (int k = 0; k < p.num_devices; ++k) {
    if (!spec_.active[k]) continue;
    for (int n = 0; n < p.num_slots; ++n) uplink_rows(x, w, k, n);
    for (int n = 0; n < p.num_slots; ++n) downlink_rows(x, w, k, n);
  }
  gateway_distance_rows(x, w);
  interference_rows(x, w);
  bandwidth_power_rows(x, w);
  speed_rows(x, w);
  device_data_rows(x, w);
  cache_rows(x, w);
  min_served_row(x, w);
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
