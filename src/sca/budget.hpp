// The time of one solve: one clock, one limit, and the shares of it each part gets, in one
// table. Private to the library.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>

namespace uavrelay::sca {

// The shares of the time limit T (Settings::time_limit_s), in one place. The upper bound comes
// first and its time counts against T; the SCA parts then share what is left, T', each stopping
// at its deadline, a fraction of T' from the start of the SCA, so that certification always
// has time left. Without a time limit only the two absolute caps hold.
namespace time_share {
// The upper bound: this share of T, at most BoundSettings::time_limit_s (30 s, the bound's own
// default, which also holds without a time limit).
constexpr double kBound = 0.2;
// What is left for the SCA after the bound, at least (s).
constexpr double kAfterBoundMin_s = 1e-3;
// Max-served alone: its SCA until 0.6 T', its certification until T'.
constexpr double kMaxServed = 0.6;
constexpr double kMaxServedCertification = 1.0;
// Max-served as the start of max-throughput: its SCA until 0.4 T', its certification until
// 0.6 T', the throughput phase until 0.85 T', its certification until T'.
constexpr double kMaxServedBeforeThroughput = 0.4;
constexpr double kMaxServedCertificationBeforeThroughput = 0.6;
constexpr double kThroughput = 0.85;
constexpr double kThroughputCertification = 1.0;
// The floor (floor.hpp): what is left of T' after certification; its 1/K rule always runs.
constexpr double kFloor = 1.0;
// Each link assignment LP (link_assignment.hpp), at most, with or without a time limit: an LP
// at K 40 takes well under a second, and this cap keeps one stalled LP from holding a solve
// without a limit. Kept as it was (answers without a time limit depend on it).
constexpr double kLinkAssignmentCap_s = 10.0;
// The polish after certification (polish.hpp): until T', at most kPolishCap_s (s), with or
// without a time limit; it is skipped when less than kPolishMin_s is left.
constexpr double kPolish = 1.0;
constexpr double kPolishCap_s = 20.0;
constexpr double kPolishMin_s = 0.05;
// The least time a subproblem backend is handed, however little is left (s).
constexpr double kLeafMin_s = 0.01;
}  // namespace time_share

// Wall-clock seconds since construction (the one clock of the SCA: budgets, iteration records).
class Stopwatch {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// A wall clock started at construction, a limit (0 = none) and the caller's stop flag.
// child(fraction) is the same clock with an earlier deadline; expired() is what every loop
// tests between steps.
class Budget {
 public:
  explicit Budget(double time_limit_s = 0, const std::atomic<bool>* stop = nullptr)
      : limit_s_(time_limit_s), deadline_s_(time_limit_s), stop_(stop) {}

  bool limited() const { return limit_s_ > 0; }
  double time_limit() const { return limit_s_; }
  double elapsed() const { return clock_.seconds(); }
  // Seconds to this budget's deadline (may be negative); infinity without a limit.
  double time_left() const {
    return limited() ? deadline_s_ - elapsed() : std::numeric_limits<double>::infinity();
  }
  bool stop_requested() const { return stop_ != nullptr && stop_->load(std::memory_order_relaxed); }
  // The caller's stop flag (nullptr = none), for the leaves that poll it themselves inside a
  // subproblem (the interior-point method per Newton step, Ipopt per iteration).
  const std::atomic<bool>* stop_flag() const { return stop_; }
  // The deadline has passed, or the caller asked to stop.
  bool expired() const { return (limited() && elapsed() >= deadline_s_) || stop_requested(); }
  // The same clock and stop flag, the deadline at `fraction` of this budget's limit.
  Budget child(double fraction) const {
    Budget b = *this;
    b.deadline_s_ = limit_s_ * fraction;
    return b;
  }
  // The time limit handed to a leaf (a backend, an LP): what is left, at least
  // time_share::kLeafMin_s; 0 (= none) without a limit.
  double leaf_time_limit() const {
    return limited() ? std::max(time_share::kLeafMin_s, time_left()) : 0.0;
  }

 private:
  double limit_s_ = 0, deadline_s_ = 0;
  const std::atomic<bool>* stop_ = nullptr;
  Stopwatch clock_;
};

}  // namespace uavrelay::sca
