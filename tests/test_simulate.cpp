// Tests of the Monte Carlo fading simulation (docs/SIMULATE.md): the stream, the Rician
// sampler, the percentile, the fast trial loop against plan_rates, Lemma 1 under fading,
// reproducibility across runs and thread counts, delivery probability with and without margin,
// the cache overflow probability, option checks and the JSON keys.
//
// Every Monte Carlo tolerance is a multiple of a standard error (SE) stated next to it; the
// seeds are fixed, so each test is deterministic, and a multiple of 4 SE means a correct
// implementation would fail for some seed with probability below 1e-4.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "sim/fading_model.hpp"
#include "sim/random.hpp"
#include "test_support.hpp"
#include "uavrelay/channel.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/simulate.hpp"

namespace uavrelay {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ---- Crafted scenarios and plans ----

// Three devices along the straight line q_I -> q_F of a 20-slot mission, with overlapping
// windows so that in FD some uplinks hear the UAV's own downlink (residual self-interference).
Scenario three_device_scenario() {
  Scenario scenario = testing::default_scenario(20);
  scenario.devices.push_back(testing::make_device("a", {450, 150}, 30, 2, 8));
  scenario.devices.push_back(testing::make_device("b", {350, 60}, 30, 3, 12));
  scenario.devices.push_back(testing::make_device("c", {250, 250}, 30, 2, 6));
  return scenario;
}

struct PlannedBits {
  std::vector<double> uplink, downlink;  // rawU_k[N], rawD_k[N] with the Lemma 1 rates
};

PlannedBits planned_bits(const Scenario& scenario, const Plan& plan, const LinkGains& gains = {}) {
  const PlanRates rates = plan_rates(scenario, plan, gains);
  PlannedBits bits;
  for (int k = 0; k < scenario.num_devices(); ++k) {
    double up = 0, down = 0;
    for (int n = 0; n < scenario.slots; ++n) {
      up += rates.uplink_bps[k][n];
      down += rates.downlink_bps[k][n];
    }
    bits.uplink.push_back(scenario.slot_s * up);
    bits.downlink.push_back(scenario.slot_s * down);
  }
  return bits;
}

// Sample mean and its standard error (sample std / sqrt(n)).
struct Sample {
  double mean = 0, standard_error = 0;
};
template <class Draw>
Sample sample_of(int count, Draw draw) {
  double sum = 0, squares = 0;
  for (int i = 0; i < count; ++i) {
    const double x = draw();
    sum += x;
    squares += x * x;
  }
  Sample s;
  s.mean = sum / count;
  const double variance = (squares - count * s.mean * s.mean) / (count - 1);
  s.standard_error = std::sqrt(std::max(variance, 0.0) / count);
  return s;
}

// ---- The stream ----

TEST(RandomStream, SameSeedAndIndexGiveTheSameSequence) {
  RandomStream first(42, 7), second(42, 7);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(first.next_u64(), second.next_u64()) << "draw " << i;
}

TEST(RandomStream, NeighbouringIndicesAndSeedsGiveDifferentSequences) {
  RandomStream base(42, 7), next_index(42, 8), next_seed(43, 7);
  int equal_to_next_index = 0, equal_to_next_seed = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = base.next_u64();
    equal_to_next_index += x == next_index.next_u64();
    equal_to_next_seed += x == next_seed.next_u64();
  }
  EXPECT_EQ(equal_to_next_index, 0);
  EXPECT_EQ(equal_to_next_seed, 0);
}

TEST(RandomStream, UniformIsInOpenZeroClosedOneWithMeanOneHalf) {
  RandomStream stream(1, 0);
  // Var U = 1/12, n = 1e5: SE = 0.000913; 4 SE = 0.0037.
  const Sample s = sample_of(100000, [&] {
    const double u = stream.uniform_open0();
    EXPECT_GT(u, 0.0);
    EXPECT_LE(u, 1.0);
    return u;
  });
  EXPECT_NEAR(s.mean, 0.5, 4 * std::sqrt(1.0 / 12 / 100000));
}

