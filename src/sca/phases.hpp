// The two SCA phases (docs/ALGORITHM.md): max-served (Algorithm 1 / 2, the penalized
// relaxation) and max-throughput (Algorithm 3 / 4, from a certified start), each a loop of
// Engine::iterate to its stopping rule. Private.
#pragma once

#include <string>

#include "sca/formulation.hpp"
#include "uavrelay/solve.hpp"

namespace uavrelay::sca {

class Engine;

struct PhaseResult {
  SolveStatus status = SolveStatus::IterationLimit;
  std::string message;
  Iterate point;
};

// Algorithm 1 / 2: the penalized relaxation (P11) solved by SCA from Psi^(0).
PhaseResult max_served_loop(Engine& engine);

// Algorithm 3 / 4 from a certified start: (P2a) / (P5) by SCA (the link assignment before each
// step), until the objective is stationary; at least `min_served` stay served (sum lambda).
PhaseResult max_throughput_loop(Engine& engine, const Iterate& start, int min_served);

}  // namespace uavrelay::sca
