// The evaluator: from a scenario and a plan alone, recomputes every constraint of docs/MODEL.md,
// every violation, the bits and cache, the throughputs, and whether the plan's claims hold.
// It is separate from every solver and trusts nothing the plan says about itself.
#pragma once

#include <string>
#include <vector>

#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay {

struct EvaluationOptions {
  // Relative tolerance on every inequality (docs/MODEL.md): lhs <= rhs passes when
  // lhs - rhs <= rel_tol * max(|rhs|, scale), scale being the constraint's natural size.
  double relative_tolerance = 1e-6;
  // Tolerance on the end points q[1] = q_I and q[N] = q_F (m).
  double endpoint_tolerance_m = 1e-3;
};

struct Violation {
  std::string constraint;  // "start-point", "end-point", "speed", "uplink-bandwidth", ...,
                           // "cache", "served-claim", see docs/EVALUATOR.md
  int slot = 0;            // 1-based slot, 0 when the constraint is not per slot
  std::string device;      // device id, empty when not per device
  double amount = 0;       // by how much it is exceeded, in the constraint's unit
  std::string message;     // a readable sentence with the numbers
};

struct DeviceEvaluation {
  std::string id;
  bool served = false;          // rawU_k[N] >= S_k and rawD_k[N] >= S_k
  bool claimed_served = false;  // the plan's claim
  double uplink_bits = 0;       // rawU_k[N], raw sum over the uplink window (not capped)
  double downlink_bits = 0;     // rawD_k[N], raw sum over the downlink window (not capped)
  double collected_bits = 0;    // U_k[N] = min(S_k, rawU_k[N])
  double delivered_bits = 0;    // D_k[N] = min(U_k[N], rawD_k[N])
  // Scenario::rate_threshold_bps met in every uplink slot (always true without a threshold);
  // else the first slot below it. Part of "served".
  bool meets_rate_threshold = true;
  int first_slot_below_threshold = 0;
};

struct Evaluation {
  bool valid = false;       // no violation at all (claims included)
  bool claims_true = false; // every declared served device is served and vice versa
  int served = 0;           // evaluated served count
  double served_throughput_bits = 0;  // sum over served k of S_k
  double total_throughput_bits = 0;   // sum over k of D_k[N]
  std::vector<double> cache_bits;     // bits held in every slot n (0-based index n-1)
  double max_cache_bits = 0;
  std::vector<DeviceEvaluation> devices;
  std::vector<Violation> violations;
};

// The plan's shape must match the scenario (else InputError, see check_plan_shape).
Evaluation evaluate(const Scenario& scenario, const Plan& plan, const EvaluationOptions& options = {});

// Human-readable report, and the JSON object of `uavrelay evaluate --json`.
std::string evaluation_report(const Scenario& scenario, const Evaluation& evaluation);
std::string evaluation_to_json_text(const Evaluation& evaluation);

}  // namespace uavrelay
