// The convex subproblem of one SCA iteration, (P13) for FD and (P21) for HD, built around an
// expansion point, in scaled units. Private to the library.
//
// Scaled units (so that either backend sees numbers of order 1..1000):
//   positions q~ = q / H;  distance term 1 + |q~ - w~|^2 = d^2 / H^2
//   zeta = d^alpha / H^alpha  (the slack z of (P12:c) divided by H^alpha)
//   tau = nu / sigma^2        (the slack t of (P12:d) divided by sigma^2; FD only)
//   p~ = p2 / P_U;  rates and Phi in Mbit/s;  bits in Mbit.
// Uplink power is not a variable: p1 = P_k inside the window is optimal because uplink power
// never hurts anybody (interference comes only from downlink power).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "uavrelay/channel.hpp"
#include "uavrelay/scenario.hpp"

namespace uavrelay::sca {

// "No bound" in a subproblem's variable and row bounds (above Ipopt's nlp_upper_bound_inf, 1e19).
constexpr double kNoBound = 2e19;

// Another UAV's trajectory this UAV must keep clear of (the joint fleet method of
// docs/ALGORITHM.md "Fleets"), scaled: its positions p_j[n] / H and the horizontal clearance
// sqrt(d^2 - (H - H_j)^2) / H (d the separation with its margin) needed in every slot.
struct ScaledKeepOut {
  std::vector<Vec2> position;  // n = 0..N-1
  double clearance = 0;        // > 0
};

// Problem data in scaled units, computed once per solve.
struct ScaledProblem {
  int num_devices = 0, num_slots = 0;
  Duplex duplex = Duplex::FD;
  double altitude_m = 0;
  double pathloss_exponent = 0;
  double bandwidth_mhz = 0;       // B / 1e6: Phi = bandwidth_mhz * log2(1 + snr) in Mbit/s
  double slot_s = 0;
  double cache_mbit = 0;
  double max_step = 0;            // V * delta / H
  Vec2 start, end, gateway;       // scaled by 1/H
  std::vector<Vec2> devices;      // scaled by 1/H
  std::vector<double> data_mbit;  // S_k
  std::vector<double> uplink_snr_gain;  // e^-gamma w0 P_k / (H^alpha sigma^2): uplink snr = g/(zeta tau)
  double downlink_snr_gain = 0;   // e^-gamma w0 P_U / (H^alpha sigma^2): downlink snr = g p~ / zeta
  double interference_gain = 0;   // phi P_U / sigma^2 (FD), 0 (HD): tau = 1 + g * sum p~
  double rate_threshold_mbps = 0; // Figure 4's r_thresh: served => r1 >= this in every uplink slot
  std::vector<Windows> windows;   // per device, 1-based slots
  std::vector<ScaledKeepOut> keep_outs;  // empty for a UAV alone (sca/keep_out.hpp)
  bool in_uplink(int k, int n0) const { return windows[k].in_uplink(n0 + 1); }
  bool in_downlink(int k, int n0) const { return windows[k].in_downlink(n0 + 1); }
};

ScaledProblem make_scaled_problem(const Scenario& scenario, Duplex duplex);

struct SubproblemSpec;
// Upper bound on the modeled collected bits X_k (Mbit).
double collect_cap(const ScaledProblem& problem, int k, const SubproblemSpec& spec);

// An SCA point Psi^(j) (scaled). Arrays are [k][n] over all slots, zero outside windows.
// The slacks z, t, Phi are not stored: they are re-derived tight from q, a, p (see
// link_state), which keeps every approximation exact at the expansion point.
struct Iterate {
  std::vector<Vec2> q;
  std::vector<std::vector<double>> a1, a2, p2, r1, r2;
  std::vector<double> lambda;
  double ratio = 0;  // the max-min variable of the certification subproblem
};

// True (tight) slack values at a point: zeta per device/slot and per slot for the gateway,
// tau per slot, and Phi (Mbit/s) of every link.
struct LinkState {
  std::vector<std::vector<double>> zeta_uplink;  // [k][n]
  std::vector<double> zeta_downlink;             // [n]
  std::vector<double> tau;                       // [n] (1 in HD)
  std::vector<std::vector<double>> phi_uplink, phi_downlink;  // [k][n]
};
LinkState link_state(const ScaledProblem& problem, const Iterate& point);

// Device k's bits made consistent: its uplink rates scaled down so that X_k <= collect_cap,
// then its downlink rates so that Y_k <= X_k. Returns {X_k, Y_k} after (Mbit).
std::pair<double, double> cap_device_bits(const ScaledProblem& problem, const SubproblemSpec& spec, int k,
                                          Iterate& point);

// What one subproblem optimizes.
enum class Goal {
  ServedPenalized,     // (P13:a): max sum lambda + mu * linearized P(lambda)
  // Certification: max ratio_weight * t + throughput_weight * sum_k Y_k / scale subject to
  // Y_k >= t S_k (1+margin) for every k in ratio_set, t in [0, 1].
  MinRatio,
  ThroughputPenalized, // (P2a)/(P5): max sum_k Y_k / scale + mu * linearized P(lambda), sum lambda >= min
};

struct SubproblemSpec {
  Goal goal = Goal::ServedPenalized;
  double mu = 0;
  std::vector<bool> active;     // devices with variables; inactive ones get nothing
  bool trajectory_fixed = false;
  bool resources_fixed = false; // a1, a2, p2 fixed at the point's values (BFD2/BHD2)
  // Cache bound with U_k[n] <= S_k once the uplink window opened, for plans whose uplink
  // bits cannot be trimmed to the modeled ones (fixed resources).
  bool conservative_cache = false;
  bool balanced_product_split = true;
  bool running_sum_cache = true;
  bool implied_bounds = true;       // bounds on q, zeta, tau, Phi, r that cut off no optimum
  double served_margin = 1e-5;
  double collect_cap_margin = 1e-2;  // X_k <= S_k (1 + this)
  double min_served = 0;            // ThroughputPenalized: sum lambda >= this
  double throughput_scale = 1;      // objective divides delivered Mbit by this
  std::vector<bool> ratio_set;      // MinRatio: devices that must be served
  double ratio_weight = 1;          // MinRatio: weight of t
  double throughput_weight = 0;     // MinRatio: weight of the delivered bits
};

// Receives what a traversal of the subproblem computes; see ConvexSubproblem::traverse.
struct Sink {
  virtual ~Sink() = default;
  virtual void value(int /*row*/, double /*v*/) {}
  virtual void jacobian(int /*row*/, int /*col*/, double /*v*/) {}
  // Hessian of constraint `row` w.r.t. variables (i, j); emitted with i >= j, once per pair.
  virtual void hessian(int /*row*/, int /*i*/, int /*j*/, double /*v*/) {}
  // Called once per row, after its entries: lower <= g_row(x) <= upper; `family` names it.
  virtual void row_bounds(int /*row*/, double /*lower*/, double /*upper*/, const char* /*family*/) {}
  // Called once per row, after row_bounds: the row's family and its device and slot (0-based;
  // -1 where the row is not per device or per slot).
  virtual void row_label(int /*row*/, const char* /*family*/, int /*k*/, int /*n*/) {}
};

class ConvexSubproblem {
 public:
  ConvexSubproblem(const ScaledProblem& problem, const SubproblemSpec& spec, const Iterate& point);