// ---- The normal generator (ziggurat) ----

TEST(StandardNormal, HasTheNormalMomentsAndDistributionFunction) {
  const int count = 2000000;
  RandomStream stream(123, 0);
  std::vector<double> points = {-3.5, -3, -2, -1, 0, 0.5, 1, 2, 3, 3.5};
  // Phi at those points; 3.5 lies beyond the ziggurat's tail start 3.4426, so the tail code is
  // exercised on both sides.
  std::vector<double> phi = {2.326291e-4, 1.349898e-3, 0.02275013, 0.1586553, 0.5,
                             0.6914625, 0.8413447, 0.9772499, 0.9986501, 0.9997674};
  std::vector<int> below(points.size(), 0);
  double sum = 0, squares = 0, fourth = 0;
  for (int i = 0; i < count; ++i) {
    const double x = draw_standard_normal(stream);
    sum += x;
    squares += x * x;
    fourth += x * x * x * x;
    for (std::size_t j = 0; j < points.size(); ++j) below[j] += x < points[j];
  }
  // Mean: SE 1/sqrt(n) = 7.1e-4. Variance: SE sqrt(2/n) = 1.0e-3. E x^4 = 3: SE sqrt(96/n) = 6.9e-3.
  EXPECT_NEAR(sum / count, 0.0, 4 * std::sqrt(1.0 / count));
  EXPECT_NEAR(squares / count, 1.0, 4 * std::sqrt(2.0 / count));
  EXPECT_NEAR(fourth / count, 3.0, 4 * std::sqrt(96.0 / count));
  for (std::size_t j = 0; j < points.size(); ++j) {
    // Binomial SE sqrt(p (1 - p) / n) of a fraction.
    const double fraction = static_cast<double>(below[j]) / count;
    EXPECT_NEAR(fraction, phi[j], 4 * std::sqrt(phi[j] * (1 - phi[j]) / count)) << "x < " << points[j];
  }
}

// ---- The Rician sampler ----

// Var |h|^2 of the unit-mean Rician power gain: s2^2 + 2 mu^2 s2 = (1 + 2G) / (1 + G)^2.
double rician_variance(double rician_k) { return (1 + 2 * rician_k) / ((1 + rician_k) * (1 + rician_k)); }

TEST(RicianSampler, HasUnitMeanForEveryFactor) {
  const int count = 200000;
  for (double rician_k : {0.0, 0.5, 1.0, 10.0, 100.0}) {
    RandomStream stream(11, 3);
    const Sample s = sample_of(count, [&] { return draw_rician_power_gain(stream, rician_k); });
    // SE from the exact variance: sqrt((1+2G)/(1+G)^2 / n); G = 0: 0.00224; tolerance 4 SE.
    EXPECT_NEAR(s.mean, 1.0, 4 * std::sqrt(rician_variance(rician_k) / count)) << "G = " << rician_k;
  }
}

TEST(RicianSampler, HasTheNoncentralChiSquareVariance) {
  // The variance separates the Rician law from other unit-mean laws. The SE of a sample variance
  // is sqrt((mu4 - sigma^4) / n). G = 10: sigma^2 = 0.174 and the law is near-Gaussian
  // (mu4 ~ 3 sigma^4 = 0.09), SE ~ 0.0006 at n = 2e5; tolerance 0.01.
  const int count = 200000;
  for (double rician_k : {0.0, 10.0}) {
    RandomStream stream(5, 1);
    double sum = 0, squares = 0;
    for (int i = 0; i < count; ++i) {
      const double g = draw_rician_power_gain(stream, rician_k);
      sum += g;
      squares += g * g;
    }
    const double mean = sum / count;
    const double variance = squares / count - mean * mean;
    // Rayleigh: Var = 1, fourth central moment 9, SE of the variance sqrt(8/n) = 0.0063; 4 SE = 0.025.
    const double tolerance = rician_k == 0.0 ? 0.025 : 0.01;
    EXPECT_NEAR(variance, rician_variance(rician_k), tolerance) << "G = " << rician_k;
  }
}

