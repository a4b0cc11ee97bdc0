// The evaluator of docs/MODEL.md: from a scenario and a plan alone it recomputes the rates, the
// bits, the cache and every constraint ("Constraints every plan must meet" 1-5), records every
// violation, and decides which devices are served. It shares nothing with the solvers except
// the rate model (channel.hpp). Constraint names and tolerances: docs/EVALUATOR.md.
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "evaluate/device_bits.hpp"
#include "evaluate/tolerance.hpp"
#include "evaluate/violation_list.hpp"
#include "uavrelay/channel.hpp"
#include "uavrelay/evaluate.hpp"

namespace uavrelay {

namespace {

constexpr double kBitsPerMbit = 1e6;
// Natural scales of the inequalities whose right-hand side may be 0 or tiny: a bandwidth
// fraction is of size 1, a distance at least 1 m, a number of bits at least 1 bit.
constexpr double kBandwidthScale = 1.0;
constexpr double kMinDistanceScaleM = 1.0;
using evaluator_tolerance::kMinBitsScale;

std::string format(const char* pattern, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* pattern, ...) {
  char buffer[256];
  va_list args, args_again;
  va_start(args, pattern);
  va_copy(args_again, args);
  const int length = std::vsnprintf(buffer, sizeof buffer, pattern, args);
  va_end(args);
  std::string text;
  if (length >= 0 && static_cast<std::size_t>(length) < sizeof buffer) {
    text.assign(buffer, length);
  } else if (length >= 0) {  // long device ids: format again into a buffer of the right size
    text.resize(length + 1);
    std::vsnprintf(&text[0], text.size(), pattern, args_again);
    text.resize(length);
  }
  va_end(args_again);
  return text;
}

double mbit(double bits) { return bits / kBitsPerMbit; }

// lhs <= rhs passes when lhs - rhs <= rel_tol * max(|rhs|, scale) (docs/MODEL.md: relative 1e-6).
struct Tolerance {
  double relative;
  double allowed_excess(double rhs, double scale) const { return relative * std::max(std::fabs(rhs), scale); }
  bool exceeds(double lhs, double rhs, double scale) const { return lhs - rhs > allowed_excess(rhs, scale); }
};

class ViolationLog {
 public:
  explicit ViolationLog(std::vector<Violation>& out) : out_(out) {}
  void add(const char* constraint, int slot, const std::string& device, double amount, std::string message) {
    out_.push_back({constraint, slot, device, amount, std::move(message)});
  }

