// The mission page (view.hpp): the template src/view/mission_view.html (embedded at build time,
// cmake/EmbedViewTemplate.cmake) with the mission's data as JSON in its #mission-data script.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "uavrelay/view.hpp"
#include "view/mission_view_template.hpp"

namespace uavrelay {

namespace {

// The page draws and prints numbers to 3-4 digits: 7 significant digits keep every tooltip
// exact to its last shown digit and the page a third of the size of round-trip numbers.
constexpr int kViewDigits = 7;
// Violations listed in the page's banner (the evaluator's report has them all).
constexpr std::size_t kBannerViolations = 8;
constexpr const char* kDataMarker = "/*UAVRELAY_VIEW_DATA*/";

double shown(double value) {
  if (value == 0.0 || !std::isfinite(value)) return value == 0.0 ? 0.0 : value;
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*e", kViewDigits - 1, value);
  return std::strtod(buffer, nullptr);
}

nlohmann::json series(const std::vector<double>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (double v : values) out.push_back(shown(v));
  return out;
}

nlohmann::json point(Vec2 p) { return nlohmann::json::array({shown(p.x), shown(p.y)}); }

nlohmann::json window(int first, int last) { return nlohmann::json::array({first, last}); }

// JSON inside a <script> element: "<" only occurs inside strings, where \u003c means the same
// and "</script>" in a device id cannot end the element.
std::string script_safe(const std::string& json_text) {
  std::string out;
  out.reserve(json_text.size());
  for (char c : json_text) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

// One UAV of the page: its fields and its planned trajectory.
struct PageUav {
  std::string id;
  double altitude_m = 0, max_speed_mps = 0, cache_capacity_bits = 0, bandwidth_hz = 0;
  const std::vector<Vec2>* trajectory_m = nullptr;
};

template <typename ViolationList>
nlohmann::json evaluation_data(bool valid, int served, bool claims_true, const ViolationList& all) {
  nlohmann::json violations = nlohmann::json::array();
  for (std::size_t i = 0; i < all.size() && i < kBannerViolations; ++i)
    violations.push_back(all[i].constraint + ": " + all[i].message);
  return {{"valid", valid},
          {"served", served},
          {"claims_true", claims_true},
          {"violation_count", all.size()},
          {"violations", std::move(violations)}};
}

// The page's data (docs/VIEW.md): `common` holds the slots, gateway, channel and devices, the
// windows are those of `duplex` over all of its devices (a fleet's HD e_max is over all, too).
nlohmann::json view_data(const Scenario& common, Duplex duplex, Objective objective, const std::string& method,
                         nlohmann::json evaluation, const std::vector<PageUav>& uavs,
                         const MissionTimeline& timeline) {
  using nlohmann::json;
  json root;
  root["format"] = "uavrelay-view/1";
  root["scenario"] = {{"name", common.name},
                      {"slots", common.slots},
                      {"slot_s", common.slot_s},
                      {"gateway_m", point(common.gateway_m)},
                      {"bandwidth_hz", common.bandwidth_hz},
                      {"rate_threshold_bps", common.rate_threshold_bps}};
  root["plan"] = {{"duplex", to_string(duplex)}, {"objective", to_string(objective)}, {"method", method}};
  root["evaluation"] = std::move(evaluation);
  // Every UAV of the mission, in the scenario's order (a device's "uav" indexes this list).
  json uav_list = json::array();
  for (std::size_t m = 0; m < uavs.size(); ++m) {
    json trajectory = json::array();
    for (const Vec2& q : *uavs[m].trajectory_m) trajectory.push_back(point(q));
    uav_list.push_back({{"id", uavs[m].id},
                        {"altitude_m", uavs[m].altitude_m},
                        {"max_speed_mps", uavs[m].max_speed_mps},
                        {"cache_capacity_bits", uavs[m].cache_capacity_bits},
                        {"bandwidth_hz", uavs[m].bandwidth_hz},
                        {"trajectory_m", std::move(trajectory)},
                        {"cache_bits", series(timeline.cache_bits.at(m))}});
  }
  root["uavs"] = std::move(uav_list);
  json states = json::array();
  for (DeviceState state : device_states()) states.push_back(to_string(state));
  root["states"] = std::move(states);
  json devices = json::array();
  for (int k = 0; k < common.num_devices(); ++k) {
    const Device& device = common.devices[k];
    const DeviceTimeline& line = timeline.devices[k];
    const Windows w = device_windows(common, k, duplex);
    json state = json::array();
    for (DeviceState s : line.state) state.push_back(static_cast<int>(s));
    devices.push_back({{"id", device.id},
                       {"uav", line.uav},
                       {"position_m", point(device.position_m)},
                       {"data_bits", device.data_bits},
                       {"uplink_window", window(w.uplink_first, w.uplink_last)},
                       {"downlink_window", window(w.downlink_first, w.downlink_last)},
                       {"served", line.served},
                       {"outcome", line.outcome},
                       {"state", std::move(state)},
                       {"uplink_bps", series(line.uplink_bps)},
                       {"downlink_bps", series(line.downlink_bps)},
                       {"collected_bits", series(line.collected_bits)},
                       {"delivered_bits", series(line.delivered_bits)},
                       {"held_bits", series(line.held_bits)}});
  }
  root["devices"] = std::move(devices);
  return root;
}

void refuse_oversized(const Scenario& common) {
  const double device_slots = static_cast<double>(common.num_devices()) * common.slots;
  if (device_slots > kMaxViewDeviceSlots) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "a page of %d devices x %d slots (%.0f device-slots) is too large to play in a browser; the viewer "
                  "draws at most %.0f (evaluate --per-slot gives the numbers of any size)",
                  common.num_devices(), common.slots, device_slots, kMaxViewDeviceSlots);
    throw InputError({{"plan", text}});
  }
}

std::string page_with(const nlohmann::json& data) {
  std::string page = view::kMissionViewTemplate;
  const std::size_t marker = page.find(kDataMarker);
  if (marker == std::string::npos) throw std::logic_error("the mission page template has no data marker");
  page.replace(marker, std::char_traits<char>::length(kDataMarker), script_safe(data.dump()));
  return page;
}

}  // namespace

