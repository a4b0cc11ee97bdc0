// The Python extension uavrelay._uavrelay (docs/PYTHON.md): a thin, typed front over the
// library, like the CLI. Arrays are numpy copies (the C++ structs keep owning their data);
// reports are the library's own JSON (evaluation_to_json_text, simulation_to_json_text)
// parsed into dicts, so Python sees exactly what `evaluate --json` / `simulate --json` print.
// The GIL is released while a solve or a simulation runs.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "uavrelay/channel.hpp"
#include "uavrelay/evaluate.hpp"
#include "uavrelay/interrupt.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"
#include "uavrelay/simulate.hpp"
#include "uavrelay/solve.hpp"

#include "guards.hpp"

namespace py = pybind11;
using namespace uavrelay;

// The topics bound in files of their own.
void bind_view(py::module_& m);    // view.cpp
void bind_robust(py::module_& m);  // robust.cpp
void bind_fleet(py::module_& m);   // fleet.cpp

namespace {

// ---- Small conversions ----

py::object json_loads(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

std::string type_name(const py::handle& value) { return py::str(py::type::of(value).attr("__name__")); }

// The text `--set key=value` would take for a Python value: bools as true/false, numbers as
// Python prints them (repr of a float round-trips), strings as they are.
std::string setting_text(const std::string& key, const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (PyNumber_Check(value.ptr()) && !PyComplex_Check(value.ptr())) return py::str(value);
  throw InputError({{key, "expected a number, a string or a bool, got a " + type_name(value)}});
}

// A whole number in [low, high], else InputError naming `field`.
long long whole_in_range(const std::string& field, const py::handle& value, long long low, long long high) {
  if (py::isinstance<py::bool_>(value) || !PyIndex_Check(value.ptr()))
    throw InputError({{field, "expected a whole number, got a " + type_name(value)}});
  const py::int_ number = py::reinterpret_steal<py::int_>(PyNumber_Index(value.ptr()));
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(number.ptr(), &overflow);
  if (overflow != 0 || v < low || v > high)
    throw InputError({{field, "must be a whole number in [" + std::to_string(low) + ", " + std::to_string(high) +
                                  "], got " + std::string(py::str(value))}});
  return v;
}

// A seed: a whole number in [0, 2^64 - 1].
std::uint64_t seed_value(const py::handle& value) {
  if (py::isinstance<py::bool_>(value) || !PyIndex_Check(value.ptr()))
    throw InputError({{"seed", "expected a whole number in [0, 18446744073709551615], got a " + type_name(value)}});
  const py::int_ number = py::reinterpret_steal<py::int_>(PyNumber_Index(value.ptr()));
  const unsigned long long v = PyLong_AsUnsignedLongLong(number.ptr());
  if (PyErr_Occurred()) {
    PyErr_Clear();
    throw InputError({{"seed", "expected a whole number in [0, 18446744073709551615], got " +
                                   std::string(py::str(value))}});
  }
  return v;
}

// A real number (int or float, not bool), else InputError naming `field`.
double number_value(const std::string& field, const py::handle& value) {
  if (py::isinstance<py::bool_>(value) || !PyNumber_Check(value.ptr()) || PyComplex_Check(value.ptr()))
    throw InputError({{field, "expected a number, got a " + type_name(value)}});
  return py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
}

py::array_t<double> point_array(Vec2 p) {
  py::array_t<double> a(2);
  a.mutable_at(0) = p.x;
  a.mutable_at(1) = p.y;
  return a;
}

py::array_t<double> points_array(const std::vector<Vec2>& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i) {
    m(i, 0) = points[i].x;
    m(i, 1) = points[i].y;
  }
  return a;
}

template <typename T, typename Get>
py::array_t<T> column(std::size_t count, Get get) {
  py::array_t<T> a(static_cast<py::ssize_t>(count));
  auto m = a.template mutable_unchecked<1>();
  for (std::size_t i = 0; i < count; ++i) m(i) = get(i);
  return a;
}

std::string shape_text(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) text += (i ? ", " : "") + std::to_string(a.shape(i));
  return text + (a.ndim() == 1 ? ",)" : ")");
}

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// ---- Scenario ----

