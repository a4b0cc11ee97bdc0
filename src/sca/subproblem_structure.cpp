// The sparsity of a subproblem's Jacobian and Lagrangian Hessian, read off one traversal.
#include "sca/subproblem_solution.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace uavrelay::sca {

namespace {

// Entries merged by (i, j), numbered in the order of their first emission (the order Ipopt
// has always been given), by one sort instead of a map: K 200, N 700 emits millions.
SparseStructure collect_structure(const ConvexSubproblem& sub, bool hessian) {
  struct Recorder : Sink {
    bool want_hessian = false;
    std::vector<std::uint64_t> keys;
    void add(int i, int j) { keys.push_back((static_cast<std::uint64_t>(i) << 32) | static_cast<std::uint32_t>(j)); }
    void jacobian(int row, int col, double) override { if (!want_hessian) add(row, col); }
    void hessian(int, int i, int j, double) override { if (want_hessian) add(i, j); }
  } rec;
  rec.want_hessian = hessian;
  sub.traverse(sub.starting_point().data(), rec);
  const std::vector<std::uint64_t>& keys = rec.keys;
  // (key, emission) pairs sorted: equal keys stay in emission order, as a stable sort of the
  // emissions by key would leave them, without its indirect comparisons (1.6 s at K 5,000).
  std::vector<std::pair<std::uint64_t, int>> sorted(keys.size());
  for (std::size_t e = 0; e < keys.size(); ++e) sorted[e] = {keys[e], static_cast<int>(e)};
  std::sort(sorted.begin(), sorted.end());
  // First emission of each distinct key, then distinct keys numbered by first emission.
  std::vector<int> first_of_entry(keys.size());
  std::vector<int> firsts;
  for (std::size_t t = 0; t < sorted.size(); ++t) {
    if (t == 0 || sorted[t].first != sorted[t - 1].first) firsts.push_back(sorted[t].second);
    first_of_entry[sorted[t].second] = firsts.back();
  }
  std::sort(firsts.begin(), firsts.end());
  std::vector<int> slot_of_first(keys.size(), -1);
  SparseStructure s;
  for (std::size_t u = 0; u < firsts.size(); ++u) {
    slot_of_first[firsts[u]] = static_cast<int>(u);
    s.rows.push_back(static_cast<int>(keys[firsts[u]] >> 32));
    s.cols.push_back(static_cast<int>(keys[firsts[u]] & 0xffffffffu));
  }
  s.slot_of_entry.resize(keys.size());
  for (std::size_t e = 0; e < keys.size(); ++e) s.slot_of_entry[e] = slot_of_first[first_of_entry[e]];
  return s;
}

}  // namespace

bool evaluate_rows(const ConvexSubproblem& sub, const double* x, double* g) {
  struct ValueSink : Sink {
    double* g;
    bool finite = true;
    void value(int row, double v) override {
      g[row] = v;
      finite = finite && std::isfinite(v);
    }
  } sink;
  sink.g = g;
  std::fill(g, g + sub.num_constraints(), 0.0);
  sub.traverse(x, sink);
  return sink.finite;
}

SparseStructure jacobian_structure(const ConvexSubproblem& sub) { return collect_structure(sub, false); }
SparseStructure hessian_structure(const ConvexSubproblem& sub) { return collect_structure(sub, true); }

}  // namespace uavrelay::sca