TEST(RicianSampler, RayleighLogGainHasMeanMinusEulerGamma) {
  // Appendix A: for G = 0, |h|^2 ~ Exp(1) and E[ln |h|^2] = -gamma = -0.5772.
  // Var ln |h|^2 = pi^2 / 6, n = 1e6: SE = 0.00128; tolerance 4 SE = 0.0051.
  const int count = 1000000;
  RandomStream stream(2024, 0);
  const Sample s = sample_of(count, [&] { return std::log(draw_rician_power_gain(stream, 0.0)); });
  const double standard_error = std::sqrt(kPi * kPi / 6 / count);
  EXPECT_NEAR(s.mean, -kEulerGamma, 4 * standard_error);
  EXPECT_NEAR(s.standard_error, standard_error, 0.05 * standard_error);
}

TEST(RicianSampler, RicianLogGainMatchesTheClosedFormAndExceedsMinusGamma) {
  // |mu + w|^2 with w ~ CN(0, s2): E ln = ln mu^2 + E1(mu^2 / s2) = ln(G/(1+G)) + E1(G).
  // G = 10: ln(10/11) + E1(10) = -0.0953060 (E1(10) = 4.157e-6). This is above -gamma, which is
  // why the Lemma 1 bound still holds for Rician links. Tolerance 4 sample SE.
  const int count = 400000;
  RandomStream stream(99, 4);
  const Sample s = sample_of(count, [&] { return std::log(draw_rician_power_gain(stream, 10.0)); });
  EXPECT_NEAR(s.mean, -0.0953060228353952, 4 * s.standard_error);
  EXPECT_GT(s.mean, -kEulerGamma);
}

TEST(RicianSampler, LargeFactorConcentratesAtOne) {
  // G = 1e4: std = sqrt((1+2G)/(1+G)^2) = 0.0141. |h|^2 - 1 ~ 2 sqrt(E / (1+G)) cos(theta) with
  // E ~ Exp(1), and E < 16 in 1e4 draws with probability 1 - 1e-3, so |h|^2 stays within 0.09.
  const double rician_k = 1e4;
  RandomStream stream(8, 8);
  double largest_deviation = 0;
  const Sample s = sample_of(10000, [&] {
    const double g = draw_rician_power_gain(stream, rician_k);
    largest_deviation = std::max(largest_deviation, std::abs(g - 1));
    return g;
  });
  EXPECT_LT(largest_deviation, 0.1);
  // Sample std 0.0141 with SE sigma / sqrt(2n) = 1e-4; tolerance 0.002.
  EXPECT_NEAR(s.standard_error * std::sqrt(10000.0), std::sqrt(rician_variance(rician_k)), 0.002);
  // And the spread shrinks with G: the Rayleigh gain is far from concentrated.
  RandomStream rayleigh(8, 8);
  double rayleigh_largest = 0;
  for (int i = 0; i < 10000; ++i) rayleigh_largest = std::max(rayleigh_largest, std::abs(draw_rician_power_gain(rayleigh, 0.0) - 1));
  EXPECT_GT(rayleigh_largest, 1.0);
}

TEST(RicianSampler, RayleighDrawIsMinusLogOfOneUniform) {
  RandomStream a(3, 3), b(3, 3);
  for (int i = 0; i < 100; ++i) ASSERT_DOUBLE_EQ(draw_rayleigh_power_gain(a), -std::log(b.uniform_open0()));
}

// ---- The percentile ----

