// The rows of the convex subproblem (P13) / (P21): ConvexSubproblem::traverse, one constraint
// family per function, each headed by its equation. The variables and bounds: formulation.cpp.
#include "sca/formulation.hpp"

#include "sca/bounds.hpp"

#include <algorithm>
#include <cmath>

namespace uavrelay::sca {

namespace {

constexpr double kLn2 = 0.69314718055993530942;

}  // namespace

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
  void end(double upper, const char* family, double lower = -kNoBound) {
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

// (Sep), docs/MODEL.md "Fleets": the separation from another UAV j whose trajectory is fixed,
// |q~[n] - p~_j[n]| >= c_j (c_j the horizontal clearance, ScaledKeepOut), reverse convex. Its
// convex left side is bounded below by its first-order expansion at the expansion point q~0,
// |q~ - p~| >= u . (q~ - p~) with u = (q~0 - p~) / |q~0 - p~| (Cauchy-Schwarz; equal at q~0),
// so the row c_j - u . (q~[n] - p~_j[n]) <= 0 is an inner approximation: every point meeting
// it meets the true constraint (docs/ALGORITHM.md "Fleets"). Linear, in distance units.
void ConvexSubproblem::separation_rows(const double* x, RowWriter& w) const {
  const ScaledProblem& p = problem_;
  for (const SeparationRow& row : separation_) {
    const ScaledKeepOut& other = p.keep_outs[row.keep_out];
    const Vec2 o = other.position[row.n];
    w.at(-1, row.n);
    w.value(other.clearance - (row.normal.x * (x[q_x_[row.n]] - o.x) + row.normal.y * (x[q_y_[row.n]] - o.y)));
    w.jacobian(q_x_[row.n], -row.normal.x);
    w.jacobian(q_y_[row.n], -row.normal.y);
    w.end(0, "separation");
  }
}

// Every row, in a fixed order (the order is the row numbering): per device its uplinks then its
// downlinks, the gateway distances, interference, bandwidth and power, speed, the data rows of
// every device, the cache, the min-served row and the separation rows.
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
  separation_rows(x, w);
}

}  // namespace uavrelay::sca
