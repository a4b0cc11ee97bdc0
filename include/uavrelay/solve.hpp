// Planning: the paper's Algorithms 1-4 by successive convex approximation (inner
// approximation), each convex subproblem solved by the library's interior-point method (or
// Ipopt, Settings::backend), and the benchmark schemes of
// paper Section V by the same engine with some variables fixed.
// Its definitions are in src/sca/, a file per part rather than one solve.cpp: solver.cpp
// (solve), settings.cpp (names, statuses, the history CSV), settings_table.cpp (Settings,
// its table and its validation).
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "uavrelay/evaluate.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay {

enum class Method {
  SCA,              // trajectory, bandwidth and power all optimized (paper Algorithms 1-4)
  FixedTrajectory,  // BFD1 / BHD1: the straight line q_I -> q_F, resources optimized
  FixedResources,   // BFD2 / BHD2: equal shares inside the windows, trajectory optimized
};
const char* to_string(Method method);             // "sca", "fixed-trajectory", "fixed-resources"
Method method_from_string(const std::string& text);  // throws InputError

// The solver of each convex subproblem.
enum class Backend {
  InteriorPoint,  // the library's own primal-dual interior-point method (src/ipm), the default
  Ipopt,          // Ipopt 3.11 with MUMPS, the reference
};
const char* to_string(Backend backend);              // "ipm", "ipopt"
Backend backend_from_string(const std::string& text);  // throws InputError

// Every knob of the solver, with its default. Settings::validate() names a bad field.
struct Settings {
  // ---- The problem ----
  Duplex duplex = Duplex::FD;
  Objective objective = Objective::MaxServed;
  Method method = Method::SCA;
  // max-throughput only: at least this many devices served; -1 = the count max-served finds.
  int min_served = -1;
  // max-throughput only: when min_served cannot be met, still return the best plan found.
  bool allow_fewer = false;

  // ---- The SCA outer loop (Algorithm 1) ----
  // SCA iterations of the main phase (relaxation + penalty), at most.
  int max_iterations = 80;
  // SCA iterations of the max-throughput phase (Algorithms 3/4), at most. Its steps gain
  // 1e-4-3e-4 per iteration for a long time on contended drops (Fig. 11 at 5 MHz), so it
  // gets more than the main phase.
  int throughput_max_iterations = 200;
  // Converged when the penalty schedule is finished, every lambda is binary within
  // binary_tolerance, and the objective changed by less than this (relative) in one iteration.
  double objective_tolerance = 1e-4;
  // Wall-clock limit for the whole solve (s); 0 = none.
  double time_limit_s = 0;

  // ---- The penalty of (P11): mu * sum lambda (lambda - 1) ----
  // Iterations with mu = 0 first (the plain relaxation of (P11)); the paper leaves the
  // schedule open.
  int relaxation_iterations = 6;
  // mu after the relaxation phase, its growth factor per iteration, and its cap.
  double penalty_initial = 1.0;
  double penalty_growth = 1.3;
  double penalty_max = 10.0;
  // lambda_k counts as binary when min(lambda_k, 1 - lambda_k) is below this.
  double binary_tolerance = 1e-3;

  // max-throughput (SCA and BFD1/BHD1): before each SCA iteration of the throughput phase,
  // re-solve the links of the current trajectory as a linear program in which each downlink
  // slot goes, as a whole, to one device (docs/ALGORITHM.md, "Link assignment"); its point
  // replaces the SCA point when its true objective is higher. false = SCA steps only.
  bool throughput_assignment = true;
  // max-throughput: an interior-point subproblem stopped by its Newton-step limit at a
  // feasible point whose true objective is below its expansion point's is re-solved by Ipopt
  // (docs/ALGORITHM.md, "Stalled subproblems"). false = the stop is taken as it is.
  bool rescue_worse_stops = true;
  // max-served and max-throughput (SCA and BFD1/BHD1): after certification, the resources of
  // the final trajectory are re-solved as a MILP over the served set and the bits of every
  // link (docs/ALGORITHM.md, "Polish"); its plan is kept when the evaluator certifies it and it
  // is better. false = the certified SCA plan as it is.
  bool polish = true;

  // ---- Certification (round, fix the served set, re-solve, drop the weakest) ----
  // A served device must get S_k * (1 + served_margin) bits up and down, so that the
  // evaluator's 1e-6 relative tolerance is never what decides.
  double served_margin = 1e-5;
  // SCA iterations of the max-min subproblem that certifies one candidate set, at most.
  int certify_iterations = 25;
  // After certifying the devices the relaxation served (lambda ~ 1), try to add this many of
  // those it left fractional (lambda >= 0.5), best first, one certification each.
  int certify_add_attempts = 3;