  int num_variables() const { return num_variables_; }
  int num_constraints() const { return num_constraints_; }
  void bounds(std::vector<double>& x_lower, std::vector<double>& x_upper,
              std::vector<double>& g_lower, std::vector<double>& g_upper) const;
  const std::vector<double>& starting_point() const { return start_; }

  // The objective is linear: value and constant gradient. Ipopt minimizes, so this is the
  // negative of the quantity maximized.
  double objective(const double* x) const;
  void objective_gradient(std::vector<double>& grad) const { grad = objective_gradient_; }

  // Visits every constraint row in a fixed order; the emitted Jacobian and Hessian entries
  // do not depend on x, so the first traversal gives the sparsity structure.
  void traverse(const double* x, Sink& sink) const;

  // The point described by a solution x (untightened).
  Iterate to_iterate(const double* x) const;
  // Name of a constraint row, for messages ("uplink-rate[k=3,n=12]").
  std::string row_name(int row) const;

 private:
  struct UplinkVars { int a = -1, zeta = -1, phi = -1, r = -1; };
  struct DownlinkVars { int a = -1, p = -1, phi = -1, r = -1; };
  struct UplinkExpansion { double zeta0, tau0, phi0, a0, beta; };
  struct DownlinkExpansion { double p0, zeta0, phi0, a0, beta; };

