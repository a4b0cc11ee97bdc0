#include "lp/linear_program.hpp"

#include <Cbc_C_Interface.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <mutex>

namespace uavrelay::lp {

int LinearProgram::add_column(double lower, double upper, double objective, bool integer) {
  lower_.push_back(lower);
  upper_.push_back(upper);
  objective_.push_back(objective);
  integer_.push_back(integer);
  return static_cast<int>(lower_.size()) - 1;
}

void LinearProgram::add_row(const std::vector<std::pair<int, double>>& terms, double lower, double upper) {
  if (terms.empty()) return;
  const int row = static_cast<int>(row_lower_.size());
  for (const auto& [column, coefficient] : terms) entries_.push_back({column, row, coefficient});
  row_lower_.push_back(lower);
  row_upper_.push_back(upper);
}

LinearProgram::Outcome LinearProgram::minimize(double time_limit_s, bool integer_objective) const {
  static std::mutex cbc_mutex;
  std::lock_guard<std::mutex> lock(cbc_mutex);
  const int columns = num_columns();
  std::vector<Entry> sorted = entries_;
  std::sort(sorted.begin(), sorted.end(), [](const Entry& a, const Entry& b) {
    return a.column != b.column ? a.column < b.column : a.row < b.row;
  });
  std::vector<CoinBigIndex> start(columns + 1, 0);
  std::vector<int> index;
  std::vector<double> value;
  for (const Entry& e : sorted) {
    ++start[e.column + 1];
    index.push_back(e.row);
    value.push_back(e.coefficient);
  }
  for (int j = 0; j < columns; ++j) start[j + 1] += start[j];
  std::unique_ptr<Cbc_Model, void (*)(Cbc_Model*)> model(Cbc_newModel(), Cbc_deleteModel);
  Cbc_loadProblem(model.get(), columns, static_cast<int>(row_lower_.size()), start.data(), index.data(),
                  value.data(), lower_.data(), upper_.data(), objective_.data(), row_lower_.data(),
                  row_upper_.data());
  bool any_integer = false;
  for (int j = 0; j < columns; ++j)
    if (integer_[j]) { Cbc_setInteger(model.get(), j); any_integer = true; }
  Cbc_setLogLevel(model.get(), std::getenv("UAVRELAY_CBC_LOG") ? std::atoi(std::getenv("UAVRELAY_CBC_LOG")) : 0);
  Cbc_setMaximumSeconds(model.get(), std::max(0.01, time_limit_s));
  if (any_integer && integer_objective) Cbc_setAllowableGap(model.get(), 0.99);
  Cbc_solve(model.get());
  Outcome outcome;
  if (any_integer && Cbc_bestSolution(model.get()) != nullptr) {
    outcome.has_incumbent = true;
    outcome.incumbent = Cbc_getObjValue(model.get());
  }
  outcome.proven_optimal = Cbc_isProvenOptimal(model.get()) != 0;
  if (Cbc_isProvenInfeasible(model.get())) return outcome;  // no information
  if (outcome.proven_optimal) {
    outcome.best_bound = any_integer ? std::min(Cbc_getObjValue(model.get()), Cbc_getBestPossibleObjValue(model.get()))
                                     : Cbc_getObjValue(model.get());
    outcome.usable_bound = std::isfinite(outcome.best_bound);
    if (const double* x = Cbc_getColSolution(model.get()); x != nullptr) outcome.solution.assign(x, x + columns);
  } else if (any_integer && Cbc_isInitialSolveProvenOptimal(model.get())) {
    // Stopped by the time limit after the root LP: CBC's best bound is valid.
    outcome.best_bound = Cbc_getBestPossibleObjValue(model.get());
    outcome.usable_bound = std::isfinite(outcome.best_bound) && std::abs(outcome.best_bound) < 1e29;
  }
  return outcome;
}

}  // namespace uavrelay::lp