TEST(NearestRankPercentile, FollowsTheNearestRankDefinition) {
  std::vector<double> hundred;
  for (int i = 100; i >= 1; --i) hundred.push_back(i);  // unsorted on purpose
  EXPECT_EQ(nearest_rank_percentile(hundred, 5), 5);    // rank ceil(5) = 5
  std::vector<double> ten = {10, 9, 8, 7, 6, 5, 4, 3, 2, 1};
  EXPECT_EQ(nearest_rank_percentile(ten, 5), 1);        // rank ceil(0.5) = 1
  EXPECT_EQ(nearest_rank_percentile(ten, 50), 5);       // rank 5
  EXPECT_EQ(nearest_rank_percentile(ten, 51), 6);       // rank ceil(5.1) = 6
  EXPECT_EQ(nearest_rank_percentile(ten, 100), 10);
  std::vector<double> twenty_one(21);
  for (int i = 0; i < 21; ++i) twenty_one[i] = 20 - i;  // 0..20
  EXPECT_EQ(nearest_rank_percentile(twenty_one, 5), 1); // rank ceil(1.05) = 2 -> value 1
  std::vector<double> one = {3.5};
  EXPECT_EQ(nearest_rank_percentile(one, 5), 3.5);
  std::vector<double> none;
  EXPECT_THROW(nearest_rank_percentile(none, 5), std::invalid_argument);
  EXPECT_THROW(nearest_rank_percentile(one, 0), std::invalid_argument);
}

// ---- The fast trial loop against plan_rates ----

// Arbitrary positive gains per [k][n] and per slot.
std::vector<std::vector<double>> arbitrary_gains(int devices, int slots, std::uint64_t seed) {
  RandomStream stream(seed, 0);
  std::vector<std::vector<double>> gains(devices, std::vector<double>(slots));
  for (auto& row : gains)
    for (double& g : row) g = 0.05 + 3 * stream.uniform_open0();
  return gains;
}

void expect_trial_matches_plan_rates(const Scenario& scenario, const Plan& plan, bool with_loop) {
  const sim::FadingModel model(scenario, plan);
  const auto uplink = arbitrary_gains(scenario.num_devices(), scenario.slots, 1);
  const auto downlink = arbitrary_gains(scenario.num_devices(), scenario.slots, 2);
  const std::vector<double> loop = arbitrary_gains(1, scenario.slots, 3)[0];
  LinkGains gains{&uplink, &downlink, with_loop ? &loop : nullptr};
  const PlannedBits reference = planned_bits(scenario, plan, gains);

  sim::GivenGains given(uplink, downlink, with_loop ? &loop : nullptr);
  sim::TrialScratch scratch = model.make_scratch();
  sim::TrialOutcome outcome = model.make_outcome();
  model.run_trial(given, scratch, outcome);
  for (int k = 0; k < scenario.num_devices(); ++k) {
    ASSERT_GT(reference.uplink[k], 0);
    ASSERT_GT(reference.downlink[k], 0);
    // Same formulas, summed in another order: only rounding differs.
    EXPECT_NEAR(outcome.uplink_bits[k], reference.uplink[k], 1e-12 * reference.uplink[k]) << "device " << k;
    EXPECT_NEAR(outcome.downlink_bits[k], reference.downlink[k], 1e-12 * reference.downlink[k]) << "device " << k;
  }
}

TEST(FadingModel, TrialBitsEqualPlanRatesWithTheSameGains) {
  const Scenario scenario = three_device_scenario();
  expect_trial_matches_plan_rates(scenario, equal_share_plan(scenario, Duplex::FD), /*with_loop=*/false);
  expect_trial_matches_plan_rates(scenario, equal_share_plan(scenario, Duplex::FD), /*with_loop=*/true);
  expect_trial_matches_plan_rates(scenario, equal_share_plan(scenario, Duplex::HD), /*with_loop=*/false);
}

