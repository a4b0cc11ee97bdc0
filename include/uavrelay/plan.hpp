// A plan: trajectory, bandwidth and power of every link in every slot (docs/FILES.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "uavrelay/scenario.hpp"

namespace uavrelay {

enum class Duplex { FD, HD };
enum class Objective { MaxServed, MaxThroughput };

const char* to_string(Duplex duplex);        // "fd", "hd"
const char* to_string(Objective objective);  // "max-served", "max-throughput"
Duplex duplex_from_string(const std::string& text);        // throws InputError
Objective objective_from_string(const std::string& text);  // throws InputError

// Slot windows of one device, 1-based inclusive; an empty window has first > last.
struct Windows {
  int uplink_first = 1, uplink_last = 0;
  int downlink_first = 1, downlink_last = 0;
  bool in_uplink(int slot) const { return slot >= uplink_first && slot <= uplink_last; }
  bool in_downlink(int slot) const { return slot >= downlink_first && slot <= downlink_last; }
  int uplink_length() const { return uplink_last >= uplink_first ? uplink_last - uplink_first + 1 : 0; }
  int downlink_length() const { return downlink_last >= downlink_first ? downlink_last - downlink_first + 1 : 0; }
};

// Uplink {s_k..e_k}; downlink FD {e_k+1..N}, HD {e_max+1..N} (docs/MODEL.md "Windows").
Windows device_windows(const Scenario& scenario, int device_index, Duplex duplex);
// Last uplink slot over all devices, e_max (Scenario::hd_last_uplink_slot when set).
int last_uplink_slot(const Scenario& scenario);

// A device's entry of the delivery certificate (Settings::delivery_target; docs/FILES.md):
// the fraction of fading trials in which its whole data arrived, the Wilson 95 % lower bound of
// that probability, and whether the bound meets the plan's delivery_target. Informative, like
// the summary: the evaluator does not read it; `uavrelay simulate` recomputes the probability.
struct DeviceDelivery {
  double probability = 0;
  double lower_bound = 0;
  bool guaranteed = false;
};

struct DevicePlan {
  std::string id;
  bool served = false;                    // the plan's claim; the evaluator decides
  std::optional<DeviceDelivery> delivery; // set on every device when the plan has a delivery_target
  std::vector<double> uplink_bandwidth;   // a1[k][n], n = 0..N-1 (slot n+1)
  std::vector<double> uplink_power_w;     // p1[k][n] (W)
  std::vector<double> downlink_bandwidth; // a2[k][n]
  std::vector<double> downlink_power_w;   // p2[k][n] (W)
};

// Informative only: an evaluator recomputes it and does not trust it.
struct PlanSummary {
  int served = 0;
  double served_throughput_mbit = 0;
  double total_throughput_mbit = 0;
  double solve_s = 0;
  int iterations = 0;
  // Plans with a delivery_target only: devices guaranteed, and the expected number of devices
  // and Mbit delivered whole under fading (sum of p_k, sum of S_k p_k).
  std::optional<int> guaranteed;
  std::optional<double> expected_delivered_devices;
  std::optional<double> expected_delivered_mbit;
};

struct Plan {
  std::string scenario;  // the scenario's name
  Duplex duplex = Duplex::FD;
  Objective objective = Objective::MaxServed;
  std::string method = "sca";
  // The delivery probability a device must reach to count as guaranteed (docs/FILES.md);
  // 0 = the plan carries no delivery certificate.
  double delivery_target = 0;
  std::vector<Vec2> trajectory_m;  // q[n], N points
  std::vector<DevicePlan> devices; // in the scenario's order
  PlanSummary summary;
  // Free-form provenance written as the "provenance" object (settings, seed, status...),
  // kept as JSON text.
  std::string provenance_json;
};

// A plan of all zeros on the straight line q_I -> q_F (docs/MODEL.md fixed-trajectory line).
Plan empty_plan(const Scenario& scenario, Duplex duplex);
// q[n] = q_I + (n-1)/(N-1) (q_F - q_I).
std::vector<Vec2> straight_line(const Scenario& scenario);
// The equal shares of docs/MODEL.md on the straight line: inside its windows every device gets
// a1 = a2 = 1/K, p1 = P_k, p2 = P_U/K; nothing outside them. All devices claimed unserved.
Plan equal_share_plan(const Scenario& scenario, Duplex duplex);

// Checks the plan's shape against the scenario (ids in order, arrays of length N, finite,
// format tag) and throws InputError naming the field.
void check_plan_shape(const Scenario& scenario, const Plan& plan);

// JSON (docs/FILES.md "uavrelay-plan/1"). The readers throw InputError naming the field.
Plan plan_from_json_text(const std::string& text);
Plan read_plan(const std::string& path);
std::string plan_to_json_text(const Plan& plan);  // deterministic
void write_plan(const Plan& plan, const std::string& path);

}  // namespace uavrelay