 private:
  std::vector<Violation>& out_;
};

// ---- Constraint 1: end points and speed ----

void check_end_point(const char* constraint, const char* point_name, int slot, Vec2 planned, Vec2 required,
                     const char* required_name, double tolerance_m, ViolationLog& log) {
  const double distance = std::hypot(planned.x - required.x, planned.y - required.y);
  if (distance <= tolerance_m) return;
  log.add(constraint, slot, "", distance,
          format("%s = (%.9g, %.9g) m is %.9g m from %s = (%.9g, %.9g) m (tolerance %.3g m)", point_name, planned.x,
                 planned.y, distance, required_name, required.x, required.y, tolerance_m));
}

void check_trajectory(const Scenario& scenario, const Plan& plan, const EvaluationOptions& options,
                      const Tolerance& tolerance, ViolationLog& log) {
  const auto& q = plan.trajectory_m;
  const int slots = scenario.slots;
  if (slots == 0) return;
  check_end_point("start-point", "q[1]", 1, q.front(), scenario.start_m, "q_I", options.endpoint_tolerance_m, log);
  check_end_point("end-point", "q[N]", slots, q.back(), scenario.end_m, "q_F", options.endpoint_tolerance_m, log);
  const double max_step_m = scenario.max_speed_mps * scenario.slot_s;  // V * delta, paper (1)
  for (int slot = 2; slot <= slots; ++slot) {
    const Vec2 from = q[slot - 2], to = q[slot - 1];
    const double step = std::hypot(to.x - from.x, to.y - from.y);
    if (!tolerance.exceeds(step, max_step_m, kMinDistanceScaleM)) continue;
    log.add("speed", slot, "", step - max_step_m,
            format("slot %d: the UAV moves %.9g m from q[%d] to q[%d], more than V*delta = %.9g m by %.3g m", slot,
                   step, slot - 1, slot, max_step_m, step - max_step_m));
  }
}

// ---- Constraints 2 and 3: ranges of every entry, sums over the devices of every slot ----

// The bounds of one decision variable x[k][n] of one device: x >= 0 and, when it has one,
// x <= cap. The tolerance scale of "x >= 0" is the size of x (1 for a fraction, P_k or P_U for a
// power); that of "x <= cap" is the cap.
struct EntryBounds {
  const char* below_zero_constraint;
  const char* above_cap_constraint;  // nullptr: no per-entry cap
  const char* symbol;                // "a1", "p1", ...
  const char* unit;                  // "" or " W"
  double zero_scale;
  double cap = 0;
  const char* cap_name = "";
};

void check_entries(const EntryBounds& bounds, const std::vector<double>& values, const std::string& device,
                   const Tolerance& tolerance, ViolationLog& log) {
  // Limits with their tolerance, computed once: the loop is a plain comparison.
  const double lowest = -tolerance.allowed_excess(0.0, bounds.zero_scale);
  const double highest = bounds.above_cap_constraint ? bounds.cap + tolerance.allowed_excess(bounds.cap, bounds.cap)
                                                     : std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < values.size(); ++n) {
    const double value = values[n];
    if (value >= lowest && value <= highest) continue;
    const int slot = static_cast<int>(n) + 1;
    if (value < lowest) {
      log.add(bounds.below_zero_constraint, slot, device, -value,
              format("device %s, slot %d: %s = %.9g%s is negative", device.c_str(), slot, bounds.symbol, value,
                     bounds.unit));
    } else {
      log.add(bounds.above_cap_constraint, slot, device, value - bounds.cap,
              format("device %s, slot %d: %s = %.9g%s exceeds %s = %.9g%s by %.3g%s", device.c_str(), slot,
                     bounds.symbol, value, bounds.unit, bounds.cap_name, bounds.cap, bounds.unit,
                     value - bounds.cap, bounds.unit));
    }
  }
}

// sum_k max(x[k][n], 0) for every slot n. The entries are clipped at 0 as the rates clip them
// (channel.cpp): a negative entry, reported on its own when beyond its tolerance, earns nothing,
// so it must not free budget for the others either. Summing the signed values would let many
// entries just above -1e-6 buy a served device no bound allows (docs/BOUND.md relies on this).
std::vector<double> slot_sums(const Plan& plan, std::vector<double> DevicePlan::*values, int slots) {
  std::vector<double> sums(slots, 0.0);
  for (const auto& device_plan : plan.devices) {
    const auto& series = device_plan.*values;
    for (int n = 0; n < slots; ++n) sums[n] += std::max(series[n], 0.0);
  }
  return sums;
}

// sum_k x[k][n] <= budget for every slot, the tolerance scale being the budget.
void check_slot_sums(const char* constraint, const char* symbol, const char* unit, const std::vector<double>& sums,
                     double budget, const char* budget_name, const Tolerance& tolerance, ViolationLog& log) {
  for (std::size_t n = 0; n < sums.size(); ++n) {
    if (!tolerance.exceeds(sums[n], budget, budget)) continue;
    const int slot = static_cast<int>(n) + 1;
    log.add(constraint, slot, "", sums[n] - budget,
            format("slot %d: sum over devices of %s = %.9g%s exceeds %s = %.9g%s by %.3g%s", slot, symbol, sums[n],
                   unit, budget_name, budget, unit, sums[n] - budget, unit));
  }
}

// Constraint 2 for one link: 0 <= a <= 1 per entry (range_constraint), sum_k a <= 1 per slot.
void check_bandwidth(const Plan& plan, int slots, std::vector<double> DevicePlan::*fractions, const char* symbol,
                     const char* range_constraint, const char* sum_constraint, const Tolerance& tolerance,
                     ViolationLog& log) {
  const EntryBounds bounds{range_constraint, range_constraint, symbol, "", kBandwidthScale, 1.0, "1"};
  for (const auto& device_plan : plan.devices)
    check_entries(bounds, device_plan.*fractions, device_plan.id, tolerance, log);
  check_slot_sums(sum_constraint, symbol, "", slot_sums(plan, fractions, slots), 1.0, "1", tolerance, log);
}

// Constraint 3, uplink: 0 <= p1[k][n] <= P_k ("uplink-power-negative", "uplink-power").
void check_uplink_power(const Scenario& scenario, const Plan& plan, const Tolerance& tolerance, ViolationLog& log) {
  for (std::size_t k = 0; k < plan.devices.size(); ++k) {
    const double cap_w = scenario.devices[k].power_w;
    const EntryBounds bounds{"uplink-power-negative", "uplink-power", "p1", " W", cap_w, cap_w, "P_k"};
    check_entries(bounds, plan.devices[k].uplink_power_w, plan.devices[k].id, tolerance, log);
  }
}

// Constraint 3, downlink: p2 >= 0 ("downlink-power-negative"), sum_k p2 <= P_U ("downlink-power").
void check_downlink_power(const Scenario& scenario, const Plan& plan, const Tolerance& tolerance,
                          ViolationLog& log) {
  const EntryBounds bounds{"downlink-power-negative", nullptr, "p2", " W", scenario.uav_power_w};
  for (const auto& device_plan : plan.devices)
    check_entries(bounds, device_plan.downlink_power_w, device_plan.id, tolerance, log);
  check_slot_sums("downlink-power", "p2", " W", slot_sums(plan, &DevicePlan::downlink_power_w, scenario.slots),
                  scenario.uav_power_w, "P_U", tolerance, log);
}

// ---- Bits, cache (constraint 4) and served (constraint 5) ----

// Fills each device's raw and capped bits and adds its held bits to `cache_bits` per slot:
// U_k[n] = min(S_k, rawU_k[n]), D_k[n] = min(U_k[N], rawD_k[n]), held(n) = sum_k U_k[n] - D_k[n-1].
void account_device_bits(const Device& device, const std::vector<double>& uplink_bps,
                         const std::vector<double>& downlink_bps, double slot_s, DeviceEvaluation& result,
                         std::vector<double>& cache_bits) {
  const std::size_t slots = cache_bits.size();
  device_bits::CollectedBits uplink(device.data_bits);
  for (std::size_t n = 0; n < slots; ++n)
    cache_bits[n] += uplink.add(slot_s * uplink_bps[n]);  // rates are zero outside the window
  const double collected = uplink.collected();  // U_k[N]
  device_bits::DeliveredBits downlink(collected);
  for (std::size_t n = 0; n < slots; ++n) {
    cache_bits[n] -= downlink.delivered();  // D_k[n-1], with D_k[0] = 0
    downlink.add(slot_s * downlink_bps[n]);
  }
  result.uplink_bits = uplink.raw();
  result.downlink_bits = downlink.raw();
  result.collected_bits = collected;
  result.delivered_bits = downlink.delivered();  // D_k[N]: over-delivery frees nothing
}

// Served iff rawU_k[N] >= S_k and rawD_k[N] >= S_k, with the relative tolerance on S_k.
// (S_k - raw <= 1e-6 * max(S_k, 1 bit)).
bool is_served(const Device& device, const DeviceEvaluation& result, const Tolerance& tolerance) {
  const double scale = std::max(device.data_bits, kMinBitsScale);
  return !tolerance.exceeds(device.data_bits, result.uplink_bits, scale) &&
         !tolerance.exceeds(device.data_bits, result.downlink_bits, scale) && result.meets_rate_threshold;
}

// Figure 4's r_thresh (Scenario::rate_threshold_bps): a served device needs at least that
// planning rate in every slot of its uplink window (relative tolerance on the threshold).
bool meets_rate_threshold(const Scenario& scenario, int k, const std::vector<double>& uplink_bps,
                          const Tolerance& tolerance, int& worst_slot) {
  worst_slot = 0;
  if (scenario.rate_threshold_bps <= 0) return true;
  const Device& d = scenario.devices[k];
  for (int n = d.start_slot; n <= d.end_slot; ++n) {
    if (tolerance.exceeds(scenario.rate_threshold_bps, uplink_bps[n - 1], scenario.rate_threshold_bps)) {
      worst_slot = n;
      return false;
    }
  }
  return true;
}

void check_cache(const Scenario& scenario, const std::vector<double>& cache_bits, const Tolerance& tolerance,
                 ViolationLog& log) {
  const double capacity = scenario.cache_bits;
  for (std::size_t n = 0; n < cache_bits.size(); ++n) {
    if (!tolerance.exceeds(cache_bits[n], capacity, std::max(capacity, kMinBitsScale))) continue;
    const int slot = static_cast<int>(n) + 1;
    log.add("cache", slot, "", cache_bits[n] - capacity,
            format("slot %d: the UAV holds %.9g Mbit, more than C = %.9g Mbit by %.3g Mbit", slot,
                   mbit(cache_bits[n]), mbit(capacity), mbit(cache_bits[n] - capacity)));
  }
}

void check_claim(const Device& device, const DeviceEvaluation& result, ViolationLog& log) {
  if (result.claimed_served == result.served) return;
  if (result.claimed_served) {
    const double shortfall = device.data_bits - std::min(result.uplink_bits, result.downlink_bits);
    if (!result.meets_rate_threshold) {
      log.add("served-claim", result.first_slot_below_threshold, device.id, 0.0,
              format("device %s is declared served but its uplink rate in slot %d is below the rate threshold",
                     device.id.c_str(), result.first_slot_below_threshold));
      return;
    }
    log.add("served-claim", 0, device.id, shortfall,
            format("device %s is declared served but is not: uplink %.9g Mbit, downlink %.9g Mbit of S = %.9g Mbit",
                   device.id.c_str(), mbit(result.uplink_bits), mbit(result.downlink_bits), mbit(device.data_bits)));
  } else {
    log.add("unclaimed-served", 0, device.id, 0.0,
            format("device %s is served (uplink %.9g Mbit, downlink %.9g Mbit of S = %.9g Mbit) but the plan "
                   "declares it unserved",
                   device.id.c_str(), mbit(result.uplink_bits), mbit(result.downlink_bits), mbit(device.data_bits)));
  }
}

}  // namespace

