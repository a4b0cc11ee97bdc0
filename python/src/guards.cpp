// The guards of guards.hpp: no object without its C++ value, pickling at every protocol, and
// a solve lock that neither waits for itself nor survives into a forked child.
#include "guards.hpp"

#include <pybind11/eval.h>
#include <pthread.h>

#include <chrono>
#include <stdexcept>
#include <string>

#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"

namespace py = pybind11;

namespace uavrelay::python {

namespace {

// ---- No object without its C++ value ----

const char* const kMadeByFunctions =
    "is made by uavrelay's functions (read_scenario, Scenario.from_json, generate; read_plan, Plan.from_json, "
    "equal_share_plan; solve; Scenario.devices; and their fleet_ counterparts), not directly: an object made by __new__ would have no value";

// The C slot: also stops object.__new__(cls) and pybind11_object.__new__(cls), which check
// that the class's own tp_new is the one they would call.
extern "C" PyObject* refuse_new(PyTypeObject* type, PyObject*, PyObject*) {
  PyErr_Format(PyExc_TypeError, "%s %s", type->tp_name, kMadeByFunctions);
  return nullptr;
}

void refuse_construction(py::object cls) {
  const std::string name = py::str(cls.attr("__name__"));
  // Class.__new__(Class) finds this first, so the message names the class.
  cls.attr("__new__") = py::staticmethod(py::cpp_function(
      [name](const py::args&, const py::kwargs&) -> py::object {
        throw py::type_error("uavrelay." + name + " " + kMadeByFunctions);
      },
      py::name("__new__")));
  // Last: setting "__new__" above made the slot call the Python-level __new__; the slot itself
  // must refuse too (see refuse_new).
  reinterpret_cast<PyTypeObject*>(cls.ptr())->tp_new = &refuse_new;
  PyType_Modified(reinterpret_cast<PyTypeObject*>(cls.ptr()));
}

// pybind11's own base class (Class.__mro__[1]) aborts the process when asked for an instance
// of itself or of a Python subclass without a C++ type: refuse those, pass the rest on.
newfunc pybind11_object_new = nullptr;

extern "C" PyObject* checked_pybind11_object_new(PyTypeObject* type, PyObject* args, PyObject* kwargs) {
  if (py::detail::all_type_info(type).empty()) {
    PyErr_Format(PyExc_TypeError, "%s has no C++ type: it cannot be instantiated", type->tp_name);
    return nullptr;
  }
  return pybind11_object_new(type, args, kwargs);
}

void guard_pybind11_base() {
  auto* base = reinterpret_cast<PyTypeObject*>(py::detail::get_internals().instance_base);
  if (base->tp_new == &checked_pybind11_object_new) return;  // another import did it
  pybind11_object_new = base->tp_new;
  base->tp_new = &checked_pybind11_object_new;
  PyType_Modified(base);
}

// ---- Pickling ----

// __reduce_ex__ at every protocol: (loader, (json text,)). The loaders are Python functions of
// this module, so pickle finds them by name (pybind11's functions cannot be pickled), and
// copyreg's protocol 0/1 path, which would make a bare pybind11 base object (an abort), and
// the protocol 2+ path through __new__ are never taken.
template <typename T, typename ToJson>
void pickle_as_json(py::module_& m, const char* class_name, const char* loader, ToJson to_json) {
  py::object cls = m.attr(class_name);
  py::object load = m.attr(loader);
  cls.attr("__reduce_ex__") = py::cpp_function(
      [load, to_json](const T& value, const py::object&) { return py::make_tuple(load, py::make_tuple(to_json(value))); },
      py::name("__reduce_ex__"), py::is_method(cls));
  cls.attr("__reduce__") = py::cpp_function(
      [load, to_json](const T& value) { return py::make_tuple(load, py::make_tuple(to_json(value))); },
      py::name("__reduce__"), py::is_method(cls));
}

void refuse_pickling(py::module_& m, const char* class_name, const std::string& advice) {
  py::object cls = m.attr(class_name);
  const std::string message = "cannot pickle uavrelay." + std::string(class_name) + ": " + advice;
  cls.attr("__reduce_ex__") = py::cpp_function(
      [message](const py::object&, const py::object&) -> py::object { throw py::type_error(message); },
      py::name("__reduce_ex__"), py::is_method(cls));
  cls.attr("__reduce__") = py::cpp_function(
      [message](const py::object&) -> py::object { throw py::type_error(message); }, py::name("__reduce__"),
      py::is_method(cls));
}

// ---- The solve lock ----

// A pointer, so that a forked child can take a fresh lock: the parent's may be held by a
// thread that does not exist in the child. (The old one is left as it is, never destroyed.)
std::timed_mutex* solve_mutex = new std::timed_mutex;
// This thread is inside solve() (a progress callback runs on the solving thread).
thread_local bool this_thread_solves = false;

extern "C" void fresh_solve_lock_in_child() { solve_mutex = new std::timed_mutex; }

}  // namespace

SolveLock::SolveLock() : mutex_(solve_mutex) {
  if (this_thread_solves)
    throw std::runtime_error(
        "solve() was called from a progress callback of a running solve(): solves run one at a time (the linear "
        "solver is not thread-safe), so it would wait for itself; return True from the callback to stop the "
        "running solve, then solve again");
  for (;;) {
    bool locked = false;
    {
      py::gil_scoped_release release;
      locked = mutex_->try_lock_for(std::chrono::milliseconds(100));
    }
    if (locked) break;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C while waiting
  }
  this_thread_solves = true;
}

SolveLock::~SolveLock() {
  this_thread_solves = false;
  mutex_->unlock();
}

void bind_guards(py::module_& m) {
  static std::once_flag at_fork;
  std::call_once(at_fork, [] { pthread_atfork(nullptr, nullptr, &fresh_solve_lock_in_child); });

  py::exec(R"(
def _scenario_from_pickle(text):
    """Unpickles a uavrelay.Scenario (pickled as its JSON text)."""
    return Scenario.from_json(text)

def _plan_from_pickle(text):
    """Unpickles a uavrelay.Plan (pickled as its JSON text)."""
    return Plan.from_json(text)
)", m.attr("__dict__"));
  pickle_as_json<Scenario>(m, "Scenario", "_scenario_from_pickle",
                           [](const Scenario& s) { return scenario_to_json_text(s); });
  pickle_as_json<Plan>(m, "Plan", "_plan_from_pickle", [](const Plan& p) { return plan_to_json_text(p); });
  refuse_pickling(m, "SolveResult", "pickle its .plan (a Plan) and the numbers you need instead");
  refuse_pickling(m, "Devices", "pickle the Scenario instead");

  refuse_pickling(m, "FleetScenario", "pickle its to_json() text instead (fleet_scenario_from_json reads it)");
  refuse_pickling(m, "FleetPlan", "pickle its to_json() text instead (fleet_plan_from_json reads it)");
  refuse_pickling(m, "FleetSolveResult", "pickle its .plan.to_json() text and the numbers you need instead");

  for (const char* name : {"Scenario", "Plan", "SolveResult", "Devices", "FleetScenario", "FleetPlan", "FleetSolveResult"})
    refuse_construction(m.attr(name));
  guard_pybind11_base();
}

}  // namespace uavrelay::python