TEST(FadingModel, PlanningGainsGiveThePlannedBits) {
  const Scenario scenario = three_device_scenario();
  const Plan plan = equal_share_plan(scenario, Duplex::FD);
  const PlannedBits reference = planned_bits(scenario, plan);
  const std::vector<std::vector<double>> planning_gain(scenario.num_devices(),
                                                       std::vector<double>(scenario.slots, std::exp(-kEulerGamma)));
  const sim::FadingModel model(scenario, plan);
  sim::GivenGains given(planning_gain, planning_gain);
  sim::TrialScratch scratch = model.make_scratch();
  sim::TrialOutcome outcome = model.make_outcome();
  model.run_trial(given, scratch, outcome);
  for (int k = 0; k < scenario.num_devices(); ++k) {
    EXPECT_NEAR(outcome.uplink_bits[k], reference.uplink[k], 1e-12 * reference.uplink[k]);
    EXPECT_NEAR(outcome.downlink_bits[k], reference.downlink[k], 1e-12 * reference.downlink[k]);
  }
}

TEST(FadingModel, SkipsLinksOutsideWindowsOrWithoutResources) {
  Scenario scenario = three_device_scenario();
  Plan plan = equal_share_plan(scenario, Duplex::FD);
  // Resources outside device a's uplink window (slot 15) earn nothing; a zero-power slot neither.
  plan.devices[0].uplink_bandwidth[14] = 0.3;
  plan.devices[0].uplink_power_w[14] = scenario.devices[0].power_w;
  plan.devices[0].uplink_power_w[3] = 0;
  const sim::FadingModel model(scenario, plan);
  const auto& links = model.devices()[0].uplink;
  EXPECT_EQ(links.size(), 6u);  // slots 2..8 less slot 4
  for (const auto& link : links) {
    EXPECT_NE(link.slot_index, 14);
    EXPECT_NE(link.slot_index, 3);
  }
}

// ---- The simulation ----

SimulationOptions options_with(int trials, double rician_k, std::uint64_t seed = 1, int threads = 0) {
  SimulationOptions options;
  options.trials = trials;
  options.rician_k = rician_k;
  options.seed = seed;
  options.threads = threads;
  return options;
}

void expect_lemma1_holds(const Scenario& scenario, const Plan& plan, SimulationOptions options) {
  const SimulationResult result = simulate(scenario, plan, options);
  const PlannedBits planned = planned_bits(scenario, plan);
  ASSERT_EQ(result.devices.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const DeviceSimulation& d = result.devices[k];
    SCOPED_TRACE(d.id + " G " + std::to_string(result.rician_k) + " " + to_string(plan.duplex) + " loop " +
                 to_string(options.loop_fading));
    EXPECT_NEAR(d.planned_uplink_mbit, planned.uplink[k] / 1e6, 1e-9 * planned.uplink[k]);
    EXPECT_NEAR(d.planned_downlink_mbit, planned.downlink[k] / 1e6, 1e-9 * planned.downlink[k]);
    ASSERT_GT(d.stderr_uplink_mbit, 0);
    ASSERT_GT(d.stderr_downlink_mbit, 0);
    // Lemma 1: E[rate] >= planning rate, per link, hence for the sums; the sample mean may fall
    // below its expectation by 3 standard errors with probability 0.13%.
    EXPECT_GE(d.mean_uplink_mbit, d.planned_uplink_mbit - 3 * d.stderr_uplink_mbit);
    EXPECT_GE(d.mean_downlink_mbit, d.planned_downlink_mbit - 3 * d.stderr_downlink_mbit);
    // The percentile sits below the mean for these near-symmetric sums.
    EXPECT_LT(d.p05_uplink_mbit, d.mean_uplink_mbit);
    EXPECT_LT(d.p05_downlink_mbit, d.mean_downlink_mbit);
  }
}