  // ---- Formulation variants (each measured against the reference) ----
  // Scale the difference-of-convex split of a * Phi in (36) so that both factors weigh the
  // same at the expansion point: a*Phi = ((b a + Phi/b)^2 - (b a - Phi/b)^2)/4 with
  // b^2 = Phi0/a0. false = the paper's (36) as written (b = 1, rates in Mbit/s).
  bool balanced_product_split = true;
  // The cache bound (P13:g), safe form of docs/MODEL.md, via running-sum variables (one sparse
  // equality per slot) instead of one dense inequality per slot. Same feasible set.
  bool running_sum_cache = true;
  // Give the trajectory a box (the hull of start, end, gateway and devices) and zeta, tau,
  // Phi and the rates the bounds they can never exceed. Cuts off no optimal plan; gives Ipopt
  // a compact region. false = the reference (those variables free above).
  bool implied_bounds = true;
  // Hand Ipopt the Lagrangian Hessian without the terms of rows whose current multiplier has
  // the wrong sign, so that it stays PSD (exact at the solution; the subproblem is convex).
  // false = the exact Hessian at every Ipopt iterate.
  bool convexified_hessian = true;
  // Start each Ipopt solve from the previous subproblem's primal-dual solution.
  bool warm_start = false;

  // ---- The subproblem backend ----
  // ipm: the library's interior-point method (one AMD ordering and symbolic LDL^T per
  // subproblem, docs/ALGORITHM.md); a subproblem it cannot solve goes to Ipopt. ipopt: Ipopt only.
  Backend backend = Backend::InteriorPoint;
  // Scaled primal, dual and complementarity tolerance of the interior-point method.
  double ipm_tolerance = 1e-8;
  // Newton steps per subproblem, at most.
  int ipm_max_iterations = 200;
  // 1 prints every Newton step of every subproblem to stderr (diagnostics).
  int ipm_print_level = 0;
  // Start each interior-point subproblem after the first of a phase from the previous one's
  // multipliers (the primal start is the expansion point either way) with the barrier at
  // ipm_warm_mu; a warm solve that fails (or takes 100 Newton steps) is repeated cold.
  bool ipm_warm_start = true;
  double ipm_warm_mu = 1e-4;
  // A subproblem the interior-point method cannot solve goes to Ipopt only up to this many
  // variables (0 = never): Ipopt's MUMPS needs minutes per subproblem at K 60 and runs out of
  // memory, or crashes, at K 200, N 700 (500k variables). K 60, N 160 has 35k variables.
  int ipopt_fallback_max_variables = 50000;

  // ---- The upper bound (docs/BOUND.md) ----
  // Compute the bound first (SolveResult::upper_bound, gap); max-served then stops with
  // status Optimal as soon as its certified plan serves that many. Its time counts against
  // time_limit_s (it gets at most a fifth of it).
  bool compute_bound = true;

  // ---- Ipopt (each convex subproblem) ----
  double ipopt_tolerance = 1e-7;
  int ipopt_max_iterations = 1000;
  int ipopt_print_level = 0;
  // Ipopt's barrier update: "monotone" (Fiacco-McCormick) or "adaptive".
  std::string ipopt_mu_strategy = "monotone";
  // Ipopt's bound_push and bound_frac: how far the start is pushed inside its bounds. The
  // expansion point is a good start; Ipopt's 1e-2 pushes it away (measured: 912 -> 413 Ipopt
  // iterations over three K 20 starts, docs/ALGORITHM.md).
  double ipopt_bound_push = 1e-4;
  // Ipopt's max_hessian_perturbation: the largest delta_w its inertia correction may add to
  // the Hessian. The subproblem is convex (tested row by row), so a wrong inertia is MUMPS
  // misjudging a near-singular KKT matrix; Ipopt's default 1e20 then escalates delta_w to
  // 1e5 and decays it by 1/3 per iteration, which stalls it for hundreds of iterations
  // (measured: K 20 first subproblems 67-249 -> 31-45 Ipopt iterations, docs/ALGORITHM.md).
  // Above the cap Ipopt takes its emergency step instead. 1e20 = Ipopt's default.
  double ipopt_max_hessian_perturbation = 1e-2;
  // Extra Ipopt options, "name=value,name=value" (a whole number is set as an integer, another
  // number as a real, anything else as a string), for experiments. Recorded in provenance
  // like every setting. Settings::validate has Ipopt check every name and value.
  std::string ipopt_options;