std::string mission_view_html(const Scenario& scenario, const Plan& plan, const Evaluation& evaluation) {
  refuse_oversized(scenario);
  const MissionTimeline timeline = mission_timeline(scenario, plan, evaluation);
  const PageUav uav{"u1", scenario.altitude_m, scenario.max_speed_mps, scenario.cache_bits, scenario.bandwidth_hz,
                    &plan.trajectory_m};
  return page_with(view_data(scenario, plan.duplex, plan.objective, plan.method,
                             evaluation_data(evaluation.valid, evaluation.served, evaluation.claims_true,
                                             evaluation.violations),
                             {uav}, timeline));
}

std::string mission_view_html(const FleetScenario& fleet, const FleetPlan& plan, const FleetEvaluation& evaluation) {
  refuse_oversized(fleet.common);
  const MissionTimeline timeline = mission_timeline(fleet, plan, evaluation);
  std::vector<PageUav> uavs;
  for (int m = 0; m < fleet.num_uavs(); ++m) {
    const FleetUav& u = fleet.uavs[m];
    uavs.push_back({u.id, u.altitude_m, u.max_speed_mps, u.cache_bits, u.bandwidth_hz, &plan.uavs[m].trajectory_m});
  }
  nlohmann::json data = view_data(fleet.common, plan.duplex, plan.objective, plan.method,
                                  evaluation_data(evaluation.valid, evaluation.served, evaluation.claims_true,
                                                  evaluation.violations),
                                  uavs, timeline);
  data["scenario"]["min_separation_m"] = fleet.min_separation_m;
  if (fleet.num_uavs() > 1) data["evaluation"]["min_separation_found_m"] = shown(evaluation.min_separation_found_m);
  return page_with(data);
}

}  // namespace uavrelay
