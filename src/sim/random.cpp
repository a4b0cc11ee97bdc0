// The random pieces of the fading simulation: the per-trial stream, the Rician and Rayleigh
// power-gain samplers, and the nearest-rank percentile (docs/SIMULATE.md).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/random.hpp"

namespace uavrelay {

namespace {

// splitmix64 (Steele, Lea, Flood 2014): its finaliser is a bijective 64-bit mixer; stepping its
// state by the golden gamma gives a sequence that seeds xoshiro well.
constexpr std::uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ULL;

std::uint64_t splitmix64_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t splitmix64_next(std::uint64_t& state) {
  state += kGoldenGamma;
  return splitmix64_mix(state);
}

std::uint64_t rotate_left(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

// Ziggurat for the standard normal (Marsaglia, Tsang 2000, in the ZIGNOR form of Doornik 2005:
// 128 layers, the layer index from bits that the uniform does not use). x[i] are the layer edges,
// x[0] = V / f(R) the width of the base layer (which holds the tail beyond R), x[128] = 0;
// ratio[i] = x[i+1] / x[i] is the fraction of layer i that lies wholly under the density.
constexpr int kZigguratLayers = 128;
constexpr double kZigguratR = 3.442619855899;           // start of the tail
constexpr double kZigguratV = 9.91256303526217e-3;      // area of every layer

struct ZigguratTables {
  double x[kZigguratLayers + 1];
  double ratio[kZigguratLayers];
};

ZigguratTables make_ziggurat_tables() {
  ZigguratTables t{};
  double f = std::exp(-0.5 * kZigguratR * kZigguratR);
  t.x[0] = kZigguratV / f;
  t.x[1] = kZigguratR;
  t.x[kZigguratLayers] = 0.0;
  for (int i = 2; i < kZigguratLayers; ++i) {
    t.x[i] = std::sqrt(-2.0 * std::log(kZigguratV / t.x[i - 1] + f));
    f = std::exp(-0.5 * t.x[i] * t.x[i]);
  }
  for (int i = 0; i < kZigguratLayers; ++i) t.ratio[i] = t.x[i + 1] / t.x[i];
  return t;
}

const ZigguratTables kZiggurat = make_ziggurat_tables();

// A normal beyond R (Marsaglia 1964): x = -ln(U1) / R, accept when -2 ln U2 >= x^2.
double normal_tail(RandomStream& stream, bool negative) {
  double x, y;
  do {
    x = std::log(stream.uniform_open0()) / kZigguratR;
    y = std::log(stream.uniform_open0());
  } while (-2.0 * y < x * x);
  return negative ? x - kZigguratR : kZigguratR - x;
}

}  // namespace

RandomStream::RandomStream(std::uint64_t seed, std::uint64_t stream_index) {
  // The key hashes seed and index separately before combining them, so that neighbouring seeds
  // or indices do not give splitmix64 sequences that are shifts of one another (as seed + index *
  // gamma would).
  std::uint64_t key = splitmix64_mix(splitmix64_mix(seed) ^ splitmix64_mix(stream_index + kGoldenGamma));
  for (auto& word : state_) word = splitmix64_next(key);
  // splitmix64 never yields four zero words in a row from a full-period sequence in practice;
  // guard the one forbidden xoshiro state anyway.
  if ((state_[0] | state_[1] | state_[2] | state_[3]) == 0) state_[0] = kGoldenGamma;
}

std::uint64_t RandomStream::next_u64() {
  // xoshiro256++ (Blackman, Vigna 2019).
  const std::uint64_t result = rotate_left(state_[0] + state_[3], 23) + state_[0];
  const std::uint64_t t = state_[1] << 17;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = rotate_left(state_[3], 45);
  return result;
}

double RandomStream::uniform_open0() {
  return static_cast<double>((next_u64() >> 11) + 1) * 0x1.0p-53;
}

double draw_standard_normal(RandomStream& stream) {
  for (;;) {
    const std::uint64_t bits = stream.next_u64();
    // u uniform on (-1, 1) from the top 53 bits; the layer from the lowest 7 (unused by u).
    const double u = (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-52 - 1.0;
    const int layer = static_cast<int>(bits & (kZigguratLayers - 1));
    // Inside the part of the layer wholly under the density: accept at once (~99% of draws).
    if (std::abs(u) < kZiggurat.ratio[layer]) return u * kZiggurat.x[layer];
    if (layer == 0) return normal_tail(stream, u < 0);
    // In the wedge: accept with the density's shape between the layer's two edges.
    const double x = u * kZiggurat.x[layer];
    const double f_outer = std::exp(-0.5 * (kZiggurat.x[layer] * kZiggurat.x[layer] - x * x));
    const double f_inner = std::exp(-0.5 * (kZiggurat.x[layer + 1] * kZiggurat.x[layer + 1] - x * x));
    if (f_inner + stream.uniform_open0() * (f_outer - f_inner) < 1.0) return x;
  }
}

double draw_rayleigh_power_gain(RandomStream& stream) { return -std::log(stream.uniform_open0()); }

RicianPowerGain::RicianPowerGain(double rician_k)
    : rayleigh_(rician_k == 0.0),
      los_amplitude_(std::sqrt(rician_k / (1.0 + rician_k))),
      sigma_(std::sqrt(0.5 / (1.0 + rician_k))) {}

double RicianPowerGain::operator()(RandomStream& stream) const {
  if (rayleigh_) return draw_rayleigh_power_gain(stream);
  // h = mu + sigma (n1 + j n2): |h|^2 = (mu + sigma n1)^2 + (sigma n2)^2, mean mu^2 + 2 sigma^2 = 1.
  const double in_phase = los_amplitude_ + sigma_ * draw_standard_normal(stream);
  const double quadrature = sigma_ * draw_standard_normal(stream);
  return in_phase * in_phase + quadrature * quadrature;
}

double draw_rician_power_gain(RandomStream& stream, double rician_k) { return RicianPowerGain(rician_k)(stream); }

double nearest_rank_percentile(std::vector<double>& values, double percent) {
  if (values.empty()) throw std::invalid_argument("nearest_rank_percentile: no values");
  if (!(percent > 0.0 && percent <= 100.0))
    throw std::invalid_argument("nearest_rank_percentile: percent must be in (0, 100]");
  const double n = static_cast<double>(values.size());
  // Rank ceil(p/100 * n), 1-based; the small slack keeps e.g. 5/100 * 100 at rank 5 despite
  // binary rounding of the product.
  std::size_t rank = static_cast<std::size_t>(std::ceil(percent / 100.0 * n - 1e-9));
  rank = std::clamp<std::size_t>(rank, 1, values.size());
  auto nth = values.begin() + static_cast<std::ptrdiff_t>(rank - 1);
  std::nth_element(values.begin(), nth, values.end());
  return *nth;
}

}  // namespace uavrelay
