// The paper's Algorithm 1 (FD) / 2 (HD) for max-served and Algorithm 3 / 4 for max-throughput,
// as one sequence: the upper bound, the max-served phase and its certification, the floor,
// then the max-throughput phase and its certification. The parts: engine.hpp (one SCA
// iteration), phases.hpp (the loops), certify.hpp (plans the evaluator passes),
// subproblem_solver.hpp (the backends), budget.hpp (the shares of the time limit).
#include <algorithm>
#include <sstream>

#include "sca/budget.hpp"
#include "sca/certify.hpp"
#include "sca/engine.hpp"
#include "sca/keep_out.hpp"
#include "sca/phases.hpp"
#include "sca/polish.hpp"
#include "uavrelay/bound.hpp"
#include "uavrelay/robust.hpp"
#include "uavrelay/solve.hpp"

namespace uavrelay {

namespace {

using namespace sca;

void finish(SolveResult& result, Engine& engine, double seconds) {
  while (result.message.size() >= 2 && result.message.compare(result.message.size() - 2, 2, "; ") == 0)
    result.message.resize(result.message.size() - 2);
  if (engine.stop_requested() && has_certified_plan(result.status)) {
    result.status = SolveStatus::Interrupted;
    if (result.message.find("stop requested") == std::string::npos) result.message = "stop requested; " + result.message;
  }
  result.history = engine.history();
  result.sca_iterations = static_cast<int>(result.history.size());
  result.subproblem_iterations = engine.subproblem_iterations();
  result.solve_s = seconds;
  result.plan.summary.served = result.evaluation.served;
  result.plan.summary.served_throughput_mbit = result.evaluation.served_throughput_bits / 1e6;
  result.plan.summary.total_throughput_mbit = result.evaluation.total_throughput_bits / 1e6;
  result.plan.summary.solve_s = seconds;
  result.plan.summary.iterations = result.sca_iterations;
}

// The start of max-throughput given by the caller, checked by the evaluator.
Certified given_start(Engine& engine, const Plan& start, PhaseResult& phase) {
  const Scenario& scenario = engine.scenario();
  Certified served;
  check_plan_shape(scenario, start);
  served.evaluation = evaluate(scenario, start);
  if (!served.evaluation.valid)
    throw InputError({{"start", "the start plan does not pass the evaluator: " +
                                    (served.evaluation.violations.empty() ? std::string("?")
                                                                          : served.evaluation.violations.front().message)}});
  served.ok = true;
  served.plan = start;
  served.point = engine.point_from_plan(start);
  phase.status = SolveStatus::Converged;
  phase.message = "started from the given plan";
  return served;
}

// Algorithm 1 / 2 and its certification, never below the straight-line floor; each part within
// its share of the time limit (budget.hpp, time_share).
Certified max_served_stage(Engine& engine, std::ostringstream& notes, PhaseResult& phase) {
  const Settings& settings = engine.settings();
  const bool then_throughput = settings.objective == Objective::MaxThroughput;
  engine.set_phase_share(then_throughput ? time_share::kMaxServedBeforeThroughput : time_share::kMaxServed);
  phase = max_served_loop(engine);
  engine.set_phase_share(then_throughput ? time_share::kMaxServedCertificationBeforeThroughput
                                         : time_share::kMaxServedCertification);
  Certified served = certify(engine, phase.point, false, notes);
  // Beside other UAVs the straight line is a floor only where it keeps clear of them.
  const KeepOutRequest* keep_out = engine.keep_out();
  if (keep_out == nullptr || clears_keep_outs(*keep_out, engine.scenario(), straight_line(engine.scenario())))
    keep_above_floor(engine.scenario(), settings, served, notes, engine.budget());
  if (served.ok) served.point = engine.point_from_plan(served.plan);
  return served;
}

// Algorithm 3 / 4 from the certified max-served plan, and its certification; the start is kept
// when the throughput plan is not better.
Certified max_throughput_stage(Engine& engine, const Certified& served, int required, std::ostringstream& notes,
                               PhaseResult& throughput) {
  const Scenario& scenario = engine.scenario();
  engine.set_phase_share(time_share::kThroughput);
  throughput = max_throughput_loop(engine, served.point, required);
  engine.set_phase_share(time_share::kThroughputCertification);
  std::vector<bool> set = rounded_set(throughput.point, engine.servable());
  if (std::count(set.begin(), set.end(), true) < required) {
    set.assign(scenario.num_devices(), false);
    for (int k = 0; k < scenario.num_devices(); ++k) set[k] = served.evaluation.devices[k].served;
    notes << "throughput phase rounded to fewer than " << required << " served: kept the start's set; ";
  }
  Certified best = certify(engine, throughput.point, true, notes, &set);
  if (!best.ok || best.evaluation.served < required ||
      best.evaluation.total_throughput_bits < served.evaluation.total_throughput_bits) {
    notes << "the throughput plan was not better than its max-served start: kept the start; ";
    best = served;
  }
  best.plan.objective = Objective::MaxThroughput;
  best.evaluation = evaluate(scenario, best.plan);
  return best;
}

// The served count max-throughput must keep: Settings::min_served, else the count found; -1
// when it cannot be met (the result says why), unless allow_fewer.
int required_served(const Scenario& scenario, const Settings& settings, int found, std::ostringstream& notes,
                    SolveResult& result) {
  const int required = settings.min_served >= 0 ? settings.min_served : found;
  if (required <= found) return required;
  std::ostringstream msg;
  msg << "cannot serve " << required << " devices"
      << (required > scenario.num_devices() ? " (the scenario has only " + std::to_string(scenario.num_devices()) + ")" : "")
      << "; the best found serves " << found;
  if (!settings.allow_fewer) {
    result.status = SolveStatus::TooFewServed;
    result.message = msg.str();
    result.min_served = required;
    return -1;
  }
  notes << msg.str() << " (allow_fewer: planning for " << found << "); ";
  return found;
}

// The polish (polish.hpp) of a certified plan, within what is left of the time limit: `best` is
// replaced when the polished plan is certified and better. Not for fixed-resources (BFD2/BHD2:
// its resources are the benchmark), nor once max-served has reached the upper bound.
void polish_stage(Engine& engine, Certified& best, int min_served, std::ostringstream& notes) {
  const Settings& settings = engine.settings();
  if (!settings.polish || !best.ok || settings.method == Method::FixedResources || engine.stop_requested()) return;
  if (settings.objective == Objective::MaxServed && engine.served_target() >= 0 &&
      best.evaluation.served >= engine.served_target())
    return;
  const Budget& budget = engine.budget();
  const double left = budget.limited() ? budget.child(time_share::kPolish).time_left() : time_share::kPolishCap_s;
  const double time_s = std::min(left, time_share::kPolishCap_s);
  if (time_s < time_share::kPolishMin_s) return;
  PolishResult polished = polish_resources(engine.scenario(), settings, best.plan, best.evaluation, min_served, time_s);
  if (!polished.improved) return;
  notes << polished.note << "; ";
  best.plan = std::move(polished.plan);
  best.evaluation = std::move(polished.evaluation);
}

std::string with_notes(const std::string& message, const std::ostringstream& notes) {
  return message + (notes.str().empty() ? "" : "; " + notes.str());
}

// solve() without the bound, on valid input: the outer loops and certification, stopping
// max-served early at `served_target` (-1 = none).
SolveResult solve_to_target(const Scenario& scenario, const Settings& settings, const ProgressCallback& progress,
                            const Plan* start, const std::atomic<bool>* stop, int served_target,
                            const KeepOutRequest* keep_out = nullptr) {
  SolveResult result;
  Engine engine(scenario, settings, progress, stop, keep_out);
  engine.set_served_target(settings.objective == Objective::MaxServed ? served_target : -1);
  std::ostringstream notes;

  // ---- max-served (Algorithm 1 / 2), or the given start of max-throughput ----
  PhaseResult phase;
  const bool given = settings.objective == Objective::MaxThroughput && start != nullptr;
  Certified served = given ? given_start(engine, *start, phase) : max_served_stage(engine, notes, phase);
  if (settings.objective == Objective::MaxServed) polish_stage(engine, served, 0, notes);
  if (!served.ok) {
    result.status = SolveStatus::CertificationFailed;
    result.message = served.message + "; " + notes.str();
  } else if (settings.objective == Objective::MaxServed) {
    result.status = phase.status;
    result.message = with_notes(phase.message + "; certified " + std::to_string(served.evaluation.served) + " served", notes);
    result.plan = std::move(served.plan);
    result.evaluation = std::move(served.evaluation);
    result.min_served = result.evaluation.served;
  } else {
    // ---- max-throughput (Algorithm 3 / 4) ----
    result.start_total_throughput_mbit = served.evaluation.total_throughput_bits / 1e6;
    const int required = required_served(scenario, settings, served.evaluation.served, notes, result);
    double all_data_bits = 0;
    for (const Device& d : scenario.devices) all_data_bits += d.data_bits;
    if (required < 0) {
      // TooFewServed: result says why.
    } else if (served.evaluation.total_throughput_bits >= all_data_bits * (1.0 - 1e-9)) {
      // Every bit of every device already arrives: no plan can deliver more.
      result.min_served = required;
      result.status = phase.status;
      result.message = phase.message + "; the max-served start already delivers all data of every device";
      result.plan = std::move(served.plan);
      result.plan.objective = Objective::MaxThroughput;
      result.evaluation = evaluate(scenario, result.plan);
    } else {
      result.min_served = required;
      PhaseResult throughput;
      Certified best = max_throughput_stage(engine, served, required, notes, throughput);
      polish_stage(engine, best, required, notes);
      result.status = throughput.status;
      result.message = with_notes(throughput.message + "; " + std::to_string(best.evaluation.served) +
                                      " served (at least " + std::to_string(required) + "), total " +
                                      std::to_string(best.evaluation.total_throughput_bits / 1e6) + " Mbit (start " +
                                      std::to_string(result.start_total_throughput_mbit) + ")",
                                  notes);
      result.plan = std::move(best.plan);
      result.evaluation = std::move(best.evaluation);
    }
  }
  finish(result, engine, engine.elapsed());
  return result;
}

}  // namespace

namespace sca {

SolveResult solve_keeping_out(const Scenario& scenario, const Settings& settings, const KeepOutRequest& request,
                              const ProgressCallback& progress, const std::atomic<bool>* stop) {
  require_valid(settings);
  if (settings.delivery_target > 0)
    throw InputError({{"delivery_target", std::string("is not available beside other UAVs (the joint fleet method)")}});
  require_valid(scenario);
  if (!request.start_trajectory_m.empty() &&
      request.start_trajectory_m.size() != static_cast<std::size_t>(scenario.slots))
    throw InputError({{"keep_out.start_trajectory_m", std::string("must have one point per slot")}});
  if (request.start_plan != nullptr) {
    check_plan_shape(scenario, *request.start_plan);
    if (!evaluate(scenario, *request.start_plan).valid)
      throw InputError({{"keep_out.start_plan", std::string("does not pass the evaluator")}});
  }
  return solve_to_target(scenario, settings, progress, nullptr, stop, request.served_target, &request);
}

}  // namespace sca

// Max-throughput is optimal when the certified total is within this relative gap of the bound.
constexpr double kThroughputOptimalTolerance = 1e-5;

SolveResult solve(const Scenario& scenario, const Settings& settings, const ProgressCallback& progress,
                  const Plan* start, const std::atomic<bool>* stop) {
  // Bad input of any kind: InputError (solve.hpp), checked once here.
  require_valid(settings);
  // A delivery target is a layer around this nominal solve (src/robust), which it calls back.
  if (settings.delivery_target > 0) return solve_with_delivery_target(scenario, settings, progress, start, stop);
  require_valid(scenario);
  if (!settings.compute_bound) return solve_to_target(scenario, settings, progress, start, stop, -1);
  // The bound first: its share of the time limit (budget.hpp), and its time counts against it.
  BoundSettings bound_settings;
  if (settings.time_limit_s > 0)
    bound_settings.time_limit_s = std::min(bound_settings.time_limit_s, time_share::kBound * settings.time_limit_s);
  bound_settings.throughput = settings.objective == Objective::MaxThroughput;
  const BoundResult upper = bound(scenario, settings.duplex, bound_settings);
  Settings rest = settings;
  if (settings.time_limit_s > 0)
    rest.time_limit_s = std::max(time_share::kAfterBoundMin_s, settings.time_limit_s - upper.seconds);
  // Ctrl-C during the bound (passed on to the caller's handler, docs/BOUND.md) stops the solve.
  const std::atomic<bool> interrupted_in_bound{true};
  SolveResult result =
      solve_to_target(scenario, rest, progress, start, upper.interrupted ? &interrupted_in_bound : stop, upper.upper_bound);
  result.upper_bound = upper.upper_bound;
  result.bound_method = upper.method;
  result.bound_s = upper.seconds;
  result.solve_s += upper.seconds;
  result.plan.summary.solve_s = result.solve_s;
  if (has_certified_plan(result.status)) {
    result.gap = upper.upper_bound - result.evaluation.served;
    if (settings.objective == Objective::MaxServed && result.gap <= 0) {
      result.status = SolveStatus::Optimal;
      result.message += "; optimal: the certified plan serves the upper bound (" + upper.method + ")";
    }
  }
  if (settings.objective == Objective::MaxThroughput) {
    result.throughput_upper_bound_mbit = upper.throughput_upper_bound_mbit;
    if (has_certified_plan(result.status)) {
      result.throughput_gap_mbit = upper.throughput_upper_bound_mbit - result.evaluation.total_throughput_bits / 1e6;
      // No plan delivers more, so the phase's own stopping rule (or limit) no longer matters.
      // The bound carries the evaluator's tolerance allowance (2e-6 relative), hence 1e-5.
      if (result.throughput_gap_mbit <= kThroughputOptimalTolerance * std::max(1.0, upper.throughput_upper_bound_mbit)) {
        result.status = SolveStatus::Optimal;
        result.message += "; optimal: the certified plan delivers the throughput upper bound (" +
                          upper.throughput_method + ")";
      }
    }
  }
  return result;
}

}  // namespace uavrelay
