# Command-line tests of fleet files (docs/FILES.md "Fleet files"): generate, solve, evaluate and
# bound take a scenario with "uavs"; bad fleet files exit 2 naming the field.
set(_fleet_expect sh ${CMAKE_CURRENT_LIST_DIR}/expect_exit.sh)
set(_fleet_tiny ${UAVRELAY_FIXTURES}/fleet-tiny.scenario.json)
set(_fleet_plan ${CMAKE_CURRENT_BINARY_DIR}/cli_fleet_solve.plan.json)

add_test(NAME cli_fleet_generate
         COMMAND ${_fleet_expect} 0 [=["uavs": \[]=] -- ${UAVRELAY_CLI_EXE} generate --preset fleet --set K=5 --set M=2)
add_test(NAME cli_fleet_generate_bad_m
         COMMAND ${_fleet_expect} 2 [=[--set M: expected a whole number in \[1, 100\]]=] -- ${UAVRELAY_CLI_EXE} generate --preset fleet --set M=0)
add_test(NAME cli_fleet_solve
         COMMAND ${_fleet_expect} 0 [=[problem +max-served / fd / partitioned, 2 UAVs]=] -- ${UAVRELAY_CLI_EXE} solve ${_fleet_tiny} --method partitioned -q -o ${_fleet_plan})
set_tests_properties(cli_fleet_solve PROPERTIES FIXTURES_SETUP cli_fleet_plan)
add_test(NAME cli_fleet_evaluate
         COMMAND ${_fleet_expect} 0 [=[VALID fleet plan for scenario "fleet-tiny"]=] -- ${UAVRELAY_CLI_EXE} evaluate ${_fleet_tiny} ${_fleet_plan})
set_tests_properties(cli_fleet_evaluate PROPERTIES FIXTURES_REQUIRED cli_fleet_plan)
add_test(NAME cli_fleet_evaluate_json
         COMMAND ${_fleet_expect} 0 [=["other_uav"|"uavs": \[]=] -- ${UAVRELAY_CLI_EXE} evaluate ${_fleet_tiny} ${_fleet_plan} --json)
set_tests_properties(cli_fleet_evaluate_json PROPERTIES FIXTURES_REQUIRED cli_fleet_plan)
add_test(NAME cli_fleet_evaluate_too_close
         COMMAND ${_fleet_expect} 1 [=[separation: slot 20: UAVs u1 and u2 are 10 m apart]=] -- ${UAVRELAY_CLI_EXE} evaluate ${UAVRELAY_FIXTURES}/fleet-tiny-sep15.scenario.json ${UAVRELAY_FIXTURES}/fleet-tiny-too-close.plan.json)
add_test(NAME cli_fleet_bound
         COMMAND ${_fleet_expect} 0 [=[uav u2 alone]=] -- ${UAVRELAY_CLI_EXE} bound ${_fleet_tiny} --duplex hd)
add_test(NAME cli_fleet_bad_uav_id
         COMMAND ${_fleet_expect} 2 [=[uavs\[1\]\.id: duplicate id "u1"]=] -- ${UAVRELAY_CLI_EXE} solve ${UAVRELAY_FIXTURES}/fleet-duplicate-uav.scenario.json -q -o ${CMAKE_CURRENT_BINARY_DIR}/cli_fleet_bad.plan.json)
add_test(NAME cli_fleet_bad_separation
         COMMAND ${_fleet_expect} 2 [=[min_separation_m: expected a number]=] -- ${UAVRELAY_CLI_EXE} bound ${UAVRELAY_FIXTURES}/fleet-bad-separation.scenario.json)
add_test(NAME cli_fleet_start_refused
         COMMAND ${_fleet_expect} 2 [=[--start: ]=] -- ${UAVRELAY_CLI_EXE} solve ${_fleet_tiny} -q --start ${UAVRELAY_FIXTURES}/fleet-tiny-too-close.plan.json -o ${CMAKE_CURRENT_BINARY_DIR}/cli_fleet_start.plan.json)
add_test(NAME cli_fleet_bad_method
         COMMAND ${_fleet_expect} 2 [=[method: must be "sca", "partitioned"]=] -- ${UAVRELAY_CLI_EXE} solve ${_fleet_tiny} -q --method bogus -o ${CMAKE_CURRENT_BINARY_DIR}/cli_fleet_bogus.plan.json)
add_test(NAME cli_fleet_simulate
         COMMAND ${_fleet_expect} 0 [=[Served: planned [0-9]+, mean under fading]=] -- ${UAVRELAY_CLI_EXE} simulate ${_fleet_tiny} ${_fleet_plan} --trials 200)
set_tests_properties(cli_fleet_simulate PROPERTIES FIXTURES_REQUIRED cli_fleet_plan)
add_test(NAME cli_fleet_simulate_invalid
         COMMAND ${_fleet_expect} 1 [=[does not pass the evaluator]=] -- ${UAVRELAY_CLI_EXE} simulate ${UAVRELAY_FIXTURES}/fleet-tiny-sep15.scenario.json ${UAVRELAY_FIXTURES}/fleet-tiny-too-close.plan.json --trials 10)
# The joint method is the default for fleets: its plan is certified (written only then).
add_test(NAME cli_fleet_solve_joint
         COMMAND ${_fleet_expect} 0 [=[problem +max-served / hd / sca, 2 UAVs]=] -- ${UAVRELAY_CLI_EXE} solve ${UAVRELAY_FIXTURES}/fleet-tiny-sep15.scenario.json --duplex hd -o ${CMAKE_CURRENT_BINARY_DIR}/cli_fleet_joint.plan.json)