// The devices of a scenario as columns (K = number of devices).
struct DeviceTable {
  py::list ids;
  py::array_t<double> positions_m;  // (K, 2)
  py::array_t<double> data_mbit;    // (K,)
  py::array_t<int> start_slot;      // (K,), 1-based
  py::array_t<int> end_slot;        // (K,), 1-based, inclusive
  py::array_t<double> power_w;      // (K,)
  std::size_t size = 0;
};

DeviceTable device_table(const Scenario& s) {
  DeviceTable t;
  const auto& d = s.devices;
  t.size = d.size();
  std::vector<Vec2> positions;
  for (const Device& device : d) {
    t.ids.append(device.id);
    positions.push_back(device.position_m);
  }
  t.positions_m = points_array(positions);
  t.data_mbit = column<double>(d.size(), [&](std::size_t k) { return d[k].data_bits / 1e6; });
  t.start_slot = column<int>(d.size(), [&](std::size_t k) { return d[k].start_slot; });
  t.end_slot = column<int>(d.size(), [&](std::size_t k) { return d[k].end_slot; });
  t.power_w = column<double>(d.size(), [&](std::size_t k) { return d[k].power_w; });
  return t;
}

py::dict windows_dict(const Scenario& s, const std::string& duplex_text) {
  const Duplex duplex = duplex_from_string(duplex_text);
  std::vector<Windows> w;
  for (int k = 0; k < s.num_devices(); ++k) w.push_back(device_windows(s, k, duplex));
  const std::size_t K = w.size();
  py::dict out;
  out["uplink_first"] = column<int>(K, [&](std::size_t k) { return w[k].uplink_first; });
  out["uplink_last"] = column<int>(K, [&](std::size_t k) { return w[k].uplink_last; });
  out["downlink_first"] = column<int>(K, [&](std::size_t k) { return w[k].downlink_first; });
  out["downlink_last"] = column<int>(K, [&](std::size_t k) { return w[k].downlink_last; });
  return out;
}

Scenario generate(const std::string& preset, const py::object& seed, const py::kwargs& overrides) {
  GeneratorRequest request;
  request.preset = preset;
  request.seed = seed_value(seed);
  for (const auto& [key, value] : overrides) {
    const std::string name = py::str(key);
    request.overrides.emplace_back(name, setting_text("set." + name, value));
  }
  return generate_scenario(request);
}

// ---- Plan ----

int plan_slots(const Plan& p) { return static_cast<int>(p.trajectory_m.size()); }

using PlanRow = std::vector<double> DevicePlan::*;

py::array_t<double> plan_matrix(const Plan& p, PlanRow row) {
  const py::ssize_t K = static_cast<py::ssize_t>(p.devices.size()), N = plan_slots(p);
  py::array_t<double> a({K, N});
  auto m = a.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < K; ++k) {
    const std::vector<double>& values = p.devices[k].*row;
    for (py::ssize_t n = 0; n < N; ++n) m(k, n) = n < static_cast<py::ssize_t>(values.size()) ? values[n] : 0.0;
  }
  return a;
}

void set_plan_matrix(Plan& p, PlanRow row, const std::string& name, const DoubleArray& a) {
  const py::ssize_t K = static_cast<py::ssize_t>(p.devices.size()), N = plan_slots(p);
  if (a.ndim() != 2 || a.shape(0) != K || a.shape(1) != N)
    throw InputError({{name, "expected an array of shape (K, N) = (" + std::to_string(K) + ", " + std::to_string(N) +
                                 "), got " + shape_text(a)}});
  auto m = a.unchecked<2>();
  // Refused here: a NaN or inf would be written as null, and the file could not be read back.
  for (py::ssize_t k = 0; k < K; ++k)
    for (py::ssize_t n = 0; n < N; ++n)
      if (!std::isfinite(m(k, n)))
        throw InputError({{name + "[" + std::to_string(k) + "][" + std::to_string(n) + "]",
                           "must be a finite number, got " + std::string(py::str(py::float_(m(k, n))))}});
  for (py::ssize_t k = 0; k < K; ++k) {
    std::vector<double>& values = p.devices[k].*row;
    values.assign(N, 0.0);
    for (py::ssize_t n = 0; n < N; ++n) values[n] = m(k, n);
  }
}

