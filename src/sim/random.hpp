// The random pieces of the fading simulation (uavrelay/simulate.hpp, docs/SIMULATE.md): the
// per-trial stream, the Rician and Rayleigh power-gain samplers and the nearest-rank
// percentile. Internal to the library (the simulation, its tests and its benchmark use them).
#pragma once

#include <cstdint>
#include <vector>

namespace uavrelay {

// The random stream of one trial: xoshiro256++ whose 256-bit state is filled by splitmix64
// from a key that hashes (seed, stream index) (docs/SIMULATE.md "Streams"). Fixed integer
// arithmetic only, so the same (seed, index) gives the same numbers on every machine and
// standard library (std:: distributions are deliberately not used).
class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::uint64_t stream_index);
  std::uint64_t next_u64();
  // Uniform on (0, 1]: (top 53 bits + 1) * 2^-53; never 0, so its logarithm is finite.
  double uniform_open0();

 private:
  std::uint64_t state_[4];
};

// Standard normal N(0, 1) by the ziggurat method (Marsaglia-Tsang, 128 layers, Doornik's
// ZIGNOR form): one 64-bit draw for ~99% of the values; exact tail beyond 3.44.
double draw_standard_normal(RandomStream& stream);

// |h|^2 = |sqrt(G/(1+G)) e^{j theta} + sqrt(1/(1+G)) w|^2 with w ~ CN(0,1) and a deterministic
// LoS component of magnitude 1 (phase theta = 0; w is circularly symmetric, so the phase does not
// change the law). A noncentral chi-square with 2 degrees of freedom and unit mean; G = 0 is
// Rayleigh (|h|^2 ~ Exp(1), drawn as -ln U), G -> infinity concentrates at 1. `rician_k` is
// linear, >= 0. For G > 0, w = (n1 + j n2) / sqrt(2) with two standard normals.
class RicianPowerGain {
 public:
  explicit RicianPowerGain(double rician_k);
  double operator()(RandomStream& stream) const;

 private:
  bool rayleigh_;
  double los_amplitude_;  // sqrt(G/(1+G))
  double sigma_;          // sqrt(1/(2(1+G))): std of each of Re w, Im w of the NLoS part
};
// The same, one draw: RicianPowerGain(rician_k)(stream).
double draw_rician_power_gain(RandomStream& stream, double rician_k);
// Exp(1): the power gain of a Rayleigh link, -ln U.
double draw_rayleigh_power_gain(RandomStream& stream);

// Nearest-rank percentile: with the values sorted ascending, x_(ceil(p/100 * n)) (1-based rank,
// at least 1). `values` is reordered. p in (0, 100]; n >= 1.
double nearest_rank_percentile(std::vector<double>& values, double percent);

}  // namespace uavrelay
