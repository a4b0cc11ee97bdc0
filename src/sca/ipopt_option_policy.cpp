// The allow-list of extra Ipopt options (ipopt_option_policy.hpp).
#include "sca/ipopt_option_policy.hpp"

#include <limits>

#include "model/text_number.hpp"
#include "sca/name_value_list.hpp"

namespace uavrelay::sca {

namespace {

enum class Kind { Real, Integer, Choice };

struct AllowedOption {
  const char* name;
  Kind kind;
  long long low = 0, high = 0;     // Integer: the accepted range (within a C int)
  std::vector<std::string> choices;  // Choice: the accepted values
};

constexpr long long kIntMax = std::numeric_limits<int>::max();

AllowedOption real(const char* name) { return {name, Kind::Real, 0, 0, {}}; }
AllowedOption integer(const char* name, long long low, long long high) { return {name, Kind::Integer, low, high, {}}; }
AllowedOption choice(const char* name, std::vector<std::string> choices) {
  return {name, Kind::Choice, 0, 0, std::move(choices)};
}

// Real options: finite numbers; Ipopt checks each one's own range (ipopt_options_problem).
// Integer ranges are ours: Ipopt takes a C int, and a few counts (second-order corrections,
// quasi-Newton history) would cost time or memory without bound.
const std::vector<AllowedOption>& allowed_options() {
  static const std::vector<AllowedOption> table = {
      // termination
      real("tol"), real("constr_viol_tol"), real("dual_inf_tol"), real("compl_inf_tol"),
      real("acceptable_tol"), real("acceptable_constr_viol_tol"), real("acceptable_dual_inf_tol"),
      real("acceptable_compl_inf_tol"), real("acceptable_obj_change_tol"),
      integer("acceptable_iter", 0, kIntMax), integer("max_iter", 0, kIntMax),
      // the barrier parameter
      choice("mu_strategy", {"monotone", "adaptive"}), choice("mu_oracle", {"probing", "loqo", "quality-function"}),
      real("mu_init"), real("mu_max"), real("mu_min"), real("mu_target"), real("mu_linear_decrease_factor"),
      real("mu_superlinear_decrease_power"), real("barrier_tol_factor"),
      // the starting point and bounds
      real("bound_push"), real("bound_frac"), real("bound_mult_init_val"), real("bound_relax_factor"),
      choice("honor_original_bounds", {"yes", "no"}),
      choice("fixed_variable_treatment", {"make_parameter", "make_constraint", "relax_bounds"}),
      // the warm start
      choice("warm_start_init_point", {"yes", "no"}), real("warm_start_bound_push"), real("warm_start_bound_frac"),
      real("warm_start_mult_bound_push"),
      // the line search and the steps
      integer("max_soc", 0, 1000), real("kappa_d"), choice("accept_every_trial_step", {"yes", "no"}),
      choice("alpha_for_y", {"primal", "bound-mult", "min", "max", "full"}), choice("recalc_y", {"yes", "no"}),
      integer("watchdog_shortened_iter_trigger", 0, kIntMax), integer("watchdog_trial_iter_max", 1, 1000),
      // the Hessian and its inertia correction
      choice("hessian_approximation", {"exact", "limited-memory"}), integer("limited_memory_max_history", 0, 1000),
      real("max_hessian_perturbation"), real("min_hessian_perturbation"), real("first_hessian_perturbation"),
      // scaling (equilibration-based needs HSL's MC19, which is not built in)
      choice("nlp_scaling_method", {"none", "gradient-based"}), real("nlp_scaling_max_gradient"),
      real("obj_scaling_factor"),
      // the linear solver: only the one built in
      choice("linear_solver", {"mumps"}), real("mumps_pivtol"),
      // a timing table on standard output, like ipopt_print_level's output
      choice("print_timing_statistics", {"yes", "no"}),
  };
  return table;
}

// Why a known-dangerous option is refused (the common cases; any other name gets the list).
std::string refusal_reason(const std::string& name) {
  if (name == "output_file" || name == "file_print_level" || name == "file_append" || name == "option_file_name")
    return "refused: it makes Ipopt write or read a file of its choosing (an output must never overwrite an input)";
  if (name.rfind("print_options", 0) == 0 || name == "print_user_options" || name == "print_advanced_options")
    return "refused: it prints Ipopt's documentation";
  if (name.rfind("derivative_test", 0) == 0 || name.rfind("point_perturbation", 0) == 0)
    return "refused: Ipopt's derivative checker ignores the time limit";
  if (name == "max_cpu_time" || name == "max_wall_time")
    return "refused: the time limit is the solver's own (time_limit_s)";
  if (name == "print_level" || name == "sb")
    return "refused: use the setting ipopt_print_level";
  return "";
}

std::string allowed_list_text() {
  std::string text;
  for (const AllowedOption& o : allowed_options()) text += (text.empty() ? "" : ", ") + std::string(o.name);
  return text;
}

std::string choices_text(const std::vector<std::string>& choices) {
  std::string text;
  for (std::size_t i = 0; i < choices.size(); ++i)
    text += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
  return text;
}

}  // namespace

std::vector<std::string> allowed_ipopt_option_names() {
  std::vector<std::string> names;
  for (const AllowedOption& o : allowed_options()) names.emplace_back(o.name);
  return names;
}

std::vector<InputProblem> ipopt_option_policy_problems(const std::string& options) {
  std::vector<InputProblem> problems;
  for (const NameValueItem& item : name_value_items(options)) {
    if (!item.has_equals) continue;  // the syntax is the caller's check
    const std::string& name = item.name;
    const std::string& value = item.value;
    const std::string field = "ipopt_options." + name;

    const AllowedOption* allowed = nullptr;
    for (const AllowedOption& o : allowed_options())
      if (name == o.name) allowed = &o;
    if (!allowed) {
      const std::string reason = refusal_reason(name);
      problems.push_back({field, reason.empty() ? "not an Ipopt option uavrelay passes on (allowed: " +
                                                      allowed_list_text() + ")"
                                                : reason});
      continue;
    }
    switch (allowed->kind) {
      case Kind::Real:
        if (!detail::parse_real(value))
          problems.push_back({field, "expected a finite number, got \"" + value + "\""});
        break;
      case Kind::Integer: {
        const auto whole = detail::parse_whole(value);
        if (!whole || *whole < allowed->low || *whole > allowed->high)
          problems.push_back({field, "must be a whole number in [" + std::to_string(allowed->low) + ", " +
                                         std::to_string(allowed->high) + "], got \"" + value + "\""});
        break;
      }
      case Kind::Choice: {
        bool known = false;
        for (const std::string& c : allowed->choices) known = known || value == c;
        if (!known) {
          std::string message = "must be " + choices_text(allowed->choices) + ", got \"" + value + "\"";
          if (name == "linear_solver") message += " (the only linear solver built in)";
          problems.push_back({field, message});
        }
        break;
      }
    }
  }
  return problems;
}

}  // namespace uavrelay::sca
