#include "lp/linear_program.hpp"

// CBC's C++ interface, set up exactly as its C interface (Cbc_newModel, Cbc_loadProblem,
// Cbc_solve) does, so that the same algorithm runs; the C++ side is needed to hold the wall
// clock and Ctrl-C: a Clp event handler, a CBC event handler and CbcMain1's callback.
#include <CbcEventHandler.hpp>
#include <CbcModel.hpp>
#include <CbcSolver.hpp>
#include <ClpEventHandler.hpp>
#include <ClpSimplex.hpp>
#include <ClpSolve.hpp>
#include <OsiClpSolverInterface.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <mutex>

namespace uavrelay::lp {

namespace {

// ---- Ctrl-C ----

// Set by the SIGINT handler of an InterruptScope; lock-free, so safe in a signal handler.
std::atomic<bool> g_interrupted{false};
std::mutex g_scope_mutex;
int g_scope_depth = 0;
struct sigaction g_previous_action {};
bool g_installed = false;
// The outermost scope's extra stop flag, and whether the default handler waits for a second
// Ctrl-C; read by the handler only.
std::atomic<std::atomic<bool>*> g_also_stop{nullptr};
std::atomic<bool> g_hold_default_once{false};

// Records the Ctrl-C for the solves and passes it on at once to the handler that was in place:
// the default one ends the process (exit 130) right here, Python's marks KeyboardInterrupt.
// Only async-signal-safe calls (sigaction, raise, the previous handler, itself a handler).
extern "C" void record_interrupt(int signal_number, siginfo_t* info, void* context) {
  g_interrupted.store(true);
  if (std::atomic<bool>* also = g_also_stop.load()) also->store(true);
  if (g_previous_action.sa_flags & SA_SIGINFO) {
    if (g_previous_action.sa_sigaction != nullptr) g_previous_action.sa_sigaction(signal_number, info, context);
  } else if (g_previous_action.sa_handler == SIG_DFL) {
    sigaction(SIGINT, &g_previous_action, nullptr);  // the next Ctrl-C ends the process
    if (g_hold_default_once.exchange(false)) return;
    raise(SIGINT);
  } else if (g_previous_action.sa_handler != SIG_IGN) {
    g_previous_action.sa_handler(signal_number);
  }
}

// ---- The clock and the stop, shared with the handlers (CBC's calls are serialised) ----

using Clock = std::chrono::steady_clock;

struct StopState {
  Clock::time_point deadline;
  // CBC reads an LP that was stopped early as infeasible: in the preprocessing (probing) or
  // the search that would fix or prune feasible points and make the bound unsound. So LPs are
  // stopped only up to the search (a pure LP, the MILP's root LP, the preprocessing), and once
  // one was stopped after the root nothing CBC concludes is used (CbcMain1 is ended at its
  // next callback and the root LP's optimum is the bound); in the search they run to the end
  // and the search is stopped between nodes.
  bool lp_stoppable = true;
  bool stoppable_in_search = false;  // large MILPs: their node LPs take seconds each
  bool root_optimal = false;
  double root_objective = 0;
  bool stopped_after_root = false;  // an LP was stopped after the root LP was recorded
  bool aborted = false;             // CbcMain1 was ended by our callback before the search
  bool expired() const { return g_interrupted.load() || Clock::now() >= deadline; }
};
StopState* g_state = nullptr;

// Stops Clp (status 5, "stopped by event") at the next iteration once the time is up.
class DeadlineClpHandler : public ClpEventHandler {
 public:
  int event(Event) override {
    if (g_state == nullptr || !g_state->lp_stoppable || !g_state->expired()) return -1;
    if (g_state->root_optimal) g_state->stopped_after_root = true;
    return 0;
  }
  ClpEventHandler* clone() const override { return new DeadlineClpHandler(*this); }
};

// Stops the branch and bound at the next node once the time is up; CBC then reports its best
// proven bound, as at its own time limit.
class DeadlineCbcHandler : public CbcEventHandler {
 public:
  CbcAction event(CbcEvent) override { return g_state != nullptr && g_state->expired() ? stop : noAction; }
  CbcEventHandler* clone() const override { return new DeadlineCbcHandler(*this); }
};

// CbcMain1's callback: 1 after the root LP (recorded: a valid bound by itself), 2 after the
// preprocessing, 3 before the search; a non-zero return at 2 or 3 ends CbcMain1.
int cbc_callback(CbcModel* model, int where_from) {
  if (g_state == nullptr) return 0;
  if (where_from == 1) {
    const OsiSolverInterface* root = model->solver();
    if (root != nullptr && root->isProvenOptimal()) {
      g_state->root_optimal = true;
      g_state->root_objective = root->getObjValue();
    }
    return 0;
  }
  if ((where_from == 2 || where_from == 3) &&
      (!g_state->root_optimal || g_state->stopped_after_root || g_state->expired())) {
    g_state->aborted = true;
    return 1;
  }
  // The search: stopped between nodes only, or (large) also inside a node LP, which discards
  // the search's conclusions (stopped_after_root) and keeps the root LP's bound.
  if (where_from == 3) g_state->lp_stoppable = g_state->stoppable_in_search;
  return 0;
}

// The initial-solve options: Clp's defaults (OsiClpSolverInterface starts from a default
// ClpSolve), except that Clp's initialSolve must not install its own SIGINT handler (special
// option 2, it would swallow Ctrl-C). Clp's primal start ("idiot crash") never looks at the
// clock or the event handler; the bound estimates the size before it calls (src/bound).
void set_initial_solve_options(OsiClpSolverInterface& solver) {
  ClpSolve options;
  options.setSpecialOption(2, 1);
  solver.setSolveOptions(options);
}

// Above this many nonzeros CBC runs without its preprocessing, cut generators, primal
// heuristics and strong branching: they run between its checks of the clock (minutes at 10^6 nonzeros on a busy
// machine) and at such sizes the time limit ends the search near the root LP's bound anyway.
// For the same reason a node LP may be stopped at the deadline (the root LP's bound is kept).
// Every experiment's MILP is far smaller and runs CBC's default strategy unchanged.
constexpr std::size_t kLargeNonzeros = 200000;

}  // namespace

InterruptScope::InterruptScope(std::atomic<bool>* also_stop, bool hold_default_once) {
  std::lock_guard<std::mutex> lock(g_scope_mutex);
  if (g_scope_depth++ > 0) return;
  g_interrupted.store(false);
  g_also_stop.store(also_stop);
  g_hold_default_once.store(hold_default_once);
  struct sigaction current {};
  sigaction(SIGINT, nullptr, &current);
  g_installed = current.sa_handler != SIG_IGN;  // an ignored Ctrl-C stays ignored
  if (!g_installed) return;
  g_previous_action = current;
  struct sigaction action {};
  action.sa_sigaction = record_interrupt;
  action.sa_flags = SA_SIGINFO;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
}

InterruptScope::~InterruptScope() {
  std::lock_guard<std::mutex> lock(g_scope_mutex);
  if (--g_scope_depth > 0) return;
  g_also_stop.store(nullptr);
  g_hold_default_once.store(false);
  if (!g_installed) return;
  sigaction(SIGINT, &g_previous_action, nullptr);
  g_installed = false;
}

bool InterruptScope::interrupted() { return g_interrupted.load(); }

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

int LinearProgram::append(const LinearProgram& other) {
  const int column_offset = num_columns();
  const int row_offset = static_cast<int>(row_lower_.size());
  lower_.insert(lower_.end(), other.lower_.begin(), other.lower_.end());
  upper_.insert(upper_.end(), other.upper_.begin(), other.upper_.end());
  objective_.insert(objective_.end(), other.objective_.begin(), other.objective_.end());
  integer_.insert(integer_.end(), other.integer_.begin(), other.integer_.end());
  for (const Entry& e : other.entries_) entries_.push_back({e.column + column_offset, e.row + row_offset, e.coefficient});
  row_lower_.insert(row_lower_.end(), other.row_lower_.begin(), other.row_lower_.end());
  row_upper_.insert(row_upper_.end(), other.row_upper_.begin(), other.row_upper_.end());
  return column_offset;
}

LinearProgram::Outcome LinearProgram::minimize(double time_limit_s, bool integer_objective) const {
  static std::mutex cbc_mutex;
  std::lock_guard<std::mutex> lock(cbc_mutex);
  const InterruptScope interrupt_scope;
  StopState state;
  state.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(std::max(0.01, std::min(time_limit_s, 1e9))));
  Outcome outcome;
  if (state.expired()) return outcome;
  const int columns = num_columns();
  std::vector<Entry> sorted = entries_;
  std::sort(sorted.begin(), sorted.end(), [](const Entry& a, const Entry& b) {
    return a.column != b.column ? a.column < b.column : a.row < b.row;
  });
  std::vector<CoinBigIndex> start(columns + 1, 0);
  std::vector<int> index;
  std::vector<double> value;
  index.reserve(sorted.size());
  value.reserve(sorted.size());
  for (const Entry& e : sorted) {
    ++start[e.column + 1];
    index.push_back(e.row);
    value.push_back(e.coefficient);
  }
  std::vector<Entry>().swap(sorted);
  for (int j = 0; j < columns; ++j) start[j + 1] += start[j];
  if (state.expired()) return outcome;

