// Pairwise cuts of the upper bound (docs/BOUND.md, "Pairwise cuts"): a proof that no trajectory
// lets the UAV collect the whole data of two devices j and k, so that z_j + z_k <= 1 holds for
// every plan the evaluator passes. The proof projects the trajectory on the line through w_j and
// w_k and bounds, by a dynamic programme over a grid of that line and over buckets of j's
// collected bits (all rounded outward), the most k's uplink can carry while j's carries S'_j.
#pragma once

#include <vector>

#include "uavrelay/scenario.hpp"

namespace uavrelay::bound_detail {

// What the proof needs of one device: its position, its uplink window (1-based slots, empty
// when first > last), S'_k: the part of its data that "served" needs within the evaluator's
// tolerance (Mbit), and its power (the full-band uplink rate at a ground distance
// follows from it, as in the bound's capacities).
struct PairCutDevice {
  Vec2 position_m;
  int uplink_first = 1, uplink_last = 0;
  double needed_mbit = 0;
  double power_w = 0;  // device power, already times (1 + tol)
};

class PairCutProver {
 public:
  // `tolerance`: the bound's relative loosening (shares sum to at most 1 + tolerance, each step
  // of the UAV may be V delta (1 + tolerance)); `cell_m`: the grid spacing h of the programme.
  PairCutProver(const Scenario& scenario, std::vector<PairCutDevice> devices, double tolerance, double cell_m);

  // True when it is proven that no plan collects S'_j from j and S'_k from k in their uplink
  // windows. False means "not proven" (never "both can be served").
  bool conflict(int j, int k) const;

  // The programme's value: an upper bound, over every trajectory and every split of the uplink
  // band, of the Mbit k's links can carry while j's carry at least S'_j (-inf when no
  // trajectory gets S'_j from j); X, j's Mbit, is tracked in `buckets` steps of S'_j / buckets,
  // rounded outward. Exposed for the tests.
  double second_given_first(int j, int k, int buckets) const;

  // Buckets of the programme (its cost grows linearly with them).
  static constexpr int kBuckets = 128;

 private:
  struct PairTables;
  PairTables tables(int j, int k) const;
  double second_given_first(const PairTables& t, int buckets) const;
  bool simple_path_serves_both(const PairTables& t) const;

  const Scenario& scenario_;
  std::vector<PairCutDevice> devices_;
  double tolerance_, cell_m_, step_m_;
  // Per device, the rate at ground distance m h for m = 0..; per device and uplink slot, the
  // index of the distance from w_k to the region the UAV can reach in that slot.
  std::vector<std::vector<double>> rate_by_distance_;
  std::vector<std::vector<int>> reach_distance_index_;
};

}  // namespace uavrelay::bound_detail
