// The margin loop of Settings::delivery_target (include/uavrelay/robust.hpp, docs/ALGORITHM.md
// "Delivery target"): a layer outside the SCA solver. It calls the nominal solve() on scenarios
// whose data sizes are inflated, S_k' = S_k (1 + m_k), and the fading simulation on the real
// scenario; nothing of the formulation changes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "uavrelay/evaluate.hpp"
#include "uavrelay/robust.hpp"

namespace uavrelay {

namespace {

using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

// A device's inflated size is at most this many times its real one: beyond it the margin loop
// gives up on the device (the solver then drops it, or it is simply not guaranteed).
constexpr double kMaxInflation = 10.0;
// A device below P gets at least this much more per round, so the loop always moves.
constexpr double kMinStep = 0.02;
// One round at most doubles a device's inflation (the normal model is least reliable far out).
constexpr double kMaxStepFactor = 2.0;
// The calibration of the normal model by the simulated probability moves its aim by at most
// this many standard deviations (a single-slot Rayleigh link's tail is far from normal).
constexpr double kMaxCalibrationShift = 1.5;
// Memory of one simulation: 16 bytes per device and trial (docs/SIMULATE.md "Speed").
constexpr double kMaxDeviceTrials = 5e7;

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Phi^-1(p) for p in (0, 1), by bisection (70 halvings of [-40, 40]: below 1e-19 apart).
double normal_quantile(double p) {
  double low = -40, high = 40;
  for (int i = 0; i < 70; ++i) {
    const double mid = 0.5 * (low + high);
    (normal_cdf(mid) < p ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

// One direction of one device under fading, in units of S_k: the simulated mean over the
// planned bits, and the coefficient of variation (std / mean) of the window sum.
struct DirectionModel {
  double mean_over_planned = 1;
  double variation = 0;
};

DirectionModel direction_model(double planned_mbit, double mean_mbit, double stderr_mbit, int trials) {
  DirectionModel m;
  if (planned_mbit > 0 && mean_mbit > 0) {
    m.mean_over_planned = mean_mbit / planned_mbit;
    m.variation = stderr_mbit * std::sqrt(static_cast<double>(trials)) / mean_mbit;
  }
  return m;
}

// The deterministic equivalent: the window sum is close to normal (a sum of many independent
// per-slot terms); a plan that gives both directions x S_k planned bits, spread as this plan
// spreads them, delivers with about Phi((x r_U - 1) / (x r_U c_U)) Phi((x r_D - 1) / (x r_D c_D))
// (uplink and downlink gains are independent; the loop gain touches uplinks only).
double predicted_delivery(double x, const DirectionModel& up, const DirectionModel& down) {
  auto one = [x](const DirectionModel& d) {
    const double mean = x * d.mean_over_planned;
    if (d.variation <= 1e-12) return mean >= 1.0 ? 1.0 : 0.0;
    return normal_cdf((mean - 1.0) / (mean * d.variation));
  };
  return one(up) * one(down);
}

// The inflation 1 + m a device delivered with the simulated probability `probability` by a
// plan that gave it x_now S_k planned bits needs to be delivered with probability `aim`.
double needed_inflation(const DeviceSimulation& d, int trials, double aim) {
  const DirectionModel up = direction_model(d.planned_uplink_mbit, d.mean_uplink_mbit, d.stderr_uplink_mbit, trials);
  const DirectionModel down =
      direction_model(d.planned_downlink_mbit, d.mean_downlink_mbit, d.stderr_downlink_mbit, trials);
  const double x_now = std::max(1.0, std::min(d.planned_uplink_mbit, d.planned_downlink_mbit) / d.data_mbit);
  // Calibration: where the model is more optimistic than the simulation (a skewed lower tail),
  // aim that much higher, measured in standard deviations.
  const double half = 0.5 / trials;
  const double simulated = std::clamp(d.delivery_probability, half, 1.0 - half);
  const double modelled = std::clamp(predicted_delivery(x_now, up, down), half, 1.0 - half);
  const double shift = std::clamp(normal_quantile(modelled) - normal_quantile(simulated), 0.0, kMaxCalibrationShift);
  const double calibrated_aim = normal_cdf(normal_quantile(aim) + shift);
  const double cap = std::min(kMaxInflation, kMaxStepFactor * x_now);
  if (predicted_delivery(cap, up, down) < calibrated_aim) return cap;
  double low = x_now, high = cap;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (low + high);
    (predicted_delivery(mid, up, down) >= calibrated_aim ? high : low) = mid;
  }
  return high;
}

Scenario inflated_scenario(const Scenario& scenario, const std::vector<double>& margins) {
  Scenario out = scenario;
  double real_total = 0, inflated_total = 0;
  for (int k = 0; k < scenario.num_devices(); ++k) {
    out.devices[k].data_bits = scenario.devices[k].data_bits * (1.0 + margins[k]);
    real_total += scenario.devices[k].data_bits;
    inflated_total += out.devices[k].data_bits;
  }
  // The cache held in any slot is at most sum_k U_k <= sum_k S_k (docs/MODEL.md). When that fits
  // in C no plan can overflow the real cache, so the inflated sizes must not make it bind. Else C
  // stays: a plan that keeps sum_k (U_k' - D_k') <= C keeps the real held bits, which are never
  // more, within it too.
  if (real_total <= scenario.cache_bits) out.cache_bits = std::max(scenario.cache_bits, inflated_total);
  return out;
}

// A plan of the inflated scenario as a plan of the real one: same links, the claims the
// evaluator finds on the real data sizes (every device served for S_k' is served for S_k).
Plan plan_for_real_scenario(const Scenario& scenario, Plan plan) {
  const Evaluation evaluation = evaluate(scenario, plan);
  for (int k = 0; k < scenario.num_devices() && k < static_cast<int>(evaluation.devices.size()); ++k)
    plan.devices[k].served = evaluation.devices[k].served;
  return plan;
}

struct Candidate {
  int solve = 0;                // 1-based; 1 = the nominal plan
  std::vector<double> margins;  // m_k it was solved with
  SolveResult result;           // plan and evaluation on the real scenario, with the certificate
  Plan inflated_plan;           // the plan as solved (its claims on the inflated scenario)
  SimulationResult simulation;
  int guaranteed = 0;
  double expected_devices = 0, expected_mbit = 0;
};

// Most devices guaranteed, then most data expected to arrive whole.
bool better(const Candidate& a, const Candidate& b) {
  if (a.guaranteed != b.guaranteed) return a.guaranteed > b.guaranteed;
  return a.expected_mbit > b.expected_mbit * (1.0 + 1e-12);
}

void set_summary(Plan& plan, const Evaluation& evaluation) {
  plan.summary.served = evaluation.served;
  plan.summary.served_throughput_mbit = evaluation.served_throughput_bits / 1e6;
  plan.summary.total_throughput_mbit = evaluation.total_throughput_bits / 1e6;
}

Json number_array(const std::vector<double>& values) {
  Json out = Json::array();
  for (double v : values) out.push_back(v);
  return out;
}

}  // namespace

double wilson_lower_bound(long long successes, long long trials, double z) {
  if (trials < 1) return 0;
  const double n = static_cast<double>(trials);
  const double p = std::clamp(static_cast<double>(successes) / n, 0.0, 1.0);
  const double z2 = z * z;
  const double centre = p + z2 / (2 * n);
  const double spread = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  return std::max(0.0, (centre - spread) / (1 + z2 / n));
}

double delivery_aim(double target, int trials) {
  return std::min(1.0 - 0.5 / trials, target + 4.0 * std::sqrt(target * (1 - target) / trials));
}

SimulationResult certify_delivery(const Scenario& scenario, Plan& plan, double target, const Settings& settings) {
  SimulationOptions options;
  options.trials = settings.delivery_trials;
  options.seed = static_cast<std::uint64_t>(settings.delivery_seed);
  options.loop_fading = loop_fading_from_string(settings.delivery_loop_fading);
  SimulationResult simulation = simulate(scenario, plan, options);
  plan.delivery_target = target;
  int guaranteed = 0;
  double expected_devices = 0, expected_mbit = 0;
  for (std::size_t k = 0; k < plan.devices.size(); ++k) {
    const DeviceSimulation& d = simulation.devices[k];
    const long long delivered = std::llround(d.delivery_probability * simulation.trials);
    DeviceDelivery entry;
    entry.probability = d.delivery_probability;
    entry.lower_bound = wilson_lower_bound(delivered, simulation.trials);
    entry.guaranteed = plan.devices[k].served && entry.lower_bound >= target;
    plan.devices[k].delivery = entry;
    guaranteed += entry.guaranteed ? 1 : 0;
    expected_devices += d.delivery_probability;
    expected_mbit += d.delivery_probability * d.data_mbit;
  }
  plan.summary.guaranteed = guaranteed;
  plan.summary.expected_delivered_devices = expected_devices;
  plan.summary.expected_delivered_mbit = expected_mbit;
  return simulation;
}

namespace {

// One call of solve_with_delivery_target: the inner solves (their history and counts
// renumbered over the whole loop), the candidates, and the record the plan carries
// (Plan::delivery_json). The stages of run() are its member functions.
class DeliveryLoop {
 public:
  DeliveryLoop(const Scenario& scenario, const Settings& settings, const ProgressCallback& progress,
               const std::atomic<bool>* stop)
      : scenario_(scenario),
        settings_(settings),
        progress_(progress),
        stop_(stop),
        target_(settings.delivery_target),
        limit_(settings.time_limit_s),
        t0_(Clock::now()) {}

  SolveResult run(const Plan* start);

 private:
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }
  bool stopped() const { return stop_ != nullptr && stop_->load(); }
  SolveResult run_solve(const Scenario& sc, Settings inner, const Plan* inner_start);
  SolveResult finish(SolveResult out, const std::string& note);
  Candidate make_candidate(int solve_index, const std::vector<double>& margins, SolveResult r,
                           const Plan& inflated_plan);
  std::vector<double> raise_margins(const Candidate& c, bool first) const;
  bool solve_inflated(int solve_index, const Settings& inner);
  void solve_uniform_margin();
  void margin_loop();
  void max_throughput_pass();
  SolveResult chosen_result(const SolveResult& nominal) const;

  const Scenario& scenario_;
  const Settings& settings_;
  const ProgressCallback& progress_;
  const std::atomic<bool>* stop_;
  const double target_;
  const double limit_;
  const Clock::time_point t0_;

  std::vector<IterationRecord> history_;
  int sca_total_ = 0, subproblem_total_ = 0;
  Json record_;
  Json candidates_json_ = Json::array();
  std::string stop_reason_;
  std::vector<double> margins_;  // of the solve in progress
  Candidate best_, latest_candidate_;
  bool hit_time_limit_ = false;
  double aim_ = 0;
};

// Inner solves: the nominal solver, progress renumbered over the whole loop.
SolveResult DeliveryLoop::run_solve(const Scenario& sc, Settings inner, const Plan* inner_start) {
  inner.delivery_target = 0;
  const int iteration_offset = static_cast<int>(history_.size());
  const double time_offset = elapsed();
  ProgressCallback renumbered;
  if (progress_)
    renumbered = [this, iteration_offset, time_offset](const IterationRecord& r) {
      IterationRecord copy = r;
      copy.iteration += iteration_offset;
      copy.elapsed_s += time_offset;
      progress_(copy);
    };
  SolveResult r = solve(sc, inner, renumbered, inner_start, stop_);
  for (IterationRecord rec : r.history) {
    rec.iteration += iteration_offset;
    rec.elapsed_s += time_offset;
    history_.push_back(rec);
  }
  sca_total_ += r.sca_iterations;
  subproblem_total_ += r.subproblem_iterations;
  return r;
}

SolveResult DeliveryLoop::finish(SolveResult out, const std::string& note) {
  out.history = history_;
  out.sca_iterations = sca_total_;
  out.subproblem_iterations = subproblem_total_;
  out.solve_s = elapsed();
  out.plan.summary.solve_s = out.solve_s;
  out.plan.summary.iterations = sca_total_;
  record_["candidates"] = candidates_json_;
  record_["stopped"] = stop_reason_;
  out.delivery_json = record_.dump();
  if (!note.empty()) out.message += "; " + note;
  return out;
}

Candidate DeliveryLoop::make_candidate(int solve_index, const std::vector<double>& margins, SolveResult r,
                                       const Plan& inflated_plan) {
  Candidate c;
  c.solve = solve_index;
  c.margins = margins;
  c.inflated_plan = inflated_plan;
  c.simulation = certify_delivery(scenario_, r.plan, target_, settings_);
  c.guaranteed = *r.plan.summary.guaranteed;
  c.expected_devices = *r.plan.summary.expected_delivered_devices;
  c.expected_mbit = *r.plan.summary.expected_delivered_mbit;
  c.result = std::move(r);
  Json j;
  j["solve"] = solve_index;
  j["status"] = to_string(c.result.status);
  j["served"] = c.result.evaluation.served;
  j["guaranteed"] = c.guaranteed;
  j["expected_delivered_devices"] = c.expected_devices;
  j["expected_delivered_mbit"] = c.expected_mbit;
  j["margins"] = number_array(margins);
  candidates_json_.push_back(j);
  return c;
}

// Margins from a candidate's simulation: every served device below the aim is raised to the
// inflation the normal model says it needs (calibrated by its simulated probability), at
// least kMinStep more than before. Devices the candidate does not serve keep theirs, except
// after the nominal plan, where they start at the median of the raised ones.
std::vector<double> DeliveryLoop::raise_margins(const Candidate& c, bool first) const {
  const int num_devices = scenario_.num_devices();
  std::vector<double> next = margins_;
  std::vector<double> raised;
  for (int k = 0; k < num_devices; ++k) {
    const DevicePlan& d = c.result.plan.devices[k];
    // Below the aim, not merely below P: a device raised only until its bound passes on this
    // sample would be fitted to the sample's noise (and fail on another seed half the time).
    if (!d.served || d.delivery->probability >= aim_) continue;
    const double x = needed_inflation(c.simulation.devices[k], c.simulation.trials, aim_);
    const double inflation = std::min(kMaxInflation, std::max(x, (1.0 + margins_[k]) * (1.0 + kMinStep)));
    next[k] = inflation - 1.0;
    raised.push_back(next[k]);
  }
  if (first && !raised.empty()) {
    std::vector<double> sorted = raised;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double median = sorted[sorted.size() / 2];
    for (int k = 0; k < num_devices; ++k)
      if (!c.result.plan.devices[k].served) next[k] = median;
  }
  return next;
}

// One solve with the sizes inflated by margins_, its plan on the real scenario certified into
// latest_candidate_; false (and why in stop_reason_) when it gives no such plan.
bool DeliveryLoop::solve_inflated(int solve_index, const Settings& inner) {
  const Scenario inflated = inflated_scenario(scenario_, margins_);
  SolveResult r = run_solve(inflated, inner, nullptr);
  // A solve cut by what was left of the limit makes the loop's outcome a time-limit one,
  // whichever candidate is kept.
  if (r.status == SolveStatus::TimeLimit) hit_time_limit_ = true;
  if (!has_certified_plan(r.status)) {
    stop_reason_ = "solve " + std::to_string(solve_index) + " found no certified plan (" + to_string(r.status) + ")";
    return false;
  }
  const Plan inflated_plan = r.plan;
  r.plan = plan_for_real_scenario(scenario_, std::move(r.plan));
  r.evaluation = evaluate(scenario_, r.plan);
  if (!r.evaluation.valid) {  // cannot happen (docs/ALGORITHM.md); never return such a plan
    stop_reason_ = "solve " + std::to_string(solve_index) + ": its plan does not pass the evaluator on the real scenario";
    return false;
  }
  set_summary(r.plan, r.evaluation);
  latest_candidate_ = make_candidate(solve_index, margins_, std::move(r), inflated_plan);
  return true;
}

// The uniform-margin yardstick: one solve with every size inflated alike; it is the result
// whatever it guarantees (it is measured against the loop, not a candidate of it).
void DeliveryLoop::solve_uniform_margin() {
  Settings inner = settings_;
  if (limit_ > 0) inner.time_limit_s = std::max(0.5, limit_ - elapsed() - 1.0);
  margins_.assign(scenario_.num_devices(), settings_.delivery_uniform_margin);
  if (solve_inflated(2, inner)) {
    best_ = latest_candidate_;
    stop_reason_ = "delivery_robust = false: one plan for the uniform margin, certified";
  } else {
    stop_reason_ += "; kept the nominal plan";
  }
}

// The margin loop: raise the margins of the devices below the aim and solve again, keeping
// the best candidate, until no margin changes, the solves or the time run out, or a stop.
void DeliveryLoop::margin_loop() {
  std::vector<double> next = raise_margins(best_, true);
  for (int solve_index = 2;; ++solve_index) {
    if (next == margins_) {
      stop_reason_ = "every device served reaches the aim (no margin changed)";
      break;
    }
    if (solve_index > settings_.delivery_max_solves) {
      stop_reason_ = "delivery_max_solves reached";
      break;
    }
    if (stopped()) {
      stop_reason_ = "stop requested";
      break;
    }
    // Each solve gets what is left of the limit, less a second for the simulation.
    Settings inner = settings_;
    inner.objective = Objective::MaxServed;
    inner.min_served = -1;
    if (limit_ > 0) {
      const double left = limit_ - elapsed() - 1.0;
      if (left < 0.5) {
        stop_reason_ = "time limit";
        hit_time_limit_ = true;
        break;
      }
      inner.time_limit_s = left;
    }
    margins_ = next;
    if (!solve_inflated(solve_index, inner)) break;
    if (better(latest_candidate_, best_)) best_ = latest_candidate_;
    next = raise_margins(latest_candidate_, false);
  }
}

// ---- max-throughput: the most data, at the chosen plan's served set for its sizes ----
void DeliveryLoop::max_throughput_pass() {
  Settings inner = settings_;
  inner.objective = Objective::MaxThroughput;
  inner.min_served = best_.inflated_plan.summary.served;
  inner.allow_fewer = true;
  if (limit_ > 0) inner.time_limit_s = limit_ - elapsed() - 1.0;
  const Scenario inflated = inflated_scenario(scenario_, best_.margins);
  SolveResult r = run_solve(inflated, inner, &best_.inflated_plan);
  if (!has_certified_plan(r.status)) return;
  const Plan inflated_plan = r.plan;
  r.plan = plan_for_real_scenario(scenario_, std::move(r.plan));
  r.evaluation = evaluate(scenario_, r.plan);
  if (!r.evaluation.valid) return;
  set_summary(r.plan, r.evaluation);
  Candidate c = make_candidate(static_cast<int>(candidates_json_.size()) + 1, best_.margins, std::move(r), inflated_plan);
  if (c.guaranteed >= best_.guaranteed && c.expected_mbit > best_.expected_mbit) best_ = std::move(c);
}

// The chosen candidate's result with the nominal solve's bounds (of the real scenario: no
// plan serves, so guarantees, more) and its status.
SolveResult DeliveryLoop::chosen_result(const SolveResult& nominal) const {
  const int upper_bound = nominal.upper_bound;
  SolveResult out = best_.result;
  if (settings_.objective == Objective::MaxThroughput) out.plan.objective = Objective::MaxThroughput;
  out.upper_bound = upper_bound;
  out.bound_method = nominal.bound_method;
  out.bound_s = nominal.bound_s;
  out.gap = upper_bound >= 0 ? upper_bound - out.evaluation.served : -1;
  if (settings_.objective == Objective::MaxServed || best_.solve > 1) {
    out.throughput_upper_bound_mbit = nominal.throughput_upper_bound_mbit;
    out.throughput_gap_mbit = nominal.throughput_upper_bound_mbit >= 0
                                  ? nominal.throughput_upper_bound_mbit - out.evaluation.total_throughput_bits / 1e6
                                  : -1;
  }
  // Optimal only when proven for what is maximized: a plan guaranteeing the upper bound's count.
  if (out.status == SolveStatus::Optimal && !(upper_bound >= 0 && best_.guaranteed >= upper_bound))
    out.status = SolveStatus::Converged;
  if (hit_time_limit_ && out.status != SolveStatus::Optimal) out.status = SolveStatus::TimeLimit;
  if (stopped() && has_certified_plan(out.status)) out.status = SolveStatus::Interrupted;
  return out;
}

SolveResult DeliveryLoop::run(const Plan* start) {
  // ---- The nominal plan: always a candidate ----
  Settings nominal_settings = settings_;
  if (limit_ > 0) nominal_settings.time_limit_s = settings_.delivery_robust ? 0.4 * limit_ : limit_;
  SolveResult nominal = run_solve(scenario_, nominal_settings, start);
  record_["target"] = target_;
  record_["confidence"] = "Wilson 95 % lower bound >= target";
  record_["trials"] = settings_.delivery_trials;
  record_["seed"] = settings_.delivery_seed;
  record_["rician_k"] = scenario_.rician_k;
  record_["loop_fading"] = settings_.delivery_loop_fading;
  record_["robust"] = settings_.delivery_robust;
  if (!has_certified_plan(nominal.status)) {
    stop_reason_ = "the nominal solve found no certified plan";
    return finish(nominal, "no delivery certificate");
  }

  margins_.assign(scenario_.num_devices(), 0.0);
  Plan nominal_plan = nominal.plan;
  best_ = make_candidate(1, margins_, nominal, nominal_plan);
  const int nominal_guaranteed = best_.guaranteed;
  aim_ = delivery_aim(target_, settings_.delivery_trials);
  record_["aim"] = aim_;

  if (!settings_.delivery_robust && settings_.delivery_uniform_margin > 0)
    solve_uniform_margin();
  else if (!settings_.delivery_robust)
    stop_reason_ = "delivery_robust = false: the nominal plan, certified";
  else
    margin_loop();
  if (settings_.delivery_robust && settings_.objective == Objective::MaxThroughput && best_.solve > 1 && !stopped() &&
      !(limit_ > 0 && limit_ - elapsed() < 1.5))
    max_throughput_pass();

  SolveResult out = chosen_result(nominal);
  record_["chosen"] = best_.solve;
  record_["nominal_guaranteed"] = nominal_guaranteed;
  std::ostringstream note;
  note << "delivery target " << target_ << ": " << best_.guaranteed << " guaranteed (nominal plan "
       << nominal_guaranteed << "), plan of solve " << best_.solve << " of " << candidates_json_.size() << "; "
       << stop_reason_;
  return finish(std::move(out), note.str());
}

}  // namespace

SolveResult solve_with_delivery_target(const Scenario& scenario, const Settings& settings,
                                       const ProgressCallback& progress, const Plan* start,
                                       const std::atomic<bool>* stop) {
  require_valid(settings);
  require_valid(scenario);
  if (!(settings.delivery_target > 0 && settings.delivery_target < 1))
    throw InputError({{"delivery_target", std::string("must be in (0, 1) for the delivery layer")}});
  if (static_cast<double>(scenario.num_devices()) * settings.delivery_trials > kMaxDeviceTrials)
    throw InputError({{"delivery_trials", "devices * delivery_trials must be <= 5e7 (16 bytes each in memory), got " +
                                              std::to_string(scenario.num_devices()) + " * " +
                                              std::to_string(settings.delivery_trials)}});
  if (settings.delivery_uniform_margin > 0 && settings.delivery_robust)
    throw InputError({{"delivery_uniform_margin", "applies with delivery_robust = false only (the margin loop "
                                                   "chooses its own margins), got " +
                                                       std::to_string(settings.delivery_uniform_margin)}});
  return DeliveryLoop(scenario, settings, progress, stop).run(start);
}

}  // namespace uavrelay
