// Ipopt adapter: a TNLP over ConvexSubproblem::traverse. Every callback catches and
// returns false; Ipopt's return codes map onto SubproblemOutcome.
#include "sca/ipopt_adapter.hpp"

#include "model/text_number.hpp"
#include "sca/budget.hpp"
#include "sca/name_value_list.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace uavrelay::sca {

namespace {

using Ipopt::Index;
using Ipopt::Number;

class SubproblemTnlp : public Ipopt::TNLP {
 public:
  SubproblemTnlp(const ConvexSubproblem& sub, const PrimalDual* warm, bool convexified_hessian, double time_limit_s,
                 const std::atomic<bool>* stop)
      : sub_(sub), warm_(warm), jac_(jacobian_structure(sub)), hess_(hessian_structure(sub)),
        convexified_hessian_(convexified_hessian), time_limit_s_(time_limit_s), stop_(stop) {
    sub_.bounds(xl_, xu_, gl_, gu_);
    // Which side of each row is its feasible one, once (eval_h reads it per Hessian entry).
    row_side_.resize(gl_.size(), RowSide::Other);
    for (std::size_t j = 0; j < gl_.size(); ++j) {
      if (gu_[j] < 1e19 && gl_[j] <= -1e19) row_side_[j] = RowSide::UpperOnly;
      if (gl_[j] > -1e19 && gu_[j] >= 1e19) row_side_[j] = RowSide::LowerOnly;
    }
  }

