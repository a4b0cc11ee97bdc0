// A linear (or mixed-integer) program in the "columns with bounds, rows with sides" form
// COIN-OR CBC loads; private to the library. Used by the upper bound (src/bound) and by the
// max-throughput link assignment (src/sca/link_assignment.cpp).
#pragma once

#include <atomic>
#include <utility>
#include <vector>

namespace uavrelay::lp {

// Ctrl-C while the bound or a CBC call runs (Clp would otherwise swallow it). While a scope is
// alive a SIGINT sets a flag that the solves poll (they stop at their next iteration, node or
// device) and that interrupted() reports, and is passed on at once to the handler in place
// before: the default one ends the process (exit 130), Python's raises KeyboardInterrupt once
// the call returns. Scopes nest (a count); the outermost restores the handler. An ignored
// SIGINT stays ignored. interrupted() stays true until the next outermost scope begins.
//
// The outermost scope may also name a stop flag to set on SIGINT (a solve's, solve.hpp), and
// ask that the default handler be held back once: then the first Ctrl-C only sets the flags
// (the solve winds down and its caller reports) and the second ends the process as before.
class InterruptScope {
 public:
  InterruptScope() : InterruptScope(nullptr, false) {}
  InterruptScope(std::atomic<bool>* also_stop, bool hold_default_once);
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  static bool interrupted();
};

class LinearProgram {
 public:
  int add_column(double lower, double upper, double objective, bool integer = false);
  void set_objective(int column, double coefficient) { objective_[column] = coefficient; }
  // lower <= sum coefficient * column <= upper; a row without terms is not added.
  void add_row(const std::vector<std::pair<int, double>>& terms, double lower, double upper);
  int num_columns() const { return static_cast<int>(lower_.size()); }
  // Prompt stop: CBC without its preprocessing, cuts and heuristics, its search stoppable inside
  // a node LP (as for every large model): the time limit then holds to a fraction of a second
  // even on a loaded machine, at the price of fewer incumbents (fewer MILPs proven optimal
  // before the limit). The bound's value is CBC's best bound either way.
  void set_prompt_stop(bool prompt) { prompt_stop_ = prompt; }
  // Adds every column and row of `other` (a block of a larger program, e.g. one UAV's part of a
  // fleet's relaxation); returns the index here of its column 0.
  int append(const LinearProgram& other);

  struct Outcome {
    bool proven_optimal = false;
    bool usable_bound = false;
    double best_bound = 0;  // a lower bound on the minimum (valid even when not optimal)
    bool has_incumbent = false;
    double incumbent = 0;   // the best feasible objective found (MILP)
    std::vector<double> solution;  // the column values, when proven optimal
    std::vector<double> incumbent_solution;  // the column values of the incumbent (MILP), when there is one
  };

  // Minimizes within `time_limit_s` of wall clock from the call (Ctrl-C ends it too, see
  // InterruptScope); CBC's calls are serialised (its solver driver keeps static state).
  // A pure LP stopped early has no usable bound; a MILP stopped after its root LP keeps the
  // best bound proven so far (at least the root LP's).
  // `integer_objective`: every feasible objective value is a whole number, so the search may
  // stop once the best bound is within 0.99 of the incumbent (their floors then agree).
  Outcome minimize(double time_limit_s, bool integer_objective = false) const;

 private:
  struct Entry {
    int column, row;
    double coefficient;
  };
  std::vector<double> lower_, upper_, objective_;
  std::vector<bool> integer_;
  std::vector<Entry> entries_;
  std::vector<double> row_lower_, row_upper_;
  bool prompt_stop_ = false;
};

}  // namespace uavrelay::lp