void set_trajectory(Plan& p, const DoubleArray& a) {
  const py::ssize_t N = plan_slots(p);
  if (a.ndim() != 2 || a.shape(0) != N || a.shape(1) != 2)
    throw InputError({{"trajectory", "expected an array of shape (N, 2) = (" + std::to_string(N) + ", 2), got " +
                                         shape_text(a)}});
  auto m = a.unchecked<2>();
  for (py::ssize_t n = 0; n < N; ++n)
    for (py::ssize_t c = 0; c < 2; ++c)
      if (!std::isfinite(m(n, c)))
        throw InputError({{"trajectory[" + std::to_string(n) + "][" + std::to_string(c) + "]",
                           "must be a finite number, got " + std::string(py::str(py::float_(m(n, c))))}});
  for (py::ssize_t n = 0; n < N; ++n) p.trajectory_m[n] = {m(n, 0), m(n, 1)};
}

std::vector<std::string> served_ids(const Plan& p) {
  std::vector<std::string> ids;
  for (const DevicePlan& d : p.devices)
    if (d.served) ids.push_back(d.id);
  return ids;
}

void set_served_ids(Plan& p, const std::vector<std::string>& ids) {
  std::vector<InputProblem> problems;
  for (const std::string& id : ids) {
    bool known = false;
    for (const DevicePlan& d : p.devices) known = known || d.id == id;
    if (!known) problems.push_back({"served_ids", "no device \"" + id + "\" in the plan"});
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  for (DevicePlan& d : p.devices) {
    d.served = false;
    for (const std::string& id : ids) d.served = d.served || d.id == id;
  }
}

// ---- Solve ----

py::dict record_dict(const IterationRecord& r) {
  py::dict d;
  for_each_field(r, [&](const char* name, const auto& value) { d[name] = value; });
  return d;
}


SolveResult py_solve(const Scenario& scenario, const std::string& duplex, const std::string& objective,
                     const std::string& method, const py::object& time_limit, const py::object& min_served,
                     bool allow_fewer, const py::object& settings_dict, const Plan* start, const py::object& progress) {
  SettingsRequest request;
  request.duplex = duplex_from_string(duplex);
  request.objective = objective_from_string(objective);
  request.method = method_from_string(method);
  if (!time_limit.is_none()) {
    request.time_limit_s = number_value("time_limit", time_limit);
  }
  if (!min_served.is_none())
    request.min_served = static_cast<int>(whole_in_range("min_served", min_served, 0, std::numeric_limits<int>::max()));
  request.allow_fewer = allow_fewer;
  if (!settings_dict.is_none()) {
    if (!py::isinstance<py::dict>(settings_dict))
      throw InputError({{"settings", "expected a dict of setting -> value, got a " + type_name(settings_dict)}});
    for (const auto& [key, value] : settings_dict.cast<py::dict>()) {
      const std::string name = py::str(key);
      request.set.emplace_back(name, setting_text(name, value));
    }
  }
  const Settings settings = build_settings(request);
  const auto bad = settings.validate();
  if (!bad.empty()) {
    std::vector<InputProblem> problems;
    for (const auto& b : bad) problems.push_back({"settings", b});
    throw InputError(problems);
  }

  // Ctrl-C sets the stop flag at once (StopOnInterrupt, uavrelay/interrupt.hpp): the solve
  // winds down within a Newton step and KeyboardInterrupt is raised when it returns. Every SCA
  // iteration: take the GIL briefly, run pending signal handlers and the user's callback; an
  // exception, or the callback returning True, sets the stop flag, and the solve winds down
  // (solve.hpp) before it is re-raised.
  std::atomic<bool> stop{false};
  std::exception_ptr raised;
  const ProgressCallback callback = [&](const IterationRecord& record) {
    py::gil_scoped_acquire gil;
    if (stop) return;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!progress.is_none() && py::bool_(progress(record_dict(record)))) stop = true;
    } catch (...) {
      raised = std::current_exception();
      stop = true;
    }
  };
  SolveResult result;
  {
    // Solves from several Python threads run one at a time (Ipopt's MUMPS is not thread-safe;
    // parallel sweeps use processes: `uavrelay sweep --jobs`, multiprocessing). guards.hpp.
    const python::SolveLock lock;
    const StopOnInterrupt ctrl_c(stop);  // after the lock: the running solve's flag is this one
    py::gil_scoped_release release;
    result = solve(scenario, settings, callback, start, &stop);
  }
  if (raised) std::rethrow_exception(raised);
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // a Ctrl-C after the last callback
  if (has_certified_plan(result.status)) {
    result.plan.scenario = scenario.name;
    result.plan.provenance_json = solve_provenance_json_text("uavrelay python solve", settings, result);
  }
  return result;
}

