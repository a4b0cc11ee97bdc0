// Fleets in Python (docs/PYTHON.md "Fleets"): FleetScenario, FleetPlan with trajectories as
// an (M, N, 2) array and the association as a (K,) array, the fleet evaluator, bound and the
// planning methods (joint sca, partitioned and the benchmarks).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include "guards.hpp"
#include "uavrelay/fleet.hpp"
#include "uavrelay/interrupt.hpp"

namespace py = pybind11;

namespace uavrelay {

namespace {

py::object json_loads(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

// A Python value as the text a --set value would be: True -> "true", 1.5 -> "1.5".
std::string value_text(const std::string& field, const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value) || py::isinstance<py::str>(value))
    return py::str(value);
  throw InputError({{field, "expected a number, a bool or a str, got a " +
                                std::string(py::str(py::type::of(value).attr("__name__")))}});
}

py::array_t<double> trajectories_array(const FleetPlan& plan) {
  const std::size_t num_uavs = plan.uavs.size();
  const std::size_t slots = num_uavs ? plan.uavs[0].trajectory_m.size() : 0;
  py::array_t<double> out({num_uavs, slots, std::size_t{2}});
  auto view = out.mutable_unchecked<3>();
  for (std::size_t m = 0; m < num_uavs; ++m)
    for (std::size_t n = 0; n < slots; ++n) {
      view(m, n, 0) = plan.uavs[m].trajectory_m[n].x;
      view(m, n, 1) = plan.uavs[m].trajectory_m[n].y;
    }
  return out;
}

void set_trajectories(FleetPlan& plan, const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
  const std::size_t num_uavs = plan.uavs.size();
  const std::size_t slots = num_uavs ? plan.uavs[0].trajectory_m.size() : 0;
  if (a.ndim() != 3 || static_cast<std::size_t>(a.shape(0)) != num_uavs ||
      static_cast<std::size_t>(a.shape(1)) != slots || a.shape(2) != 2)
    throw InputError({{"trajectories", "expected shape (" + std::to_string(num_uavs) + ", " + std::to_string(slots) +
                                           ", 2), got an array of " + std::to_string(a.ndim()) + " dimensions"}});
  auto view = a.unchecked<3>();
  for (std::size_t m = 0; m < num_uavs; ++m)
    for (std::size_t n = 0; n < slots; ++n) {
      if (!std::isfinite(view(m, n, 0)) || !std::isfinite(view(m, n, 1)))
        throw InputError({{"trajectories[" + std::to_string(m) + "][" + std::to_string(n) + "]", "must be finite"}});
      plan.uavs[m].trajectory_m[n] = {view(m, n, 0), view(m, n, 1)};
    }
}

py::array_t<int> association_array(const FleetPlan& plan) {
  py::array_t<int> out(plan.association.size());
  auto view = out.mutable_unchecked<1>();
  for (std::size_t k = 0; k < plan.association.size(); ++k) view(k) = plan.association[k];
  return out;
}

void set_association(FleetPlan& plan, const py::array_t<long long, py::array::c_style | py::array::forcecast>& a) {
  if (a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != plan.devices.size())
    throw InputError({{"association", "expected shape (" + std::to_string(plan.devices.size()) + ",)"}});
  auto view = a.unchecked<1>();
  for (std::size_t k = 0; k < plan.devices.size(); ++k)
    if (view(k) < -1 || view(k) >= static_cast<long long>(plan.uavs.size()))
      throw InputError({{"association[" + std::to_string(k) + "]", "must be -1 (none) or a UAV index in [0, " +
                                                                       std::to_string(plan.uavs.size() - 1) + "]"}});
  for (std::size_t k = 0; k < plan.devices.size(); ++k) plan.association[k] = static_cast<int>(view(k));
}

py::dict uav_dict(const FleetUav& u) {
  py::dict d;
  d["id"] = u.id;
  d["altitude_m"] = u.altitude_m;
  d["max_speed_mps"] = u.max_speed_mps;
  d["start_m"] = py::make_tuple(u.start_m.x, u.start_m.y);
  d["end_m"] = py::make_tuple(u.end_m.x, u.end_m.y);
  d["power_w"] = u.power_w;
  d["cache_mbit"] = u.cache_bits / 1e6;
  d["bandwidth_hz"] = u.bandwidth_hz;
  return d;
}

FleetScenario py_generate_fleet(const std::string& preset, const py::object& seed, const py::kwargs& overrides) {
  GeneratorRequest request;
  request.preset = preset;
  if (!py::isinstance<py::int_>(seed) || py::isinstance<py::bool_>(seed) || seed.cast<py::int_>() < py::int_(0))
    throw InputError({{"seed", std::string("expected a whole number >= 0")}});
  request.seed = seed.cast<std::uint64_t>();
  for (const auto& [key, value] : overrides) {
    const std::string name = py::str(key);
    request.overrides.emplace_back(name, value_text("set." + name, value));
  }
  return generate_fleet_scenario(request);
}

FleetSolveResult py_solve_fleet(const FleetScenario& fleet, const std::string& duplex, const std::string& method,
                                const std::string& objective, const py::object& time_limit, const py::object& settings_dict) {
  Settings settings;
  settings.duplex = duplex_from_string(duplex);
  settings.objective = objective_from_string(objective);
  const FleetMethod fleet_method = fleet_method_from_string(method);
  if (!time_limit.is_none()) apply_setting(settings, "time_limit_s", value_text("time_limit", time_limit));
  if (!settings_dict.is_none()) {
    if (!py::isinstance<py::dict>(settings_dict)) throw InputError({{"settings", std::string("expected a dict")}});
    for (const auto& [key, value] : settings_dict.cast<py::dict>()) {
      const std::string name = py::str(key);
      apply_setting(settings, name, value_text(name, value));
    }
  }
  require_valid(settings);
  // Ctrl-C sets the stop flag at once (StopOnInterrupt, uavrelay/interrupt.hpp): the solve winds
  // down within a Newton step and KeyboardInterrupt is raised when it returns. Every SCA
  // iteration takes the GIL briefly to run pending signal handlers, as solve() does.
  std::atomic<bool> stop{false};
  bool interrupted = false;
  const ProgressCallback callback = [&](const IterationRecord&) {
    py::gil_scoped_acquire gil;
    if (!interrupted && PyErr_CheckSignals() != 0) {
      interrupted = true;
      stop = true;
    }
  };
  FleetSolveResult result;
  {
    // One solve at a time in this process, fleets included (guards.hpp).
    const python::SolveLock lock;
    const StopOnInterrupt ctrl_c(stop);  // after the lock: the running solve's flag is this one
    py::gil_scoped_release release;
    result = solve_fleet(fleet, fleet_method, settings, callback, &stop);
  }
  if (interrupted || PyErr_CheckSignals() != 0) throw py::error_already_set();
  if (has_certified_plan(result.status)) {
    result.plan.scenario = fleet.common.name;
    result.plan.provenance_json = fleet_provenance_json_text("uavrelay python solve_fleet", fleet_method, settings, result);
  }
  return result;
}

}  // namespace

}  // namespace uavrelay

