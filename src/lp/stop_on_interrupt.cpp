// StopOnInterrupt (uavrelay/interrupt.hpp) is the outermost lp::InterruptScope with the
// solve's stop flag.
#include "uavrelay/interrupt.hpp"

#include "lp/linear_program.hpp"

namespace uavrelay {

struct StopOnInterrupt::Scope {
  explicit Scope(std::atomic<bool>& stop) : scope(&stop, true) {}
  lp::InterruptScope scope;
};

StopOnInterrupt::StopOnInterrupt(std::atomic<bool>& stop) : scope_(std::make_unique<Scope>(stop)) {}
StopOnInterrupt::~StopOnInterrupt() = default;
bool StopOnInterrupt::interrupted() { return lp::InterruptScope::interrupted(); }

}  // namespace uavrelay
