// Fleet scenario and plan files (docs/FILES.md "Fleets"). The common parts (format, slots,
// channel, devices, the four arrays of a device, summary, provenance) are read and written by
// the single-UAV readers and writers, so that every rule and message stays in one place;
// this file reads and writes what a fleet adds ("uavs", "min_separation_m", a device's "uav").
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "model/json_io.hpp"
#include "uavrelay/fleet.hpp"

namespace uavrelay {

namespace {

using json_io::FieldReader;
using json_io::index_path;
using json_io::Json;
using json_io::member_path;
using json_io::round_significant;

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

double number_or_missing(const std::optional<double>& value) { return value ? *value : kMissing; }
Vec2 position_or_missing(const std::optional<Vec2>& value) { return value ? *value : Vec2{kMissing, kMissing}; }

// Runs a single-UAV reader on `document` and moves its problems into `reader`.
template <typename Read>
bool read_common(FieldReader& reader, Read&& read) {
  try {
    read();
    return true;
  } catch (const InputError& error) {
    for (const InputProblem& problem : error.problems()) reader.add(problem.path, problem.message);
    return false;
  }
}

// A UAV object of the file, with what the reader could not read left NaN for validate().
FleetUav read_uav(FieldReader& reader, const Json& entry, const std::string& path, double default_bandwidth_hz) {
  FleetUav uav;
  uav.altitude_m = uav.max_speed_mps = uav.power_w = uav.cache_bits = uav.bandwidth_hz = kMissing;
  uav.start_m = uav.end_m = {kMissing, kMissing};
  if (!reader.expect_object(entry, path)) return uav;
  if (const auto id = reader.string_member(entry, path, "id", true)) uav.id = *id;
  uav.altitude_m = number_or_missing(reader.number_member(entry, path, "altitude_m", true));
  uav.max_speed_mps = number_or_missing(reader.number_member(entry, path, "max_speed_mps", true));
  uav.start_m = position_or_missing(reader.position_member(entry, path, "start_m", true));
  uav.end_m = position_or_missing(reader.position_member(entry, path, "end_m", true));
  const auto power_dbm = reader.number_member(entry, path, "power_dbm", true);
  uav.power_w = power_dbm ? dbm_to_watt(*power_dbm) : kMissing;
  const auto cache_mbit = reader.number_member(entry, path, "cache_mbit", true);
  uav.cache_bits = cache_mbit ? *cache_mbit * 1e6 : kMissing;
  if (reader.member(entry, path, "bandwidth_hz", false))
    uav.bandwidth_hz = number_or_missing(reader.number_member(entry, path, "bandwidth_hz", true));
  else
    uav.bandwidth_hz = default_bandwidth_hz;
  return uav;
}

// A stand-in "uav" object for the single-UAV reader of the common data: valid, and replaced.
Json placeholder_uav() {
  return Json{{"altitude_m", 100}, {"max_speed_mps", 1},  {"start_m", Json::array({0, 0})},
              {"end_m", Json::array({0, 0})}, {"power_dbm", 0}, {"cache_mbit", 0}};
}

FleetScenario fleet_scenario_from_document(const Json& root) {
  if (!root.is_object() || !root.contains("uavs")) {
    // The single form (or not a scenario at all: the single reader says why).
    return fleet_from_scenario(scenario_from_json_text(root.dump()));
  }
  FieldReader reader;
  FleetScenario fleet;
  if (root.contains("uav"))
    reader.add("uav", "a scenario has exactly one of \"uav\" (one UAV) and \"uavs\" (a fleet), got both");

  Json common = Json::object();
  for (const auto& item : root.items()) {
    if (item.key() == "uavs") {
      common["uav"] = placeholder_uav();
    } else if (item.key() != "min_separation_m" && item.key() != "uav") {
      common[item.key()] = item.value();
    }
  }
  const bool common_ok = read_common(reader, [&] { fleet.common = scenario_from_json_text(common.dump()); });
  const double default_bandwidth_hz = common_ok ? fleet.common.bandwidth_hz : kMissing;

  if (root.contains("min_separation_m"))
    fleet.min_separation_m = number_or_missing(reader.number_member(root, "", "min_separation_m", true));
  const Json& uavs = root["uavs"];
  if (reader.expect_array(uavs, "uavs")) {
    if (uavs.size() > static_cast<std::size_t>(kMaxUavs))
      reader.add("uavs", "must list at most " + std::to_string(kMaxUavs) + " UAVs, got " + std::to_string(uavs.size()) +
                             " (none read)");
    else if (uavs.empty())
      reader.add("uavs", "must list at least 1 UAV, got none");
    else
      for (std::size_t m = 0; m < uavs.size(); ++m)
        fleet.uavs.push_back(read_uav(reader, uavs[m], index_path("uavs", m), default_bandwidth_hz));
  }
  if (!fleet.uavs.empty()) {  // `common` is itself a valid scenario: the first UAV's fields
    const FleetUav& first = fleet.uavs.front();
    fleet.common.altitude_m = first.altitude_m;
    fleet.common.max_speed_mps = first.max_speed_mps;
    fleet.common.start_m = first.start_m;
    fleet.common.end_m = first.end_m;
    fleet.common.uav_power_w = first.power_w;
    fleet.common.cache_bits = first.cache_bits;
  }
  // The model's rules, minus what the reading already reported for the same field.
  if (common_ok && !fleet.uavs.empty())
    for (const auto& problem : validate(fleet)) reader.add_unless_covered(problem);
  if (reader.has_problems()) throw InputError(reader.listed_problems());
  return fleet;
}

Json position_json(Vec2 p) { return Json::array({p.x, p.y}); }

Json uav_json(const FleetUav& uav) {
  Json object = Json::object();
  object["id"] = uav.id;
  object["altitude_m"] = uav.altitude_m;
  object["max_speed_mps"] = uav.max_speed_mps;
  object["start_m"] = position_json(uav.start_m);
  object["end_m"] = position_json(uav.end_m);
  object["power_dbm"] = round_significant(watt_to_dbm(uav.power_w));
  object["cache_mbit"] = round_significant(uav.cache_bits / 1e6);
  object["bandwidth_hz"] = uav.bandwidth_hz;
  return object;
}

// The single form represents a fleet exactly when it has one UAV with the whole band.
bool writes_single_form(const FleetScenario& fleet) {
  return fleet.single_form && fleet.uavs.size() == 1 && fleet.uavs[0].bandwidth_hz == fleet.common.bandwidth_hz;
}

Scenario common_with_first_uav(const FleetScenario& fleet) {
  Scenario s = fleet.uavs.empty() ? fleet.common : uav_subscenario(fleet, 0, all_devices(fleet));
  s.bandwidth_hz = fleet.common.bandwidth_hz;
  s.noise_w = fleet.common.noise_w;
  s.extra_json = fleet.common.extra_json;
  s.hd_last_uplink_slot = 0;
  return s;
}

// ---- Plans ----

FleetPlan fleet_plan_from_document(const Json& root) {
  if (!root.is_object() || !root.contains("uavs")) {
    FleetScenario one;  // the single form: its UAV is the scenario's only one
    FleetPlan plan = fleet_plan_from_plan(one, plan_from_json_text(root.dump()));
    plan.single_form = true;
    return plan;
  }
  FieldReader reader;
  FleetPlan plan;
  if (root.contains("trajectory_m"))
    reader.add("trajectory_m", "a plan has exactly one of \"trajectory_m\" (one UAV) and \"uavs\" (a fleet), got both");

  std::map<std::string, int> index_of_uav;
  const Json& uavs = root["uavs"];
  std::size_t first_length = 0;
  if (reader.expect_array(uavs, "uavs")) {
    if (uavs.size() > static_cast<std::size_t>(kMaxUavs))
      reader.add("uavs", "must list at most " + std::to_string(kMaxUavs) + " UAVs, got " + std::to_string(uavs.size()));
    else
      for (std::size_t m = 0; m < uavs.size(); ++m) {
        const std::string path = index_path("uavs", m);
        FleetTrajectory entry;
        if (reader.expect_object(uavs[m], path)) {
          if (const auto id = reader.string_member(uavs[m], path, "id", true)) {
            entry.id = *id;
            if (!index_of_uav.emplace(*id, static_cast<int>(m)).second)
              reader.add(member_path(path, "id"), "duplicate id " + Json(*id).dump());
          }
          const Json* points = reader.member(uavs[m], path, "trajectory_m", true);
          const std::string points_path = member_path(path, "trajectory_m");
          if (points && reader.expect_array(*points, points_path)) {
            for (std::size_t n = 0; n < points->size(); ++n) {
              const auto q = reader.position((*points)[n], index_path(points_path, n));
              entry.trajectory_m.push_back(q ? *q : Vec2{kMissing, kMissing});
            }
            if (m == 0)
              first_length = points->size();
            else if (points->size() != first_length)
              reader.add(points_path, "expected " + std::to_string(first_length) + " points (as uavs[0]), got " +
                                          std::to_string(points->size()));
          }
        }
        plan.uavs.push_back(std::move(entry));
      }
  }

  // The common document: the first UAV's length of zero points stands in for trajectory_m,
  // and every device loses its "uav" (read here).
  Json common = Json::object();
  std::vector<std::optional<int>> association;
  for (const auto& item : root.items()) {
    if (item.key() == "uavs") {
      common["trajectory_m"] = Json::array();
      for (std::size_t n = 0; n < first_length; ++n) common["trajectory_m"].push_back(Json::array({0, 0}));
    } else if (item.key() == "devices" && item.value().is_array()) {
      Json devices = Json::array();
      for (std::size_t k = 0; k < item.value().size(); ++k) {
        Json device = item.value()[k];
        const std::string path = index_path("devices", k);
        int u = -1;
        if (device.is_object()) {
          const Json* value = reader.member(device, path, "uav", true);
          if (value && !value->is_null()) {
            if (const auto id = reader.string(*value, member_path(path, "uav"))) {
              const auto it = index_of_uav.find(*id);
              if (it == index_of_uav.end())
                reader.add(member_path(path, "uav"), "names no UAV of \"uavs\", got " + Json(*id).dump());
              else
                u = it->second;
            }
          }
          device.erase("uav");
        }
        plan.association.push_back(u);
        devices.push_back(std::move(device));
      }
      common["devices"] = std::move(devices);
    } else if (item.key() != "trajectory_m") {
      common[item.key()] = item.value();
    }
  }
  Plan single;
  read_common(reader, [&] { single = plan_from_json_text(common.dump()); });
  if (reader.has_problems()) throw InputError(reader.listed_problems());
  plan.scenario = single.scenario;
  plan.duplex = single.duplex;
  plan.objective = single.objective;
  plan.method = single.method;
  plan.devices = std::move(single.devices);
  plan.summary = single.summary;
  plan.provenance_json = std::move(single.provenance_json);
  plan.association.resize(plan.devices.size(), -1);
  return plan;
}

}  // namespace

FleetScenario fleet_scenario_from_json_text(const std::string& text) {
  return fleet_scenario_from_document(json_io::parse_json_text(text, ""));
}

FleetScenario read_fleet_scenario(const std::string& path) {
  return fleet_scenario_from_document(json_io::parse_json_text(json_io::read_text_file(path), path));
}

std::string fleet_scenario_to_json_text(const FleetScenario& fleet) {
  const std::string single_text = scenario_to_json_text(common_with_first_uav(fleet));
  if (writes_single_form(fleet)) return single_text;
  const Json single = Json::parse(single_text);
  Json root = Json::object();
  for (const auto& item : single.items()) {
    if (item.key() == "uav") {
      root["min_separation_m"] = fleet.min_separation_m;
      Json uavs = Json::array();
      for (const FleetUav& uav : fleet.uavs) uavs.push_back(uav_json(uav));
      root["uavs"] = std::move(uavs);
    } else {
      root[item.key()] = item.value();
    }
  }
  return root.dump(1, ' ', false, Json::error_handler_t::replace) + "\n";
}

void write_fleet_scenario(const FleetScenario& fleet, const std::string& path) {
  json_io::write_text_file(path, fleet_scenario_to_json_text(fleet));
}

bool is_fleet_scenario_file(const std::string& path) {
  const Json root = json_io::parse_json_text(json_io::read_text_file(path), path);
  return root.is_object() && root.contains("uavs");
}

bool is_fleet_plan_file(const std::string& path) { return is_fleet_scenario_file(path); }

FleetPlan fleet_plan_from_json_text(const std::string& text) {
  return fleet_plan_from_document(json_io::parse_json_text(text, ""));
}

FleetPlan read_fleet_plan(const std::string& path) {
  return fleet_plan_from_document(json_io::parse_json_text(json_io::read_text_file(path), path));
}

std::string fleet_plan_to_json_text(const FleetPlan& plan) {
  Plan single;
  single.scenario = plan.scenario;
  single.duplex = plan.duplex;
  single.objective = plan.objective;
  single.method = plan.method;
  single.trajectory_m = plan.uavs.empty() ? std::vector<Vec2>{} : plan.uavs[0].trajectory_m;
  single.devices = plan.devices;
  single.summary = plan.summary;
  single.provenance_json = plan.provenance_json;
  const bool all_on_the_one_uav =
      plan.uavs.size() == 1 &&
      std::all_of(plan.association.begin(), plan.association.end(), [](int u) { return u == 0; });
  if (plan.single_form && all_on_the_one_uav) return plan_to_json_text(single);

  const Json parsed = Json::parse(plan_to_json_text(single));
  Json root = Json::object();
  for (const auto& item : parsed.items()) {
    if (item.key() == "trajectory_m") {
      Json uavs = Json::array();
      for (const FleetTrajectory& uav : plan.uavs) {
        Json points = Json::array();
        for (const Vec2& q : uav.trajectory_m) points.push_back(Json::array({q.x, q.y}));
        uavs.push_back(Json{{"id", uav.id}, {"trajectory_m", std::move(points)}});
      }
      root["uavs"] = std::move(uavs);
    } else if (item.key() == "devices") {
      Json devices = Json::array();
      for (std::size_t k = 0; k < item.value().size(); ++k) {
        Json device = Json::object();
        for (const auto& field : item.value()[k].items()) {
          device[field.key()] = field.value();
          if (field.key() == "id") {
            const int u = k < plan.association.size() ? plan.association[k] : -1;
            device["uav"] = u >= 0 && u < static_cast<int>(plan.uavs.size()) ? Json(plan.uavs[u].id) : Json(nullptr);
          }
        }
        devices.push_back(std::move(device));
      }
      root["devices"] = std::move(devices);
    } else {
      root[item.key()] = item.value();
    }
  }
  std::string text;
  json_io::write_compact_arrays(root, 0, text);
  return text + "\n";
}

void write_fleet_plan(const FleetPlan& plan, const std::string& path) {
  json_io::write_text_file(path, fleet_plan_to_json_text(plan));
}

}  // namespace uavrelay
