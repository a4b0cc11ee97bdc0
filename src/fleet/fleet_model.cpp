// Fleet scenarios and plans as data (docs/MODEL.md "Fleets"): conversions to and from the
// single-UAV model, validation, and the shape check of a fleet plan.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "model/json_io.hpp"
#include "uavrelay/fleet.hpp"

namespace uavrelay {

namespace {

using json_io::number_text;

std::string uav_path(int m) { return "uavs[" + std::to_string(m) + "]"; }

// 3-D distance between two UAVs at ground points a, b.
double uav_distance(const FleetUav& u, Vec2 a, const FleetUav& v, Vec2 b) {
  const double dh = u.altitude_m - v.altitude_m;
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + dh * dh);
}

// A problem validate(Scenario) found on the subscenario of UAV m, renamed to the fleet
// file's field: "uav.max_speed_mps" -> "uavs[m].max_speed_mps".
InputProblem renamed_uav_problem(InputProblem problem, int m) {
  const std::string to = uav_path(m) + ".";
  auto replace_all = [&to](std::string& text) {
    for (std::size_t at = text.find("uav."); at != std::string::npos; at = text.find("uav.", at + to.size())) {
      // Only whole words: not "...uavs[0].x" nor part of a longer name.
      if (at > 0 && (std::isalnum(static_cast<unsigned char>(text[at - 1])) || text[at - 1] == '_')) {
        at += 1;
        continue;
      }
      text.replace(at, 4, to);
    }
  };
  replace_all(problem.path);
  replace_all(problem.message);
  return problem;
}

}  // namespace

FleetScenario fleet_from_scenario(const Scenario& scenario) {
  FleetScenario fleet;
  fleet.common = scenario;
  fleet.common.hd_last_uplink_slot = 0;
  FleetUav uav;
  uav.id = "u1";
  uav.altitude_m = scenario.altitude_m;
  uav.max_speed_mps = scenario.max_speed_mps;
  uav.start_m = scenario.start_m;
  uav.end_m = scenario.end_m;
  uav.power_w = scenario.uav_power_w;
  uav.cache_bits = scenario.cache_bits;
  uav.bandwidth_hz = scenario.bandwidth_hz;
  fleet.uavs.push_back(uav);
  fleet.single_form = true;
  return fleet;
}

std::vector<int> all_devices(const FleetScenario& fleet) {
  std::vector<int> indices(fleet.common.devices.size());
  for (std::size_t k = 0; k < indices.size(); ++k) indices[k] = static_cast<int>(k);
  return indices;
}

Scenario uav_subscenario(const FleetScenario& fleet, int m, const std::vector<int>& device_indices) {
  const FleetUav& uav = fleet.uavs.at(static_cast<std::size_t>(m));
  Scenario s = fleet.common;
  s.altitude_m = uav.altitude_m;
  s.max_speed_mps = uav.max_speed_mps;
  s.start_m = uav.start_m;
  s.end_m = uav.end_m;
  s.uav_power_w = uav.power_w;
  s.cache_bits = uav.cache_bits;
  // The same noise density over UAV m's band: sigma_m^2 = sigma^2 B^m / B (exactly sigma^2
  // when B^m = B, so that M = 1 is the single-UAV scenario bit for bit).
  if (uav.bandwidth_hz != fleet.common.bandwidth_hz)
    s.noise_w = fleet.common.noise_w * (uav.bandwidth_hz / fleet.common.bandwidth_hz);
  s.bandwidth_hz = uav.bandwidth_hz;
  s.devices.clear();
  s.devices.reserve(device_indices.size());
  for (int k : device_indices) s.devices.push_back(fleet.common.devices.at(static_cast<std::size_t>(k)));
  // HD: every UAV relays after e_max over all the fleet's devices (docs/MODEL.md "Fleets").
  const int fleet_last_uplink = last_uplink_slot(fleet.common);
  int share_last_uplink = 0;
  for (const Device& d : s.devices) share_last_uplink = std::max(share_last_uplink, d.end_slot);
  s.hd_last_uplink_slot = fleet_last_uplink > share_last_uplink ? fleet_last_uplink : 0;
  return s;
}

