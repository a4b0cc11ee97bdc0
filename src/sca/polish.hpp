// The polish after SCA (docs/ALGORITHM.md, "Polish"): with the trajectory of a certified plan
// fixed, the resource allocation is re-solved as a MILP over the served indicators and the
// bits of every link, and the plan it describes is kept when the evaluator certifies it and it
// is better. Why: at a fixed trajectory the uplink rates are linear in the shares (the device
// sends at P_k) and a downlink slot given to one device is linear in its share, so the MILP
// sees the served-set choice that the SCA's penalty only approaches. The MILP shares a
// downlink slot by time, which the rate model does not allow exactly (a split slot loses a
// little, the noise being that of the whole band): its plan is an estimate until evaluated,
// and a device left short by a split asks for the shortfall in the next round. Private.
#pragma once

#include <string>

#include "uavrelay/evaluate.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"
#include "uavrelay/solve.hpp"

namespace uavrelay::sca {

struct PolishResult {
  bool improved = false;   // `plan` is certified and better than the given plan
  Plan plan;               // claims = the evaluator's served set
  Evaluation evaluation;   // of `plan`
  // The first MILP was solved to optimality: with downlink slots shared by time, nothing better
  // exists at this trajectory and power profile (the plan may still fall short of it).
  bool milp_optimal = false;
  std::string note;           // what improved, for the solve's message (empty when nothing did)
};

// Polishes `plan` (certified: `evaluation` valid) for settings.objective: max-served keeps the
// plan with more served devices (ties: more throughput); max-throughput keeps the plan with
// more total throughput among those serving at least max(min_served, the plan's count).
// In FD each slot keeps the plan's downlink power total where an uplink can hear it (its
// interference), and uses P_U elsewhere. `time_limit_s` (> 0) bounds the whole polish.
PolishResult polish_resources(const Scenario& scenario, const Settings& settings, const Plan& plan,
                              const Evaluation& evaluation, int min_served, double time_limit_s);

}  // namespace uavrelay::sca
