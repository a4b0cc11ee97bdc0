// An SCA point made exact, so that its true objective can be compared and certified: used by
// every SCA iteration (engine.hpp) and by certification (certify.hpp). Private.
#pragma once

#include "sca/formulation.hpp"

namespace uavrelay::sca {

// Brings a subproblem's solution back onto a point where every approximation is exact:
// bounds and budgets clipped, rates no larger than the true a * Phi, bits consistent
// (Y <= X), lambda and the ratio no larger than the bits support.
Iterate tighten(const ScaledProblem& problem, Iterate x, const SubproblemSpec& spec);

}  // namespace uavrelay::sca