Evaluation evaluate(const Scenario& scenario, const Plan& plan, const EvaluationOptions& options) {
  check_plan_shape(scenario, plan);
  const Tolerance tolerance{options.relative_tolerance};
  Evaluation evaluation;
  ViolationLog log(evaluation.violations);

  // Constraints 1-3, from the decision variables alone.
  check_trajectory(scenario, plan, options, tolerance, log);
  check_bandwidth(plan, scenario.slots, &DevicePlan::uplink_bandwidth, "a1", "uplink-bandwidth-range",
                  "uplink-bandwidth", tolerance, log);
  check_bandwidth(plan, scenario.slots, &DevicePlan::downlink_bandwidth, "a2", "downlink-bandwidth-range",
                  "downlink-bandwidth", tolerance, log);
  check_uplink_power(scenario, plan, tolerance, log);
  check_downlink_power(scenario, plan, tolerance, log);

  // Bits from the Lemma 1 planning rates, then the cache (4) and the claims (5).
  const PlanRates rates = plan_rates(scenario, plan);
  evaluation.cache_bits.assign(scenario.slots, 0.0);
  evaluation.devices.resize(scenario.devices.size());
  for (std::size_t k = 0; k < scenario.devices.size(); ++k) {
    const Device& device = scenario.devices[k];
    DeviceEvaluation& result = evaluation.devices[k];
    result.id = device.id;
    result.claimed_served = plan.devices[k].served;
    account_device_bits(device, rates.uplink_bps[k], rates.downlink_bps[k], scenario.slot_s, result,
                        evaluation.cache_bits);
    int slot_below = 0;
    result.meets_rate_threshold = meets_rate_threshold(scenario, static_cast<int>(k), rates.uplink_bps[k], tolerance,
                                                       slot_below);
    result.first_slot_below_threshold = slot_below;
    result.served = is_served(device, result, tolerance);
    if (result.served) {
      ++evaluation.served;
      evaluation.served_throughput_bits += device.data_bits;
    }
    evaluation.total_throughput_bits += result.delivered_bits;
  }
  if (!evaluation.cache_bits.empty())
    evaluation.max_cache_bits = *std::max_element(evaluation.cache_bits.begin(), evaluation.cache_bits.end());
  check_cache(scenario, evaluation.cache_bits, tolerance, log);

  evaluation.claims_true = true;
  for (std::size_t k = 0; k < scenario.devices.size(); ++k) {
    const DeviceEvaluation& result = evaluation.devices[k];
    if (result.served != result.claimed_served) evaluation.claims_true = false;
    check_claim(scenario.devices[k], result, log);
  }
  evaluation.valid = evaluation.violations.empty();
  return evaluation;
}

