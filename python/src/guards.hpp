// What keeps the Python extension from crashing, aborting or hanging on hostile but legal
// Python: objects made by Class.__new__ without a C++ value, pickle protocols 0 and 1, a
// progress callback that calls solve(), and a fork while another thread solves.
#pragma once

#include <pybind11/pybind11.h>

#include <mutex>

namespace uavrelay::python {

// After the classes are bound: Scenario, Plan, SolveResult and Devices can no longer be made
// by __new__ (pybind11 would hand out an object whose C++ value was never constructed, and
// the first method call reads uninitialized memory); Scenario and Plan pickle at every
// protocol through their JSON text; SolveResult and Devices refuse pickling with a TypeError.
void bind_guards(pybind11::module_& m);

// The one solve at a time of this process (Ipopt's linear solver, MUMPS, is not thread-safe).
// Construct it with the GIL held, just before releasing the GIL for the solve:
//   - a solve() called from a progress callback of a running solve on the same thread raises
//     RuntimeError (waiting for itself would hang forever);
//   - waiting for another thread's solve releases the GIL and lets Ctrl-C raise
//     KeyboardInterrupt;
//   - a child forked while another thread solves gets a lock of its own (pthread_atfork),
//     not the parent's, which no thread of the child would ever release.
class SolveLock {
 public:
  SolveLock();
  ~SolveLock();
  SolveLock(const SolveLock&) = delete;
  SolveLock& operator=(const SolveLock&) = delete;

 private:
  std::timed_mutex* mutex_;
};

}  // namespace uavrelay::python
