// Ctrl-C as a stop request for solve() (solve.hpp, its `stop` flag).
#pragma once

#include <atomic>
#include <memory>

namespace uavrelay {

// While alive, SIGINT sets `stop` at once, so a solve given that flag winds down within a
// Newton step (or a part of one) instead of at the end of its SCA iteration, and is then passed
// on to the handler in place before: Python's (KeyboardInterrupt once the call returns), or,
// for the default handler, only from the second Ctrl-C on (the first lets the solve end with
// its best certified plan; the second ends the process, exit 130). An ignored SIGINT stays
// ignored. Scopes nest with the bound's own (docs/BOUND.md); only the outermost installs.
class StopOnInterrupt {
 public:
  explicit StopOnInterrupt(std::atomic<bool>& stop);
  ~StopOnInterrupt();
  StopOnInterrupt(const StopOnInterrupt&) = delete;
  StopOnInterrupt& operator=(const StopOnInterrupt&) = delete;
  // A SIGINT arrived since the outermost scope began.
  static bool interrupted();

 private:
  struct Scope;
  std::unique_ptr<Scope> scope_;
};

}  // namespace uavrelay