// ---- Simulate ----

py::dict py_simulate(const Scenario& scenario, const Plan& plan, const py::object& trials, const py::object& seed,
                     const py::object& rician_k, const py::object& rician_k_db, const std::string& loop_fading,
                     const py::object& threads) {
  SimulationOptions options;
  options.trials = static_cast<int>(whole_in_range("trials", trials, 1, std::numeric_limits<int>::max()));
  options.seed = seed_value(seed);
  options.threads = static_cast<int>(whole_in_range("threads", threads, 0, 4096));
  options.loop_fading = loop_fading_from_string(loop_fading);
  if (!rician_k.is_none() && !rician_k_db.is_none())
    throw InputError(std::vector<InputProblem>{{"rician_k_db", "give rician_k (linear) or rician_k_db, not both"}});
  if (!rician_k.is_none()) options.rician_k = number_value("rician_k", rician_k);
  if (!rician_k_db.is_none()) {
    const double db = number_value("rician_k_db", rician_k_db);  // -inf = Rayleigh (G = 0)
    if (std::isnan(db) || db == std::numeric_limits<double>::infinity())
      throw InputError({{"rician_k_db", "must be a number in dB, or -inf for G = 0, got " + std::string(py::str(rician_k_db))}});
    options.rician_k = std::isinf(db) ? 0.0 : db_to_linear(db);
  }
  SimulationResult result;
  {
    py::gil_scoped_release release;
    result = simulate(scenario, plan, options);
  }
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C during the run

  py::dict out = json_loads(simulation_to_json_text(result));
  const auto& d = result.devices;
  const std::size_t K = d.size();
  out["served_distribution"] =
      column<double>(result.served_distribution.size(), [&](std::size_t m) { return result.served_distribution[m]; });
  py::list ids;
  for (const auto& device : d) ids.append(device.id);
  out["device_ids"] = ids;
  out["device_planned_served"] = column<bool>(K, [&](std::size_t k) { return d[k].planned_served; });
  using Field = double DeviceSimulation::*;
  const std::pair<const char*, Field> fields[] = {
      {"data_mbit", &DeviceSimulation::data_mbit},
      {"planned_uplink_mbit", &DeviceSimulation::planned_uplink_mbit},
      {"planned_downlink_mbit", &DeviceSimulation::planned_downlink_mbit},
      {"mean_uplink_mbit", &DeviceSimulation::mean_uplink_mbit},
      {"mean_downlink_mbit", &DeviceSimulation::mean_downlink_mbit},
      {"stderr_uplink_mbit", &DeviceSimulation::stderr_uplink_mbit},
      {"stderr_downlink_mbit", &DeviceSimulation::stderr_downlink_mbit},
      {"p05_uplink_mbit", &DeviceSimulation::p05_uplink_mbit},
      {"p05_downlink_mbit", &DeviceSimulation::p05_downlink_mbit},
      {"delivery_probability", &DeviceSimulation::delivery_probability},
  };
  for (const auto& [name, field] : fields) out[name] = column<double>(K, [&](std::size_t k) { return d[k].*field; });
  return out;
}

