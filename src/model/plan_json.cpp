// Plan files (docs/FILES.md "uavrelay-plan/1"): reader that names the field of every problem
// (down to one slot of one series), and a deterministic writer with one-line number series.
#include <cmath>
#include <optional>

#include "model/json_io.hpp"
#include "uavrelay/plan.hpp"

namespace uavrelay {

namespace {

using json_io::FieldReader;
using json_io::index_path;
using json_io::Json;
using json_io::member_path;

constexpr const char* kPlanFormat = "uavrelay-plan/1";

// One per-slot series of a device, e.g. "uplink_power_w": numbers, one per trajectory point.
std::vector<double> read_series(FieldReader& reader, const Json& device, const std::string& device_path,
                                const char* key, std::size_t expected_length, bool length_known) {
  std::vector<double> values;
  const Json* array = reader.member(device, device_path, key, true);
  const std::string path = member_path(device_path, key);
  if (!array || !reader.expect_array(*array, path)) return values;
  values.reserve(array->size());
  for (std::size_t n = 0; n < array->size(); ++n) {
    const auto value = reader.number((*array)[n], index_path(path, n));
    values.push_back(value ? *value : std::nan(""));
  }
  if (length_known && values.size() != expected_length)
    reader.add(path, "expected " + std::to_string(expected_length) + " values (one per trajectory_m point), got " +
                         std::to_string(values.size()));
  return values;
}

void read_summary(FieldReader& reader, const Json& root, PlanSummary& summary) {
  const Json* object = reader.member(root, "", "summary", false);
  if (!object || !reader.expect_object(*object, "summary")) return;
  if (const auto v = reader.integer_member(*object, "summary", "served", false)) summary.served = static_cast<int>(*v);
  if (const auto v = reader.number_member(*object, "summary", "served_throughput_mbit", false))
    summary.served_throughput_mbit = *v;
  if (const auto v = reader.number_member(*object, "summary", "total_throughput_mbit", false))
    summary.total_throughput_mbit = *v;
  if (const auto v = reader.number_member(*object, "summary", "solve_s", false)) summary.solve_s = *v;
  if (const auto v = reader.integer_member(*object, "summary", "iterations", false))
    summary.iterations = static_cast<int>(*v);
  // The delivery certificate's totals (plans with a delivery_target).
  if (const auto v = reader.integer_member(*object, "summary", "guaranteed", false)) {
    if (*v >= 0) summary.guaranteed = static_cast<int>(*v);
    else reader.add("summary.guaranteed", "must be >= 0, got " + std::to_string(*v));
  }
  if (const auto v = reader.number_member(*object, "summary", "expected_delivered_devices", false))
    summary.expected_delivered_devices = *v;
  if (const auto v = reader.number_member(*object, "summary", "expected_delivered_mbit", false))
    summary.expected_delivered_mbit = *v;
}

// A probability in [0, 1] (also refuses NaN, which a JSON number cannot be, but be explicit).
std::optional<double> probability_member(FieldReader& reader, const Json& object, const std::string& path,
                                         const char* key, bool required) {
  const auto v = reader.number_member(object, path, key, required);
  if (v && !(*v >= 0.0 && *v <= 1.0)) {
    reader.add(member_path(path, key), "must be a probability in [0, 1], got " + json_io::number_text(*v));
    return std::nullopt;
  }
  return v;
}

// The device's entry of the delivery certificate: all three fields or none.
void read_device_delivery(FieldReader& reader, const Json& entry, const std::string& path, DevicePlan& device) {
  const bool any = entry.contains("delivery_probability") || entry.contains("delivery_lower_bound") ||
                   entry.contains("delivery_guaranteed");
  if (!any) return;
  const auto probability = probability_member(reader, entry, path, "delivery_probability", true);
  const auto lower_bound = probability_member(reader, entry, path, "delivery_lower_bound", true);
  std::optional<bool> guaranteed;
  if (const Json* g = reader.member(entry, path, "delivery_guaranteed", true))
    guaranteed = reader.boolean(*g, member_path(path, "delivery_guaranteed"));
  if (!probability || !lower_bound || !guaranteed) return;
  if (*lower_bound > *probability)
    reader.add(member_path(path, "delivery_lower_bound"), "must be <= delivery_probability (" +
                                                               json_io::number_text(*probability) + "), got " +
                                                               json_io::number_text(*lower_bound));
  device.delivery = DeviceDelivery{*probability, *lower_bound, *guaranteed};
}

Plan plan_from_document(const Json& root) {
  if (!root.is_object())
    throw InputError({{"", "expected a JSON object (a plan) at the top level, got " + json_io::describe_value(root)}});
  FieldReader reader;
  Plan plan;
  reader.check_format(root, kPlanFormat);
  // Ids and names are printed in reports: no control characters (json_io.hpp).
  const auto plain_text = [&reader](const std::string& path, const std::string& text) {
    if (const std::string bad = json_io::control_character_problem(text); !bad.empty()) reader.add(path, bad);
  };
  if (const auto name = reader.string_member(root, "", "scenario", true)) {
    plan.scenario = *name;
    plain_text("scenario", *name);
  }
  if (const auto duplex = reader.string_member(root, "", "duplex", true)) {
    if (*duplex == "fd" || *duplex == "hd")
      plan.duplex = duplex_from_string(*duplex);
    else
      reader.add("duplex", "must be \"fd\" or \"hd\", got " + Json(*duplex).dump());
  }
  if (const auto objective = reader.string_member(root, "", "objective", true)) {
    if (*objective == "max-served" || *objective == "max-throughput")
      plan.objective = objective_from_string(*objective);
    else
      reader.add("objective", "must be \"max-served\" or \"max-throughput\", got " + Json(*objective).dump());
  }
  if (const auto method = reader.string_member(root, "", "method", true)) {
    plan.method = *method;
    plain_text("method", *method);
  }
  if (const auto target = reader.number_member(root, "", "delivery_target", false)) {
    if (*target >= 0.0 && *target < 1.0) plan.delivery_target = *target;
    else reader.add("delivery_target", "must be in [0, 1) (0 = no certificate), got " + json_io::number_text(*target));
  }

  bool trajectory_ok = false;
  const Json* trajectory = reader.member(root, "", "trajectory_m", true);
  if (trajectory && reader.expect_array(*trajectory, "trajectory_m")) {
    trajectory_ok = true;
    for (std::size_t n = 0; n < trajectory->size(); ++n) {
      const auto point = reader.position((*trajectory)[n], index_path("trajectory_m", n));
      plan.trajectory_m.push_back(point ? *point : Vec2{std::nan(""), std::nan("")});
    }
  }
  const std::size_t slots = plan.trajectory_m.size();

  const Json* devices = reader.member(root, "", "devices", true);
  if (devices && reader.expect_array(*devices, "devices")) {
    for (std::size_t k = 0; k < devices->size(); ++k) {
      const std::string path = index_path("devices", k);
      const Json& entry = (*devices)[k];
      DevicePlan device;
      if (reader.expect_object(entry, path)) {
        if (const auto id = reader.string_member(entry, path, "id", true)) {
          device.id = *id;
          plain_text(member_path(path, "id"), *id);
        }
        if (const Json* served = reader.member(entry, path, "served", true))
          if (const auto claim = reader.boolean(*served, member_path(path, "served"))) device.served = *claim;
        read_device_delivery(reader, entry, path, device);
        device.uplink_bandwidth = read_series(reader, entry, path, "uplink_bandwidth", slots, trajectory_ok);
        device.uplink_power_w = read_series(reader, entry, path, "uplink_power_w", slots, trajectory_ok);
        device.downlink_bandwidth = read_series(reader, entry, path, "downlink_bandwidth", slots, trajectory_ok);
        device.downlink_power_w = read_series(reader, entry, path, "downlink_power_w", slots, trajectory_ok);
      }
      plan.devices.push_back(std::move(device));
    }
  }

  read_summary(reader, root, plan.summary);
  if (const Json* provenance = reader.member(root, "", "provenance", false))
    if (reader.expect_object(*provenance, "provenance")) plan.provenance_json = provenance->dump();

  if (reader.has_problems()) throw InputError(reader.listed_problems());
  return plan;
}

Json series_json(const std::vector<double>& values) {
  Json array = Json::array();
  for (double v : values) array.push_back(v);
  return array;
}

}  // namespace

Plan plan_from_json_text(const std::string& text) { return plan_from_document(json_io::parse_json_text(text, "")); }

Plan read_plan(const std::string& path) {
  const std::string text = json_io::read_text_file(path);
  return plan_from_document(json_io::parse_json_text(text, path));
}

std::string plan_to_json_text(const Plan& plan) {
  Json root = Json::object();
  root["format"] = kPlanFormat;
  root["scenario"] = plan.scenario;
  root["duplex"] = to_string(plan.duplex);
  root["objective"] = to_string(plan.objective);
  root["method"] = plan.method;
  if (plan.delivery_target > 0) root["delivery_target"] = plan.delivery_target;
  Json trajectory = Json::array();
  for (const Vec2& q : plan.trajectory_m) trajectory.push_back(Json::array({q.x, q.y}));
  root["trajectory_m"] = std::move(trajectory);

  Json devices = Json::array();
  for (const DevicePlan& d : plan.devices) {
    Json device = Json::object();
    device["id"] = d.id;
    device["served"] = d.served;
    if (d.delivery) {
      device["delivery_probability"] = d.delivery->probability;
      device["delivery_lower_bound"] = d.delivery->lower_bound;
      device["delivery_guaranteed"] = d.delivery->guaranteed;
    }
    device["uplink_bandwidth"] = series_json(d.uplink_bandwidth);
    device["uplink_power_w"] = series_json(d.uplink_power_w);
    device["downlink_bandwidth"] = series_json(d.downlink_bandwidth);
    device["downlink_power_w"] = series_json(d.downlink_power_w);
    devices.push_back(std::move(device));
  }
  root["devices"] = std::move(devices);

  Json summary = Json::object();
  summary["served"] = plan.summary.served;
  summary["served_throughput_mbit"] = plan.summary.served_throughput_mbit;
  summary["total_throughput_mbit"] = plan.summary.total_throughput_mbit;
  summary["solve_s"] = plan.summary.solve_s;
  summary["iterations"] = plan.summary.iterations;
  if (plan.summary.guaranteed) summary["guaranteed"] = *plan.summary.guaranteed;
  if (plan.summary.expected_delivered_devices)
    summary["expected_delivered_devices"] = *plan.summary.expected_delivered_devices;
  if (plan.summary.expected_delivered_mbit) summary["expected_delivered_mbit"] = *plan.summary.expected_delivered_mbit;
  root["summary"] = std::move(summary);

  if (!plan.provenance_json.empty()) {
    Json provenance = Json::parse(plan.provenance_json, nullptr, /*allow_exceptions=*/false);
    if (provenance.is_discarded() || !provenance.is_object())
      throw InputError({{"provenance", "provenance_json must be the text of a JSON object, got: " + plan.provenance_json}});
    root["provenance"] = std::move(provenance);
  }

  std::string text;
  json_io::write_compact_arrays(root, 0, text);
  return text + "\n";
}

void write_plan(const Plan& plan, const std::string& path) { json_io::write_text_file(path, plan_to_json_text(plan)); }

}  // namespace uavrelay
