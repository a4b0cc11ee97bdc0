// The fleet evaluator (docs/MODEL.md "Fleets", docs/EVALUATOR.md): every UAV's part is
// checked by the single-UAV evaluator on that UAV's subscenario (its band, noise, power,
// cache, end points and the fleet's e_max), which is exactly the fleet model restricted to
// one UAV because the bands are orthogonal; what couples the UAVs is checked here: the
// association (an unassociated device has no link and is not served) and the separation of
// every pair in every slot.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "evaluate/violation_list.hpp"
#include "uavrelay/fleet.hpp"

namespace uavrelay {

namespace {

std::string format_number(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

bool any_nonzero(const DevicePlan& d) {
  auto nonzero = [](const std::vector<double>& v) {
    return std::any_of(v.begin(), v.end(), [](double x) { return x != 0.0; });
  };
  return nonzero(d.uplink_bandwidth) || nonzero(d.uplink_power_w) || nonzero(d.downlink_bandwidth) ||
         nonzero(d.downlink_power_w);
}

FleetViolation tagged(const Violation& violation, const std::string& uav) {
  FleetViolation v;
  static_cast<Violation&>(v) = violation;
  v.uav = uav;
  v.message = "UAV " + uav + ": " + violation.message;
  return v;
}

}  // namespace

FleetEvaluation evaluate(const FleetScenario& fleet, const FleetPlan& plan, const EvaluationOptions& options) {
  check_fleet_plan_shape(fleet, plan);
  FleetEvaluation result;
  const int num_uavs = fleet.num_uavs();
  const int slots = fleet.common.slots;
  result.devices.resize(fleet.common.devices.size());
  for (std::size_t k = 0; k < result.devices.size(); ++k) {
    result.devices[k].id = fleet.common.devices[k].id;
    result.devices[k].claimed_served = plan.devices[k].served;
  }

  // Each UAV with its own devices: the single-UAV model exactly.
  for (int m = 0; m < num_uavs; ++m) {
    const std::vector<int> mine = devices_of_uav(plan, m);
    const Scenario sub = uav_subscenario(fleet, m, mine);
    const Plan sub_plan = uav_subplan(plan, m, mine);
    const Evaluation e = evaluate(sub, sub_plan, options);
    UavEvaluation u;
    u.id = fleet.uavs[m].id;
    u.devices = static_cast<int>(mine.size());
    u.served = e.served;
    u.served_throughput_bits = e.served_throughput_bits;
    u.total_throughput_bits = e.total_throughput_bits;
    u.cache_bits = e.cache_bits;
    u.max_cache_bits = e.max_cache_bits;
    result.uavs.push_back(std::move(u));
    for (std::size_t i = 0; i < mine.size(); ++i) result.devices[mine[i]] = e.devices[i];
    for (const Violation& violation : e.violations) result.violations.push_back(tagged(violation, fleet.uavs[m].id));
  }

  // Unassociated devices: no UAV collects or relays their data (docs/MODEL.md "Fleets").
  for (std::size_t k = 0; k < plan.devices.size(); ++k) {
    if (plan.association[k] >= 0) continue;
    const std::string& id = fleet.common.devices[k].id;
    if (any_nonzero(plan.devices[k])) {
      FleetViolation v;
      v.constraint = "unassociated-links";
      v.device = id;
      v.message = "device " + id + " has no UAV (\"uav\": null) but some of its bandwidths or powers are not zero";
      result.violations.push_back(std::move(v));
    }
    if (plan.devices[k].served) {
      FleetViolation v;
      v.constraint = "served-claim";
      v.device = id;
      v.amount = fleet.common.devices[k].data_bits;
      v.message = "device " + id + " is declared served but has no UAV";
      result.violations.push_back(std::move(v));
    }
  }

  // Separation of every pair in every slot, with the end points' 1e-3 m tolerance.
  result.min_separation_found_m = std::numeric_limits<double>::infinity();
  const double d_sep = fleet.min_separation_m;
  for (int m = 0; m < num_uavs; ++m)
    for (int j = m + 1; j < num_uavs; ++j) {
      const double dh = fleet.uavs[m].altitude_m - fleet.uavs[j].altitude_m;
      const auto& a = plan.uavs[m].trajectory_m;
      const auto& b = plan.uavs[j].trajectory_m;
      for (int n = 0; n < slots; ++n) {
        const double dx = a[n].x - b[n].x, dy = a[n].y - b[n].y;
        const double distance = std::sqrt(dx * dx + dy * dy + dh * dh);
        result.min_separation_found_m = std::min(result.min_separation_found_m, distance);
        if (d_sep <= 0 || distance >= d_sep - options.endpoint_tolerance_m) continue;
        FleetViolation v;
        v.constraint = "separation";
        v.slot = n + 1;
        v.uav = fleet.uavs[m].id;
        v.other_uav = fleet.uavs[j].id;
        v.amount = d_sep - distance;
        v.message = "slot " + std::to_string(n + 1) + ": UAVs " + v.uav + " and " + v.other_uav + " are " +
                    format_number(distance) + " m apart (3-D), less than min_separation_m " + format_number(d_sep) +
                    " (tolerance " + format_number(options.endpoint_tolerance_m) + " m)";
        result.violations.push_back(std::move(v));
      }
    }

  result.claims_true = true;
  for (std::size_t k = 0; k < result.devices.size(); ++k) {
    const DeviceEvaluation& d = result.devices[k];
    if (d.served != d.claimed_served) result.claims_true = false;
    if (d.served) {
      ++result.served;
      result.served_throughput_bits += fleet.common.devices[k].data_bits;
    }
    result.total_throughput_bits += d.delivered_bits;
  }
  result.valid = result.violations.empty();
  return result;
}

std::string fleet_evaluation_report(const FleetScenario& fleet, const FleetEvaluation& e) {
  std::ostringstream out;
  char line[256];
  out << (e.valid ? "VALID" : "INVALID") << " fleet plan for scenario \"" << fleet.common.name << "\" ("
      << e.violations.size() << " violation" << (e.violations.size() == 1 ? "" : "s") << ")\n";
  std::snprintf(line, sizeof line, "served: %d of %d devices by %d UAVs (claims %s)\n", e.served,
                fleet.num_devices(), fleet.num_uavs(), e.claims_true ? "true" : "false");
  out << line;
  std::snprintf(line, sizeof line, "served throughput: %.6f Mbit\ntotal throughput:  %.6f Mbit\n",
                e.served_throughput_bits / 1e6, e.total_throughput_bits / 1e6);
  out << line;
  if (fleet.num_uavs() > 1) {
    std::snprintf(line, sizeof line, "closest UAVs: %.3f m (min_separation_m %.3f)\n", e.min_separation_found_m,
                  fleet.min_separation_m);
    out << line;
  }
  out << "\n";
  std::snprintf(line, sizeof line, "%-10s %8s %7s %14s %14s %16s\n", "uav", "devices", "served", "served_Mbit",
                "total_Mbit", "max_cache_Mbit");
  out << line;
  for (std::size_t m = 0; m < e.uavs.size(); ++m) {
    const UavEvaluation& u = e.uavs[m];
    std::snprintf(line, sizeof line, "%-10s %8d %7d %14.6f %14.6f %9.3f/%-6.0f\n", u.id.c_str(), u.devices, u.served,
                  u.served_throughput_bits / 1e6, u.total_throughput_bits / 1e6, u.max_cache_bits / 1e6,
                  fleet.uavs[m].cache_bits / 1e6);
    out << line;
  }
  evaluate_internal::write_violation_list(out, e.violations);
  return out.str();
}

std::string fleet_evaluation_to_json_text(const FleetEvaluation& e) {
  using nlohmann::json;
  json root;
  root["valid"] = e.valid;
  root["claims_true"] = e.claims_true;
  root["served"] = e.served;
  root["served_throughput_mbit"] = e.served_throughput_bits / 1e6;
  root["total_throughput_mbit"] = e.total_throughput_bits / 1e6;
  if (std::isfinite(e.min_separation_found_m)) root["min_separation_found_m"] = e.min_separation_found_m;
  json uavs = json::array();
  for (const UavEvaluation& u : e.uavs) {
    json cache = json::array();
    for (double bits : u.cache_bits) cache.push_back(bits / 1e6);
    uavs.push_back({{"id", u.id},
                    {"devices", u.devices},
                    {"served", u.served},
                    {"served_throughput_mbit", u.served_throughput_bits / 1e6},
                    {"total_throughput_mbit", u.total_throughput_bits / 1e6},
                    {"max_cache_mbit", u.max_cache_bits / 1e6},
                    {"cache_mbit", std::move(cache)}});
  }
  root["uavs"] = std::move(uavs);
  json devices = json::array();
  for (const DeviceEvaluation& d : e.devices)
    devices.push_back({{"id", d.id},
                       {"served", d.served},
                       {"claimed_served", d.claimed_served},
                       {"uplink_mbit", d.uplink_bits / 1e6},
                       {"downlink_mbit", d.downlink_bits / 1e6},
                       {"collected_mbit", d.collected_bits / 1e6},
                       {"delivered_mbit", d.delivered_bits / 1e6}});
  root["devices"] = std::move(devices);
  json lines = json::array(), details = json::array();
  for (const FleetViolation& v : e.violations) {
    lines.push_back(evaluate_internal::violation_line(v));
    details.push_back({{"constraint", v.constraint},
                       {"slot", v.slot},
                       {"uav", v.uav},
                       {"other_uav", v.other_uav},
                       {"device", v.device},
                       {"amount", v.amount},
                       {"message", v.message}});
  }
  root["violation_count"] = e.violations.size();
  root["violations"] = std::move(lines);
  root["violation_details"] = std::move(details);
  return root.dump(2) + "\n";
}

}  // namespace uavrelay
