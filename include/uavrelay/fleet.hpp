// Fleets: M UAVs serving one area (docs/MODEL.md "Fleets"). A fleet scenario is the common
// data of a scenario (slots, gateway, channel, devices) plus one record per UAV; a fleet plan
// has one trajectory per UAV and associates every device with at most one UAV for the whole
// mission. With M = 1 everything here is the single-UAV model exactly: fleet_from_scenario
// and uav_subscenario convert between the two, and the single-UAV code is reused per UAV.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "uavrelay/bound.hpp"
#include "uavrelay/evaluate.hpp"
#include "uavrelay/plan.hpp"
#include "uavrelay/scenario.hpp"
#include "uavrelay/simulate.hpp"
#include "uavrelay/solve.hpp"

namespace uavrelay {

// Default of min_separation_m (m); 0 turns the separation constraint off.
constexpr double kDefaultMinSeparationM = 10.0;
// The most UAVs a fleet scenario may list: a typo (1e6 UAVs) gets a clear error.
constexpr int kMaxUavs = 100;

struct FleetUav {
  std::string id;              // unique, e.g. "u1"
  double altitude_m = 0;       // H^m
  double max_speed_mps = 0;    // V^m
  Vec2 start_m;                // q_I^m
  Vec2 end_m;                  // q_F^m
  double power_w = 0;          // P_U^m (W)
  double cache_bits = 0;       // C^m (bits)
  double bandwidth_hz = 0;     // B^m (Hz); its noise is sigma^2 B^m / B
};

struct FleetScenario {
  // Slots, gateway, channel (B = common.bandwidth_hz and sigma^2 = common.noise_w over it),
  // rate threshold, devices, name and extra fields. Its single-UAV fields (altitude_m ...
  // cache_bits) are not part of the fleet: readers and fleet_from_scenario set them to the
  // first UAV's so that `common` is itself a valid scenario; `uavs` is what counts.
  Scenario common;
  std::vector<FleetUav> uavs;
  double min_separation_m = kDefaultMinSeparationM;  // d_sep (m)
  // Read from (or made from) a file with "uav" rather than "uavs": written back that way.
  bool single_form = false;

