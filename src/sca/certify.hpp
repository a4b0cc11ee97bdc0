// Certification (docs/ALGORITHM.md): the plan a point describes (extract_plan), the served set
// fixed and re-solved until the evaluator passes the plan (certify_once, certify), and the
// straight-line floor under every answer. Points are made exact by exact_point.hpp. Private.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "sca/budget.hpp"
#include "sca/exact_point.hpp"
#include "sca/formulation.hpp"
#include "uavrelay/evaluate.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/solve.hpp"

namespace uavrelay::sca {

class Engine;

// The plan a point describes for the devices in `keep` (the others get nothing); `claimed`
// are the devices it claims to serve. Unless the resources are fixed, bandwidth is trimmed so
// that the true rates equal the modeled ones: the bits the plan really collects are then
// exactly those the cache bound counted.
Plan extract_plan(const Scenario& scenario, const Settings& settings, const ScaledProblem& problem, const Iterate& x,
                  const std::vector<bool>& keep, const std::vector<bool>& claimed);

struct Certified {
  bool ok = false;
  Plan plan;
  Evaluation evaluation;
  Iterate point;
  std::string message;
};

// One certification attempt: fix the served set, re-solve (max-min of delivered/needed over
// the set, and in max-throughput also the delivered bits of everybody) until every device of
// the set gets S_k (1 + margin), then extract the plan and have the evaluator check it.
// `x` returns the last point reached (for choosing whom to drop).
Certified certify_once(Engine& engine, const Iterate& start, const std::vector<bool>& set, bool throughput,
                       Iterate& x);

// Certification of a rounded SCA point: the devices whose lambda is (nearly) 1 first,
// dropping the weakest until the evaluator passes the plan; then, one at a time in order of
// lambda, the devices the relaxation left fractional, each kept only if it can be certified.
// `forced_set` (optional) replaces the rounding.
Certified certify(Engine& engine, const Iterate& point, bool throughput, std::ostringstream& notes,
                  const std::vector<bool>* forced_set = nullptr);

// The devices a point serves when rounded (lambda >= 1/2), among `active`.
std::vector<bool> rounded_set(const Iterate& x, const std::vector<bool>& active);

// The guarantee of floor.hpp: a certified SCA plan that serves fewer than the straight-line
// equal-share plan is replaced by it (`notes` says so); so is a failed certification. The
// floor's refinement gets what is left of `budget`.
void keep_above_floor(const Scenario& scenario, const Settings& settings, Certified& served,
                      std::ostringstream& notes, const Budget& budget);

}  // namespace uavrelay::sca