TEST(Simulate, Lemma1HoldsForRayleighAndRicianFading) {
  const Scenario scenario = three_device_scenario();
  for (Duplex duplex : {Duplex::FD, Duplex::HD}) {
    const Plan plan = equal_share_plan(scenario, duplex);
    expect_lemma1_holds(scenario, plan, options_with(4000, 0.0));
    expect_lemma1_holds(scenario, plan, options_with(4000, 10.0));
  }
  // With a random FD loop gain, E ln(phi g I + sigma^2) <= ln(phi I + sigma^2) (Jensen), so the
  // bound still holds.
  SimulationOptions loop = options_with(4000, 0.0);
  loop.loop_fading = LoopFading::Rayleigh;
  expect_lemma1_holds(scenario, equal_share_plan(scenario, Duplex::FD), loop);
}

TEST(Simulate, LargeRicianFactorGivesTheGainOneBits) {
  // For large G, |h|^2 -> 1: the mean bits approach the instantaneous bits with gain 1, which
  // exceed the planned ones (1 > e^-gamma).
  const Scenario scenario = three_device_scenario();
  const Plan plan = equal_share_plan(scenario, Duplex::FD);
  const std::vector<std::vector<double>> unit(3, std::vector<double>(scenario.slots, 1.0));
  const PlannedBits gain_one = planned_bits(scenario, plan, LinkGains{&unit, &unit, nullptr});
  const SimulationResult result = simulate(scenario, plan, options_with(2000, 1e6));
  for (int k = 0; k < 3; ++k) {
    const DeviceSimulation& d = result.devices[k];
    // G = 1e6: std of |h|^2 is 1.4e-3, so each per-slot log2 moves by < 1e-2 bits/Hz; the
    // sums agree with the gain-one bits to 1e-3 relative.
    EXPECT_NEAR(d.mean_uplink_mbit, gain_one.uplink[k] / 1e6, 1e-3 * gain_one.uplink[k] / 1e6);
    EXPECT_NEAR(d.mean_downlink_mbit, gain_one.downlink[k] / 1e6, 1e-3 * gain_one.downlink[k] / 1e6);
    EXPECT_GT(d.mean_uplink_mbit, d.planned_uplink_mbit);
  }
}

TEST(Simulate, SameSeedGivesTheSameNumbersWhateverTheThreads) {
  const Scenario scenario = three_device_scenario();
  const Plan plan = equal_share_plan(scenario, Duplex::FD);
  SimulationOptions options = options_with(1001, 0.0, 77, 1);
  options.loop_fading = LoopFading::Rayleigh;
  const SimulationResult reference = simulate(scenario, plan, options);
  const std::string reference_json = simulation_to_json_text(reference);
  for (int threads : {1, 2, 3, 8}) {
    options.threads = threads;
    const SimulationResult again = simulate(scenario, plan, options);
    EXPECT_EQ(again.threads, threads);
    EXPECT_EQ(simulation_to_json_text(again), reference_json) << threads << " threads";
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(again.devices[k].mean_uplink_mbit, reference.devices[k].mean_uplink_mbit);
      EXPECT_EQ(again.devices[k].p05_downlink_mbit, reference.devices[k].p05_downlink_mbit);
      EXPECT_EQ(again.devices[k].delivery_probability, reference.devices[k].delivery_probability);
    }
  }
  // A different seed draws different gains.
  options.seed = 78;
  const SimulationResult other = simulate(scenario, plan, options);
  EXPECT_NE(other.devices[0].mean_uplink_mbit, reference.devices[0].mean_uplink_mbit);
}

TEST(Simulate, ThreadsNeverExceedTrials) {
  const Scenario scenario = three_device_scenario();
  const SimulationResult result = simulate(scenario, equal_share_plan(scenario, Duplex::FD), options_with(3, 0.0, 1, 16));
  EXPECT_EQ(result.threads, 3);
  EXPECT_EQ(result.trials, 3);
}

