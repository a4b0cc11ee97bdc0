// The approximating functions of the inner approximation (paper Lemmas 2-3, Appendix C,
// (36), (46)), as plain functions: value at a point given the expansion point. The
// formulation builds its constraints from these; the tests check each one against the true
// function (below or above as it must be, equal with equal gradient at the expansion point).
#pragma once

#include <cmath>

namespace uavrelay::sca::bounds {

// Lemma 3 ("lemma:11"): sqrt(x y) <= sqrt(x0)/(2 sqrt(y0)) y + sqrt(y0)/(2 sqrt(x0)) x.
inline double sqrt_product_upper(double x, double y, double x0, double y0) {
  return std::sqrt(x0) / (2.0 * std::sqrt(y0)) * y + std::sqrt(y0) / (2.0 * std::sqrt(x0)) * x;
}

// (B1) / (Lemma2_3): y z <= y0/(2 z0) z^2 + z0/(2 y0) y^2 (convex upper bound).
inline double product_upper(double y, double z, double y0, double z0) {
  return y0 / (2.0 * z0) * z * z + z0 / (2.0 * y0) * y * y;
}

// (Lemma2_5): concave lower bound of ln(1 + x/(y z)).
inline double log_ratio3_lower(double x, double y, double z, double x0, double y0, double z0) {
  const double yz0 = y0 * z0;
  return std::log1p(x0 / yz0) - x0 / yz0 + 2.0 * std::sqrt(x0) * std::sqrt(x) / yz0 -
         x0 * (x + product_upper(y, z, y0, z0)) / (yz0 * (x0 + yz0));
}

// (Lemma2_6): concave lower bound of ln(1 + x/z).
inline double log_ratio2_lower(double x, double z, double x0, double z0) {
  return std::log1p(x0 / z0) - x0 / z0 + 2.0 * std::sqrt(x0) * std::sqrt(x) / z0 - x0 * (x + z) / (z0 * (x0 + z0));
}

// (36) with the split scale b (b = 1 is the paper's): concave lower bound of a * phi,
// a*phi = ((b a + phi/b)^2 - (b a - phi/b)^2) / 4 with the convex first square linearized.
inline double product_lower(double a, double phi, double a0, double phi0, double b) {
  const double u0 = b * a0, v0 = phi0 / b, diff = b * a - phi / b;
  return 0.25 * (u0 + v0) * (u0 + v0) + 0.5 * (u0 + v0) * (b * (a - a0) + (phi - phi0) / b) - 0.25 * diff * diff;
}

// (46): the linearization of the convex penalty lambda (lambda - 1) at lambda0 (a lower bound).
inline double penalty_lower(double lambda, double lambda0) {
  return lambda * (2.0 * lambda0 - 1.0) - lambda0 * lambda0;
}

}  // namespace uavrelay::sca::bounds
