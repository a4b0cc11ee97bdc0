// The allow-list of extra Ipopt options (src/sca/ipopt_option_policy.hpp), through
// Settings::validate: options that write files, print documentation, pick a linear solver
// that is not built in, ignore the time limit or wrap a C int are refused, naming the option.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sca/ipopt_option_policy.hpp"
#include "sca/name_value_list.hpp"
#include "uavrelay/solve.hpp"

namespace uavrelay {
namespace {

std::vector<std::string> problems_of(const std::string& ipopt_options) {
  Settings s;
  s.ipopt_options = ipopt_options;
  return s.validate();
}

// The one problem of `ipopt_options`, which must start with `start`.
void expect_one_problem(const std::string& ipopt_options, const std::string& start) {
  const auto bad = problems_of(ipopt_options);
  ASSERT_EQ(bad.size(), 1u) << ipopt_options;
  EXPECT_EQ(bad[0].rfind(start, 0), 0u) << bad[0];
}

// The one splitter of "name=value,..." that the settings check, the policy and the Ipopt
// adapter share: the first '=' divides, a trailing comma adds nothing, an empty item is kept.
TEST(NameValueList, SplitsAtCommasAndTheFirstEquals) {
  const std::vector<sca::NameValueItem> items = sca::name_value_items("tol=1e-8,,mu_strategy=a=b,bare,");
  ASSERT_EQ(items.size(), 4u);
  EXPECT_EQ(items[0].text, "tol=1e-8");
  EXPECT_TRUE(items[0].has_equals);
  EXPECT_EQ(items[0].name, "tol");
  EXPECT_EQ(items[0].value, "1e-8");
  EXPECT_EQ(items[1].text, "");
  EXPECT_FALSE(items[1].has_equals);
  EXPECT_EQ(items[2].name, "mu_strategy");
  EXPECT_EQ(items[2].value, "a=b");
  EXPECT_EQ(items[3].text, "bare");
  EXPECT_FALSE(items[3].has_equals);
  EXPECT_TRUE(sca::name_value_items("").empty());
  // The settings check names the bad item, the empty one included.
  expect_one_problem("tol=1e-8,,max_iter=5", "ipopt_options: expected name=value,name=value (Ipopt options), got \"\"");
  expect_one_problem("=5", "ipopt_options: expected name=value,name=value (Ipopt options), got \"=5\"");
}

TEST(IpoptOptionPolicy, OptionsThatWriteOrReadFilesAreRefused) {
  expect_one_problem("output_file=/tmp/any-file", "ipopt_options.output_file: refused: it makes Ipopt write");
  expect_one_problem("file_print_level=5", "ipopt_options.file_print_level: refused");
  expect_one_problem("option_file_name=ipopt.opt", "ipopt_options.option_file_name: refused");
}

TEST(IpoptOptionPolicy, OptionsThatPrintDocumentationAreRefused) {
  expect_one_problem("print_options_documentation=yes",
                     "ipopt_options.print_options_documentation: refused: it prints Ipopt's documentation");
  expect_one_problem("print_user_options=yes", "ipopt_options.print_user_options: refused");
}

TEST(IpoptOptionPolicy, OnlyTheBuiltInLinearSolver) {
  expect_one_problem("linear_solver=ma97", "ipopt_options.linear_solver: must be mumps, got \"ma97\"");
  expect_one_problem("linear_solver=pardiso", "ipopt_options.linear_solver: must be mumps");
  EXPECT_TRUE(problems_of("linear_solver=mumps").empty());
}

TEST(IpoptOptionPolicy, IntegersMustFitACInt) {
  // 4294967297 = 2^32 + 1 used to reach Ipopt as 1.
  expect_one_problem("max_iter=4294967297", "ipopt_options.max_iter: must be a whole number in [0, 2147483647]");
  expect_one_problem("max_iter=-1", "ipopt_options: Ipopt rejects \"max_iter=-1\"");  // Ipopt's own range
  EXPECT_TRUE(problems_of("max_iter=2147483647").empty());
  expect_one_problem("max_soc=100000", "ipopt_options.max_soc: must be a whole number in [0, 1000]");
}

TEST(IpoptOptionPolicy, TheDerivativeCheckerAndTimeLimitsAreRefused) {
  expect_one_problem("derivative_test=second-order", "ipopt_options.derivative_test: refused: Ipopt's derivative checker ignores the time limit");
  expect_one_problem("max_cpu_time=1e9", "ipopt_options.max_cpu_time: refused: the time limit is the solver's own");
  expect_one_problem("print_level=12", "ipopt_options.print_level: refused: use the setting ipopt_print_level");
}

TEST(IpoptOptionPolicy, AnOptionIpoptKnowsButNotOnTheListIsRefusedWithTheList) {
  expect_one_problem("line_search_method=cg-penalty", "ipopt_options.line_search_method: not an Ipopt option uavrelay passes on (allowed: tol,");
}

TEST(IpoptOptionPolicy, EveryProblemNamesItsOptionAndRequireValidKeepsTheField) {
  Settings s;
  s.ipopt_options = "mu_init=1e-2,output_file=x.txt,linear_solver=ma57";
  const auto bad = s.validate();
  ASSERT_EQ(bad.size(), 2u);
  try {
    require_valid(s);
    ADD_FAILURE() << "require_valid accepted output_file";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 2u);
    EXPECT_EQ(e.problems()[0].path, "ipopt_options.output_file");
    EXPECT_EQ(e.problems()[1].path, "ipopt_options.linear_solver");
  }
}

// The options the documentation uses for experiments stay allowed; the list is plain names.
TEST(IpoptOptionPolicy, TheDocumentedExperimentOptionsStayAllowed) {
  EXPECT_TRUE(problems_of("mu_init=1e-2,max_soc=0,mu_strategy=adaptive,tol=1").empty());
  EXPECT_TRUE(problems_of("print_timing_statistics=yes").empty());
  EXPECT_TRUE(problems_of("hessian_approximation=limited-memory,limited_memory_max_history=6").empty());
  const auto names = sca::allowed_ipopt_option_names();
  EXPECT_GE(names.size(), 20u);
  for (const std::string& name : names)
    EXPECT_EQ(name.find_first_of("=, "), std::string::npos) << name;
}

}  // namespace
}  // namespace uavrelay