  // ---- Delivery under fading (include/uavrelay/robust.hpp, docs/ALGORITHM.md "Delivery target") ----
  // 0 = off (the nominal plan). P in (0, 1): solve maximizes the devices delivered whole with
  // probability >= P under the scenario's fading (channel.rician_k_db), certified by simulation.
  double delivery_target = 0;
  // true: the margin loop; false: the nominal plan with its delivery certificate only.
  bool delivery_robust = true;
  // Fading trials and seed of every delivery estimate (a Wilson 95 % bound over >= 10,000).
  int delivery_trials = 10000;
  int delivery_seed = 1;
  // The FD loop gain in those trials: "none" (|g_U|^2 = 1) or "rayleigh", as `simulate` has it.
  std::string delivery_loop_fading = "none";
  // Solves of the margin loop, at most, the nominal one included.
  int delivery_max_solves = 6;
  // With delivery_robust = false: > 0 plans once for every S_k inflated by (1 + this), the
  // uniform-margin yardstick, instead of the nominal plan; the certificate is the same.
  double delivery_uniform_margin = 0;

  // Every problem found, as "field: message" (empty = valid).
  std::vector<std::string> validate() const;
};

// The settings table (src/sca/settings_table.cpp, one row per field, as HiGHS's option
// records) drives apply_setting, Settings::validate, settings_to_json_text and the list.
struct SettingInfo {
  std::string name;          // the field's name, as --set and experiment files spell it
  std::string type;          // "bool", "int", "real", "choice" or "string"
  std::string default_text;  // the default, as apply_setting reads it
  std::string range;         // "[1, inf)", "monotone | adaptive", ...
  std::string description;
};
// Every setting, in table order.
std::vector<SettingInfo> settings_table();
// The table as aligned text (name, type, default, range, description), one line per setting.
std::string settings_list_text();
// Sets one field by name from text, as `--set name=value` does; throws InputError naming the
// key on an unknown key or a bad value.
void apply_setting(Settings& settings, const std::string& key, const std::string& value);
// Throws InputError with every problem of settings.validate(), each named by its field.
void require_valid(const Settings& settings);

// What a front end (the CLI, the Python module, a sweep run) asks of a solve: the problem, then
// `name=value` settings (--set, settings={...}, an experiment's "solver" objects) applied in
// order. build_settings is the one way the three front ends build Settings; each then checks
// them with require_valid (or validate()) before it reads more input.
struct SettingsRequest {
  Duplex duplex = Duplex::FD;
  Objective objective = Objective::MaxServed;
  Method method = Method::SCA;
  int min_served = -1;
  bool allow_fewer = false;
  double time_limit_s = 0;  // 0 = none
  std::vector<std::pair<std::string, std::string>> set;
};
// Throws InputError naming the key on an unknown key or a bad value (apply_setting).
Settings build_settings(const SettingsRequest& request);
// Every field as one JSON object {name: value} in table order (numbers, booleans, strings),
// for the provenance of a plan.
std::string settings_to_json_text(const Settings& settings);

enum class SolveStatus {
  Converged,           // the outer loop met its convergence test; the plan is certified
  Optimal,             // the certified plan reaches the upper bound: max-served, it serves as many;
                       // max-throughput, its total is within 1e-5 (relative) of the throughput bound
  IterationLimit,      // max_iterations reached; the certified plan of the last point
  TimeLimit,           // time_limit_s reached; the certified plan of the best point so far
  SubproblemFailed,    // Ipopt failed on a subproblem; the certified plan of the last good point
  NoFeasibleStart,     // no start point could be built (e.g. no device can ever be served)
  TooFewServed,        // max-throughput: fewer than min_served devices could be served
  CertificationFailed, // no plan passed the evaluator (a bug: please report)
  Interrupted,         // the caller's stop flag was set; the certified plan of the best point so far
};
const char* to_string(SolveStatus status);
// True when the result carries a certified plan that can be written.
bool has_certified_plan(SolveStatus status);

