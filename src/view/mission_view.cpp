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

nlohmann::json view_data(const Scenario& scenario, const Plan& plan, const Evaluation& evaluation) {
  using nlohmann::json;
  const MissionTimeline timeline = mission_timeline(scenario, plan, evaluation);
  json root;
  root["format"] = "uavrelay-view/1";
  root["scenario"] = {{"name", scenario.name},
                      {"slots", scenario.slots},
                      {"slot_s", scenario.slot_s},
                      {"gateway_m", point(scenario.gateway_m)},
                      {"bandwidth_hz", scenario.bandwidth_hz},
                      {"rate_threshold_bps", scenario.rate_threshold_bps}};
  root["plan"] = {{"duplex", to_string(plan.duplex)}, {"objective", to_string(plan.objective)}, {"method", plan.method}};
  json violations = json::array();
  for (std::size_t i = 0; i < evaluation.violations.size() && i < kBannerViolations; ++i)
    violations.push_back(evaluation.violations[i].constraint + ": " + evaluation.violations[i].message);
  root["evaluation"] = {{"valid", evaluation.valid},
                        {"served", evaluation.served},
                        {"claims_true", evaluation.claims_true},
                        {"violation_count", evaluation.violations.size()},
                        {"violations", std::move(violations)}};
  // Every UAV of the mission (one today; a fleet plan adds one entry per UAV, docs/VIEW.md).
  json trajectory = json::array();
  for (const Vec2& q : plan.trajectory_m) trajectory.push_back(point(q));
  root["uavs"] = json::array({{{"id", "u1"},
                               {"altitude_m", scenario.altitude_m},
                               {"max_speed_mps", scenario.max_speed_mps},
                               {"cache_capacity_bits", scenario.cache_bits},
                               {"trajectory_m", std::move(trajectory)},
                               {"cache_bits", series(timeline.cache_bits.at(0))}}});
  json states = json::array();
  for (DeviceState state : device_states()) states.push_back(to_string(state));
  root["states"] = std::move(states);
  json devices = json::array();
  for (int k = 0; k < scenario.num_devices(); ++k) {
    const Device& device = scenario.devices[k];
    const DeviceTimeline& line = timeline.devices[k];
    const Windows w = device_windows(scenario, k, plan.duplex);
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

}  // namespace

std::string mission_view_html(const Scenario& scenario, const Plan& plan, const Evaluation& evaluation) {
  const double device_slots = static_cast<double>(scenario.num_devices()) * scenario.slots;
  if (device_slots > kMaxViewDeviceSlots) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "a page of %d devices x %d slots (%.0f device-slots) is too large to play in a browser; the viewer "
                  "draws at most %.0f (evaluate --per-slot gives the numbers of any size)",
                  scenario.num_devices(), scenario.slots, device_slots, kMaxViewDeviceSlots);
    throw InputError({{"plan", text}});
  }
  std::string page = view::kMissionViewTemplate;
  const std::size_t marker = page.find(kDataMarker);
  if (marker == std::string::npos) throw std::logic_error("the mission page template has no data marker");
  page.replace(marker, std::char_traits<char>::length(kDataMarker),
               script_safe(view_data(scenario, plan, evaluation).dump()));
  return page;
}

}  // namespace uavrelay
