// Scenario files (docs/FILES.md "uavrelay-scenario/1"): reader that reports every problem with
// the field's path, and a deterministic writer whose output reads back to the same bytes.
#include <climits>
#include <cmath>
#include <limits>
#include <set>

#include "model/json_io.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay {

namespace {

using json_io::FieldReader;
using json_io::Json;
using json_io::index_path;
using json_io::round_significant;

constexpr const char* kScenarioFormat = "uavrelay-scenario/1";
constexpr double kDefaultRsiDb = -80.0;
constexpr double kDefaultRicianKDb = 10.0;
constexpr double kDefaultDevicePowerDbm = 10.0;

// A field that could not be read stays NaN (or kMissingSlot): validate() then flags the same
// path, and that duplicate is dropped because the reader already reported the field.
constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();
constexpr int kMissingSlot = INT_MIN;

const std::set<std::string>& known_top_level_keys() {
  static const std::set<std::string> keys = {"format", "name", "slots", "slot_s", "gateway_m",
                                             "uav", "channel", "devices"};
  return keys;
}

double number_or_missing(const std::optional<double>& value) { return value ? *value : kMissing; }
int slot_or_missing(const std::optional<long long>& value) { return value ? static_cast<int>(*value) : kMissingSlot; }
Vec2 position_or_missing(const std::optional<Vec2>& value) { return value ? *value : Vec2{kMissing, kMissing}; }

// A dB field that may be null, meaning a linear value of 0 (-infinity dB, which JSON cannot
// write): rsi_db null = no self-interference, rician_k_db null = Rayleigh fading.
double db_or_zero_linear(FieldReader& reader, const Json& object, const std::string& object_path, const char* key,
                         double default_db) {
  const Json* value = reader.member(object, object_path, key, false);
  if (!value) return db_to_linear(default_db);
  if (value->is_null()) return 0.0;
  const auto db = reader.number(*value, json_io::member_path(object_path, key));
  return db ? db_to_linear(*db) : kMissing;
}

void read_uav(FieldReader& reader, const Json& root, Scenario& s) {
  const Json* uav = reader.member(root, "", "uav", true);
  if (!uav || !reader.expect_object(*uav, "uav")) return;
  const std::string path = "uav";
  s.altitude_m = number_or_missing(reader.number_member(*uav, path, "altitude_m", true));
  s.max_speed_mps = number_or_missing(reader.number_member(*uav, path, "max_speed_mps", true));
  s.start_m = position_or_missing(reader.position_member(*uav, path, "start_m", true));
  s.end_m = position_or_missing(reader.position_member(*uav, path, "end_m", true));
  const auto power_dbm = reader.number_member(*uav, path, "power_dbm", true);
  s.uav_power_w = power_dbm ? dbm_to_watt(*power_dbm) : kMissing;
  const auto cache_mbit = reader.number_member(*uav, path, "cache_mbit", true);
  s.cache_bits = cache_mbit ? *cache_mbit * 1e6 : kMissing;
}

void read_channel(FieldReader& reader, const Json& root, Scenario& s) {
  const Json* channel = reader.member(root, "", "channel", true);
  if (!channel || !reader.expect_object(*channel, "channel")) return;
  const std::string path = "channel";
  s.bandwidth_hz = number_or_missing(reader.number_member(*channel, path, "bandwidth_hz", true));
  const Json* noise = reader.member(*channel, path, "noise_dbm", false);
  if (noise) {
    const auto noise_dbm = reader.number(*noise, "channel.noise_dbm");
    s.noise_w = noise_dbm ? dbm_to_watt(*noise_dbm) : kMissing;
  } else if (std::isfinite(s.bandwidth_hz) && s.bandwidth_hz > 0) {
    s.noise_w = default_noise_w(s.bandwidth_hz);
  } else {
    s.noise_w = 1.0;  // placeholder: the bandwidth is already reported, noise is not at fault
  }
  const auto ref_gain_db = reader.number_member(*channel, path, "ref_gain_db", true);
  s.ref_gain = ref_gain_db ? db_to_linear(*ref_gain_db) : kMissing;
  s.pathloss_exponent = number_or_missing(reader.number_member(*channel, path, "pathloss_exponent", true));
  s.rsi = db_or_zero_linear(reader, *channel, path, "rsi_db", kDefaultRsiDb);
  s.rician_k = db_or_zero_linear(reader, *channel, path, "rician_k_db", kDefaultRicianKDb);
  if (reader.member(*channel, path, "rate_threshold_mbps", false)) {
    const auto threshold = reader.number_member(*channel, path, "rate_threshold_mbps", true);
    s.rate_threshold_bps = threshold ? *threshold * 1e6 : kMissing;
  }
}

Device read_device(FieldReader& reader, const Json& entry, const std::string& path) {
  Device d;
  d.id.clear();
  d.position_m = {kMissing, kMissing};
  d.data_bits = kMissing;
  d.start_slot = d.end_slot = kMissingSlot;
  d.power_w = kMissing;
  if (!reader.expect_object(entry, path)) return d;  // placeholder keeps the indices aligned
  if (const auto id = reader.string_member(entry, path, "id", true)) d.id = *id;
  d.position_m = position_or_missing(reader.position_member(entry, path, "position_m", true));
  const auto data_mbit = reader.number_member(entry, path, "data_mbit", true);
  d.data_bits = data_mbit ? *data_mbit * 1e6 : kMissing;
  d.start_slot = slot_or_missing(reader.integer_member(entry, path, "start_slot", true));
  d.end_slot = slot_or_missing(reader.integer_member(entry, path, "end_slot", true));
  const Json* power = reader.member(entry, path, "power_dbm", false);
  if (!power) {
    d.power_w = dbm_to_watt(kDefaultDevicePowerDbm);
  } else {
    const auto power_dbm = reader.number(*power, json_io::member_path(path, "power_dbm"));
    d.power_w = power_dbm ? dbm_to_watt(*power_dbm) : kMissing;
  }
  return d;
}

Scenario scenario_from_document(const Json& root) {
  if (!root.is_object())
    throw InputError({{"", "expected a JSON object (a scenario) at the top level, got " + json_io::describe_value(root)}});
  FieldReader reader;
  Scenario s;
  s.slot_s = s.altitude_m = s.max_speed_mps = s.uav_power_w = s.cache_bits = kMissing;
  s.bandwidth_hz = s.noise_w = s.ref_gain = s.pathloss_exponent = s.rsi = s.rician_k = kMissing;
  s.gateway_m = s.start_m = s.end_m = {kMissing, kMissing};

  reader.check_format(root, kScenarioFormat);
  if (const auto name = reader.string_member(root, "", "name", false)) s.name = *name;
  const auto slots = reader.integer_member(root, "", "slots", true);
  s.slots = slots ? static_cast<int>(*slots) : 0;
  s.slot_s = number_or_missing(reader.number_member(root, "", "slot_s", true));
  s.gateway_m = position_or_missing(reader.position_member(root, "", "gateway_m", true));
  read_uav(reader, root, s);
  read_channel(reader, root, s);

  const Json* devices = reader.member(root, "", "devices", true);
  if (devices && reader.expect_array(*devices, "devices")) {
    if (devices->size() > static_cast<std::size_t>(kMaxDevices))
      reader.add("devices", "must list at most " + std::to_string(kMaxDevices) + " devices, got " +
                                std::to_string(devices->size()) + " (none read)");
    else
      for (std::size_t k = 0; k < devices->size(); ++k)
        s.devices.push_back(read_device(reader, (*devices)[k], index_path("devices", k)));
  }

  for (const auto& item : root.items())
    if (!known_top_level_keys().count(item.key())) s.extra_json[item.key()] = item.value().dump();

  // The model's rules, minus what the reader already reported for the same field.
  for (const auto& problem : validate(s)) reader.add_unless_covered(problem);
  if (reader.has_problems()) throw InputError(reader.listed_problems());
  return s;
}

Json position_json(Vec2 p) { return Json::array({p.x, p.y}); }

// Converted values are rounded so that file -> struct -> file gives the same digits.
Json converted(double value) { return Json(round_significant(value)); }

// -infinity dB (linear 0) is written as null, which the reader maps back to 0.
Json db_or_null(double linear) { return linear > 0 ? converted(linear_to_db(linear)) : Json(nullptr); }

}  // namespace