  int add_variable(double lower, double upper, double start);
  // traverse(), one constraint family per function, each headed by its equation.
  struct RowWriter;
  void distance_row(const double* x, RowWriter& w, int qx, int qy, int zeta, Vec2 node) const;
  void product_row(const double* x, RowWriter& w, int r, int a, int phi, double a0, double phi0, double beta) const;
  void uplink_rows(const double* x, RowWriter& w, int k, int n) const;
  void downlink_rows(const double* x, RowWriter& w, int k, int n) const;
  void gateway_distance_rows(const double* x, RowWriter& w) const;
  void interference_rows(const double* x, RowWriter& w) const;
  void bandwidth_power_rows(const double* x, RowWriter& w) const;
  void speed_rows(const double* x, RowWriter& w) const;
  void device_data_rows(const double* x, RowWriter& w) const;
  void cache_rows(const double* x, RowWriter& w) const;
  void min_served_row(const double* x, RowWriter& w) const;
  void separation_rows(const double* x, RowWriter& w) const;
  // The box of the implied bounds (spec_.implied_bounds), and the variables' layout in parts.
  struct LayoutBox {
    bool implied = false;
    Vec2 low, high;
    double half_alpha = 1;
    double zeta_max(Vec2 node) const;  // the largest zeta of a link to `node` from the box
  };
  LayoutBox layout_box(const Iterate& point) const;
  void build_layout(const Iterate& point);
  void layout_trajectory(const Iterate& point, const LayoutBox& box);
  void layout_links(const Iterate& point, const LayoutBox& box);
  void layout_served(const Iterate& point);
  void layout_separation(const Iterate& point);
  void build_objective();

  const ScaledProblem& problem_;
  SubproblemSpec spec_;
  int num_variables_ = 0, num_constraints_ = 0;
  std::vector<double> x_lower_, x_upper_, start_;
  std::vector<double> objective_gradient_;
  double objective_constant_ = 0;
  // Variable indices (-1 = not a variable).
  std::vector<int> q_x_, q_y_, zeta_downlink_, tau_, hold_;
  std::vector<std::vector<UplinkVars>> uplink_;
  std::vector<std::vector<DownlinkVars>> downlink_;
  std::vector<std::vector<UplinkExpansion>> uplink_expansion_;
  std::vector<std::vector<DownlinkExpansion>> downlink_expansion_;
  std::vector<int> lambda_;
  std::vector<int> useful_;  // u_k = min(Y_k, S_k): the delivered bits the throughput counts
  int ratio_ = -1;
  std::vector<double> lambda0_;
  // One row of separation_rows: slot n kept on the far side of the tangent line of keep-out
  // j's clearance circle, u . (q~[n] - p~_j[n]) >= clearance, u the unit vector from p~_j[n]
  // to the expansion point.
  struct SeparationRow { int n; int keep_out; Vec2 normal; };
  std::vector<SeparationRow> separation_;
};

}  // namespace uavrelay::sca
