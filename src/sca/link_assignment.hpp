// The link assignment of the max-throughput phase (docs/ALGORITHM.md, "Link assignment"): for
// the trajectory of an SCA point, the uplink shares and the downlink slots are re-solved as a
// linear program. Why: under docs/MODEL.md every device's downlink goes to the same gateway
// with the noise of the whole band, so in one slot sum_k a2 log2(1 + c p2) is largest when one
// device takes the slot (a2 = p2 = 1); the difference-of-convex steps of (44) move an
// allocation split between devices towards such a vertex only a little per iteration. In the
// LP a slot is shared by time (rate linear in the share), which only the cache sees; each
// device's bits are then packed into whole consecutive slots, a slot where one device ends and
// the next begins being split so that the first loses nothing.
#pragma once

#include <vector>

#include "sca/formulation.hpp"

namespace uavrelay::sca {

struct LinkAssignment {
  bool ok = false;       // false: the LP found nothing (infeasible, or out of time)
  Iterate point;         // same trajectory; a1, a2, p2, r1, r2 exact; lambda = 1 (for tighten() to lower)
  double lp_mbit = 0;    // the LP's objective: sum_k min(S_k, Y_k) with time-shared slots
};

// `point` must be exact (Engine::tighten). The devices of `keep_served` need
// S_k (1 + served_margin) delivered (and the rate threshold in every uplink slot). Per slot the
// downlink power total stays that of `point` where an uplink can be interfered with (FD), and
// is P_U elsewhere. `time_limit_s` bounds the LP.
LinkAssignment assign_links(const ScaledProblem& problem, const SubproblemSpec& spec, const Iterate& point,
                            const std::vector<bool>& keep_served, double time_limit_s);

}  // namespace uavrelay::sca
