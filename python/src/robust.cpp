// The delivery certificate in Python (Settings::delivery_target, docs/PYTHON.md): a `delivery`
// property on Plan and on SolveResult, and `certify_delivery`, which attaches a certificate to
// any plan. Added to the classes module.cpp defines, so it must be bound after them.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "uavrelay/robust.hpp"

namespace py = pybind11;
using namespace uavrelay;

namespace {

// None for a plan without a certificate; else {target, guaranteed, expected_delivered_devices,
// expected_delivered_mbit, probability, lower_bound, guaranteed_ids}, arrays in device order.
py::object delivery_dict(const Plan& plan) {
  if (plan.delivery_target <= 0) return py::none();
  py::dict d;
  d["target"] = plan.delivery_target;
  d["guaranteed"] = plan.summary.guaranteed.value_or(0);
  d["expected_delivered_devices"] = plan.summary.expected_delivered_devices.value_or(0.0);
  d["expected_delivered_mbit"] = plan.summary.expected_delivered_mbit.value_or(0.0);
  std::vector<double> probability, lower_bound;
  std::vector<std::string> ids;
  for (const DevicePlan& device : plan.devices) {
    const DeviceDelivery entry = device.delivery.value_or(DeviceDelivery{});
    probability.push_back(entry.probability);
    lower_bound.push_back(entry.lower_bound);
    if (entry.guaranteed) ids.push_back(device.id);
  }
  d["probability"] = py::array_t<double>(probability.size(), probability.data());
  d["lower_bound"] = py::array_t<double>(lower_bound.size(), lower_bound.data());
  d["guaranteed_ids"] = ids;
  return std::move(d);
}

void add_property(py::module_& m, const char* class_name, py::cpp_function getter, const char* doc) {
  py::object cls = m.attr(class_name);
  py::object property = py::module_::import("builtins").attr("property");
  cls.attr("delivery") = property(getter, py::none(), py::none(), doc);
}

}  // namespace

void bind_robust(py::module_& m) {
  add_property(m, "Plan", py::cpp_function([](const Plan& p) { return delivery_dict(p); }),
               "the delivery certificate (dict: target, guaranteed, expected_delivered_devices, "
               "expected_delivered_mbit, probability, lower_bound, guaranteed_ids), None without one");
  add_property(m, "SolveResult", py::cpp_function([](const SolveResult& r) { return delivery_dict(r.plan); }),
               "the plan's delivery certificate (settings delivery_target > 0), None otherwise");
  m.def(
      "certify_delivery",
      [](const Scenario& scenario, const Plan& plan, double target, int trials, int seed, const std::string& loop_fading) {
        Settings settings;
        settings.delivery_target = target;
        settings.delivery_trials = trials;
        settings.delivery_seed = seed;
        settings.delivery_loop_fading = loop_fading;
        require_valid(settings);
        Plan certified = plan;
        {
          py::gil_scoped_release release;
          certify_delivery(scenario, certified, target, settings);
        }
        return certified;
      },
      py::arg("scenario"), py::arg("plan"), py::arg("target"), py::kw_only(), py::arg("trials") = 10000,
      py::arg("seed") = 1, py::arg("loop_fading") = "none",
      "A copy of the plan with its delivery certificate at probability `target` (Wilson 95 % bound over "
      "`trials` fading trials of the scenario's Rician factor)");
}