  // As Cbc_newModel: a CbcModel over a copy of a fresh Clp solver, CbcMain0 on it.
  OsiClpSolverInterface fresh_solver;
  CbcModel model(fresh_solver);
  CbcSolverUsefulData data;
  CbcMain0(model, data);
  data.noPrinting_ = false;
  auto* solver = dynamic_cast<OsiClpSolverInterface*>(model.solver());
  solver->loadProblem(columns, static_cast<int>(row_lower_.size()), start.data(), index.data(), value.data(),
                      lower_.data(), upper_.data(), objective_.data(), row_lower_.data(), row_upper_.data());
  bool any_integer = false;
  for (int j = 0; j < columns; ++j)
    if (integer_[j]) { solver->setInteger(j); any_integer = true; }
  model.setLogLevel(std::getenv("UAVRELAY_CBC_LOG") ? std::atoi(std::getenv("UAVRELAY_CBC_LOG")) : 0);
  model.setMaximumSeconds(std::max(0.01, time_limit_s));
  if (any_integer && integer_objective) model.setAllowableGap(0.99);
  set_initial_solve_options(*solver);
  const DeadlineClpHandler clp_handler;
  solver->getModelPtr()->passInEventHandler(&clp_handler);
  const DeadlineCbcHandler cbc_handler;
  model.passInEventHandler(&cbc_handler);
  g_state = &state;
  struct ClearState {
    ~ClearState() { g_state = nullptr; }
  } clear_state;

