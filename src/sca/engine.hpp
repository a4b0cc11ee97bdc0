// The state one solve shares (Engine): the scaled problem, the subproblem solver, the time
// budget and the history; and one SCA iteration (Engine::iterate): approximate, solve,
// evaluate. The loops that drive it: phases.hpp; certification: certify.hpp. Private.
#pragma once

#include <atomic>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "sca/budget.hpp"
#include "sca/exact_point.hpp"
#include "sca/formulation.hpp"
#include "sca/keep_out.hpp"
#include "sca/subproblem_solver.hpp"
#include "uavrelay/solve.hpp"

namespace uavrelay::sca {

// A ratio of delivered to needed bits counts as reached (every device of the set served).
constexpr double kRatioReached = 1.0 - 1e-9;

inline double sum_slots(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

// Everything one solve shares: the data, the clock, the history.
class Engine {
 public:
  // `keep_out` (optional, keep_out.hpp): the other UAVs of a fleet to keep clear of, and the
  // first trajectory.
  Engine(const Scenario& scenario, const Settings& settings, const ProgressCallback& progress,
         const std::atomic<bool>* stop, const KeepOutRequest* keep_out = nullptr)
      : scenario_(scenario), settings_(settings), progress_(progress),
        problem_(make_scaled_problem(scenario, settings.duplex)), solver_(make_subproblem_solver(settings)),
        budget_(settings.time_limit_s, stop), phase_budget_(budget_), keep_out_(keep_out) {
    if (keep_out_ != nullptr) problem_.keep_outs = scale_keep_outs(*keep_out_, scenario_);
    for (int k = 0; k < problem_.num_devices; ++k)
      servable_.push_back(problem_.windows[k].uplink_length() > 0 && problem_.windows[k].downlink_length() > 0);
  }

  const ScaledProblem& problem() const { return problem_; }
  const std::vector<bool>& servable() const { return servable_; }
  std::vector<IterationRecord>& history() { return history_; }
  int subproblem_iterations() const { return subproblem_iterations_; }
  double elapsed() const { return budget_.elapsed(); }
  // The time limit is shared out between phases (budget.hpp, time_share): each phase stops at
  // its own deadline, a fraction of the limit, so that certification always has time left.
  void set_phase_share(double fraction) { phase_budget_ = budget_.child(fraction); }
  const Budget& budget() const { return budget_; }
  // A stop request (solve()'s `stop`) ends the solve the way the time limit does.
  bool stop_requested() const { return budget_.stop_requested(); }
  std::string stop_reason() const { return stop_requested() ? "stop requested" : "time limit reached"; }
  bool out_of_time() const { return phase_budget_.expired(); }
  // The upper bound on the served count (-1 = none): max-served stops once a binary point
  // reaches it, since no plan serves more.
  void set_served_target(int target) { served_target_ = target; }
  int served_target() const { return served_target_; }

  // What every subproblem of this solve shares: the method's fixed variables, the variants.
  SubproblemSpec base_spec(const std::vector<bool>& active) const;

  // Psi^(0): the straight line (or the keep-out request's start trajectory) with the equal
  // shares of docs/MODEL.md in every active device's windows and no bits yet (r = 0, lambda = 0). It is feasible for (P13) by construction,
  // so (P13_1) is not needed to find a start (see docs/ALGORITHM.md).
  Iterate initial_point(const std::vector<bool>& active) const;

  // The point a certified plan describes (for max-throughput starts).
  Iterate point_from_plan(const Plan& plan) const;
  // The first point of max-served: initial_point, or the keep-out request's start plan.
  Iterate max_served_start(const std::vector<bool>& active) const {
    if (keep_out_ != nullptr && keep_out_->start_plan != nullptr) return point_from_plan(*keep_out_->start_plan);
    return initial_point(active);
  }

  // Brings a subproblem's solution back onto a point where every approximation is exact
  // (exact_point.hpp).
  Iterate tighten(Iterate x, const SubproblemSpec& spec) const { return sca::tighten(problem_, std::move(x), spec); }

  // The true objective of a goal at a point (no approximation), and sum_k Y_k.
  // Modeled delivered bits, each device counting at most S_k.
  double delivered_mbit(const Iterate& x) const;
  double phase_objective(const SubproblemSpec& spec, const Iterate& x) const;

  struct Step {
    bool ok = false;
    Iterate next;
    SubproblemSolution solution;
  };

  // Max-throughput subproblems (the throughput phase and its certification) whose feasible
  // interior-point stops below the expansion point are re-solved by Ipopt.
  bool rescues_worse_stops(const SubproblemSpec& spec) const;
  // The true objective of the stop, made exact, is below that of the (exact) expansion point.
  bool worse_than_expansion(const ConvexSubproblem& subproblem, const SubproblemSpec& spec, const Iterate& point,
                            const SubproblemSolution& stop) const;

  // One SCA iteration: approximate at `point`, solve, evaluate; recorded and reported.
  Step iterate(const SubproblemSpec& spec, const Iterate& point, const std::string& phase, PrimalDual* warm);

  // The link assignment of the throughput phase (link_assignment.hpp) at the trajectory of
  // `point`, made exact, with every lambda binary (1 where the bits support it, else 0). The
  // devices of `keep` must stay served. false: the LP gave nothing.
  bool assign_links(const SubproblemSpec& spec, const Iterate& point, const std::vector<bool>& keep,
                    Iterate& out) const;
  // Time and outcome of the assignment before the next iteration (its record carries them).
  void record_assignment(double seconds, bool accepted) {
    pending_assign_s_ += seconds;
    pending_assigned_ = pending_assigned_ || accepted;
  }

  const Scenario& scenario() const { return scenario_; }
  const Settings& settings() const { return settings_; }
  // The fleet's other UAVs (nullptr for a UAV alone).
  const KeepOutRequest* keep_out() const { return keep_out_; }

 private:
  const Scenario& scenario_;
  const Settings& settings_;
  const ProgressCallback& progress_;
  ScaledProblem problem_;
  std::unique_ptr<SubproblemSolver> solver_;  // the backend, its options translated once
  Budget budget_, phase_budget_;              // the whole solve's, the current phase's
  std::vector<bool> servable_;
  std::vector<IterationRecord> history_;
  int subproblem_iterations_ = 0;
  int served_target_ = -1;
  double pending_assign_s_ = 0;
  bool pending_assigned_ = false;
  const KeepOutRequest* keep_out_ = nullptr;
};

}  // namespace uavrelay::sca