  SubproblemSolution result;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = sub_.num_variables();
    m = sub_.num_constraints();
    nnz_jac = static_cast<Index>(jac_.rows.size());
    nnz_h = static_cast<Index>(hess_.rows.size());
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    std::copy(xl_.begin(), xl_.begin() + n, x_l);
    std::copy(xu_.begin(), xu_.begin() + n, x_u);
    std::copy(gl_.begin(), gl_.begin() + m, g_l);
    std::copy(gu_.begin(), gu_.begin() + m, g_u);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_l, Number* z_u, Index m,
                          bool init_lambda, Number* lambda) override {
    try {
      const bool warm = warm_ != nullptr && static_cast<Index>(warm_->x.size()) == n &&
                        static_cast<Index>(warm_->constraint_multipliers.size()) == m;
      if (init_x) {
        const auto& start = sub_.starting_point();
        std::copy(start.begin(), start.end(), x);
      }
      if (init_z) {
        if (!warm) return false;
        std::copy(warm_->bound_lower_multipliers.begin(), warm_->bound_lower_multipliers.end(), z_l);
        std::copy(warm_->bound_upper_multipliers.begin(), warm_->bound_upper_multipliers.end(), z_u);
      }
      if (init_lambda) {
        if (!warm) return false;
        std::copy(warm_->constraint_multipliers.begin(), warm_->constraint_multipliers.end(), lambda);
      }
      return true;
    } catch (...) {
      return false;
    }
  }

  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    try {
      obj = sub_.objective(x);
      return std::isfinite(obj);
    } catch (...) {
      return false;
    }
  }

  bool eval_grad_f(Index n, const Number*, bool, Number* grad) override {
    try {
      std::vector<double> g;
      sub_.objective_gradient(g);
      std::copy(g.begin(), g.begin() + n, grad);
      return true;
    } catch (...) {
      return false;
    }
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    try {
      return evaluate_rows(sub_, x, g);
    } catch (...) {
      return false;
    }
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index nele, Index* rows, Index* cols,
                  Number* values) override {
    try {
      if (values == nullptr) {
        std::copy(jac_.rows.begin(), jac_.rows.end(), rows);
        std::copy(jac_.cols.begin(), jac_.cols.end(), cols);
        return true;
      }
      struct JacSink : Sink {
        Number* v;
        const std::vector<int>* slot;
        std::size_t entry = 0;
        bool finite = true;
        void jacobian(int, int, double value) override {
          v[(*slot)[entry++]] += value;
          finite = finite && std::isfinite(value);
        }
      } sink;
      sink.v = values;
      sink.slot = &jac_.slot_of_entry;
      std::fill(values, values + nele, 0.0);
      sub_.traverse(x, sink);
      return sink.finite;
    } catch (...) {
      return false;
    }
  }

  bool eval_h(Index, const Number* x, bool, Number /*obj_factor: objective is linear*/, Index,
              const Number* lambda, bool, Index nele, Index* rows, Index* cols, Number* values) override {
    try {
      if (values == nullptr) {
        std::copy(hess_.rows.begin(), hess_.rows.end(), rows);
        std::copy(hess_.cols.begin(), hess_.cols.end(), cols);
        return true;
      }
      struct HessSink : Sink {
        Number* v;
        const Number* lambda;
        const std::vector<int>* slot;
        const std::vector<RowSide>* side;
        bool convexified = false;
        std::size_t entry = 0;
        bool finite = true;
        void hessian(int row, int, int, double value) override {
          double weight = lambda[row];
          // Convexified Lagrangian Hessian: every nonlinear row is convex on its feasible side
          // (g <= u) or concave (g >= l), but Ipopt's multiplier of a row can have the wrong
          // sign away from the solution, which makes the Hessian indefinite and sends Ipopt
          // into inertia correction. Dropping those terms keeps it PSD; at a KKT point the
          // signs are right, so it is exact there.
          if (convexified) {
            const RowSide s = (*side)[row];
            if ((s == RowSide::UpperOnly && weight < 0) || (s == RowSide::LowerOnly && weight > 0)) weight = 0;
          }
          v[(*slot)[entry++]] += weight * value;
          finite = finite && std::isfinite(value);
        }
      } sink;
      sink.v = values;
      sink.lambda = lambda;
      sink.slot = &hess_.slot_of_entry;
      sink.side = &row_side_;
      sink.convexified = convexified_hessian_;
      std::fill(values, values + nele, 0.0);
      sub_.traverse(x, sink);
      return sink.finite;
    } catch (...) {
      return false;
    }
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number, Number, Number,
                             Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    result.iterations = iter;
    // Ipopt 3.11 limits CPU time only; on a loaded machine wall time runs ahead of it, so the
    // solve's wall-clock limit is enforced here (Ipopt then stops with User_Requested_Stop).
    if (time_limit_s_ > 0 && clock_.seconds() > time_limit_s_)
      return false;
    // The caller's stop (Ctrl-C) likewise, at the next iteration.
    return stop_ == nullptr || !stop_->load(std::memory_order_relaxed);
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_l, const Number* z_u,
                         Index m, const Number* g, const Number* lambda, Number obj_value,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    try {
      result.solution.x.assign(x, x + n);
      result.solution.bound_lower_multipliers.assign(z_l, z_l + n);
      result.solution.bound_upper_multipliers.assign(z_u, z_u + n);
      result.solution.constraint_multipliers.assign(lambda, lambda + m);
      result.objective = obj_value;
      double worst = 0;
      for (Index i = 0; i < n; ++i) worst = std::max({worst, xl_[i] - x[i], x[i] - xu_[i]});
      for (Index j = 0; j < m; ++j) worst = std::max({worst, gl_[j] - g[j], g[j] - gu_[j]});
      result.max_violation = worst;
    } catch (...) {
      result.solution.x.clear();
    }
  }

 private:
  const ConvexSubproblem& sub_;
  const PrimalDual* warm_;
  SparseStructure jac_, hess_;
  enum class RowSide : signed char { Other, UpperOnly, LowerOnly };
  std::vector<RowSide> row_side_;
  bool convexified_hessian_ = true;
  double time_limit_s_ = 0;
  const std::atomic<bool>* stop_ = nullptr;
  Stopwatch clock_;
  std::vector<double> xl_, xu_, gl_, gu_;
};

const char* status_text(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "Unknown_Ipopt_Status";
}

SubproblemOutcome outcome_of(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return SubproblemOutcome::Solved;
    case Ipopt::Solved_To_Acceptable_Level: return SubproblemOutcome::SolvedAcceptable;
    case Ipopt::Maximum_Iterations_Exceeded: return SubproblemOutcome::IterationLimit;
    case Ipopt::Maximum_CpuTime_Exceeded: return SubproblemOutcome::TimeLimit;
    case Ipopt::User_Requested_Stop: return SubproblemOutcome::TimeLimit;  // the wall-clock limit or the stop flag
    case Ipopt::Infeasible_Problem_Detected: return SubproblemOutcome::Infeasible;
    default: return SubproblemOutcome::Failed;
  }
}