  int num_uavs() const { return static_cast<int>(uavs.size()); }
  int num_devices() const { return common.num_devices(); }
};

// A one-UAV fleet: the UAV's fields of `scenario`, id "u1", the whole band, d_sep default.
FleetScenario fleet_from_scenario(const Scenario& scenario);
// The single-UAV scenario UAV `uav` sees when it serves the devices `device_indices` (indices
// into fleet.common.devices, in that order): its altitude, speed, end points, power, cache,
// band B^m and noise sigma^2 B^m / B; in HD it relays after the fleet's e_max over ALL
// devices (Scenario::hd_last_uplink_slot), not after the last end_slot of its share. Its name
// is the fleet's. With M = 1 and every device it is the single-UAV scenario exactly.
Scenario uav_subscenario(const FleetScenario& fleet, int uav, const std::vector<int>& device_indices);
// Every device index 0..K-1.
std::vector<int> all_devices(const FleetScenario& fleet);

// Every rule of docs/MODEL.md "Fleets" and docs/FILES.md (empty = valid): the common data as
// validate(Scenario), each UAV's fields (named "uavs[m].altitude_m" ...), unique non-empty UAV
// ids, bands > 0, min_separation_m >= 0, the separation of every pair at the start and at the
// end points, 1 <= M <= kMaxUavs.
std::vector<InputProblem> validate(const FleetScenario& fleet);
void require_valid(const FleetScenario& fleet);

// JSON (docs/FILES.md): a scenario with "uavs" or with "uav" (a fleet of one, single_form).
// Exactly one of the two. Readers validate and throw InputError naming the field.
FleetScenario fleet_scenario_from_json_text(const std::string& text);
FleetScenario read_fleet_scenario(const std::string& path);
std::string fleet_scenario_to_json_text(const FleetScenario& fleet);  // deterministic
void write_fleet_scenario(const FleetScenario& fleet, const std::string& path);
// True when the file's top-level object has a "uavs" member (a fleet file). Reads and parses
// the file; throws InputError like the readers when it is not JSON.
bool is_fleet_scenario_file(const std::string& path);
bool is_fleet_plan_file(const std::string& path);

// ---- Plans ----

struct FleetTrajectory {
  std::string id;                  // the UAV's id, scenario order
  std::vector<Vec2> trajectory_m;  // q^m[n], N points
};

struct FleetPlan {
  std::string scenario;
  Duplex duplex = Duplex::FD;
  Objective objective = Objective::MaxServed;
  std::string method = "partitioned";
  std::vector<FleetTrajectory> uavs;  // one per scenario UAV, scenario order
  // u(k): index into `uavs` of device k's UAV, -1 = none (then its four arrays are zero).
  std::vector<int> association;
  // The four arrays of device k are its links with its own UAV (scenario order).
  std::vector<DevicePlan> devices;
  PlanSummary summary;
  std::string provenance_json;
  // Read from a plan with "trajectory_m" (a one-UAV plan): written back that way, and its
  // UAV is the scenario's only UAV whatever its id.
  bool single_form = false;
};

// Every device unassociated, every UAV on its straight line q_I^m -> q_F^m, all zeros.
FleetPlan empty_fleet_plan(const FleetScenario& fleet, Duplex duplex);
// A one-UAV plan as a fleet plan of `fleet` (M = 1): every device associated with the UAV.
FleetPlan fleet_plan_from_plan(const FleetScenario& fleet, const Plan& plan);
// UAV `uav`'s part of a fleet plan as a plan of uav_subscenario(fleet, uav, devices): its
// trajectory and the entries of `device_indices`.
Plan uav_subplan(const FleetPlan& plan, int uav, const std::vector<int>& device_indices);
// Indices of the devices associated with UAV `uav`, in scenario order.
std::vector<int> devices_of_uav(const FleetPlan& plan, int uav);

// Shape against the scenario (UAV ids in order, N points each, device ids in order, arrays
// of N finite numbers, association in range); throws InputError naming the field.
void check_fleet_plan_shape(const FleetScenario& fleet, const FleetPlan& plan);

// JSON (docs/FILES.md): "uavs" with one {"id", "trajectory_m"} per UAV, and "uav" (an id or
// null) on every device; a plan with "trajectory_m" instead is read as a one-UAV plan whose
// devices all belong to the single UAV "u1" (resolve ids against a scenario with
// check_fleet_plan_shape). The readers throw InputError naming the field.
FleetPlan fleet_plan_from_json_text(const std::string& text);
FleetPlan read_fleet_plan(const std::string& path);
std::string fleet_plan_to_json_text(const FleetPlan& plan);  // deterministic, "uavs" form
void write_fleet_plan(const FleetPlan& plan, const std::string& path);

// ---- Evaluation ----

struct FleetViolation : Violation {
  std::string uav;        // the UAV's id; empty when the violation is about no single UAV
  std::string other_uav;  // "separation": the second UAV of the pair
};

struct UavEvaluation {
  std::string id;
  int devices = 0;  // associated with it
  int served = 0;
  double served_throughput_bits = 0;
  double total_throughput_bits = 0;
  std::vector<double> cache_bits;  // held in every slot, its own devices only
  double max_cache_bits = 0;
};

struct FleetEvaluation {
  bool valid = false;       // no violation at all (claims included)
  bool claims_true = false;
  int served = 0;
  double served_throughput_bits = 0;
  double total_throughput_bits = 0;
  std::vector<UavEvaluation> uavs;
  std::vector<DeviceEvaluation> devices;  // scenario order
  std::vector<FleetViolation> violations;
  // Smallest 3-D distance between two UAVs over all slots (m); +inf with one UAV.
  double min_separation_found_m = 0;
};

// Checks every constraint of docs/MODEL.md "Fleets": each UAV's part by the single-UAV
// evaluator (its trajectory, speed, end points, budgets, cache, claims of its devices), an
// unassociated device has no link ("unassociated-links") and is not claimed served, and the
// separation of every pair in every slot ("separation", 1e-3 m tolerance). The plan's shape
// must match (check_fleet_plan_shape, else InputError).
FleetEvaluation evaluate(const FleetScenario& fleet, const FleetPlan& plan, const EvaluationOptions& options = {});
std::string fleet_evaluation_report(const FleetScenario& fleet, const FleetEvaluation& evaluation);
std::string fleet_evaluation_to_json_text(const FleetEvaluation& evaluation);

// ---- The bound (docs/BOUND.md "Fleets") ----

struct FleetBoundResult {
  int upper_bound = 0;                    // no valid fleet plan serves more
  double throughput_upper_bound_mbit = 0; // no valid fleet plan delivers more
  std::vector<BoundResult> per_uav;       // UAV m alone over every device
  // The coupled MILP (M > 1): every UAV's relaxation over all devices, each device served by
  // one UAV at most; -1 when it did not fit the time or memory.
  int coupled_upper_bound = -1;
  // The MILP that gave upper_bound was solved to optimality (every per-UAV one, or the coupled one).
  bool milp_optimal = false;
  // "coupled-milp", "coupled-milp-time-limit" (CBC's best bound), "sum-of-uavs" or "device-count"
  std::string method;
  double seconds = 0;
};
// The least of K, sum_m (bound of UAV m alone over all devices) and, with M > 1, the coupled
// MILP; the throughput min(sum_k S_k, sum_m of the per-UAV throughput bounds). With M > 1
// each per-UAV bound gets time_limit_s / (2 M) and the coupled MILP what is left. (A fleet
// solve runs the per-UAV bounds before planning and the coupled MILP after it, in what is
// left of the bound's share and of the time limit.)
FleetBoundResult fleet_bound(const FleetScenario& fleet, Duplex duplex, const BoundSettings& settings = {});

// ---- Planning ----

enum class FleetMethod {
  Sca,              // joint: rounds over the UAVs from the partitioned plan, each re-planned beside
                    // the others (docs/ALGORITHM.md "Fleets"); never serves fewer than Partitioned
  Partitioned,      // devices split first (partition_devices), each UAV planned alone by solve()
  FixedTrajectory,  // the same split; every UAV on its straight line, resources optimized
  FixedResources,   // the same split; equal shares 1/K_m per UAV, trajectories optimized
};
const char* to_string(FleetMethod method);  // "sca", "partitioned", "fixed-trajectory", "fixed-resources"
FleetMethod fleet_method_from_string(const std::string& text);  // throws InputError ("method")

// The split of docs/ALGORITHM.md "Fleets": association[k] = UAV index (never -1). Each UAV may
// take at most ceil(K B^m / sum B) devices; devices are placed in order of how much closer
// their nearest UAV path (segment q_I^m q_F^m) is than their second nearest (most decided
// first), each on the nearest path with room. Deterministic.
std::vector<int> partition_devices(const FleetScenario& fleet);

struct FleetSolveResult {
  SolveStatus status = SolveStatus::NoFeasibleStart;
  std::string message;
  FleetPlan plan;              // certified by the fleet evaluator when has_certified_plan
  FleetEvaluation evaluation;
  std::vector<SolveResult> per_uav;  // each UAV's single-UAV solve (its final one)
  // UAVs whose optimized trajectory broke the separation and were re-planned on their
  // straight line (docs/ALGORITHM.md "Fleets").
  std::vector<std::string> straightened_uavs;
  int upper_bound = -1, gap = -1;  // Settings::compute_bound: fleet_bound
  double throughput_upper_bound_mbit = -1, throughput_gap_mbit = -1;
  double bound_s = 0;
  double solve_s = 0;
};

// Plans a fleet by `method`, each UAV's share by solve() with `settings` (its method is set
// from `method`; settings.method must be SCA, the default). Sca starts from Partitioned (half
// of the time limit) and re-plans UAVs beside the others while the certified fleet plan
// gains (docs/ALGORITHM.md "Fleets"). The time limit is shared out over the UAVs in turn.
// Max-throughput keeps each UAV's own max-served count; settings.min_served (-1 = none) is
// a fleet's required served count for Sca only (status TooFewServed when it cannot be met,
// unless allow_fewer) and must be -1 for the other methods when M > 1. Bad input throws
// InputError as solve() does.
FleetSolveResult solve_fleet(const FleetScenario& fleet, FleetMethod method, const Settings& settings,
                             const ProgressCallback& progress = {}, const std::atomic<bool>* stop = nullptr);
std::string fleet_provenance_json_text(const std::string& tool, FleetMethod method, const Settings& settings,
                                       const FleetSolveResult& result);

// ---- Fading simulation (docs/SIMULATE.md "Fleets") ----

// simulate() of each UAV's part on its subscenario (UAV m, 0-based, draws from seed + m, so
// the UAVs fade independently and M = 1 is simulate() exactly), combined: devices in scenario
// order (an unassociated device never delivers), planned and mean served counts summed, the
// served distribution the convolution of the UAVs' (the law of a sum of independent counts),
// and the cache-overflow probability 1 - prod_m (1 - p_m) (some UAV overflows). `per_uav`
// (optional) receives each UAV's own result (empty for a UAV without devices).
SimulationResult simulate(const FleetScenario& fleet, const FleetPlan& plan, const SimulationOptions& options = {},
                          std::vector<SimulationResult>* per_uav = nullptr);

// ---- Generator ----

// generate_scenario for fleets: the keys of generate_scenario plus "M" (number of UAVs),
// "uav_spacing_m" (distance between consecutive starts and ends, default 20 m) and
// "uav_altitude_step_m" (default 10 m). Preset "fleet": area 1,000 m, K 60, N 120, M 3. UAV m
// (0-based) starts at q_I + (0, m s) and ends at q_F + (m s, 0), s the spacing, flies at
// H + m * step, with the band split equally and the preset's other UAV values. Throws
// InputError naming "set.M" etc.
FleetScenario generate_fleet_scenario(const GeneratorRequest& request);
// True when a request asks for a fleet (preset "fleet" or an "M" key).
bool is_fleet_request(const GeneratorRequest& request);
// The keys generate_fleet_scenario adds to generator_keys(), with their meaning.
std::vector<std::pair<std::string, std::string>> fleet_generator_keys();

}  // namespace uavrelay
