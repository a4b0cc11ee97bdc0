// The max-served and max-throughput phases (phases.hpp).
#include "sca/phases.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "sca/engine.hpp"

namespace uavrelay::sca {

namespace {

// A subproblem without a usable point ended by the time (or the stop flag): the phase ends on
// time, not on a failure. The backend stops a Newton step short of the deadline it predicts
// the step would overrun, so the budget itself may not have expired yet.
bool stopped_by_time(const Engine& engine, const Engine::Step& step) {
  return engine.out_of_time() || step.solution.outcome == SubproblemOutcome::TimeLimit;
}

}  // namespace

// Algorithm 1 / 2: the penalized relaxation (P11) solved by SCA from Psi^(0) (or a given plan).
PhaseResult max_served_loop(Engine& engine) {
  const Settings& settings = engine.settings();
  const std::vector<bool>& active = engine.servable();
  PhaseResult result;
  Iterate point = engine.max_served_start(active);
  bool penalized = settings.relaxation_iterations == 0;
  double mu = penalized ? settings.penalty_initial : 0.0;
  double previous = -std::numeric_limits<double>::infinity();
  PrimalDual warm;
  int relax_iterations = 0;
  for (int it = 1; it <= settings.max_iterations; ++it) {
    if (engine.out_of_time()) {
      result.status = SolveStatus::TimeLimit;
      result.message = engine.stop_reason() + " after " + std::to_string(it - 1) + " SCA iterations";
      break;
    }
    SubproblemSpec spec = engine.base_spec(active);
    spec.goal = Goal::ServedPenalized;
    spec.mu = mu;
    Engine::Step step = engine.iterate(spec, point, penalized ? "penalty" : "relax", &warm);
    if (!step.ok) {
      result.status = stopped_by_time(engine, step) ? SolveStatus::TimeLimit : SolveStatus::SubproblemFailed;
      result.message = "subproblem: " + step.solution.status + " at SCA iteration " + std::to_string(it);
      break;
    }
    point = step.next;
    const double objective = engine.phase_objective(spec, point);
    const double change = std::abs(objective - previous) / std::max(1.0, std::abs(objective));
    previous = objective;
    bool binary = true;
    for (std::size_t k = 0; k < point.lambda.size(); ++k)
      if (active[k]) binary = binary && std::min(point.lambda[k], 1.0 - point.lambda[k]) < settings.binary_tolerance;
    // A binary point serving as many as the upper bound cannot be improved on (docs/BOUND.md).
    if (binary && engine.served_target() >= 0) {
      int rounded = 0;
      for (std::size_t k = 0; k < point.lambda.size(); ++k) rounded += active[k] && point.lambda[k] >= 0.5;
      if (rounded >= engine.served_target()) {
        result.status = SolveStatus::Converged;
        result.message = "reached the upper bound (" + std::to_string(rounded) + " served) after " +
                         std::to_string(it) + " SCA iterations";
        break;
      }
    }
    // A binary, stationary point needs no more penalty: the relaxation is tight there (Remark 1).
    if (binary && change < settings.objective_tolerance) {
      result.status = SolveStatus::Converged;
      result.message = "converged after " + std::to_string(it) + " SCA iterations";
      break;
    }
    if (!penalized) {
      ++relax_iterations;
      if (relax_iterations >= settings.relaxation_iterations || change < settings.objective_tolerance) {
        penalized = true;
        mu = settings.penalty_initial;
        previous = -std::numeric_limits<double>::infinity();
      }
      continue;
    }
    // Stationary at the final penalty but not binary: the penalty cannot make these devices
    // binary here (their bits are capped by the rest of the plan); certification rounds them.
    const bool schedule_done = mu >= settings.penalty_max || settings.penalty_growth == 1.0;
    if (schedule_done && change < settings.objective_tolerance) {
      int fractional = 0;
      for (std::size_t k = 0; k < point.lambda.size(); ++k)
        if (active[k] && std::min(point.lambda[k], 1.0 - point.lambda[k]) >= settings.binary_tolerance) ++fractional;
      result.status = SolveStatus::Converged;
      result.message = "converged after " + std::to_string(it) + " SCA iterations (" + std::to_string(fractional) +
                       " lambda fractional)";
      break;
    }
    mu = std::min(settings.penalty_max, mu * settings.penalty_growth);
  }
  if (result.message.empty()) result.message = "iteration limit (" + std::to_string(settings.max_iterations) + ") reached";
  result.point = point;
  return result;
}

// Algorithm 3 / 4 from a certified start: (P2a) / (P5) by SCA, then certification.
PhaseResult max_throughput_loop(Engine& engine, const Iterate& start, int min_served) {
  const Settings& settings = engine.settings();
  const std::vector<bool>& active = engine.servable();
  PhaseResult result;
  Iterate point = start;
  double previous = -std::numeric_limits<double>::infinity();
  PrimalDual warm;
  // With the resources fixed (BFD2/BHD2) there is nothing to assign.
  const bool assign = settings.throughput_assignment && settings.method != Method::FixedResources;
  for (int it = 1; it <= settings.throughput_max_iterations; ++it) {
    if (engine.out_of_time()) {
      result.status = SolveStatus::TimeLimit;
      result.message = engine.stop_reason() + " in the throughput phase";
      break;
    }
    SubproblemSpec spec = engine.base_spec(active);
    spec.goal = Goal::ThroughputPenalized;
    spec.mu = settings.penalty_initial;
    // Sum lambda >= N - 1/2: with lambda <= 1, "= N" would leave (P3:b) no interior when N
    // equals the number of servable devices; certification then requires the exact set.
    spec.min_served = std::max(0.0, min_served - 0.5);
    if (it == 1) {
      // BFD2/BHD2 fix every device's shares at 1/K (a, and p2 = P_U / K). A certified plan gives
      // its unserved devices nothing, and with their shares fixed at zero the downlink bound
      // (35) at zero power is negative while Phi >= 0: the subproblem had no feasible point
      // (every BFD2/BHD2 max-throughput run ended subproblem-failed). Partial deliveries count
      // here, so every servable device gets its equal shares back.
      if (settings.method == Method::FixedResources) {
        const Iterate shares = engine.initial_point(active);
        point.a1 = shares.a1;
        point.a2 = shares.a2;
        point.p2 = shares.p2;
      }
      point = engine.tighten(point, spec);
    }
    // Assign: the links of this trajectory as an LP with whole downlink slots; its point is the
    // expansion point when it is better for the true objective and keeps enough served.
    if (assign) {
      Stopwatch watch;
      Iterate assigned;
      bool accepted = false;
      std::vector<bool> keep(point.lambda.size(), false);  // the devices the point serves
      for (std::size_t k = 0; k < keep.size(); ++k) keep[k] = active[k] && point.lambda[k] >= 0.5;
      if (engine.assign_links(spec, point, keep, assigned)) {
        const double lambda_sum = std::accumulate(assigned.lambda.begin(), assigned.lambda.end(), 0.0);
        const double now = engine.phase_objective(spec, point);
        accepted = lambda_sum >= spec.min_served &&
                   engine.phase_objective(spec, assigned) > now + 1e-9 * std::max(1.0, std::abs(now));
        if (accepted) point = std::move(assigned);
      }
      engine.record_assignment(watch.seconds(), accepted);
    }
    Engine::Step step = engine.iterate(spec, point, "throughput", &warm);
    if (!step.ok) {
      result.status = stopped_by_time(engine, step) ? SolveStatus::TimeLimit : SolveStatus::SubproblemFailed;
      result.message = "subproblem: " + step.solution.status + " in the throughput phase";
      break;
    }
    point = step.next;
    const double objective = engine.phase_objective(spec, point);
    const double change = std::abs(objective - previous) / std::max(1.0, std::abs(objective));
    previous = objective;
    if (change < settings.objective_tolerance) {
      result.status = SolveStatus::Converged;
      result.message = "converged after " + std::to_string(it) + " throughput iterations";
      break;
    }
  }
  if (result.message.empty()) result.message = "iteration limit reached in the throughput phase";
  result.point = point;
  return result;
}

}  // namespace uavrelay::sca