// uavrelay.InputError (a ValueError): str() is the CLI's message, one "field: problem" a line;
// .problems is the list of (field, problem) pairs.
PyObject* input_error_type = nullptr;
// uavrelay.IoError (an OSError): a file that cannot be read or written, as the CLI's exit 4.
PyObject* io_error_type = nullptr;

void translate_input_error(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const InputError& e) {
    py::list problems;
    for (const InputProblem& problem : e.problems()) problems.append(py::make_tuple(problem.path, problem.message));
    py::object error = py::reinterpret_borrow<py::object>(input_error_type)(e.what());
    error.attr("problems") = problems;
    PyErr_SetObject(input_error_type, error.ptr());
  } catch (const IoError& e) {
    PyErr_SetString(io_error_type, e.what());
  }
}

}  // namespace

namespace {

// InputError and IoError, and the translation of the library's exceptions into them.
void bind_errors(py::module_& m) {
  input_error_type = PyErr_NewExceptionWithDoc(
      "uavrelay.InputError",
      "Bad input (a file, a field, an option). str(error) is the command line's message, one "
      "'field: problem' per line; error.problems is the list of (field, problem) pairs.",
      PyExc_ValueError, nullptr);
  m.add_object("InputError", py::handle(input_error_type));
  io_error_type = PyErr_NewExceptionWithDoc("uavrelay.IoError",
                                            "A file that cannot be read or written (the command line's exit 4).",
                                            PyExc_OSError, nullptr);
  m.add_object("IoError", py::handle(io_error_type));
  py::register_exception_translator(&translate_input_error);
}

// Scenario, Devices, read_scenario, generate and the key lists.
void bind_scenario(py::module_& m) {
  // ---- Scenario ----
  py::class_<DeviceTable>(m, "Devices", "The devices of a scenario as columns (K devices).")
      .def_readonly("ids", &DeviceTable::ids, "device ids, list of K str")
      .def_readonly("positions_m", &DeviceTable::positions_m, "ground positions w_k (m), float64 (K, 2)")
      .def_readonly("data_mbit", &DeviceTable::data_mbit, "data sizes S_k (Mbit), float64 (K,)")
      .def_readonly("start_slot", &DeviceTable::start_slot, "first uplink slot s_k (1-based), int32 (K,)")
      .def_readonly("end_slot", &DeviceTable::end_slot, "last uplink slot e_k (1-based, inclusive), int32 (K,)")
      .def_readonly("power_w", &DeviceTable::power_w, "transmit powers P_k (W), float64 (K,)")
      .def("__len__", [](const DeviceTable& t) { return t.size; });

  py::class_<Scenario>(m, "Scenario", "A mission (MODEL.md), validated. Read-only; edit its JSON to change it.")
      .def_static("from_json", &scenario_from_json_text, py::arg("text"), "Parses a uavrelay-scenario/1 JSON text")
      .def("to_json", &scenario_to_json_text, "The scenario as JSON text (deterministic)")
      .def("write", &write_scenario, py::arg("path"), "Writes the scenario's JSON file")
      // Pickled as its JSON text (for multiprocessing).
      .def(py::pickle([](const Scenario& s) { return py::make_tuple(scenario_to_json_text(s)); },
                      [](const py::tuple& t) { return scenario_from_json_text(t[0].cast<std::string>()); }))
      .def_readonly("name", &Scenario::name)
      .def_property_readonly("num_devices", &Scenario::num_devices, "K")
      .def_readonly("num_slots", &Scenario::slots, "N")
      .def_readonly("slot_s", &Scenario::slot_s, "slot length delta (s)")
      .def_property_readonly("gateway_m", [](const Scenario& s) { return point_array(s.gateway_m); }, "w_0 (m), (2,)")
      .def_readonly("altitude_m", &Scenario::altitude_m, "H (m)")
      .def_readonly("max_speed_mps", &Scenario::max_speed_mps, "V (m/s)")
      .def_property_readonly("start_m", [](const Scenario& s) { return point_array(s.start_m); }, "q_I (m), (2,)")
      .def_property_readonly("end_m", [](const Scenario& s) { return point_array(s.end_m); }, "q_F (m), (2,)")
      .def_readonly("uav_power_w", &Scenario::uav_power_w, "P_U (W)")
      .def_property_readonly("cache_mbit", [](const Scenario& s) { return s.cache_bits / 1e6; }, "C (Mbit)")
      .def_readonly("bandwidth_hz", &Scenario::bandwidth_hz, "B (Hz)")
      .def_readonly("noise_w", &Scenario::noise_w, "sigma^2 over B (W)")
      .def_readonly("ref_gain", &Scenario::ref_gain, "omega_0 (linear)")
      .def_readonly("pathloss_exponent", &Scenario::pathloss_exponent, "alpha")
      .def_readonly("rsi", &Scenario::rsi, "phi, residual self-interference (linear)")
      .def_readonly("rician_k", &Scenario::rician_k, "G, Rician factor (linear)")
      .def_property_readonly("rate_threshold_mbps", [](const Scenario& s) { return s.rate_threshold_bps / 1e6; },
                             "minimum per-slot uplink rate of a served device (Mbit/s), 0 = none")
      .def_property_readonly("devices", &device_table, "the devices as columns (uavrelay.Devices)")
      .def("windows", &windows_dict, py::arg("duplex") = "fd",
           "Slot windows per device (1-based, inclusive; empty when first > last): dict of int32 (K,) "
           "arrays uplink_first, uplink_last, downlink_first, downlink_last")
      .def("__repr__", [](const Scenario& s) {
        return "<uavrelay.Scenario '" + s.name + "': " + std::to_string(s.num_devices()) + " devices, " +
               std::to_string(s.slots) + " slots>";
      });

  m.def("read_scenario", &read_scenario, py::arg("path"), "Reads and validates a scenario file");
  m.def("generate", &generate, py::arg("preset") = "paper-default", py::arg("seed") = 1,
        "A random scenario from a preset, a seed and the generator's --set keys as keyword arguments");
  m.def("generator_presets", &generator_presets, "The generator's presets");
  m.def("generator_keys", [] {
    py::dict keys;
    for (const auto& [key, meaning] : generator_keys()) keys[py::str(key)] = meaning;
    return keys;
  }, "The generator's keys (keyword arguments of generate) -> meaning");
  m.def("setting_keys", [] {
    std::vector<std::string> names;
    for (const SettingInfo& info : settings_table()) names.push_back(info.name);
    return names;
  }, "The solver settings accepted by solve(settings={...}), in table order");
}

// Plan, read_plan, equal_share_plan.
void bind_plan(py::module_& m) {
  // ---- Plan ----
  py::class_<Plan>(m, "Plan", "A plan: trajectory, bandwidth and power of every link in every slot")
      .def_static("from_json", &plan_from_json_text, py::arg("text"), "Parses a uavrelay-plan/1 JSON text")
      .def("to_json", &plan_to_json_text, "The plan as JSON text (deterministic)")
      .def("write", &write_plan, py::arg("path"), "Writes the plan's JSON file")
      .def(py::pickle([](const Plan& p) { return py::make_tuple(plan_to_json_text(p)); },
                      [](const py::tuple& t) { return plan_from_json_text(t[0].cast<std::string>()); }))
      .def("copy", [](const Plan& p) { return p; })
      .def("__copy__", [](const Plan& p) { return p; })
      .def("__deepcopy__", [](const Plan& p, py::dict) { return p; }, py::arg("memo"))
      .def_readonly("scenario", &Plan::scenario, "the scenario's name")
      .def_property_readonly("duplex", [](const Plan& p) { return to_string(p.duplex); })
      .def_property_readonly("objective", [](const Plan& p) { return to_string(p.objective); })
      .def_readonly("method", &Plan::method)
      .def_property_readonly("num_devices", [](const Plan& p) { return p.devices.size(); }, "K")
      .def_property_readonly("num_slots", &plan_slots, "N")
      .def_property_readonly("device_ids", [](const Plan& p) {
        std::vector<std::string> ids;
        for (const DevicePlan& d : p.devices) ids.push_back(d.id);
        return ids;
      })
      .def_property("trajectory", [](const Plan& p) { return points_array(p.trajectory_m); }, &set_trajectory,
                    "UAV positions q[n] (m), float64 (N, 2)")
      .def_property("uplink_bandwidth", [](const Plan& p) { return plan_matrix(p, &DevicePlan::uplink_bandwidth); },
                    [](Plan& p, const DoubleArray& a) { set_plan_matrix(p, &DevicePlan::uplink_bandwidth, "uplink_bandwidth", a); },
                    "a1[k][n], fraction of B, float64 (K, N)")
      .def_property("downlink_bandwidth", [](const Plan& p) { return plan_matrix(p, &DevicePlan::downlink_bandwidth); },
                    [](Plan& p, const DoubleArray& a) { set_plan_matrix(p, &DevicePlan::downlink_bandwidth, "downlink_bandwidth", a); },
                    "a2[k][n], fraction of B, float64 (K, N)")
      .def_property("uplink_power_w", [](const Plan& p) { return plan_matrix(p, &DevicePlan::uplink_power_w); },
                    [](Plan& p, const DoubleArray& a) { set_plan_matrix(p, &DevicePlan::uplink_power_w, "uplink_power_w", a); },
                    "p1[k][n] (W), float64 (K, N)")
      .def_property("downlink_power_w", [](const Plan& p) { return plan_matrix(p, &DevicePlan::downlink_power_w); },
                    [](Plan& p, const DoubleArray& a) { set_plan_matrix(p, &DevicePlan::downlink_power_w, "downlink_power_w", a); },
                    "p2[k][n] (W), float64 (K, N)")
      .def_property("served_ids", &served_ids, &set_served_ids, "ids of the devices the plan claims served")
      .def_property_readonly("summary", [](const Plan& p) {
        py::dict d;
        d["served"] = p.summary.served;
        d["served_throughput_mbit"] = p.summary.served_throughput_mbit;
        d["total_throughput_mbit"] = p.summary.total_throughput_mbit;
        d["solve_s"] = p.summary.solve_s;
        d["iterations"] = p.summary.iterations;
        return d;
      }, "the plan's own summary (informative: the evaluator recomputes it)")
      .def_property_readonly("provenance", [](const Plan& p) -> py::object {
        return p.provenance_json.empty() ? py::none() : json_loads(p.provenance_json);
      }, "the provenance object (dict), None when absent")
      .def("__repr__", [](const Plan& p) {
        return "<uavrelay.Plan '" + p.scenario + "' " + to_string(p.duplex) + " " + p.method + ": " +
               std::to_string(served_ids(p).size()) + "/" + std::to_string(p.devices.size()) + " claimed served, " +
               std::to_string(plan_slots(p)) + " slots>";
      });

  m.def("read_plan", &read_plan, py::arg("path"), "Reads a plan file");
  m.def("equal_share_plan", [](const Scenario& s, const std::string& duplex) {
    return equal_share_plan(s, duplex_from_string(duplex));
  }, py::arg("scenario"), py::arg("duplex") = "fd",
        "The equal shares of MODEL.md on the straight line; every device claimed unserved");
}

// evaluate, evaluation_report.
void bind_evaluate(py::module_& m) {
  // ---- Evaluate ----
  m.def("evaluate", [](const Scenario& s, const Plan& p) { return json_loads(evaluation_to_json_text(evaluate(s, p))); },
        py::arg("scenario"), py::arg("plan"), "The evaluator's verdict: the dict of `uavrelay evaluate --json`");
  m.def("evaluation_report", [](const Scenario& s, const Plan& p) { return evaluation_report(s, evaluate(s, p)); },
        py::arg("scenario"), py::arg("plan"), "The evaluator's text report (`uavrelay evaluate`)");
}

// SolveResult and solve.
void bind_solve(py::module_& m) {
  // ---- Solve ----
  py::class_<SolveResult>(m, "SolveResult", "The outcome of solve()")
      .def_property_readonly("status", [](const SolveResult& r) { return to_string(r.status); },
                             "the CLI's status word: converged, iteration-limit, time-limit, ...")
      .def_readonly("message", &SolveResult::message)
      .def_property_readonly("certified", [](const SolveResult& r) { return has_certified_plan(r.status); },
                             "True when the result carries a plan the evaluator passed")
      .def_property_readonly("served", [](const SolveResult& r) { return r.evaluation.served; },
                             "devices served by the certified plan (0 without one)")
      .def_property_readonly("plan", [](const SolveResult& r) -> py::object {
        return has_certified_plan(r.status) ? py::cast(r.plan) : py::none();
      }, "the certified Plan, None without one")
      .def_property_readonly("evaluation", [](const SolveResult& r) -> py::object {
        return has_certified_plan(r.status) ? json_loads(evaluation_to_json_text(r.evaluation)) : py::none();
      }, "evaluate(scenario, plan) of the certified plan, None without one")
      .def_property_readonly("history", [](const SolveResult& r) {
        py::list out;
        for (const IterationRecord& record : r.history) out.append(record_dict(record));
        return out;
      }, "one dict per SCA iteration (the fields of `solve --log`)")
      .def("history_csv", [](const SolveResult& r) { return history_to_csv(r.history); }, "the history as `solve --log` writes it")
      .def_readonly("sca_iterations", &SolveResult::sca_iterations)
      .def_readonly("subproblem_iterations", &SolveResult::subproblem_iterations,
                    "Newton steps or Ipopt iterations of every subproblem, either backend")
      .def_readonly("ipopt_iterations", &SolveResult::subproblem_iterations, "the old name of subproblem_iterations")
      .def_readonly("solve_s", &SolveResult::solve_s, "wall-clock seconds")
      .def_readonly("min_served", &SolveResult::min_served)
      .def_readonly("start_total_throughput_mbit", &SolveResult::start_total_throughput_mbit)
      .def_readonly("upper_bound", &SolveResult::upper_bound, "most devices any plan can serve (docs/BOUND.md); -1 when not computed")
      .def_readonly("gap", &SolveResult::gap, "upper_bound minus served; -1 when not computed")
      .def_readonly("bound_method", &SolveResult::bound_method)
      .def_readonly("throughput_upper_bound_mbit", &SolveResult::throughput_upper_bound_mbit)
      .def_readonly("throughput_gap_mbit", &SolveResult::throughput_gap_mbit)
      .def("__repr__", [](const SolveResult& r) {
        return "<uavrelay.SolveResult " + std::string(to_string(r.status)) + ": " + std::to_string(r.evaluation.served) +
               " served>";
      });

  m.def("solve", &py_solve, py::arg("scenario"), py::arg("duplex") = "fd", py::kw_only(),
        py::arg("objective") = "max-served", py::arg("method") = "sca", py::arg("time_limit") = py::none(),
        py::arg("min_served") = py::none(), py::arg("allow_fewer") = false, py::arg("settings") = py::none(),
        py::arg("start") = nullptr, py::arg("progress") = py::none(),
        "Plans a mission (`uavrelay solve`); releases the GIL, Ctrl-C interrupts it");
}

// simulate.
void bind_simulate(py::module_& m) {
  // ---- Simulate ----
  m.def("simulate", &py_simulate, py::arg("scenario"), py::arg("plan"), py::kw_only(), py::arg("trials") = 10000,
        py::arg("seed") = 1, py::arg("rician_k") = py::none(), py::arg("rician_k_db") = py::none(),
        py::arg("loop_fading") = "none", py::arg("threads") = 0,
        "Monte Carlo fading simulation (`uavrelay simulate --json`), per-device arrays as numpy");
}

}  // namespace

PYBIND11_MODULE(_uavrelay, m) {
  m.doc() = "uavrelay: UAV relay mission planning for emergency IoT networks (docs/PYTHON.md)";
  m.attr("__version__") = UAVRELAY_VERSION;
  bind_errors(m);
  bind_scenario(m);
  bind_plan(m);
  bind_evaluate(m);
  bind_solve(m);
  bind_simulate(m);
  bind_view(m);
  bind_robust(m);
  bind_fleet(m);
  // Last: the guards patch the classes bound above.
  python::bind_guards(m);
}
