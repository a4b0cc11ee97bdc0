# Command-line tests of `uavrelay bound`: the text and JSON outputs (exact key names), and
# exit 2 with the field named for bad input.
set(_bound_expect sh ${CMAKE_CURRENT_LIST_DIR}/expect_exit.sh)
set(_bound_tiny ${UAVRELAY_SCENARIOS}/example-tiny.json)

add_test(NAME cli_bound_text
         COMMAND ${_bound_expect} 0 [=[upper_bound +3 / 3]=] -- ${UAVRELAY_CLI_EXE} bound ${_bound_tiny})
add_test(NAME cli_bound_text_method
         COMMAND ${_bound_expect} 0 [=[method +milp \(relaxation solved to optimality\)]=] -- ${UAVRELAY_CLI_EXE} bound ${_bound_tiny} --duplex hd)
add_test(NAME cli_bound_json_upper_bound
         COMMAND ${_bound_expect} 0 [=["upper_bound": 3,]=] -- ${UAVRELAY_CLI_EXE} bound ${_bound_tiny} --json)
add_test(NAME cli_bound_json_throughput
         COMMAND ${_bound_expect} 0 [=["throughput_upper_bound_mbit": [0-9.]+,]=] -- ${UAVRELAY_CLI_EXE} bound ${_bound_tiny} --json --duplex hd)
add_test(NAME cli_bound_json_seconds
         COMMAND ${_bound_expect} 0 [=["seconds": [0-9.e-]+]=] -- ${UAVRELAY_CLI_EXE} bound ${_bound_tiny} --json)
# Pairwise cuts (docs/BOUND.md): two devices 2 km apart sending in the same two slots; the cut
# makes the bound 1, --no-pair-cuts leaves it at 2.
set(_bound_two_ends ${UAVRELAY_FIXTURES}/two-ends.scenario.json)
add_test(NAME cli_bound_pair_cuts_text
         COMMAND ${_bound_expect} 0 [=[pair_cuts +1]=] -- ${UAVRELAY_CLI_EXE} bound ${_bound_two_ends})
add_test(NAME cli_bound_pair_cuts_bound
         COMMAND ${_bound_expect} 0 [=[upper_bound +1 / 2]=] -- ${UAVRELAY_CLI_EXE} bound ${_bound_two_ends})
add_test(NAME cli_bound_pair_cuts_json
         COMMAND ${_bound_expect} 0 [=["pair_cuts": 1,]=] -- ${UAVRELAY_CLI_EXE} bound ${_bound_two_ends} --json)
add_test(NAME cli_bound_no_pair_cuts
         COMMAND ${_bound_expect} 0 [=[upper_bound +2 / 2]=] -- ${UAVRELAY_CLI_EXE} bound ${_bound_two_ends} --no-pair-cuts)
add_test(NAME cli_bound_bad_duplex
         COMMAND ${_bound_expect} 2 [=[duplex]=] -- ${UAVRELAY_CLI_EXE} bound ${_bound_tiny} --duplex xd)
add_test(NAME cli_bound_missing_file
         COMMAND ${_bound_expect} 2 [=[no-such.json: cannot open]=] -- ${UAVRELAY_CLI_EXE} bound ${CMAKE_CURRENT_BINARY_DIR}/no-such.json)
add_test(NAME cli_bound_invalid_scenario
         COMMAND ${_bound_expect} 2 [=[devices\[[0-9]+\]\.data_mbit]=] -- ${UAVRELAY_CLI_EXE} bound ${UAVRELAY_FIXTURES}/negative-data.scenario.json)
add_test(NAME cli_bound_bad_time_limit
         COMMAND ${_bound_expect} 2 [=[--time-limit: must be > 0]=] -- ${UAVRELAY_CLI_EXE} bound ${_bound_tiny} --time-limit -1)
# solve prints the bound and its gap; the tiny example is solved to the bound (status optimal).
add_test(NAME cli_bound_in_solve
         COMMAND ${_bound_expect} 0 [=[upper bound +3 \(gap 0; milp]=] -- ${UAVRELAY_CLI_EXE} solve ${_bound_tiny} -q -o ${CMAKE_CURRENT_BINARY_DIR}/cli_bound_in_solve.plan.json)
add_test(NAME cli_bound_solve_optimal
         COMMAND ${_bound_expect} 0 [=[status +optimal]=] -- ${UAVRELAY_CLI_EXE} solve ${_bound_tiny} -q -o ${CMAKE_CURRENT_BINARY_DIR}/cli_bound_solve_optimal.plan.json)
add_test(NAME cli_bound_solve_off
         COMMAND ${_bound_expect} 0 [=[status +converged]=] -- ${UAVRELAY_CLI_EXE} solve ${_bound_tiny} -q --set compute_bound=false -o ${CMAKE_CURRENT_BINARY_DIR}/cli_bound_solve_off.plan.json)
# Ctrl-C ends `bound` at once (exit 130) in every phase: reading, the capacities, the model
# build, CBC's root LP and search (K 5,000; Clp used to swallow it and the bound ran on to
# exit 0). SIGINT after 0.5, 2 and 6 s of a bound allowed 60 s; at most 3 s more is allowed
# (a shared machine), where the old behaviour took 20-60 s.
add_test(NAME cli_bound_ctrl_c_ends_it
         COMMAND sh -c [=[
exe=$0; w=$1
rm -rf "$w"; mkdir -p "$w"
"$exe" generate --preset fig10 --set K=5000 -o "$w/k5000.json" || exit 1
for delay in 0.5 2 6; do
  started=$(date +%s.%N)
  timeout -s INT --preserve-status "$delay" "$exe" bound "$w/k5000.json" --time-limit 60 > "$w/out" 2>&1; rc=$?
  ended=$(date +%s.%N)
  cat "$w/out"
  echo "SIGINT after $delay s: exit $rc, $(awk "BEGIN { print $ended - $started }") s"
  [ "$rc" -eq 130 ] || { echo "FAIL: exit $rc, expected 130"; exit 1; }
  awk "BEGIN { exit !($ended - $started <= $delay + 3) }" || { echo "FAIL: too slow to end"; exit 1; }
done
]=] ${UAVRELAY_CLI_EXE} ${CMAKE_CURRENT_BINARY_DIR}/cli_bound_ctrl_c)
set_tests_properties(cli_bound_ctrl_c_ends_it PROPERTIES TIMEOUT 120)
