// The mission slot by slot (view.hpp): the bits of docs/MODEL.md "Bits and cache" per slot,
// from the same planning rates the evaluator uses (plan_rates), and each device's state.
#include <algorithm>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "evaluate/device_bits.hpp"
#include "evaluate/tolerance.hpp"
#include "model/csv_text.hpp"
#include "model/file_io.hpp"
#include "uavrelay/channel.hpp"
#include "uavrelay/view.hpp"

namespace uavrelay {

namespace {

// The evaluator's served rule on bits: S_k - bits <= tolerance * max(S_k, 1 bit) (docs/EVALUATOR.md).
bool reaches(double bits, double data_bits, double relative_tolerance) {
  return data_bits - bits <= relative_tolerance * std::max(data_bits, evaluator_tolerance::kMinBitsScale);
}

std::string mbit_text(double bits) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.3f", bits / 1e6);
  return buffer;
}

std::string round_trip_text(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

// Why a device the evaluator does not serve is missed, in one sentence.
std::string missed_reason(const Device& device, const DeviceEvaluation& result, const DeviceTimeline& line,
                          double relative_tolerance) {
  if (!result.meets_rate_threshold)
    return "missed: its uplink rate is below the rate threshold in slot " +
           std::to_string(result.first_slot_below_threshold);
  if (!reaches(result.uplink_bits, device.data_bits, relative_tolerance))
    return "missed: the UAV collected " + mbit_text(line.collected_bits.back()) + " of " +
           mbit_text(device.data_bits) + " Mbit by the end of its uplink window (slot " +
           std::to_string(device.end_slot) + ")";
  return "missed: collected, but the gateway received " + mbit_text(result.downlink_bits) + " of " +
         mbit_text(device.data_bits) + " Mbit by the last slot";
}

}  // namespace

const char* to_string(DeviceState state) {
  switch (state) {
    case DeviceState::Waiting: return "waiting";
    case DeviceState::Uploading: return "uploading";
    case DeviceState::Collected: return "collected";
    case DeviceState::Delivering: return "delivering";
    case DeviceState::Delivered: return "delivered";
    case DeviceState::Missed: return "missed";
  }
  return "waiting";
}

std::vector<DeviceState> device_states() {
  return {DeviceState::Waiting,    DeviceState::Uploading, DeviceState::Collected,
          DeviceState::Delivering, DeviceState::Delivered, DeviceState::Missed};
}

MissionTimeline mission_timeline(const Scenario& scenario, const Plan& plan, const Evaluation& evaluation) {
  check_plan_shape(scenario, plan);
  const double tolerance = evaluator_tolerance::kRelative;
  const int slots = scenario.slots;
  const PlanRates rates = plan_rates(scenario, plan);
  MissionTimeline timeline;
  timeline.slots = slots;
  timeline.slot_s = scenario.slot_s;
  timeline.served = evaluation.served;
  timeline.cache_bits.push_back(evaluation.cache_bits);
  for (int k = 0; k < scenario.num_devices(); ++k) {
    const Device& device = scenario.devices[k];
    const DeviceEvaluation& result = evaluation.devices.at(k);
    DeviceTimeline line;
    line.id = device.id;
    line.served = result.served;
    line.uplink_bps = rates.uplink_bps[k];
    line.downlink_bps = rates.downlink_bps[k];
    line.uplink_bits.resize(slots);
    line.downlink_bits.resize(slots);
    line.collected_bits.resize(slots);
    line.delivered_bits.resize(slots);
    line.held_bits.resize(slots);
    line.state.resize(slots);
    // The evaluator's sums, in its order: rawU and rawD accumulate slot by slot.
    device_bits::CollectedBits uplink(device.data_bits);
    for (int n = 0; n < slots; ++n) {
      line.uplink_bits[n] = scenario.slot_s * line.uplink_bps[n];
      line.collected_bits[n] = uplink.add(line.uplink_bits[n]);
    }
    device_bits::DeliveredBits downlink(uplink.collected());  // U_k[N]
    std::vector<double> raw_downlink_by_slot(slots);
    for (int n = 0; n < slots; ++n) {
      line.held_bits[n] = line.collected_bits[n] - downlink.delivered();  // U_k[n] - D_k[n-1]
      line.downlink_bits[n] = scenario.slot_s * line.downlink_bps[n];
      line.delivered_bits[n] = downlink.add(line.downlink_bits[n]);
      raw_downlink_by_slot[n] = downlink.raw();
    }
    // Served devices reach S_k on the downlink by slot N (the evaluator's rule, same tolerance),
    // so at the last slot the "delivered" count is the evaluator's served count.
    const bool can_never_be_served = !result.served && (!result.meets_rate_threshold ||
                                                        !reaches(result.uplink_bits, device.data_bits, tolerance));
    int delivered_slot = 0;
    for (int n = 0; n < slots; ++n) {
      const int slot = n + 1;
      DeviceState state = DeviceState::Waiting;
      if (result.served && reaches(raw_downlink_by_slot[n], device.data_bits, tolerance)) {
        state = DeviceState::Delivered;
        if (delivered_slot == 0) delivered_slot = slot;
      } else if (!result.served && (slot == slots || (can_never_be_served && slot >= device.end_slot))) {
        state = DeviceState::Missed;
      } else if (line.downlink_bps[n] > 0) {
        state = DeviceState::Delivering;
      } else if (line.uplink_bps[n] > 0) {
        state = DeviceState::Uploading;
      } else if (reaches(line.collected_bits[n], device.data_bits, tolerance)) {
        state = DeviceState::Collected;
      }
      line.state[n] = state;
    }
    line.outcome = result.served ? "served: all " + mbit_text(device.data_bits) + " Mbit at the gateway by slot " +
                                       std::to_string(delivered_slot)
                                 : missed_reason(device, result, line, tolerance);
    timeline.devices.push_back(std::move(line));
  }
  return timeline;
}

MissionTimeline mission_timeline(const FleetScenario& fleet, const FleetPlan& plan, const FleetEvaluation& evaluation) {
  check_fleet_plan_shape(fleet, plan);
  const int slots = fleet.common.slots;
  MissionTimeline timeline;
  timeline.slots = slots;
  timeline.slot_s = fleet.common.slot_s;
  timeline.served = evaluation.served;
  timeline.devices.resize(fleet.common.devices.size());
  // Each UAV's part is the single-UAV mission of its subscenario, as the fleet evaluator sees it.
  for (int m = 0; m < fleet.num_uavs(); ++m) {
    const std::vector<int> mine = devices_of_uav(plan, m);
    Evaluation part;
    part.served = evaluation.uavs.at(m).served;
    part.cache_bits = evaluation.uavs.at(m).cache_bits;
    for (int k : mine) part.devices.push_back(evaluation.devices.at(k));
    MissionTimeline own = mission_timeline(uav_subscenario(fleet, m, mine), uav_subplan(plan, m, mine), part);
    timeline.cache_bits.push_back(std::move(own.cache_bits.at(0)));
    for (std::size_t i = 0; i < mine.size(); ++i) {
      own.devices[i].uav = m;
      timeline.devices[mine[i]] = std::move(own.devices[i]);
    }
  }
  // A device with no UAV: nothing moves; it can never be served once its uplink window closes.
  for (std::size_t k = 0; k < plan.association.size(); ++k) {
    if (plan.association[k] >= 0) continue;
    const Device& device = fleet.common.devices[k];
    DeviceTimeline line;
    line.id = device.id;
    line.uav = -1;
    line.served = false;
    for (auto* values : {&line.uplink_bps, &line.downlink_bps, &line.uplink_bits, &line.downlink_bits,
                         &line.collected_bits, &line.delivered_bits, &line.held_bits})
      values->assign(slots, 0.0);
    line.state.assign(slots, DeviceState::Waiting);
    for (int n = 0; n < slots; ++n)
      if (n + 1 == slots || n + 1 >= device.end_slot) line.state[n] = DeviceState::Missed;
    line.outcome = "missed: associated with no UAV";
    timeline.devices[k] = std::move(line);
  }
  return timeline;
}

std::string timeline_to_csv(const MissionTimeline& timeline) {
  std::ostringstream out;
  out << "slot,device,state,uplink_bps,downlink_bps,uplink_bits,downlink_bits,collected_bits,delivered_bits,"
         "held_bits,cache_bits\n";
  for (int n = 0; n < timeline.slots; ++n) {
    for (const DeviceTimeline& line : timeline.devices) {
      const double cache = line.uav < 0 ? 0.0 : timeline.cache_bits.at(static_cast<std::size_t>(line.uav))[n];
      out << n + 1 << ',' << csv_quote(line.id) << ',' << to_string(line.state[n]);
      for (double value : {line.uplink_bps[n], line.downlink_bps[n], line.uplink_bits[n], line.downlink_bits[n],
                           line.collected_bits[n], line.delivered_bits[n], line.held_bits[n], cache})
        out << ',' << round_trip_text(value);
      out << '\n';
    }
  }
  return out.str();
}

std::string timeline_to_json_text(const MissionTimeline& timeline) {
  using nlohmann::ordered_json;
  ordered_json root;
  root["slots"] = timeline.slots;
  root["slot_s"] = timeline.slot_s;
  root["served"] = timeline.served;
  ordered_json states = ordered_json::array();
  for (DeviceState state : device_states()) states.push_back(to_string(state));
  root["states"] = std::move(states);
  root["cache_bits"] = timeline.cache_bits;
  ordered_json devices = ordered_json::array();
  for (const DeviceTimeline& line : timeline.devices) {
    ordered_json state = ordered_json::array();
    for (DeviceState s : line.state) state.push_back(to_string(s));
    devices.push_back({{"id", line.id},
                       {"uav", line.uav},
                       {"served", line.served},
                       {"outcome", line.outcome},
                       {"state", std::move(state)},
                       {"uplink_bps", line.uplink_bps},
                       {"downlink_bps", line.downlink_bps},
                       {"uplink_bits", line.uplink_bits},
                       {"downlink_bits", line.downlink_bits},
                       {"collected_bits", line.collected_bits},
                       {"delivered_bits", line.delivered_bits},
                       {"held_bits", line.held_bits}});
  }
  root["devices"] = std::move(devices);
  return root.dump(1) + "\n";
}

void write_text_output(const std::string& text, const std::string& path) { file_io::write_file_atomic(path, text); }

}  // namespace uavrelay
