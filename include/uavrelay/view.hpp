// A mission slot by slot: per device and slot the rates, bits, bits held and a state, the
// UAV's cache; as CSV or JSON (`uavrelay evaluate --per-slot`) and as one self-contained HTML
// page that plays the mission (`uavrelay view`, docs/VIEW.md).
#pragma once

#include <string>
#include <vector>

#include "uavrelay/evaluate.hpp"
#include "uavrelay/fleet.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay {

// What a device is doing in a slot, as the viewer colours it. Decided after the slot's
// transmissions, first match wins:
//   delivered  the evaluator serves it and the gateway has all its S_k bits by this slot;
//   missed     the evaluator does not serve it and it can no longer be served: its uplink
//              window has closed short of S_k (or below the rate threshold), or the mission is over;
//   delivering the UAV relays its data to the gateway in this slot (downlink rate > 0);
//   uploading  it sends to the UAV in this slot (uplink rate > 0);
//   collected  the UAV holds all of its S_k bits, nothing moves in this slot;
//   waiting    anything else (before its window, or a slot without a link).
enum class DeviceState { Waiting, Uploading, Collected, Delivering, Delivered, Missed };
const char* to_string(DeviceState state);  // "waiting", "uploading", ...
// Every state in enum order (the viewer's legend and the JSON's "states").
std::vector<DeviceState> device_states();

// One device over the mission; every vector has N entries, index n = slot n + 1.
struct DeviceTimeline {
  std::string id;
  int uav = 0;                       // index of its UAV (0: the only one; -1: a fleet device with no UAV)
  std::vector<double> uplink_bps;    // r1[k][n], plan_rates (Lemma 1 planning rates)
  std::vector<double> downlink_bps;  // r2[k][n]
  std::vector<double> uplink_bits;   // bits sent in the slot, delta * r1[k][n]
  std::vector<double> downlink_bits; // delta * r2[k][n]
  std::vector<double> collected_bits;  // U_k[n] = min(S_k, rawU_k[n])
  std::vector<double> delivered_bits;  // D_k[n] = min(U_k[N], rawD_k[n])
  std::vector<double> held_bits;       // U_k[n] - D_k[n-1]: its share of the cache
  std::vector<DeviceState> state;
  bool served = false;  // the evaluator's verdict
  std::string outcome;  // one sentence: served by slot n, or why it was missed
};

struct MissionTimeline {
  int slots = 0;
  double slot_s = 0;
  std::vector<DeviceTimeline> devices;  // in the scenario's order
  // Bits the UAV holds in every slot: the evaluator's cache_bits, one series per UAV.
  std::vector<std::vector<double>> cache_bits;
  int served = 0;  // the evaluator's served count
};

// The timeline of a plan whose shape has been checked, from the rates of plan_rates and the
// verdict `evaluation` = evaluate(scenario, plan).
MissionTimeline mission_timeline(const Scenario& scenario, const Plan& plan, const Evaluation& evaluation);
// The timeline of a fleet plan, `evaluation` = evaluate(fleet, plan): each UAV's devices as the
// single-UAV timeline of its subscenario (its band, noise and cache), `uav` its index, one
// cache series per UAV. A device with no UAV has no link and is missed from the end of its
// uplink window on. Throws InputError when the plan's shape does not match.
MissionTimeline mission_timeline(const FleetScenario& fleet, const FleetPlan& plan, const FleetEvaluation& evaluation);

// One row per device and slot: slot,device,state,uplink_bps,downlink_bps,uplink_bits,
// downlink_bits,collected_bits,delivered_bits,held_bits,cache_bits (cache_bits: the whole
// UAV's, repeated on the rows of a slot). Numbers round-trip (17 significant digits).
std::string timeline_to_csv(const MissionTimeline& timeline);
// {"slots", "slot_s", "served", "states", "cache_bits": [[N]], "devices": [{"id", "uav",
// "served", "outcome", "state": [N names], "uplink_bps": [N], ...}]}
std::string timeline_to_json_text(const MissionTimeline& timeline);

// The largest mission a page draws, in devices x slots: every device-slot adds about 60 bytes
// to the page (7 numbers), so this keeps a page below about 60 MB, what a browser still plays.
constexpr double kMaxViewDeviceSlots = 1e6;

// The self-contained HTML page of a mission: no network access (its script and style are
// inline), the data of every slot embedded. Shows whatever `evaluation` says, also an
// invalid plan (with its violations in a banner): refusing one is the caller's choice.
// A mission above kMaxViewDeviceSlots is refused (InputError naming "plan").
std::string mission_view_html(const Scenario& scenario, const Plan& plan, const Evaluation& evaluation);
// The page of a fleet plan: every UAV with its trajectory and cache, each device linked to its
// own UAV; `evaluation` = evaluate(fleet, plan) (the fleet evaluator's verdict and served count).
std::string mission_view_html(const FleetScenario& fleet, const FleetPlan& plan, const FleetEvaluation& evaluation);

// Writes a page (or any text) atomically: the old file or the whole new one, never half.
// Throws IoError naming the path.
void write_text_output(const std::string& text, const std::string& path);

}  // namespace uavrelay