void bind_fleet(py::module_& m) {
  using namespace uavrelay;
  py::class_<FleetScenario>(m, "FleetScenario", "A fleet mission (M UAVs, docs/MODEL.md \"Fleets\"), validated.")
      .def_property_readonly("name", [](const FleetScenario& f) { return f.common.name; })
      .def_property_readonly("num_uavs", &FleetScenario::num_uavs, "M")
      .def_property_readonly("num_devices", &FleetScenario::num_devices, "K")
      .def_property_readonly("num_slots", [](const FleetScenario& f) { return f.common.slots; }, "N")
      .def_readonly("min_separation_m", &FleetScenario::min_separation_m)
      .def_property_readonly("uav_ids", [](const FleetScenario& f) {
        std::vector<std::string> ids;
        for (const FleetUav& u : f.uavs) ids.push_back(u.id);
        return ids;
      })
      .def_property_readonly("uavs", [](const FleetScenario& f) {
        py::list out;
        for (const FleetUav& u : f.uavs) out.append(uav_dict(u));
        return out;
      }, "one dict per UAV (id, altitude_m, max_speed_mps, start_m, end_m, power_w, cache_mbit, bandwidth_hz)")
      .def("subscenario", [](const FleetScenario& f, int uav, const std::vector<int>& devices) {
        if (uav < 0 || uav >= f.num_uavs()) throw InputError({{"uav", std::string("no such UAV index")}});
        for (int k : devices)
          if (k < 0 || k >= f.num_devices()) throw InputError({{"devices", std::string("device index out of range")}});
        return uav_subscenario(f, uav, devices);
      }, py::arg("uav"), py::arg("devices"), "The single-UAV Scenario of UAV `uav` serving `devices` (indices)")
      .def("to_json", &fleet_scenario_to_json_text, "The scenario as JSON text (deterministic)")
      .def("write", &write_fleet_scenario, py::arg("path"), "Writes the scenario's JSON file")
      .def("__repr__", [](const FleetScenario& f) {
        return "<uavrelay.FleetScenario " + f.common.name + ": " + std::to_string(f.num_uavs()) + " UAVs, " +
               std::to_string(f.num_devices()) + " devices>";
      });
  m.def("read_fleet_scenario", &read_fleet_scenario, py::arg("path"),
        "Reads a scenario file with \"uavs\" (or \"uav\": a fleet of one)");
  m.def("fleet_scenario_from_json", &fleet_scenario_from_json_text, py::arg("text"));
  m.def("fleet_from_scenario", &fleet_from_scenario, py::arg("scenario"), "A one-UAV fleet (id u1)");
  m.def("generate_fleet", &py_generate_fleet, py::arg("preset") = "fleet", py::arg("seed") = 1,
        "A random fleet scenario (`uavrelay generate --preset fleet --set M=...`); keywords are --set keys");

  py::class_<FleetPlan>(m, "FleetPlan", "A fleet plan: one trajectory per UAV, each device with at most one UAV")
      .def_readonly("scenario", &FleetPlan::scenario)
      .def_readonly("method", &FleetPlan::method)
      .def_property_readonly("duplex", [](const FleetPlan& p) { return to_string(p.duplex); })
      .def_property_readonly("objective", [](const FleetPlan& p) { return to_string(p.objective); })
      .def_property_readonly("uav_ids", [](const FleetPlan& p) {
        std::vector<std::string> ids;
        for (const FleetTrajectory& u : p.uavs) ids.push_back(u.id);
        return ids;
      })
      .def_property_readonly("device_ids", [](const FleetPlan& p) {
        std::vector<std::string> ids;
        for (const DevicePlan& d : p.devices) ids.push_back(d.id);
        return ids;
      })
      .def_property("trajectories", &trajectories_array, &set_trajectories,
                    "q^m[n] (m), float64 (M, N, 2), scenario order of the UAVs")
      .def_property("association", &association_array, &set_association,
                    "u(k): index of device k's UAV (into uav_ids), -1 = none, int32 (K,)")
      .def_property_readonly("served_ids", [](const FleetPlan& p) {
        std::vector<std::string> ids;
        for (const DevicePlan& d : p.devices)
          if (d.served) ids.push_back(d.id);
        return ids;
      }, "ids of the devices the plan claims served")
      .def("uav_plan", [](const FleetPlan& p, int uav) {
        if (uav < 0 || uav >= static_cast<int>(p.uavs.size())) throw InputError({{"uav", std::string("no such UAV index")}});
        return uav_subplan(p, uav, devices_of_uav(p, uav));
      }, py::arg("uav"), "UAV `uav`'s part: a Plan of scenario.subscenario(uav, its devices)")
      .def("devices_of", &devices_of_uav, py::arg("uav"), "indices of the devices associated with UAV `uav`")
      .def("to_json", &fleet_plan_to_json_text)
      .def("write", &write_fleet_plan, py::arg("path"))
      .def("copy", [](const FleetPlan& p) { return p; })
      .def("__repr__", [](const FleetPlan& p) {
        return "<uavrelay.FleetPlan " + p.method + ": " + std::to_string(p.uavs.size()) + " UAVs, " +
               std::to_string(p.devices.size()) + " devices>";
      });
  m.def("read_fleet_plan", &read_fleet_plan, py::arg("path"));
  m.def("fleet_plan_from_json", &fleet_plan_from_json_text, py::arg("text"));
  m.def("empty_fleet_plan", [](const FleetScenario& f, const std::string& duplex) {
    return empty_fleet_plan(f, duplex_from_string(duplex));
  }, py::arg("scenario"), py::arg("duplex") = "fd", "every device unassociated, every UAV on its straight line");
  m.def("evaluate_fleet", [](const FleetScenario& f, const FleetPlan& p) {
    return json_loads(fleet_evaluation_to_json_text(evaluate(f, p)));
  }, py::arg("scenario"), py::arg("plan"), "The fleet evaluator's verdict as a dict (`uavrelay evaluate --json`)");
  m.def("fleet_bound", [](const FleetScenario& f, const std::string& duplex, double time_limit) {
    BoundSettings settings;
    settings.time_limit_s = time_limit;
    if (!(time_limit > 0) || !std::isfinite(time_limit))
      throw InputError({{"time_limit", std::string("must be > 0 seconds")}});
    const FleetBoundResult r = fleet_bound(f, duplex_from_string(duplex), settings);
    py::dict d;
    d["upper_bound"] = r.upper_bound;
    d["throughput_upper_bound_mbit"] = r.throughput_upper_bound_mbit;
    d["method"] = r.method;
    d["milp_optimal"] = r.milp_optimal;
    d["coupled_upper_bound"] = r.coupled_upper_bound;
    py::list per_uav;
    for (const BoundResult& b : r.per_uav) per_uav.append(b.upper_bound);
    d["per_uav"] = per_uav;
    d["seconds"] = r.seconds;
    return d;
  }, py::arg("scenario"), py::arg("duplex") = "fd", py::arg("time_limit") = 30.0, "The fleet bound (`uavrelay bound`)");

  m.def("simulate_fleet", [](const FleetScenario& f, const FleetPlan& p, int trials, std::uint64_t seed) {
    SimulationOptions options;
    options.trials = trials;
    options.seed = seed;
    return json_loads(simulation_to_json_text(simulate(f, p, options)));
  }, py::arg("scenario"), py::arg("plan"), py::kw_only(), py::arg("trials") = 10000, py::arg("seed") = 1,
     "Fading simulation of a fleet plan (`uavrelay simulate --json` on fleet files), as a dict");

  py::class_<FleetSolveResult>(m, "FleetSolveResult", "The outcome of solve_fleet()")
      .def_property_readonly("status", [](const FleetSolveResult& r) { return to_string(r.status); })
      .def_readonly("message", &FleetSolveResult::message)
      .def_property_readonly("certified", [](const FleetSolveResult& r) { return has_certified_plan(r.status); })
      .def_property_readonly("served", [](const FleetSolveResult& r) { return r.evaluation.served; })
      .def_property_readonly("plan", [](const FleetSolveResult& r) -> py::object {
        return has_certified_plan(r.status) ? py::cast(r.plan) : py::none();
      }, "the certified FleetPlan, None without one")
      .def_property_readonly("evaluation", [](const FleetSolveResult& r) -> py::object {
        return has_certified_plan(r.status) ? json_loads(fleet_evaluation_to_json_text(r.evaluation)) : py::none();
      })
      .def_readonly("upper_bound", &FleetSolveResult::upper_bound)
      .def_readonly("gap", &FleetSolveResult::gap)
      .def_readonly("throughput_upper_bound_mbit", &FleetSolveResult::throughput_upper_bound_mbit)
      .def_readonly("straightened_uavs", &FleetSolveResult::straightened_uavs)
      .def_readonly("solve_s", &FleetSolveResult::solve_s)
      .def("__repr__", [](const FleetSolveResult& r) {
        return "<uavrelay.FleetSolveResult " + std::string(to_string(r.status)) + ": " +
               std::to_string(r.evaluation.served) + " served>";
      });
  m.def("solve_fleet", &py_solve_fleet, py::arg("scenario"), py::arg("duplex") = "fd", py::kw_only(),
        py::arg("method") = "sca", py::arg("objective") = "max-served", py::arg("time_limit") = py::none(),
        py::arg("settings") = py::none(),
        "Plans a fleet (`uavrelay solve` on a fleet file): sca (joint, the default), partitioned, fixed-trajectory or fixed-resources");
}
