// The floor under every solve: the straight line q_I -> q_F with equal shares of bandwidth
// and power (docs/MODEL.md "Equal shares"), certified by the evaluator. `solve` never returns
// fewer served devices than this plan (issue 12): SCA can fail on badly scaled scenarios (an
// end point reachable only at exactly full speed, a device 1e15 m away, 200 dBm powers) that
// the straight line handles trivially. Private to the library.
#pragma once

#include <limits>

#include "uavrelay/evaluate.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay::sca {

struct FloorPlan {
  bool ok = false;        // a certified plan was found (its claims pass the evaluator)
  Plan plan;              // claims = the devices it serves; the others get nothing
  Evaluation evaluation;  // the evaluator's verdict on `plan` (valid when ok)
};

// The best certified straight-line equal-share plan, by served count then total throughput.
// Two share rules are tried: docs/MODEL.md's 1/K and P_U/K, and, per slot, an equal share among
// the devices still planned for whose window holds the slot. For each, the evaluator decides
// whom the plan serves; the devices it does not serve get nothing, the weakest half of them
// are dropped and the rest re-shared, greedily, until the evaluator certifies the claim set
// (a cache overflow drops the largest served devices, 1, 2, 4, ...). O(K N log K)
// evaluator work.
// `time_left_s` bounds the time spent on the per-slot rule beyond its first round (the
// 1/K rule, the guarantee, always runs in full: a few evaluations). `per_slot` false keeps to
// the 1/K rule, whose plans are also plans of the fixed-resources benchmark (BFD2/BHD2).
FloorPlan straight_line_floor(const Scenario& scenario, Duplex duplex,
                              double time_left_s = std::numeric_limits<double>::infinity(),
                              bool per_slot = true);

}  // namespace uavrelay::sca