  if (!any_integer) {
    solver->initialSolve();
    outcome.proven_optimal = solver->isProvenOptimal();
    if (solver->isProvenDualInfeasible() || solver->isProvenPrimalInfeasible()) return outcome;  // no information
    if (outcome.proven_optimal) {
      outcome.best_bound = solver->getObjValue();
      outcome.usable_bound = std::isfinite(outcome.best_bound);
      if (const double* x = solver->getColSolution(); x != nullptr) outcome.solution.assign(x, x + columns);
    }
    return outcome;
  }

  std::vector<const char*> argv{"Cbc_C_Interface"};
  state.stoppable_in_search = prompt_stop_ || entries_.size() > kLargeNonzeros;
  if (state.stoppable_in_search)
    for (const char* option : {"-preprocess", "off", "-cutsOnOff", "off", "-heuristicsOnOff", "off", "-strongBranching", "0"})
      argv.push_back(option);
  argv.push_back("-solve");
  argv.push_back("-quit");
  try {
    CbcMain1(static_cast<int>(argv.size()), argv.data(), model, cbc_callback, data);
  } catch (const CoinError&) {
    return outcome;  // CBC gave up: no information
  }
  // Without an optimal root LP (stopped by the clock or Ctrl-C) nothing CBC says is a bound.
  if (!state.root_optimal) return outcome;
  if (state.aborted || state.stopped_after_root) {
    // Ended before the search (time up or Ctrl-C): the root LP's optimum still bounds the MILP.
    outcome.best_bound = state.root_objective;
    outcome.usable_bound = std::isfinite(outcome.best_bound);
    return outcome;
  }
  if (const double* best = model.bestSolution(); best != nullptr) {
    outcome.has_incumbent = true;
    outcome.incumbent = model.getObjValue();
    outcome.incumbent_solution.assign(best, best + columns);
  }
  outcome.proven_optimal = model.isProvenOptimal();
  if (model.isProvenInfeasible()) return outcome;  // no information
  if (outcome.proven_optimal) {
    outcome.best_bound = std::min(model.getObjValue(), model.getBestPossibleObjValue());
    outcome.usable_bound = std::isfinite(outcome.best_bound);
    if (const double* x = model.getColSolution(); x != nullptr) outcome.solution.assign(x, x + columns);
  } else if (model.isInitialSolveProvenOptimal()) {
    // Stopped by the time limit after the root LP: CBC's best bound is valid.
    outcome.best_bound = model.getBestPossibleObjValue();
    outcome.usable_bound = std::isfinite(outcome.best_bound) && std::abs(outcome.best_bound) < 1e29;
  }
  return outcome;
}

}  // namespace uavrelay::lp
