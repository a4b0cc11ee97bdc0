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
