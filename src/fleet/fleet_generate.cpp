// Random fleet scenarios: generate_scenario draws the area, channel and devices (every key of
// it works), then the fleet's UAVs are laid out from its single UAV (docs/FILES.md "Generator").
#include <cmath>

#include "model/json_io.hpp"
#include "model/text_number.hpp"
#include "uavrelay/fleet.hpp"

namespace uavrelay {

namespace {

constexpr double kDefaultUavSpacingM = 20.0;
// Altitude layers: UAV m flies m * this above the preset's altitude, so that two UAVs are
// never closer than the default min_separation_m whatever their ground tracks.
constexpr double kDefaultAltitudeStepM = 10.0;
constexpr int kFleetPresetUavs = 3;

bool is_fleet_key(const std::string& key) {
  return key == "M" || key == "uav_spacing_m" || key == "uav_altitude_step_m";
}

}  // namespace

std::vector<std::pair<std::string, std::string>> fleet_generator_keys() {
  return {{"M", "number of UAVs (fleets)"},
          {"uav_spacing_m", "distance between consecutive UAV starts and ends (m; fleets)"},
          {"uav_altitude_step_m", "altitude step between consecutive UAVs (m; fleets)"}};
}

bool is_fleet_request(const GeneratorRequest& request) {
  if (request.preset == "fleet") return true;
  for (const auto& [key, value] : request.overrides)
    if (key == "M") return true;
  return false;
}

FleetScenario generate_fleet_scenario(const GeneratorRequest& request) {
  int num_uavs = request.preset == "fleet" ? kFleetPresetUavs : 1;
  double spacing_m = kDefaultUavSpacingM;
  double altitude_step_m = kDefaultAltitudeStepM;
  GeneratorRequest single = request;
  single.overrides.clear();
  std::vector<InputProblem> problems;
  json_io::Json fleet_overrides = json_io::Json::object();
  for (const auto& [key, value] : request.overrides) {
    if (!is_fleet_key(key)) {
      single.overrides.emplace_back(key, value);
      continue;
    }
    fleet_overrides[key] = value;
    if (key == "M") {
      const auto whole = detail::parse_whole(value);
      if (!whole || *whole < 1 || *whole > kMaxUavs)
        problems.push_back({"set.M", "expected a whole number in [1, " + std::to_string(kMaxUavs) + "], got \"" + value + "\""});
      else
        num_uavs = static_cast<int>(*whole);
    } else {
      const auto real = detail::parse_real(value);
      if (!real || !(*real >= 0))
        problems.push_back({"set." + key, "expected a finite number >= 0 (m), got \"" + value + "\""});
      else
        (key == "uav_spacing_m" ? spacing_m : altitude_step_m) = *real;
    }
  }
  // The single generator names its own problems (set.K, preset ...); both lists together.
  Scenario base;
  try {
    base = generate_scenario(single);
  } catch (const InputError& error) {
    for (const auto& problem : error.problems()) problems.push_back(problem);
  }
  if (!problems.empty()) throw InputError(std::move(problems));

  FleetScenario fleet = fleet_from_scenario(base);
  fleet.single_form = false;
  fleet.uavs.clear();
  for (int m = 0; m < num_uavs; ++m) {
    FleetUav uav;
    uav.id = "u" + std::to_string(m + 1);
    uav.altitude_m = base.altitude_m + m * altitude_step_m;
    uav.max_speed_mps = base.max_speed_mps;
    uav.start_m = {base.start_m.x, base.start_m.y + m * spacing_m};
    uav.end_m = {base.end_m.x + m * spacing_m, base.end_m.y};
    uav.power_w = base.uav_power_w;
    uav.cache_bits = base.cache_bits;
    uav.bandwidth_hz = base.bandwidth_hz / num_uavs;  // equal shares of the band
    fleet.uavs.push_back(uav);
  }
  // The provenance records the fleet keys too, so that the request can be repeated.
  auto it = fleet.common.extra_json.find("generator");
  if (it != fleet.common.extra_json.end()) {
    json_io::Json provenance = json_io::Json::parse(it->second);
    for (const auto& item : fleet_overrides.items()) provenance["overrides"][item.key()] = item.value();
    provenance["uavs"] = num_uavs;
    it->second = provenance.dump();
  }
  require_valid(fleet);
  return fleet;
}

}  // namespace uavrelay