std::vector<InputProblem> validate(const FleetScenario& fleet) {
  std::vector<InputProblem> problems;
  const int num_uavs = fleet.num_uavs();
  if (num_uavs < 1) problems.push_back({"uavs", "must list at least 1 UAV, got none"});
  if (num_uavs > kMaxUavs)
    problems.push_back({"uavs", "must list at most " + std::to_string(kMaxUavs) + " UAVs, got " + std::to_string(num_uavs)});
  if (!std::isfinite(fleet.min_separation_m) || fleet.min_separation_m < 0)
    problems.push_back({"min_separation_m", "must be a finite number >= 0 (m; 0 = no separation), got " +
                                                number_text(fleet.min_separation_m)});
  if (num_uavs < 1 || num_uavs > kMaxUavs) {
    for (auto& p : validate(fleet.common)) problems.push_back(std::move(p));
    return problems;
  }

  // The common data: validate() of the first UAV's subscenario, without its UAV fields.
  const bool band_ok_common = std::isfinite(fleet.common.bandwidth_hz) && fleet.common.bandwidth_hz > 0;
  std::map<std::string, int> first_uav_of_id;
  std::vector<bool> uav_ok(num_uavs, true);
  for (int m = 0; m < num_uavs; ++m) {
    const FleetUav& uav = fleet.uavs[m];
    const std::string path = uav_path(m);
    if (uav.id.empty()) {
      problems.push_back({path + ".id", "must be a non-empty string"});
    } else {
      const auto [it, inserted] = first_uav_of_id.emplace(uav.id, m);
      if (!inserted)
        problems.push_back({path + ".id", "duplicate id " + json_io::Json(uav.id).dump() + " (already used by " +
                                              uav_path(it->second) + ")"});
    }
    const bool band_ok = std::isfinite(uav.bandwidth_hz) && uav.bandwidth_hz > 0;
    if (!band_ok)
      problems.push_back({path + ".bandwidth_hz", "must be > 0 (Hz), got " + number_text(uav.bandwidth_hz)});
    FleetScenario checked = fleet;
    if (!band_ok || !band_ok_common) checked.uavs[m].bandwidth_hz = fleet.common.bandwidth_hz;  // reported above
    const Scenario sub = uav_subscenario(checked, m, all_devices(fleet));
    for (auto& problem : validate(sub)) {
      const bool is_uav_field = problem.path.rfind("uav.", 0) == 0;
      if (is_uav_field) {
        uav_ok[m] = false;
        problems.push_back(renamed_uav_problem(std::move(problem), m));
      } else if (m == 0) {  // the common data, the same for every UAV: reported once
        problems.push_back(std::move(problem));
      }
    }
  }

  // Separation at the start and at the end points: no plan can meet it otherwise.
  const double d_sep = fleet.min_separation_m;
  if (std::isfinite(d_sep) && d_sep > 0) {
    for (int m = 0; m < num_uavs; ++m)
      for (int j = m + 1; j < num_uavs; ++j) {
        if (!uav_ok[m] || !uav_ok[j]) continue;
        const FleetUav &u = fleet.uavs[m], &v = fleet.uavs[j];
        const double at_start = uav_distance(u, u.start_m, v, v.start_m);
        const double at_end = uav_distance(u, u.end_m, v, v.end_m);
        if (at_start < d_sep)
          problems.push_back({uav_path(j) + ".start_m", "is " + number_text(at_start) + " m (3-D) from " + uav_path(m) +
                                                            ".start_m, less than min_separation_m " + number_text(d_sep)});
        if (at_end < d_sep)
          problems.push_back({uav_path(j) + ".end_m", "is " + number_text(at_end) + " m (3-D) from " + uav_path(m) +
                                                          ".end_m, less than min_separation_m " + number_text(d_sep)});
      }
  }
  return problems;
}

void require_valid(const FleetScenario& fleet) {
  auto problems = validate(fleet);
  if (!problems.empty()) throw InputError(std::move(problems));
}

// ---- Plans ----

FleetPlan empty_fleet_plan(const FleetScenario& fleet, Duplex duplex) {
  FleetPlan plan;
  plan.scenario = fleet.common.name;
  plan.duplex = duplex;
  plan.method = "empty";
  for (int m = 0; m < fleet.num_uavs(); ++m) {
    const Scenario sub = uav_subscenario(fleet, m, {});
    plan.uavs.push_back({fleet.uavs[m].id, straight_line(sub)});
  }
  const Plan zeros = empty_plan(fleet.common, duplex);
  plan.devices = zeros.devices;
  plan.association.assign(fleet.common.devices.size(), -1);
  return plan;
}

