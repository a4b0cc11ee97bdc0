// The evaluator's tolerances (docs/MODEL.md, docs/EVALUATOR.md) for the code that must agree
// with the evaluator without calling it: the upper bound loosens every budget by them, the
// fading simulation and the mission view decide "served" by them. Their values are stated once,
// as the defaults of EvaluationOptions.
#pragma once

#include "uavrelay/evaluate.hpp"

namespace uavrelay::evaluator_tolerance {

// Relative tolerance on every inequality: lhs <= rhs passes when
// lhs - rhs <= kRelative * max(|rhs|, scale), scale being the constraint's natural size.
constexpr double kRelative = EvaluationOptions{}.relative_tolerance;
// Tolerance on the end points q[1] = q_I and q[N] = q_F (m).
constexpr double kEndpointM = EvaluationOptions{}.endpoint_tolerance_m;
// The natural scale of a number of bits is at least 1 bit, so that a tiny S_k keeps a tolerance.
constexpr double kMinBitsScale = 1.0;

}  // namespace uavrelay::evaluator_tolerance
