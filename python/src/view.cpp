// Python bindings of the slot-by-slot view (uavrelay/view.hpp, docs/VIEW.md): the per-slot
// rates of a plan as (K, N) numpy arrays, the per-slot table, and the mission page's HTML
// (uavrelay.Plan.view wraps it for notebooks, python/uavrelay/__init__.py).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "uavrelay/channel.hpp"
#include "uavrelay/evaluate.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"
#include "uavrelay/view.hpp"

namespace py = pybind11;
using namespace uavrelay;

namespace {

py::array_t<double> matrix(const std::vector<std::vector<double>>& rows, py::ssize_t columns) {
  py::array_t<double> a({static_cast<py::ssize_t>(rows.size()), columns});
  auto m = a.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < static_cast<py::ssize_t>(rows.size()); ++k)
    for (py::ssize_t n = 0; n < columns; ++n) m(k, n) = rows[k][n];
  return a;
}

py::tuple py_plan_rates(const Scenario& scenario, const Plan& plan) {
  check_plan_shape(scenario, plan);
  const PlanRates rates = plan_rates(scenario, plan);
  return py::make_tuple(matrix(rates.uplink_bps, scenario.slots), matrix(rates.downlink_bps, scenario.slots));
}

// The per-slot table as a dict of (K, N) arrays (states as a list of K lists of names).
py::dict py_per_slot(const Scenario& scenario, const Plan& plan) {
  check_plan_shape(scenario, plan);
  const MissionTimeline t = mission_timeline(scenario, plan, evaluate(scenario, plan));
  using Series = std::vector<double> DeviceTimeline::*;
  const std::pair<const char*, Series> fields[] = {
      {"uplink_bps", &DeviceTimeline::uplink_bps},         {"downlink_bps", &DeviceTimeline::downlink_bps},
      {"uplink_bits", &DeviceTimeline::uplink_bits},       {"downlink_bits", &DeviceTimeline::downlink_bits},
      {"collected_bits", &DeviceTimeline::collected_bits}, {"delivered_bits", &DeviceTimeline::delivered_bits},
      {"held_bits", &DeviceTimeline::held_bits},
  };
  py::dict out;
  py::list ids, states, outcomes;
  for (const DeviceTimeline& line : t.devices) {
    ids.append(line.id);
    py::list row;
    for (DeviceState s : line.state) row.append(to_string(s));
    states.append(row);
    outcomes.append(line.outcome);
  }
  out["device_ids"] = ids;
  for (const auto& [name, field] : fields) {
    std::vector<std::vector<double>> rows;
    for (const DeviceTimeline& line : t.devices) rows.push_back(line.*field);
    out[name] = matrix(rows, t.slots);
  }
  py::array_t<double> cache(t.slots);
  for (int n = 0; n < t.slots; ++n) cache.mutable_at(n) = t.cache_bits.at(0)[n];
  out["cache_bits"] = cache;
  out["state"] = states;
  out["outcome"] = outcomes;
  out["served"] = t.served;
  return out;
}

std::string py_view_html(const Scenario& scenario, const Plan& plan, bool allow_invalid) {
  check_plan_shape(scenario, plan);
  const Evaluation evaluation = evaluate(scenario, plan);
  if (!evaluation.valid && !allow_invalid) {
    std::vector<InputProblem> problems{{"plan", "does not pass the evaluator (" +
                                                    std::to_string(evaluation.violations.size()) +
                                                    " violations); allow_invalid=True to view it anyway"}};
    for (std::size_t i = 0; i < evaluation.violations.size() && i < 5; ++i)
      problems.push_back({"plan", evaluation.violations[i].constraint + ": " + evaluation.violations[i].message});
    throw InputError(std::move(problems));
  }
  return mission_view_html(scenario, plan, evaluation);
}

std::string py_fleet_view_html(const FleetScenario& fleet, const FleetPlan& plan, bool allow_invalid) {
  const FleetEvaluation evaluation = evaluate(fleet, plan);  // checks the shape first
  if (!evaluation.valid && !allow_invalid) {
    std::vector<InputProblem> problems{{"plan", "does not pass the fleet evaluator (" +
                                                    std::to_string(evaluation.violations.size()) +
                                                    " violations); allow_invalid=True to view it anyway"}};
    for (std::size_t i = 0; i < evaluation.violations.size() && i < 5; ++i)
      problems.push_back({"plan", evaluation.violations[i].constraint + ": " + evaluation.violations[i].message});
    throw InputError(std::move(problems));
  }
  return mission_view_html(fleet, plan, evaluation);
}

}  // namespace

void bind_view(py::module_& m) {
  m.def("plan_rates", &py_plan_rates, py::arg("scenario"), py::arg("plan"),
        "Per-slot planning rates (bit/s) of a plan, the evaluator's (Lemma 1): a tuple (uplink_bps, downlink_bps) "
        "of float64 (K, N) arrays, zero outside each device's windows");
  m.def("per_slot", &py_per_slot, py::arg("scenario"), py::arg("plan"),
        "The table of `uavrelay evaluate --per-slot`: dict of float64 (K, N) arrays uplink_bps, downlink_bps, "
        "uplink_bits, downlink_bits, collected_bits, delivered_bits, held_bits; cache_bits (N,); state (K lists "
        "of N names); outcome (K sentences); device_ids; served");
  m.def("view_html", &py_view_html, py::arg("scenario"), py::arg("plan"), py::kw_only(),
        py::arg("allow_invalid") = false,
        "The self-contained HTML page of `uavrelay view`; an invalid plan raises InputError unless allow_invalid");
  m.def("view_html", &py_fleet_view_html, py::arg("scenario"), py::arg("plan"), py::kw_only(),
        py::arg("allow_invalid") = false,
        "The page of a fleet plan (every UAV, each device with its own); an invalid plan raises InputError unless "
        "allow_invalid");
}