FleetPlan fleet_plan_from_plan(const FleetScenario& fleet, const Plan& single) {
  FleetPlan plan;
  plan.scenario = single.scenario;
  plan.duplex = single.duplex;
  plan.objective = single.objective;
  plan.method = single.method;
  plan.uavs.push_back({fleet.uavs.empty() ? std::string("u1") : fleet.uavs[0].id, single.trajectory_m});
  plan.devices = single.devices;
  plan.association.assign(single.devices.size(), 0);
  plan.summary = single.summary;
  plan.provenance_json = single.provenance_json;
  return plan;
}

std::vector<int> devices_of_uav(const FleetPlan& plan, int m) {
  std::vector<int> indices;
  for (std::size_t k = 0; k < plan.association.size(); ++k)
    if (plan.association[k] == m) indices.push_back(static_cast<int>(k));
  return indices;
}

Plan uav_subplan(const FleetPlan& plan, int m, const std::vector<int>& device_indices) {
  Plan sub;
  sub.scenario = plan.scenario;
  sub.duplex = plan.duplex;
  sub.objective = plan.objective;
  sub.method = plan.method;
  sub.trajectory_m = plan.uavs.at(static_cast<std::size_t>(m)).trajectory_m;
  sub.devices.reserve(device_indices.size());
  for (int k : device_indices) sub.devices.push_back(plan.devices.at(static_cast<std::size_t>(k)));
  return sub;
}

void check_fleet_plan_shape(const FleetScenario& fleet, const FleetPlan& plan) {
  std::vector<InputProblem> problems;
  const int slots = fleet.common.slots;
  if (plan.uavs.size() != fleet.uavs.size())
    problems.push_back({"uavs", "expected " + std::to_string(fleet.uavs.size()) + " entries (one per scenario UAV), got " +
                                    std::to_string(plan.uavs.size())});
  for (std::size_t m = 0; m < plan.uavs.size(); ++m) {
    const std::string path = uav_path(static_cast<int>(m));
    const bool any_id = plan.single_form && fleet.uavs.size() == 1;  // the one UAV, whatever its id
    if (m < fleet.uavs.size() && !any_id && plan.uavs[m].id != fleet.uavs[m].id)
      problems.push_back({path + ".id", "expected \"" + fleet.uavs[m].id + "\" (scenario order), got \"" +
                                            plan.uavs[m].id + "\""});
    const auto& q = plan.uavs[m].trajectory_m;
    if (static_cast<int>(q.size()) != slots)
      problems.push_back({path + ".trajectory_m", "expected " + std::to_string(slots) + " points, got " +
                                                      std::to_string(q.size())});
    for (std::size_t n = 0; n < q.size(); ++n)
      if (!std::isfinite(q[n].x) || !std::isfinite(q[n].y)) {
        problems.push_back({path + ".trajectory_m[" + std::to_string(n) + "]", "must be finite"});
        break;
      }
  }
  if (plan.association.size() != plan.devices.size())
    problems.push_back({"devices", "the association has " + std::to_string(plan.association.size()) +
                                       " entries for " + std::to_string(plan.devices.size()) + " devices"});
  for (std::size_t k = 0; k < plan.association.size(); ++k) {
    const int u = plan.association[k];
    if (u < -1 || u >= static_cast<int>(plan.uavs.size()))
      problems.push_back({"devices[" + std::to_string(k) + "].uav", "names no UAV of the plan (index " +
                                                                        std::to_string(u) + ")"});
  }
  if (!problems.empty()) {
    if (problems.size() > json_io::kMaxListedProblems) problems.resize(json_io::kMaxListedProblems);
    throw InputError(std::move(problems));
  }
  // The devices' arrays: the single-UAV shape check on a plan of every device.
  Plan all;
  all.scenario = plan.scenario;
  all.trajectory_m.assign(static_cast<std::size_t>(std::max(slots, 0)), Vec2{});
  all.devices = plan.devices;
  check_plan_shape(fleet.common, all);
}

}  // namespace uavrelay