Scenario scenario_from_json_text(const std::string& text) {
  return scenario_from_document(json_io::parse_json_text(text, ""));
}

Scenario read_scenario(const std::string& path) {
  const std::string text = json_io::read_text_file(path);
  return scenario_from_document(json_io::parse_json_text(text, path));
}

std::string scenario_to_json_text(const Scenario& s) {
  Json root = Json::object();
  root["format"] = kScenarioFormat;
  root["name"] = s.name;
  root["slots"] = s.slots;
  root["slot_s"] = s.slot_s;
  root["gateway_m"] = position_json(s.gateway_m);

  Json uav = Json::object();
  uav["altitude_m"] = s.altitude_m;
  uav["max_speed_mps"] = s.max_speed_mps;
  uav["start_m"] = position_json(s.start_m);
  uav["end_m"] = position_json(s.end_m);
  uav["power_dbm"] = converted(watt_to_dbm(s.uav_power_w));
  uav["cache_mbit"] = converted(s.cache_bits / 1e6);
  root["uav"] = std::move(uav);

  Json channel = Json::object();
  channel["bandwidth_hz"] = s.bandwidth_hz;
  channel["noise_dbm"] = converted(watt_to_dbm(s.noise_w));
  channel["ref_gain_db"] = converted(linear_to_db(s.ref_gain));
  channel["pathloss_exponent"] = s.pathloss_exponent;
  channel["rsi_db"] = db_or_null(s.rsi);
  channel["rician_k_db"] = db_or_null(s.rician_k);
  if (s.rate_threshold_bps != 0) channel["rate_threshold_mbps"] = converted(s.rate_threshold_bps / 1e6);
  root["channel"] = std::move(channel);

  Json devices = Json::array();
  for (const Device& d : s.devices) {
    Json device = Json::object();
    device["id"] = d.id;
    device["position_m"] = position_json(d.position_m);
    device["data_mbit"] = converted(d.data_bits / 1e6);
    device["start_slot"] = d.start_slot;
    device["end_slot"] = d.end_slot;
    device["power_dbm"] = converted(watt_to_dbm(d.power_w));
    devices.push_back(std::move(device));
  }
  root["devices"] = std::move(devices);

  // Extra top-level fields, verbatim, after the model's (std::map: sorted by key).
  for (const auto& [key, text] : s.extra_json) {
    const std::string path = "extra_json." + key;
    if (known_top_level_keys().count(key)) throw InputError({{path, "clashes with a scenario field of the same name"}});
    Json value = Json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (value.is_discarded()) throw InputError({{path, "is not valid JSON text: " + text}});
    root[key] = std::move(value);
  }
  // Non-finite numbers (an invalid struct) come out as null, which the reader rejects.
  return root.dump(1, ' ', false, Json::error_handler_t::replace) + "\n";
}

void write_scenario(const Scenario& scenario, const std::string& path) {
  json_io::write_text_file(path, scenario_to_json_text(scenario));
}

}  // namespace uavrelay
