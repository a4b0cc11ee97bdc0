// tighten: an SCA point made exact (exact_point.hpp).
#include "sca/exact_point.hpp"

#include <algorithm>

namespace uavrelay::sca {

// Brings a subproblem's solution back onto a point where every approximation is exact:
// bounds and budgets clipped, rates no larger than the true a * Phi, bits consistent
// (Y <= X), lambda and the ratio no larger than the bits support.
Iterate tighten(const ScaledProblem& p, Iterate x, const SubproblemSpec& spec) {
  const int K = p.num_devices, N = p.num_slots;
  x.q.front() = p.start;
  x.q.back() = p.end;
  for (int k = 0; k < K; ++k) {
    for (int n = 0; n < N; ++n) {
      const bool up = spec.active[k] && p.in_uplink(k, n), down = spec.active[k] && p.in_downlink(k, n);
      x.a1[k][n] = up ? std::clamp(x.a1[k][n], 0.0, 1.0) : 0.0;
      x.a2[k][n] = down ? std::clamp(x.a2[k][n], 0.0, 1.0) : 0.0;
      x.p2[k][n] = down ? std::clamp(x.p2[k][n], 0.0, 1.0) : 0.0;
      if (!up) x.r1[k][n] = 0;
      if (!down) x.r2[k][n] = 0;
    }
    if (!spec.active[k]) x.lambda[k] = 0;
  }
  for (int n = 0; n < N; ++n) {  // (P1:h), (P1:m) budgets, scaled back if Ipopt overshot
    double up = 0, down = 0, power = 0;
    for (int k = 0; k < K; ++k) { up += x.a1[k][n]; down += x.a2[k][n]; power += x.p2[k][n]; }
    for (int k = 0; k < K; ++k) {
      if (up > 1) x.a1[k][n] /= up;
      if (down > 1) x.a2[k][n] /= down;
      if (power > 1) x.p2[k][n] /= power;
    }
  }
  const LinkState st = link_state(p, x);
  double worst_ratio = 1.0;
  for (int k = 0; k < K; ++k) {
    if (!spec.active[k]) continue;
    for (int n = 0; n < N; ++n) {
      x.r1[k][n] = std::clamp(x.r1[k][n], 0.0, std::max(0.0, x.a1[k][n] * st.phi_uplink[k][n]));
      x.r2[k][n] = std::clamp(x.r2[k][n], 0.0, std::max(0.0, x.a2[k][n] * st.phi_downlink[k][n]));
    }
    const double delivered = cap_device_bits(p, spec, k, x).second;
    double supported = delivered / (p.data_mbit[k] * (1.0 + spec.served_margin));
    if (p.rate_threshold_mbps > 0)
      for (int n = 0; n < N; ++n)
        if (p.in_uplink(k, n))
          supported = std::min(supported, x.r1[k][n] / (p.rate_threshold_mbps * (1.0 + spec.served_margin)));
    x.lambda[k] = std::clamp(std::min(x.lambda[k], supported), 0.0, 1.0);
    if (spec.ratio_set.size() == static_cast<std::size_t>(K) && spec.ratio_set[k])
      worst_ratio = std::min(worst_ratio, supported);
  }
  x.ratio = std::clamp(std::min(x.ratio, worst_ratio), 0.0, 1.0);
  return x;
}

}  // namespace uavrelay::sca
