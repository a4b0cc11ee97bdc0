// Plans built from a scenario alone (empty, straight line, docs/MODEL.md equal shares) and the
// shape check every reader of a plan runs before evaluating it (docs/FILES.md "Plan").
#include <algorithm>
#include <cmath>
#include <sstream>

#include "uavrelay/channel.hpp"
#include "uavrelay/plan.hpp"

namespace uavrelay {

namespace {

// Beyond this many problems check_plan_shape stops listing and says how many more there are.
constexpr std::size_t kMaxListedShapeProblems = 20;

std::string number_text(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

DevicePlan zero_device_plan(const Device& device, int slots) {
  DevicePlan plan;
  plan.id = device.id;
  plan.served = false;
  plan.uplink_bandwidth.assign(slots, 0.0);
  plan.uplink_power_w.assign(slots, 0.0);
  plan.downlink_bandwidth.assign(slots, 0.0);
  plan.downlink_power_w.assign(slots, 0.0);
  return plan;
}

// Collects shape problems, listing the first kMaxListedShapeProblems and counting the rest.
class ShapeProblems {
 public:
  void add(std::string path, std::string message) {
    ++count_;
    if (listed_.size() < kMaxListedShapeProblems) listed_.push_back({std::move(path), std::move(message)});
  }
  // When the shape is wrong, a plan made for another scenario is the likely cause: say so first.
  void throw_if_any(const std::string& plan_scenario, const std::string& scenario_name) {
    if (count_ == 0) return;
    if (count_ > listed_.size())
      listed_.push_back({"", "... and " + std::to_string(count_ - listed_.size()) + " more problems"});
    if (!plan_scenario.empty() && plan_scenario != scenario_name)
      listed_.insert(listed_.begin(), {"scenario", "the plan was made for scenario \"" + plan_scenario +
                                                       "\", not \"" + scenario_name + "\""});
    throw InputError(std::move(listed_));
  }

 private:
  std::vector<InputProblem> listed_;
  std::size_t count_ = 0;
};

void check_series(const std::string& path, const std::vector<double>& values, int slots,
                  ShapeProblems& problems) {
  if (static_cast<int>(values.size()) != slots)
    problems.add(path, "expected " + std::to_string(slots) + " values, got " + std::to_string(values.size()));
  for (std::size_t n = 0; n < values.size(); ++n)
    if (!std::isfinite(values[n]))
      problems.add(path + "[" + std::to_string(n) + "]", "must be finite, got " + number_text(values[n]));
}

}  // namespace

int last_uplink_slot(const Scenario& scenario) {
  int last = 0;
  for (const auto& device : scenario.devices) last = std::max(last, device.end_slot);
  // A fleet UAV's share of the devices relays after the whole fleet's e_max (validate()
  // keeps the override at or after the share's own last end_slot).
  return std::max(last, scenario.hd_last_uplink_slot);
}

Windows device_windows(const Scenario& scenario, int device_index, Duplex duplex) {
  const Device& device = scenario.devices[device_index];
  Windows windows;
  windows.uplink_first = device.start_slot;
  windows.uplink_last = device.end_slot;
  // Decode-and-forward: FD relays k's data once it has been received whole (after e_k);
  // HD first collects from every device, then relays (after e_max, paper Section IV).
  windows.downlink_first = (duplex == Duplex::FD ? device.end_slot : last_uplink_slot(scenario)) + 1;
  windows.downlink_last = scenario.slots;  // empty (first > last) when the first is N + 1
  return windows;
}

std::vector<Vec2> straight_line(const Scenario& scenario) {
  const int slots = scenario.slots;
  std::vector<Vec2> line(std::max(slots, 0));
  if (slots <= 0) return line;
  line[0] = scenario.start_m;
  for (int n = 2; n <= slots; ++n) {
    const double t = static_cast<double>(n - 1) / (slots - 1);  // (n-1)/(N-1)
    line[n - 1] = {scenario.start_m.x + t * (scenario.end_m.x - scenario.start_m.x),
                   scenario.start_m.y + t * (scenario.end_m.y - scenario.start_m.y)};
  }
  if (slots >= 2) line[slots - 1] = scenario.end_m;  // exact end point, no rounding
  return line;
}

Plan empty_plan(const Scenario& scenario, Duplex duplex) {
  Plan plan;
  plan.scenario = scenario.name;
  plan.duplex = duplex;
  plan.objective = Objective::MaxServed;
  plan.method = "empty";
  plan.trajectory_m = straight_line(scenario);
  plan.devices.reserve(scenario.devices.size());
  for (const auto& device : scenario.devices) plan.devices.push_back(zero_device_plan(device, scenario.slots));
  return plan;
}

Plan equal_share_plan(const Scenario& scenario, Duplex duplex) {
  Plan plan = empty_plan(scenario, duplex);
  plan.method = "equal-share";
  const int num_devices = scenario.num_devices();
  if (num_devices == 0) return plan;
  const double share = 1.0 / num_devices;
  for (int k = 0; k < num_devices; ++k) {
    const Windows windows = device_windows(scenario, k, duplex);
    DevicePlan& device_plan = plan.devices[k];
    for (int slot = std::max(windows.uplink_first, 1); slot <= std::min(windows.uplink_last, scenario.slots); ++slot) {
      device_plan.uplink_bandwidth[slot - 1] = share;
      device_plan.uplink_power_w[slot - 1] = scenario.devices[k].power_w;
    }
    for (int slot = std::max(windows.downlink_first, 1); slot <= std::min(windows.downlink_last, scenario.slots);
         ++slot) {
      device_plan.downlink_bandwidth[slot - 1] = share;
      device_plan.downlink_power_w[slot - 1] = scenario.uav_power_w * share;
    }
  }
  return plan;
}

void check_plan_shape(const Scenario& scenario, const Plan& plan) {
  ShapeProblems problems;
  const int slots = scenario.slots;

  if (static_cast<int>(plan.trajectory_m.size()) != slots)
    problems.add("trajectory_m", "expected " + std::to_string(slots) + " points, got " +
                                     std::to_string(plan.trajectory_m.size()));
  for (std::size_t n = 0; n < plan.trajectory_m.size(); ++n) {
    const Vec2 q = plan.trajectory_m[n];
    if (!std::isfinite(q.x) || !std::isfinite(q.y))
      problems.add("trajectory_m[" + std::to_string(n) + "]",
                   "must be finite, got [" + number_text(q.x) + ", " + number_text(q.y) + "]");
  }

  if (plan.devices.size() != scenario.devices.size())
    problems.add("devices", "expected " + std::to_string(scenario.devices.size()) +
                                " entries (one per scenario device), got " + std::to_string(plan.devices.size()));
  const std::size_t common = std::min(plan.devices.size(), scenario.devices.size());
  for (std::size_t k = 0; k < plan.devices.size(); ++k) {
    const DevicePlan& device_plan = plan.devices[k];
    const std::string path = "devices[" + std::to_string(k) + "]";
    if (k < common && device_plan.id != scenario.devices[k].id)
      problems.add(path + ".id", "expected \"" + scenario.devices[k].id + "\" (scenario order), got \"" +
                                     device_plan.id + "\"");
    check_series(path + ".uplink_bandwidth", device_plan.uplink_bandwidth, slots, problems);
    check_series(path + ".uplink_power_w", device_plan.uplink_power_w, slots, problems);
    check_series(path + ".downlink_bandwidth", device_plan.downlink_bandwidth, slots, problems);
    check_series(path + ".downlink_power_w", device_plan.downlink_power_w, slots, problems);
  }
  problems.throw_if_any(plan.scenario, scenario.name);
}

}  // namespace uavrelay
