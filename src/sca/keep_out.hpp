// The single-UAV solve of one UAV of a fleet beside the others, whose trajectories are fixed
// (the joint fleet method, docs/ALGORITHM.md "Fleets"): the separation rows of
// formulation_rows.cpp keep it clear of them in every slot. Private: the public solve() plans
// a UAV alone and stays as it is.
#pragma once

#include <atomic>
#include <vector>

#include "sca/formulation.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"
#include "uavrelay/solve.hpp"

namespace uavrelay::sca {

// Added to the separation in the rows (m): the backends meet their rows to ~1e-6 m, so the
// evaluator's check (1e-3 m tolerance) is never what decides.
constexpr double kSeparationMargin_m = 1e-2;

struct KeepOutTrajectory {
  std::vector<Vec2> trajectory_m;  // N points
  double altitude_m = 0;
};

struct KeepOutRequest {
  std::vector<KeepOutTrajectory> others;
  double min_separation_m = 0;  // d_sep; 0 = none
  double margin_m = kSeparationMargin_m;
  // The trajectory of the SCA's first point (N points, metres), clear of the others; empty =
  // the straight line q_I -> q_F, as solve() starts.
  std::vector<Vec2> start_trajectory_m;
  // A certified plan of the scenario (the UAV's current part, the devices new to it given
  // nothing) whose point starts max-served instead of Psi^(0): the SCA iterates are feasible
  // and never lower the relaxation's objective, so the relaxation starts at what the UAV
  // already serves. nullptr = Psi^(0) on start_trajectory_m.
  const Plan* start_plan = nullptr;
  // Max-served stops once a certified-to-be point reaches this many served (-1 = none), as
  // solve() does at its bound; the caller knows how many devices it offers.
  int served_target = -1;
};

// The keep-outs a UAV of `scenario` (altitude H) must respect, scaled by 1/H: every other UAV
// whose altitude differs by less than d_sep (the others are always far enough), with the
// horizontal clearance sqrt((d_sep + margin)^2 - (H - H_j)^2) / H.
std::vector<ScaledKeepOut> scale_keep_outs(const KeepOutRequest& request, const Scenario& scenario);

// True when `trajectory_m` keeps d_sep (3-D) from every other UAV in every slot.
bool clears_keep_outs(const KeepOutRequest& request, const Scenario& scenario, const std::vector<Vec2>& trajectory_m);

// solve() of `scenario` without the bound, its SCA subproblems with the separation rows of
// `request`, starting from its start trajectory; the straight-line floor is used only where
// it clears the others. Every plan it returns passed the single-UAV evaluator; the caller
// checks the separation with the fleet evaluator. Bad input throws InputError as solve() does.
SolveResult solve_keeping_out(const Scenario& scenario, const Settings& settings, const KeepOutRequest& request,
                              const ProgressCallback& progress = {}, const std::atomic<bool>* stop = nullptr);

}  // namespace uavrelay::sca