// Devices a and b with the equal-share FD plan; a's data is half what the plan carries for it
// (large margin), b's data is exactly what the plan carries on its weaker link (no margin).
Scenario margin_scenario() {
  Scenario scenario = testing::default_scenario(20);
  scenario.devices.push_back(testing::make_device("margin", {450, 150}, 1, 2, 8));
  scenario.devices.push_back(testing::make_device("no-margin", {350, 60}, 1, 3, 12));
  const PlannedBits planned = planned_bits(scenario, equal_share_plan(scenario, Duplex::FD));
  scenario.devices[0].data_bits = 0.5 * std::min(planned.uplink[0], planned.downlink[0]);
  scenario.devices[1].data_bits = std::min(planned.uplink[1], planned.downlink[1]);
  return scenario;
}

TEST(Simulate, LargeMarginDeliversAlmostSurelyNoMarginMuchLess) {
  const Scenario scenario = margin_scenario();
  const Plan plan = equal_share_plan(scenario, Duplex::FD);
  const SimulationResult result = simulate(scenario, plan, options_with(10000, 0.0));
  const DeviceSimulation& margin = result.devices[0];
  const DeviceSimulation& no_margin = result.devices[1];
  // Both are served by the plan (no margin: exactly, within the evaluator's tolerance).
  EXPECT_TRUE(margin.planned_served);
  EXPECT_TRUE(no_margin.planned_served);
  EXPECT_EQ(result.planned_served, 2);
  // Margin: S is half the planned bits; the sums over 7+ Rayleigh slots have a relative std of a
  // few percent, so falling to half is many standard deviations away.
  EXPECT_GE(margin.delivery_probability, 0.999);
  EXPECT_GT(margin.p05_uplink_mbit, margin.data_mbit);
  EXPECT_GT(margin.p05_downlink_mbit, margin.data_mbit);
  // No margin: at these SNRs (20-30 dB) the Lemma 1 bound is tight, so the weaker link's sum is
  // near-symmetric about S and reaches it in roughly half of the trials. A binomial proportion
  // from 1e4 trials has SE <= 0.005, so 0.8 is far above any plausible estimate.
  EXPECT_LT(no_margin.delivery_probability, 0.8);
  EXPECT_GT(no_margin.delivery_probability, 0.05);
  EXPECT_GT(margin.delivery_probability - no_margin.delivery_probability, 0.2);
  // The 5th percentile of the zero-margin link is below S.
  EXPECT_LT(std::min(no_margin.p05_uplink_mbit, no_margin.p05_downlink_mbit), no_margin.data_mbit);
}

