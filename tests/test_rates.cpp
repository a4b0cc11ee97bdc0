// The rate model (channel.hpp) against numbers worked by hand, the windows, and the plans built
// from a scenario (plan.hpp: straight line, empty, equal shares, shape check).
#include <gtest/gtest.h>

#include <cmath>

#include "evaluate_fixtures.hpp"

namespace uavrelay {
namespace {

using testing::default_scenario;
using testing::make_device;

// Expected values below were worked with a calculator from docs/MODEL.md, given to 10+ significant
// digits; the code computes in double with pow/log2 (error ~1e-15 relative), so a relative
// tolerance of 1e-9 is far above rounding and far below any modelling error.
constexpr double kRelTol = 1e-9;

void expect_relative_near(double expected, double actual) {
  EXPECT_NEAR(actual, expected, kRelTol * std::fabs(expected)) << "expected " << expected;
}

// ---- Hand-worked numbers (docs/MODEL.md defaults) ----
// e^-gamma = exp(-0.5772156649) = 0.5614594836
// sigma^2 = -174 dBm/Hz + 10 log10(2e7) = -100.9897 dBm = 10^(-13.09897) W = 7.962143411e-14 W
// omega_0 = -30 dB = 1e-3; P_k = 10 dBm = 0.01 W; P_U = 18 dBm = 0.06309573445 W; alpha = 2.4
// Uplink: UAV (500,200), device (530,240): |q-w|^2 = 30^2 + 40^2 = 2500, d^2 = 100^2 + 2500 = 12500
//   d^alpha = 12500^1.2 = 82469.24442
// Downlink: UAV (500,200), GW (0,500): |q-w0|^2 = 500^2 + 300^2 = 340000, d0^2 = 350000
//   d0^alpha = 350000^1.2 = 4496573.050
constexpr double kSigma2 = 7.96214341106994e-14;
constexpr double kDeviceDistance2 = 12500;
constexpr double kGatewayDistance2 = 350000;

TEST(LinkFormulas, SquaredDistanceIsAltitudeSquaredPlusHorizontal) {
  EXPECT_DOUBLE_EQ(kDeviceDistance2, squared_link_distance(100, {500, 200}, {530, 240}));
  EXPECT_DOUBLE_EQ(kGatewayDistance2, squared_link_distance(100, {500, 200}, {0, 500}));
}

TEST(LinkFormulas, DefaultNoiseIsMinus174DbmPerHzOverTheBand) {
  expect_relative_near(kSigma2, default_noise_w(20e6));
}

TEST(LinkFormulas, HalfDuplexUplinkPlanningRate) {
  // HD: nu = sigma^2. snr = 0.5614594836 * 1e-3 * 0.01 / (82469.24442 * 7.962143411e-14)
  //   = 5.614594836e-6 / 6.566320e-9 = 855.0596459
  // r1 = 0.25 * 2e7 * log2(856.0596459) = 5e6 * 9.741567510 = 48707837.55 bit/s
  const double nu = uplink_noise_plus_interference_w(Duplex::HD, 1e-8, 0.02, kSigma2);
  EXPECT_DOUBLE_EQ(kSigma2, nu);  // HD ignores the downlink power entirely
  const double snr = link_snr(std::exp(-kEulerGamma), 1e-3, 0.01, kDeviceDistance2, 2.4, nu);
  expect_relative_near(855.059645857188, snr);
  expect_relative_near(48707837.5475695, link_rate_bps(0.25, 2e7, snr));
}

TEST(LinkFormulas, FullDuplexUplinkWithSelfInterference) {
  // FD: nu = phi * sum_{j != k} p2 + sigma^2 = 1e-8 * 0.02 + 7.962143411e-14 = 2.000796214e-10 W
  // snr = 5.614594836e-6 / (82469.24442 * 2.000796214e-10) = 0.3402699124
  // r1 = 5e6 * log2(1.3402699124) = 5e6 * 0.4225235694 = 2112617.847 bit/s
  const double nu = uplink_noise_plus_interference_w(Duplex::FD, 1e-8, 0.02, kSigma2);
  expect_relative_near(2.000796214341107e-10, nu);
  const double snr = link_snr(std::exp(-kEulerGamma), 1e-3, 0.01, kDeviceDistance2, 2.4, nu);
  expect_relative_near(0.3402699123746403, snr);
  expect_relative_near(2112617.846816893, link_rate_bps(0.25, 2e7, snr));
}

TEST(LinkFormulas, DownlinkPlanningRate) {
  // p2 = P_U / 2 = 0.03154786722 W; snr = 0.5614594836 * 1e-3 * 0.03154786722 / (4496573.050 * 7.962143411e-14)
  //   = 1.771283e-5 / 3.580236e-7 = 49.47397182
  // r2 = 0.5 * 2e7 * log2(50.47397182) = 1e7 * 5.657467712 = 56574677.12 bit/s
  const double snr = link_snr(std::exp(-kEulerGamma), 1e-3, dbm_to_watt(18) / 2, kGatewayDistance2, 2.4, kSigma2);
  expect_relative_near(49.47397181512149, snr);
  expect_relative_near(56574677.1218589, link_rate_bps(0.5, 2e7, snr));
}

TEST(LinkFormulas, ZeroBandwidthOrPowerCarriesNothing) {
  EXPECT_EQ(0.0, link_rate_bps(0.0, 2e7, 100.0));
  EXPECT_EQ(0.0, link_rate_bps(0.5, 2e7, link_snr(1.0, 1e-3, 0.0, 1e4, 2.4, kSigma2)));
}

// ---- Windows ----

Scenario three_device_scenario() {
  Scenario s = default_scenario(10);
  s.devices.push_back(make_device("a", {0, 0}, 10, 2, 4));
  s.devices.push_back(make_device("b", {0, 0}, 10, 1, 7));
  s.devices.push_back(make_device("c", {0, 0}, 10, 5, 10));  // e_k = N
  return s;
}

TEST(Windows, FullDuplexDownlinkStartsAfterOwnUplink) {
  const Scenario s = three_device_scenario();
  const Windows a = device_windows(s, 0, Duplex::FD);
  EXPECT_EQ(2, a.uplink_first);
  EXPECT_EQ(4, a.uplink_last);
  EXPECT_EQ(5, a.downlink_first);
  EXPECT_EQ(10, a.downlink_last);
  EXPECT_EQ(3, a.uplink_length());
  EXPECT_EQ(6, a.downlink_length());
  EXPECT_FALSE(a.in_uplink(1));
  EXPECT_TRUE(a.in_uplink(4));
  EXPECT_FALSE(a.in_downlink(4));
  EXPECT_TRUE(a.in_downlink(5));
  const Windows b = device_windows(s, 1, Duplex::FD);
  EXPECT_EQ(8, b.downlink_first);
}

TEST(Windows, FullDuplexDeviceEndingInLastSlotHasNoDownlink) {
  const Scenario s = three_device_scenario();
  const Windows c = device_windows(s, 2, Duplex::FD);
  EXPECT_EQ(0, c.downlink_length());
  for (int slot = 1; slot <= s.slots; ++slot) EXPECT_FALSE(c.in_downlink(slot)) << slot;
  EXPECT_EQ(6, c.uplink_length());
}

TEST(Windows, HalfDuplexDownlinkStartsAfterLastUplinkOfAll) {
  Scenario s = three_device_scenario();
  s.devices[2].end_slot = 8;
  EXPECT_EQ(8, last_uplink_slot(s));
  for (int k = 0; k < 3; ++k) {
    const Windows w = device_windows(s, k, Duplex::HD);
    EXPECT_EQ(9, w.downlink_first) << k;
    EXPECT_EQ(10, w.downlink_last) << k;
    EXPECT_EQ(s.devices[k].start_slot, w.uplink_first) << k;
    EXPECT_EQ(s.devices[k].end_slot, w.uplink_last) << k;
  }
}

// ---- Rates of a whole plan ----

// N = 4, UAV hovering at (500, 200); d1 at (530, 240) sends in {1, 2} (FD downlink {3, 4});
// d2 at (0, 0) sends in {1, 2, 3} (FD downlink {4}); HD downlink {4} for both.
struct TwoDeviceCase {
  Scenario scenario;
  Plan plan;
  explicit TwoDeviceCase(Duplex duplex) : scenario(default_scenario(4)) {
    scenario.devices.push_back(make_device("d1", {530, 240}, 10, 1, 2));
    scenario.devices.push_back(make_device("d2", {0, 0}, 10, 1, 3));
    plan = empty_plan(scenario, duplex);
    plan.trajectory_m.assign(4, Vec2{500, 200});
    testing::set_uplink(plan, 0, 1, 0.25, 0.01);
    // Slot 1 downlink power: d1's own 0.03 W must not interfere with d1; d2's 0.02 W is
    // outside d2's window (it earns nothing) yet interferes with d1 in FD.
    testing::set_downlink(plan, 0, 1, 0.5, 0.03);
    testing::set_downlink(plan, 1, 1, 0.5, 0.02);
    testing::set_downlink(plan, 0, 3, 0.5, dbm_to_watt(18) / 2);
    testing::set_downlink(plan, 0, 4, 0.5, dbm_to_watt(18) / 2);
  }
};

TEST(PlanRates, HalfDuplexMatchesHandValuesAndWindows) {
  const TwoDeviceCase c(Duplex::HD);
  const PlanRates rates = plan_rates(c.scenario, c.plan);
  expect_relative_near(48707837.5475695, rates.uplink_bps[0][0]);  // no interference in HD
  EXPECT_EQ(0.0, rates.downlink_bps[0][0]);  // slot 1 outside every downlink window
  EXPECT_EQ(0.0, rates.downlink_bps[1][0]);
  EXPECT_EQ(0.0, rates.downlink_bps[0][2]);  // slot 3 is before e_max + 1 = 4 in HD
  expect_relative_near(56574677.1218589, rates.downlink_bps[0][3]);
}

TEST(PlanRates, FullDuplexCountsAllOtherDownlinkPowerOfTheSlot) {
  const TwoDeviceCase c(Duplex::FD);
  const PlanRates rates = plan_rates(c.scenario, c.plan);
  // Interference 1e-8 * 0.02 W from d2 (outside its own window), not d1's own 0.03 W.
  expect_relative_near(2112617.846816893, rates.uplink_bps[0][0]);
  expect_relative_near(56574677.1218589, rates.downlink_bps[0][2]);  // slot 3 in d1's FD window
  expect_relative_near(56574677.1218589, rates.downlink_bps[0][3]);
  EXPECT_EQ(0.0, rates.downlink_bps[1][0]);
}

TEST(PlanRates, RatesOutsideTheUplinkWindowAreZero) {
  TwoDeviceCase c(Duplex::HD);
  testing::set_uplink(c.plan, 0, 3, 0.25, 0.01);  // d1's uplink window is {1, 2}
  const PlanRates rates = plan_rates(c.scenario, c.plan);
  EXPECT_EQ(0.0, rates.uplink_bps[0][2]);
  EXPECT_GT(rates.uplink_bps[0][0], 0.0);
}

TEST(PlanRates, InstantaneousRatesUseTheGivenGains) {
  const TwoDeviceCase c(Duplex::FD);
  const std::vector<std::vector<double>> uplink_gain(2, std::vector<double>(4, 2.0));
  const std::vector<std::vector<double>> downlink_gain(2, std::vector<double>(4, 1.5));
  const std::vector<double> loop_gain(4, 0.5);
  const PlanRates rates = plan_rates(c.scenario, c.plan, {&uplink_gain, &downlink_gain, &loop_gain});
  // |h|^2 = 2, phi = 1e-8 * 0.5: nu = 5e-9 * 0.02 + 7.962143411e-14 = 1.000796214e-10 W
  // snr = 2 * 1e-3 * 0.01 / (82469.24442 * 1.000796214e-10) = 2.423217106
  // r1 = 5e6 * log2(3.423217106) = 5e6 * 1.775352793 = 8876763.967 bit/s
  expect_relative_near(8876763.967015952, rates.uplink_bps[0][0]);
  // |h|^2 = 1.5: snr = 1.5 * 1e-3 * 0.03154786722 / (4496573.050 * 7.962143411e-14) = 132.1750899
  // r2 = 1e7 * log2(133.1750899) = 1e7 * 7.057180445 = 70571804.45 bit/s
  expect_relative_near(70571804.44702567, rates.downlink_bps[0][3]);
}

// ---- Plans built from the scenario ----

TEST(StraightLine, StartsAtStartEndsAtEndEvenSteps) {
  const Scenario s = default_scenario(70);
  const std::vector<Vec2> q = straight_line(s);
  ASSERT_EQ(70u, q.size());
  EXPECT_EQ(s.start_m.x, q.front().x);
  EXPECT_EQ(s.start_m.y, q.front().y);
  EXPECT_EQ(s.end_m.x, q.back().x);
  EXPECT_EQ(s.end_m.y, q.back().y);
  // q[n] = q_I + (n-1)/(N-1) (q_F - q_I): every step is |(-200,-200)|/69 = 4.09905 m;
  // 1e-9 m is many ulps of 500 m coordinates.
  const double step = std::hypot(200.0, 200.0) / 69;
  for (int n = 1; n < 70; ++n)
    EXPECT_NEAR(step, std::hypot(q[n].x - q[n - 1].x, q[n].y - q[n - 1].y), 1e-9) << n;
}

TEST(EmptyPlan, AllZerosOnTheStraightLineNothingClaimed) {
  Scenario s = three_device_scenario();
  const Plan plan = empty_plan(s, Duplex::HD);
  EXPECT_EQ(Duplex::HD, plan.duplex);
  EXPECT_EQ(s.name, plan.scenario);
  ASSERT_EQ(3u, plan.devices.size());
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(s.devices[k].id, plan.devices[k].id);
    EXPECT_FALSE(plan.devices[k].served);
    for (const auto* series : {&plan.devices[k].uplink_bandwidth, &plan.devices[k].uplink_power_w,
                               &plan.devices[k].downlink_bandwidth, &plan.devices[k].downlink_power_w}) {
      ASSERT_EQ(10u, series->size());
      for (double v : *series) EXPECT_EQ(0.0, v);
    }
  }
  EXPECT_NO_THROW(check_plan_shape(s, plan));
}

TEST(EqualSharePlan, SharesInsideWindowsNothingOutside) {
  const Scenario s = three_device_scenario();
  for (Duplex duplex : {Duplex::FD, Duplex::HD}) {
    const Plan plan = equal_share_plan(s, duplex);
    for (int k = 0; k < 3; ++k) {
      const Windows w = device_windows(s, k, duplex);
      const DevicePlan& d = plan.devices[k];
      EXPECT_FALSE(d.served);
      for (int slot = 1; slot <= s.slots; ++slot) {
        const int n = slot - 1;
        EXPECT_EQ(w.in_uplink(slot) ? 1.0 / 3 : 0.0, d.uplink_bandwidth[n]) << k << " " << slot;
        EXPECT_EQ(w.in_uplink(slot) ? s.devices[k].power_w : 0.0, d.uplink_power_w[n]) << k << " " << slot;
        EXPECT_EQ(w.in_downlink(slot) ? 1.0 / 3 : 0.0, d.downlink_bandwidth[n]) << k << " " << slot;
        EXPECT_EQ(w.in_downlink(slot) ? s.uav_power_w / 3 : 0.0, d.downlink_power_w[n]) << k << " " << slot;
      }
    }
  }
}

// ---- Shape check ----

std::string shape_error(const Scenario& s, const Plan& plan) {
  try {
    check_plan_shape(s, plan);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CheckPlanShape, NamesAShortArray) {
  Scenario s = default_scenario(70);
  for (const char* id : {"d1", "d2", "d3"}) s.devices.push_back(make_device(id, {0, 0}, 10, 1, 30));
  Plan plan = empty_plan(s, Duplex::FD);
  plan.devices[2].uplink_power_w.pop_back();
  EXPECT_EQ("devices[2].uplink_power_w: expected 70 values, got 69", shape_error(s, plan));
}

TEST(CheckPlanShape, NamesADeviceOutOfOrder) {
  Scenario s = default_scenario(5);
  for (const char* id : {"d1", "d2"}) s.devices.push_back(make_device(id, {0, 0}, 10, 1, 3));
  Plan plan = empty_plan(s, Duplex::FD);
  std::swap(plan.devices[0], plan.devices[1]);
  EXPECT_NE(std::string::npos, shape_error(s, plan).find("devices[0].id: expected \"d1\" (scenario order), got \"d2\""));
}

TEST(CheckPlanShape, NamesANonFiniteValueAndTrajectoryLength) {
  Scenario s = default_scenario(5);
  for (const char* id : {"d1", "d2"}) s.devices.push_back(make_device(id, {0, 0}, 10, 1, 3));
  Plan plan = empty_plan(s, Duplex::FD);
  plan.devices[1].downlink_power_w[4] = std::nan("");
  EXPECT_EQ("devices[1].downlink_power_w[4]: must be finite, got nan", shape_error(s, plan));
  plan = empty_plan(s, Duplex::FD);
  plan.trajectory_m.pop_back();
  EXPECT_EQ("trajectory_m: expected 5 points, got 4", shape_error(s, plan));
  plan = empty_plan(s, Duplex::FD);
  plan.devices.pop_back();
  EXPECT_NE(std::string::npos, shape_error(s, plan).find("devices: expected 2 entries"));
}

TEST(CheckPlanShape, NamesTheOtherScenarioFirstAndCapsTheList) {
  Scenario s = default_scenario(5);
  s.devices.push_back(make_device("d1", {0, 0}, 10, 1, 3));
  Plan plan = empty_plan(s, Duplex::FD);
  plan.scenario = "other";
  EXPECT_NO_THROW(check_plan_shape(s, plan));  // a name alone is no shape error
  for (double& p : plan.devices[0].uplink_power_w) p = std::nan("");
  for (double& p : plan.devices[0].downlink_power_w) p = INFINITY;
  for (double& a : plan.devices[0].uplink_bandwidth) a = std::nan("");
  for (double& a : plan.devices[0].downlink_bandwidth) a = std::nan("");  // 20 problems
  plan.trajectory_m.pop_back();                                         // 21st
  try {
    check_plan_shape(s, plan);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(22u, e.problems().size());  // hint + 20 listed + "... and 1 more problems"
    EXPECT_EQ("scenario: the plan was made for scenario \"other\", not \"test\"", e.problems().front().to_string());
    EXPECT_EQ("... and 1 more problems", e.problems().back().to_string());
  }
}

TEST(CheckPlanShape, NegativeValuesAreForTheEvaluatorNotTheShape) {
  Scenario s = default_scenario(5);
  s.devices.push_back(make_device("d1", {0, 0}, 10, 1, 3));
  Plan plan = empty_plan(s, Duplex::FD);
  plan.devices[0].uplink_power_w[0] = -1;
  EXPECT_NO_THROW(check_plan_shape(s, plan));
}

}  // namespace
}  // namespace uavrelay