// One SCA iteration (one convex subproblem), as Ceres' IterationSummary.
struct IterationRecord {
  int iteration = 0;          // 1-based, over all phases
  std::string phase;          // "relax", "penalty", "certify", "throughput"
  double objective = 0;       // true (not approximated) objective of the phase at the new point
  double lambda_sum = 0;      // sum of lambda_k
  double penalty = 0;         // P(lambda) = sum lambda (lambda - 1) (<= 0)
  double mu = 0;              // penalty parameter used
  int served_rounded = 0;     // devices with lambda >= 0.5
  double max_violation = 0;   // worst constraint violation of the subproblem's solution
  std::string subproblem_status;  // the backend's status text, naming every attempt ("ipm:Solved", "... (after ipm:...)")
  int subproblem_iterations = 0;  // subproblem iterations of either backend (Newton steps or Ipopt iterations)
  double approximate_s = 0, solve_s = 0, evaluate_s = 0;  // time of each phase of the iteration
  // max-throughput: the link assignment LP before this iteration (Settings::throughput_assignment):
  // its time, and whether its point replaced the SCA point as the expansion point.
  double assign_s = 0;
  bool assigned = false;
  double elapsed_s = 0;       // since the solve began
};

// Every field of an IterationRecord as visit(name, value), in one order: the history CSV's
// columns (history_to_csv) and the keys of the Python module's history dicts.
template <class Visit>
void for_each_field(const IterationRecord& r, Visit&& visit) {
  visit("iteration", r.iteration);
  visit("phase", r.phase);
  visit("objective", r.objective);
  visit("lambda_sum", r.lambda_sum);
  visit("penalty", r.penalty);
  visit("mu", r.mu);
  visit("served_rounded", r.served_rounded);
  visit("max_violation", r.max_violation);
  visit("subproblem_status", r.subproblem_status);
  visit("subproblem_iterations", r.subproblem_iterations);
  visit("approximate_s", r.approximate_s);
  visit("solve_s", r.solve_s);
  visit("evaluate_s", r.evaluate_s);
  visit("elapsed_s", r.elapsed_s);
  visit("assign_s", r.assign_s);
  visit("assigned", r.assigned);
}

struct SolveResult {
  SolveStatus status = SolveStatus::NoFeasibleStart;
  std::string message;
  Plan plan;                  // certified: the evaluator passed it (when has_certified_plan)
  Evaluation evaluation;      // the evaluator's verdict on `plan`
  std::vector<IterationRecord> history;
  int sca_iterations = 0;
  int subproblem_iterations = 0;  // subproblem iterations of either backend (Newton steps or Ipopt iterations)
  double solve_s = 0;
  // max-throughput: the served count required, and the max-served start it began from.
  int min_served = 0;
  double start_total_throughput_mbit = 0;
  // The upper bound (Settings::compute_bound; -1 when not computed): no plan serves more
  // than upper_bound devices; gap = upper_bound - served. max-throughput: no plan delivers
  // more than throughput_upper_bound_mbit; throughput_gap_mbit = that - total throughput.
  int upper_bound = -1;
  int gap = -1;
  double throughput_upper_bound_mbit = -1;
  double throughput_gap_mbit = -1;
  std::string bound_method;   // BoundResult::method ("milp", "milp-time-limit", "knapsack")
  double bound_s = 0;
  // Settings::delivery_target > 0: the margin loop's record (a JSON object: the certificate's
  // trials, seed and fading, and every candidate plan's margins and counts), for provenance.
  std::string delivery_json;
};

// The provenance object a plan records of its solve, as JSON text: `tool`, status, message,
// iteration counts, the bound and gap when computed, and every setting (settings_to_json_text).
std::string solve_provenance_json_text(const std::string& tool, const Settings& settings, const SolveResult& result);

using ProgressCallback = std::function<void(const IterationRecord&)>;

// Plans a mission. `start` (optional) is a plan to start max-throughput from instead of
// solving max-served first.
// `stop` (optional) lets the caller end a solve early (e.g. on Ctrl-C, interrupt.hpp): it is
// read between SCA iterations and inside a subproblem (every Newton step, and between the parts
// of a long one), and may be set from the progress callback, another thread or a signal handler. Once it is true the solve winds down as at its time limit
// (no more subproblems; the best point so far is certified, which costs evaluator calls only)
// and returns SolveStatus::Interrupted with a certified plan.
//
// One error channel: bad input of any kind (a scenario that fails validate(), settings that
// fail Settings::validate(), a start plan of the wrong shape or that the evaluator rejects)
// throws InputError, every problem named by its field ("max_iterations", "start",
// "devices[3].data_mbit"). Everything else comes back as a SolveStatus with a message; only
// has_certified_plan() statuses carry a plan.
SolveResult solve(const Scenario& scenario, const Settings& settings,
                  const ProgressCallback& progress = {}, const Plan* start = nullptr,
                  const std::atomic<bool>* stop = nullptr);

// The history as CSV (one row per iteration, with a header).
std::string history_to_csv(const std::vector<IterationRecord>& history);

}  // namespace uavrelay