std::string evaluation_report(const Scenario& scenario, const Evaluation& evaluation) {
  std::ostringstream out;
  out << (evaluation.valid ? "VALID" : "INVALID") << " plan for scenario \"" << scenario.name << "\" ("
      << evaluation.violations.size() << " violation" << (evaluation.violations.size() == 1 ? "" : "s") << ")\n";
  out << format("served: %d of %d devices (claims %s)\n", evaluation.served, scenario.num_devices(),
                evaluation.claims_true ? "true" : "false");
  out << format("served throughput: %.6f Mbit\ntotal throughput:  %.6f Mbit\n",
                mbit(evaluation.served_throughput_bits), mbit(evaluation.total_throughput_bits));
  const auto max_slot = std::max_element(evaluation.cache_bits.begin(), evaluation.cache_bits.end());
  out << format("max cache: %.6f Mbit of C = %.6f Mbit", mbit(evaluation.max_cache_bits), mbit(scenario.cache_bits));
  if (max_slot != evaluation.cache_bits.end())
    out << format(" (slot %d)", static_cast<int>(max_slot - evaluation.cache_bits.begin()) + 1);
  out << "\n\n";

  out << format("%-12s %6s %7s %14s %14s %14s %14s %14s\n", "device", "served", "claimed", "S_Mbit", "uplink_Mbit",
                "downlink_Mbit", "collected_Mbit", "delivered_Mbit");
  for (std::size_t k = 0; k < evaluation.devices.size(); ++k) {
    const DeviceEvaluation& device = evaluation.devices[k];
    const double data_bits = k < scenario.devices.size() ? scenario.devices[k].data_bits : 0.0;
    out << format("%-12s %6s %7s %14.6f %14.6f %14.6f %14.6f %14.6f\n", device.id.c_str(),
                  device.served ? "yes" : "no", device.claimed_served ? "yes" : "no", mbit(data_bits),
                  mbit(device.uplink_bits), mbit(device.downlink_bits), mbit(device.collected_bits),
                  mbit(device.delivered_bits));
  }

  evaluate_internal::write_violation_list(out, evaluation.violations);
  return out.str();
}

