// Which extra Ipopt options (Settings::ipopt_options, "name=value,...") uavrelay passes on.
//
// Ipopt accepts options that write files (output_file truncates any path it is given, the
// input scenario included), print its documentation, pick a linear solver that is not built
// in (Ipopt then aborts the whole process), or run a derivative checker that ignores the
// time limit; and an integer option takes a C int, so 4294967297 would silently become 1.
// An allow-list of options known to be harmless is the simplest rule that stays correct as
// Ipopt grows: the tolerances, the barrier update, the step and Hessian safeguards, the
// warm start and the scaling. Anything else is refused before a solve starts.
#pragma once

#include <string>
#include <vector>

#include "uavrelay/scenario.hpp"  // InputProblem

namespace uavrelay::sca {

// The problems of `options` ("name=value,..."), each at "ipopt_options.<name>": a name not on
// the allow-list, or a value outside the option's range (integers within a C int, the linear
// solver only one that is built in). Items without '=' are skipped: the caller checks the
// syntax, and Ipopt itself checks names and values it knows (ipopt_options_problem).
std::vector<InputProblem> ipopt_option_policy_problems(const std::string& options);

// The allowed option names, in the order the documentation lists them.
std::vector<std::string> allowed_ipopt_option_names();

}  // namespace uavrelay::sca