// Sets every option of `text` ("name=value,...", Settings::ipopt_options) on `opt`: a whole
// number as an integer (or a real: "tol=1"), another number as a real, anything else as a
// string. Returns the first item Ipopt rejects, "" when it accepts them all; an item without
// '=' is skipped (the syntax is checked by Settings::validate).
std::string set_extra_options(Ipopt::OptionsList& opt, const std::string& text) {
  for (const NameValueItem& item : name_value_items(text)) {
    if (!item.has_equals) continue;
    const std::string& name = item.name;
    const std::string& value = item.value;
    bool accepted = false;
    if (const auto whole = detail::parse_whole(value))
      accepted = opt.SetIntegerValue(name, static_cast<int>(*whole)) ||
                 opt.SetNumericValue(name, static_cast<double>(*whole));
    else if (const auto real = detail::parse_real(value))
      accepted = opt.SetNumericValue(name, *real);
    else
      accepted = opt.SetStringValue(name, value);
    if (!accepted) return item.text;
  }
  return "";
}

}  // namespace


SubproblemSolution solve_with_ipopt(const ConvexSubproblem& sub, const IpoptOptions& options,
                                    const PrimalDual* warm) {
  SubproblemSolution failed;
  try {
    Ipopt::SmartPtr<SubproblemTnlp> tnlp = new SubproblemTnlp(sub, options.warm_start ? warm : nullptr, options.convexified_hessian, options.time_limit_s,
                                                         options.stop);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->RethrowNonIpoptException(false);
    auto& opt = *app->Options();
    opt.SetIntegerValue("print_level", options.print_level);
    opt.SetStringValue("sb", "yes");
    opt.SetNumericValue("tol", options.tolerance);
    opt.SetNumericValue("constr_viol_tol", options.tolerance);
    opt.SetIntegerValue("max_iter", options.max_iterations);
    if (options.time_limit_s > 0) opt.SetNumericValue("max_cpu_time", options.time_limit_s);
    opt.SetStringValue("hessian_approximation", "exact");
    opt.SetStringValue("linear_solver", "mumps");
    opt.SetStringValue("mu_strategy", options.mu_strategy);
    opt.SetNumericValue("bound_push", options.bound_push);
    opt.SetNumericValue("bound_frac", options.bound_push);
    opt.SetNumericValue("max_hessian_perturbation", options.max_hessian_perturbation);
    if (options.warm_start && warm != nullptr) {
      opt.SetStringValue("warm_start_init_point", "yes");
      opt.SetNumericValue("warm_start_bound_push", 1e-6);
      opt.SetNumericValue("warm_start_mult_bound_push", 1e-6);
      opt.SetNumericValue("mu_init", 1e-4);
    }
    // Settings::ipopt_options "name=value,name=value": extra Ipopt options, for experiments.
    if (const std::string rejected = set_extra_options(opt, options.extra_options); !rejected.empty()) {
      failed.status = "ipopt_options: Ipopt rejected \"" + rejected + "\"";
      return failed;
    }
    // Initialize("") so that a stray ipopt.opt in the working directory is never read.
    if (app->Initialize("") != Ipopt::Solve_Succeeded) {
      failed.status = "Ipopt_Initialize_Failed";
      return failed;
    }
    const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::GetRawPtr(tnlp));
    SubproblemSolution result = tnlp->result;
    result.status = status_text(status);
    result.outcome = outcome_of(status);
    if (result.solution.x.empty() && result.usable()) result.outcome = SubproblemOutcome::Failed;
    return result;
  } catch (const std::exception& e) {
    failed.status = std::string("exception: ") + e.what();
  } catch (...) {
    failed.status = "unknown exception";
  }
  return failed;
}

std::string ipopt_options_problem(const std::string& options) {
  if (options.empty()) return "";  // nothing to check: no IpoptApplication is built
  try {
    // No console journal: an unknown option is reported here, once, not printed by Ipopt.
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(/*create_console_out=*/false);
    const std::string rejected = set_extra_options(*app->Options(), options);
    if (!rejected.empty())
      return "Ipopt rejects \"" + rejected + "\" (an unknown option, or a value of the wrong type or range)";
  } catch (const std::exception& e) {
    return std::string("Ipopt could not check the options: ") + e.what();
  } catch (...) {
    return "Ipopt could not check the options";
  }
  return "";
}

}  // namespace uavrelay::sca