std::string evaluation_to_json_text(const Evaluation& evaluation) {
  using nlohmann::json;
  json root;
  root["valid"] = evaluation.valid;
  root["claims_true"] = evaluation.claims_true;
  root["served"] = evaluation.served;
  root["served_throughput_mbit"] = mbit(evaluation.served_throughput_bits);
  root["total_throughput_mbit"] = mbit(evaluation.total_throughput_bits);
  root["max_cache_mbit"] = mbit(evaluation.max_cache_bits);
  json cache = json::array();
  for (double bits : evaluation.cache_bits) cache.push_back(mbit(bits));
  root["cache_mbit"] = std::move(cache);

  json devices = json::array();
  for (const auto& device : evaluation.devices) {
    devices.push_back({{"id", device.id},
                       {"served", device.served},
                       {"claimed_served", device.claimed_served},
                       {"uplink_mbit", mbit(device.uplink_bits)},
                       {"downlink_mbit", mbit(device.downlink_bits)},
                       {"collected_mbit", mbit(device.collected_bits)},
                       {"delivered_mbit", mbit(device.delivered_bits)}});
  }
  root["devices"] = std::move(devices);

  json lines = json::array();
  json details = json::array();
  for (const auto& violation : evaluation.violations) {
    lines.push_back(evaluate_internal::violation_line(violation));
    details.push_back({{"constraint", violation.constraint},
                       {"slot", violation.slot},
                       {"device", violation.device},
                       {"amount", violation.amount},
                       {"message", violation.message}});
  }
  root["violation_count"] = evaluation.violations.size();
  root["violations"] = std::move(lines);
  root["violation_details"] = std::move(details);
  return root.dump(2) + "\n";
}

}  // namespace uavrelay
