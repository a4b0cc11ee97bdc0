// Plans that keep their promise under fading (Settings::delivery_target, docs/ALGORITHM.md
// "Delivery target"). A layer around the nominal solve(): it plans for inflated data sizes
// S_k (1 + m_k), checks every plan by Monte Carlo fading simulation (simulate.hpp) on the real
// scenario, raises the margin m_k of each device delivered with probability below P, and keeps
// the plan that guarantees the most devices. The nominal plan is always a candidate.
#pragma once

#include <atomic>

#include "uavrelay/simulate.hpp"
#include "uavrelay/solve.hpp"

namespace uavrelay {

// The lower end of the Wilson score interval for `successes` out of `trials` (trials >= 1),
// at the normal quantile z (1.96: two-sided 95 %, so the true probability is below it with
// probability about 2.5 %).
double wilson_lower_bound(long long successes, long long trials, double z = 1.959963984540054);

// The smallest margin above P that an estimate over `trials` trials aims for, so that a device
// whose true probability is the aim passes the Wilson bound on a fresh sample with probability
// about 98 %: P + 4 sqrt(P (1 - P) / trials).
double delivery_aim(double target, int trials);

// The delivery certificate of a plan: simulates it on `scenario` under the scenario's Rician
// factor with settings.delivery_trials trials, settings.delivery_seed and
// settings.delivery_loop_fading, then sets plan.delivery_target = target, every device's
// `delivery` entry and the summary's guaranteed count and expected deliveries. A device is
// guaranteed iff the plan claims it served and the Wilson 95 % lower bound of its delivery
// probability is >= target. Returns the simulation. Throws InputError on a plan of the wrong
// shape or bad options (named by their setting).
SimulationResult certify_delivery(const Scenario& scenario, Plan& plan, double target, const Settings& settings);

// solve() with settings.delivery_target > 0 (solve() dispatches here): the margin loop of
// docs/ALGORITHM.md. Every inner solve is the nominal solve() with delivery_target = 0. The
// result's plan carries the certificate (certify_delivery) and claims what the evaluator finds
// on the real scenario; result.delivery_json records every candidate. `start` is used by the
// nominal candidate only (a max-throughput start). Time limit, progress and stop flag as
// solve(): they cover the whole loop.
SolveResult solve_with_delivery_target(const Scenario& scenario, const Settings& settings,
                                       const ProgressCallback& progress = {}, const Plan* start = nullptr,
                                       const std::atomic<bool>* stop = nullptr);

}  // namespace uavrelay
