// Internal to the simulation: a plan reduced, once, to the few numbers a fading trial needs.
//
// For every link that can earn bits (inside its window, bandwidth > 0, power > 0) it keeps the
// SNR per unit small-scale gain, omega_0 p / (d^alpha nu), i.e. the Lemma 1 planning SNR
// divided by e^-gamma, so that a trial only multiplies by the drawn gain and takes one log2.
// In FD with a random loop gain the uplink needs the pieces of nu separately:
// snr = |h|^2 * omega_0 p / (d^alpha sigma^2) / (1 + |g_U|^2 * phi * I / sigma^2).
// Links that cannot earn bits are skipped: their gains would not change any number.
// The channel helpers of uavrelay/channel.hpp compute every SNR, so the model is not repeated.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "evaluate/device_bits.hpp"
#include "evaluate/tolerance.hpp"
#include "sim/random.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"
#include "uavrelay/simulate.hpp"

namespace uavrelay::sim {

// Relative tolerance of the evaluator, used for "served" and for the cache bound.
constexpr double kRelativeTolerance = evaluator_tolerance::kRelative;

struct FadingLink {
  int slot_index = 0;                  // n - 1
  double bits_per_log2 = 0;            // delta * a * B: bits earned per unit of log2(1 + snr)
  double snr_per_gain = 0;             // omega_0 p / (d^alpha nu), nu with loop gain 1
  double snr_per_gain_noise_only = 0;  // omega_0 p / (d^alpha sigma^2)
  double interference_to_noise = 0;    // phi * sum_{j != k} p2[j][n] / sigma^2 (uplink, FD); 0 otherwise
};

struct DeviceLinks {
  double data_bits = 0;  // S_k
  std::vector<FadingLink> uplink;    // slot order
  std::vector<FadingLink> downlink;  // slot order
};

// What one trial yields.
struct TrialOutcome {
  std::vector<double> uplink_bits;    // rawU_k[N] per device
  std::vector<double> downlink_bits;  // rawD_k[N] per device
  bool cache_overflow = false;        // sum_k (U_k[n] - D_k[n-1]) > C in some slot
};

// Per-thread work space.
struct TrialScratch {
  std::vector<double> loop_gain;             // |g_U|^2 per slot
  std::vector<double> collected_increment;   // sum_k (U_k[n] - U_k[n-1])
  std::vector<double> delivered_increment;   // sum_k (D_k[n] - D_k[n-1])
};

class FadingModel {
 public:
  // The plan's shape must have been checked (check_plan_shape).
  FadingModel(const Scenario& scenario, const Plan& plan);

  int num_devices() const { return static_cast<int>(devices_.size()); }
  int slots() const { return slots_; }
  const std::vector<DeviceLinks>& devices() const { return devices_; }

  TrialScratch make_scratch() const;
  TrialOutcome make_outcome() const;

  // One trial. `gains` supplies, in this order of calls: fill_loop() once if has_loop(), then for
  // every device k in order its uplink gains uplink(k, n) in slot order, then its downlink gains
  // downlink(k, n) in slot order (only for the links kept, see above).
  template <class GainSource>
  void run_trial(GainSource& gains, TrialScratch& scratch, TrialOutcome& outcome) const;

 private:
  int slots_ = 0;
  double cache_bits_ = 0;
  std::vector<DeviceLinks> devices_;
};

// Gains drawn from a trial's stream: Rician |h|^2 for every link, Exp(1) loop gains when asked.
class DrawnGains {
 public:
  DrawnGains(RandomStream stream, double rician_k, bool draw_loop)
      : stream_(stream), rician_gain_(rician_k), draw_loop_(draw_loop) {}
  bool has_loop() const { return draw_loop_; }
  void fill_loop(std::vector<double>& loop) {
    for (double& g : loop) g = draw_rayleigh_power_gain(stream_);
  }
  double uplink(int, int) { return rician_gain_(stream_); }
  double downlink(int, int) { return rician_gain_(stream_); }

 private:
  RandomStream stream_;
  RicianPowerGain rician_gain_;
  bool draw_loop_;
};

// Gains given as arrays [k][n] (and optionally [n] for the loop), as in LinkGains.
class GivenGains {
 public:
  GivenGains(const std::vector<std::vector<double>>& uplink, const std::vector<std::vector<double>>& downlink,
             const std::vector<double>* loop = nullptr)
      : uplink_(uplink), downlink_(downlink), loop_(loop) {}
  bool has_loop() const { return loop_ != nullptr; }
  void fill_loop(std::vector<double>& loop) { loop = *loop_; }
  double uplink(int k, int n) const { return uplink_[k][n]; }
  double downlink(int k, int n) const { return downlink_[k][n]; }

 private:
  const std::vector<std::vector<double>>& uplink_;
  const std::vector<std::vector<double>>& downlink_;
  const std::vector<double>* loop_;
};

template <class GainSource>
void FadingModel::run_trial(GainSource& gains, TrialScratch& scratch, TrialOutcome& outcome) const {
  const bool random_loop = gains.has_loop();
  if (random_loop) gains.fill_loop(scratch.loop_gain);
  std::fill(scratch.collected_increment.begin(), scratch.collected_increment.end(), 0.0);
  std::fill(scratch.delivered_increment.begin(), scratch.delivered_increment.end(), 0.0);

  for (int k = 0; k < num_devices(); ++k) {
    const DeviceLinks& device = devices_[k];
    // Uplink: rawU accumulates; U = min(S, rawU) enters the cache as it grows (slots without
    // a link earn nothing and are skipped).
    device_bits::CollectedBits uplink(device.data_bits);
    double collected = 0;
    for (const FadingLink& link : device.uplink) {
      const double gain = gains.uplink(k, link.slot_index);
      const double snr = random_loop ? gain * link.snr_per_gain_noise_only /
                                           (1.0 + scratch.loop_gain[link.slot_index] * link.interference_to_noise)
                                     : gain * link.snr_per_gain;
      const double now_collected = uplink.add(link.bits_per_log2 * std::log2(1.0 + snr));
      scratch.collected_increment[link.slot_index] += now_collected - collected;
      collected = now_collected;
    }
    // Downlink: rawD accumulates; D = min(U[N], rawD) leaves the cache.
    device_bits::DeliveredBits downlink(collected);
    double delivered = 0;
    for (const FadingLink& link : device.downlink) {
      const double gain = gains.downlink(k, link.slot_index);
      const double now_delivered = downlink.add(link.bits_per_log2 * std::log2(1.0 + gain * link.snr_per_gain));
      scratch.delivered_increment[link.slot_index] += now_delivered - delivered;
      delivered = now_delivered;
    }
    outcome.uplink_bits[k] = uplink.raw();
    outcome.downlink_bits[k] = downlink.raw();
  }

  // Cache held in slot n: sum_k U_k[n] - sum_k D_k[n-1].
  const double cache_limit = cache_bits_ * (1.0 + kRelativeTolerance);
  double collected_sum = 0, delivered_before = 0;
  bool overflow = false;
  for (int n = 0; n < slots_; ++n) {
    collected_sum += scratch.collected_increment[n];
    if (collected_sum - delivered_before > cache_limit) overflow = true;
    delivered_before += scratch.delivered_increment[n];
  }
  outcome.cache_overflow = overflow;
}

}  // namespace uavrelay::sim
