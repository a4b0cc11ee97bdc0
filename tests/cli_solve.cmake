# Command-line tests of `uavrelay solve` on the tiny example (3 devices, 30 slots, ~0.1-1 s a solve):
# good requests solve, print the summary and write a plan that `uavrelay evaluate` accepts; bad
# input or bad settings end with exit code 2 and name the field (via tests/expect_exit.sh).
# Outputs go to the build tree (${CMAKE_CURRENT_BINARY_DIR}), one file name per test (ctest -j).

set(_solve_expect sh ${CMAKE_CURRENT_LIST_DIR}/expect_exit.sh)
set(_solve_tiny ${UAVRELAY_SCENARIOS}/example-tiny.json)

# The chain of one good case: solve (exit 0; the summary says all 3 served, converged or optimal
# (the upper bound is 3), and the problem line matches $problem_re), then evaluate the written plan (exit 0, "VALID plan").
#   sh -c CHAIN EXE DIR NAME SCENARIO PROBLEM_RE [solve args...]
set(_solve_chain [=[
exe=$0; dir=$1; name=$2; scenario=$3; problem_re=$4; shift 4
plan="$dir/cli_solve_$name.plan.json"
rm -f "$plan" "$dir/cli_solve_$name.iterations.csv"
out=$("$exe" solve "$scenario" -o "$plan" --log "$dir/cli_solve_$name.iterations.csv" "$@" 2>&1); code=$?
printf '%s\n' "$out"
if [ "$code" -ne 0 ]; then echo "cli_solve: solve exit code $code, expected 0" >&2; exit 1; fi
for re in 'served +3 / 3' 'status +(converged|optimal)' "$problem_re"; do
  if ! printf '%s\n' "$out" | grep -Eq -- "$re"; then
    echo "cli_solve: solve output does not match /$re/" >&2; exit 1
  fi
done
if [ ! -s "$plan" ]; then echo "cli_solve: no plan written to $plan" >&2; exit 1; fi
if [ ! -s "$dir/cli_solve_$name.iterations.csv" ]; then echo "cli_solve: no --log written" >&2; exit 1; fi
out=$("$exe" evaluate "$scenario" "$plan" 2>&1); code=$?
printf '%s\n' "$out"
if [ "$code" -ne 0 ]; then echo "cli_solve: evaluate exit code $code, expected 0" >&2; exit 1; fi
if ! printf '%s\n' "$out" | grep -Eq '^VALID plan'; then echo "cli_solve: evaluate did not say VALID" >&2; exit 1; fi
]=])

# cli_solve_<name>: the chain above on the tiny example with the given solve arguments.
function(uavrelay_solve_chain_test name problem_re)
  add_test(NAME cli_solve_${name}
           COMMAND sh -c "${_solve_chain}" ${UAVRELAY_CLI_EXE} ${CMAKE_CURRENT_BINARY_DIR} ${name} ${_solve_tiny}
                   "${problem_re}" ${ARGN})
  set_tests_properties(cli_solve_${name} PROPERTIES TIMEOUT 120)
endfunction()

uavrelay_solve_chain_test(tiny_fd [=[problem +max-served / fd / sca]=] --duplex fd)
uavrelay_solve_chain_test(tiny_hd [=[problem +max-served / hd / sca]=] --duplex hd)
uavrelay_solve_chain_test(tiny_fixed_trajectory [=[problem +max-served / fd / fixed-trajectory]=] --method fixed-trajectory)
uavrelay_solve_chain_test(tiny_fixed_resources [=[problem +max-served / fd / fixed-resources]=] --method fixed-resources)
uavrelay_solve_chain_test(tiny_hd_fixed_trajectory [=[problem +max-served / hd / fixed-trajectory]=]
                          --duplex hd --method fixed-trajectory --quiet)
uavrelay_solve_chain_test(tiny_hd_fixed_resources [=[problem +max-served / hd / fixed-resources]=]
                          --duplex hd --method fixed-resources --quiet)

# cli_solve_bad_<name>: `uavrelay solve SCENARIO args...` exits 2 and the output matches regex.
function(uavrelay_solve_bad_test name regex scenario)
  add_test(NAME cli_solve_bad_${name}
           COMMAND ${_solve_expect} 2 "${regex}" -- ${UAVRELAY_CLI_EXE} solve ${scenario}
                   -o ${CMAKE_CURRENT_BINARY_DIR}/cli_solve_bad_${name}.plan.json ${ARGN})
endfunction()

# Bad scenarios (fixtures), each named by its field.
uavrelay_solve_bad_test(missing_field [=[slot_s: missing]=] ${UAVRELAY_FIXTURES}/missing-field.scenario.json)
uavrelay_solve_bad_test(negative_data [=[devices\[2\]\.data_mbit: must be > 0, got -5]=]
                        ${UAVRELAY_FIXTURES}/negative-data.scenario.json)
uavrelay_solve_bad_test(malformed_json [=[not valid JSON in .*malformed\.scenario\.json at line 6]=]
                        ${UAVRELAY_FIXTURES}/malformed.scenario.json)
uavrelay_solve_bad_test(missing_scenario_file [=[no-such-scenario\.json: cannot open]=]
                        ${UAVRELAY_FIXTURES}/no-such-scenario.json)
# Bad settings and options on the good tiny scenario.
uavrelay_solve_bad_test(unknown_setting [=[no_such_key: unknown setting]=] ${_solve_tiny} --set no_such_key=1)
uavrelay_solve_bad_test(zero_max_iterations [=[max_iterations: must be >= 1, got 0]=] ${_solve_tiny} --set max_iterations=0)
uavrelay_solve_bad_test(setting_not_a_number [=[max_iterations: expected an integer, got "abc"]=] ${_solve_tiny}
                        --set max_iterations=abc)
uavrelay_solve_bad_test(setting_not_key_value [=[--set: expected setting=value]=] ${_solve_tiny} --set max_iterations)
uavrelay_solve_bad_test(unknown_duplex [=[duplex: must be "fd" or "hd", got "xd"]=] ${_solve_tiny} --duplex xd)
uavrelay_solve_bad_test(unknown_method [=[method: must be .*got "nope"]=] ${_solve_tiny} --method nope)
uavrelay_solve_bad_test(unknown_objective [=[objective: must be .*got "nope"]=] ${_solve_tiny} --objective nope)

# The settings table (issue 12): --list-settings prints every setting with its default, and a
# written plan records every setting (ipopt_options included) in its provenance.
add_test(NAME cli_solve_list_settings
         COMMAND ${_solve_expect} 0 [=[ipopt_options +string +"" +name=value]=] -- ${UAVRELAY_CLI_EXE} solve --list-settings)
add_test(NAME cli_solve_provenance_records_every_setting
         COMMAND sh -c [=[
exe=$0; scenario=$1; plan=$2
"$exe" solve "$scenario" -q -o "$plan" --set ipopt_options=mu_init=0.1 --set warm_start=true > /dev/null || exit 1
for key in '"ipopt_options": "mu_init=0.1"' '"warm_start": true' '"ipopt_max_hessian_perturbation": 0.01' '"certify_add_attempts": 3'; do
  grep -q "$key" "$plan" || { echo "provenance lacks $key"; grep -A40 provenance "$plan"; exit 1; }
done
]=] ${UAVRELAY_CLI_EXE} ${_solve_tiny} ${CMAKE_CURRENT_BINARY_DIR}/cli_solve_provenance.plan.json)