TEST(Simulate, ServedDistributionIsConsistentWithTheDeviceProbabilities) {
  const Scenario scenario = margin_scenario();
  const SimulationResult result = simulate(scenario, equal_share_plan(scenario, Duplex::FD), options_with(2000, 0.0));
  ASSERT_EQ(result.served_distribution.size(), 3u);  // m = 0, 1, 2
  double total = 0, mean = 0;
  for (std::size_t m = 0; m < result.served_distribution.size(); ++m) {
    total += result.served_distribution[m];
    mean += m * result.served_distribution[m];
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_NEAR(mean, result.mean_served, 1e-12);
  // Linearity of expectation holds exactly on the sample.
  EXPECT_NEAR(result.mean_served,
              result.devices[0].delivery_probability + result.devices[1].delivery_probability, 1e-12);
}

TEST(Simulate, CacheOverflowProbabilityFollowsTheCacheSize) {
  Scenario scenario = margin_scenario();
  const Plan plan = equal_share_plan(scenario, Duplex::FD);
  // A cache far larger than all data never overflows.
  scenario.cache_bits = 1e12;
  EXPECT_EQ(simulate(scenario, plan, options_with(500, 0.0)).cache_overflow_probability, 0.0);
  // A cache of half the "margin" device's data: in FD nothing is delivered before slot e_k + 1,
  // so whenever that device is collected whole (delivery probability ~1 above) the UAV holds S > C.
  scenario.cache_bits = 0.5 * scenario.devices[0].data_bits;
  const SimulationResult small = simulate(scenario, plan, options_with(500, 0.0));
  EXPECT_GE(small.cache_overflow_probability, 0.99);
}

TEST(Simulate, UsesTheScenarioRicianFactorUnlessOverridden) {
  Scenario scenario = three_device_scenario();
  scenario.rician_k = 10.0;
  const Plan plan = equal_share_plan(scenario, Duplex::FD);
  SimulationOptions options;
  options.trials = 50;
  const SimulationResult from_scenario = simulate(scenario, plan, options);
  EXPECT_EQ(from_scenario.rician_k, 10.0);
  options.rician_k = 10.0;
  EXPECT_EQ(simulation_to_json_text(simulate(scenario, plan, options)), simulation_to_json_text(from_scenario));
  options.rician_k = 0.0;
  const SimulationResult rayleigh = simulate(scenario, plan, options);
  EXPECT_EQ(rayleigh.rician_k, 0.0);
  EXPECT_NE(rayleigh.devices[0].mean_uplink_mbit, from_scenario.devices[0].mean_uplink_mbit);
}

TEST(Simulate, RejectsBadOptionsAndPlans) {
  const Scenario scenario = three_device_scenario();
  const Plan plan = equal_share_plan(scenario, Duplex::FD);
  SimulationOptions options;
  options.trials = 0;
  EXPECT_THROW(simulate(scenario, plan, options), InputError);
  options.trials = 10;
  options.rician_k = -1.0;
  EXPECT_THROW(simulate(scenario, plan, options), InputError);
  options.rician_k = NAN;
  EXPECT_THROW(simulate(scenario, plan, options), InputError);
  options.rician_k.reset();
  options.threads = -1;
  EXPECT_THROW(simulate(scenario, plan, options), InputError);
  options.threads = 0;
  Plan short_plan = plan;
  short_plan.devices[1].uplink_power_w.pop_back();
  EXPECT_THROW(simulate(scenario, short_plan, options), InputError);
  EXPECT_NO_THROW(simulate(scenario, plan, options));
  EXPECT_THROW(loop_fading_from_string("rician"), InputError);
  EXPECT_EQ(loop_fading_from_string("rayleigh"), LoopFading::Rayleigh);
}

TEST(Simulate, JsonHasTheDocumentedKeys) {
  const Scenario scenario = three_device_scenario();
  const SimulationResult result = simulate(scenario, equal_share_plan(scenario, Duplex::FD), options_with(20, 0.0, 5));
  const nlohmann::json json = nlohmann::json::parse(simulation_to_json_text(result));
  EXPECT_EQ(json.at("trials"), 20);
  EXPECT_EQ(json.at("seed"), 5);
  EXPECT_TRUE(json.at("rician_k_db").is_null());  // G = 0 has no dB value
  for (const char* key : {"mean_served", "served_distribution", "cache_overflow_probability", "planned_served"})
    EXPECT_TRUE(json.contains(key)) << key;
  ASSERT_EQ(json.at("devices").size(), 3u);
  for (const auto& device : json.at("devices"))
    for (const char* key : {"id", "planned_uplink_mbit", "planned_downlink_mbit", "mean_uplink_mbit",
                            "mean_downlink_mbit", "p05_uplink_mbit", "p05_downlink_mbit", "delivery_probability"})
      EXPECT_TRUE(device.contains(key)) << key;
  EXPECT_EQ(json.at("devices")[0].at("mean_uplink_mbit").get<double>(), result.devices[0].mean_uplink_mbit);
  // The table names every device.
  const std::string table = simulation_report(result);
  for (const char* id : {"a", "b", "c"}) EXPECT_NE(table.find(std::string("\n") + id + " "), std::string::npos) << id;
}

}  // namespace
}  // namespace uavrelay
