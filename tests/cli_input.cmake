# Command-line tests of bad input (docs/FILES.md): every class of bad scenario, plan or
# generator request must end with exit code 2 and name the field on stderr. CTest cannot check
# for exit code 2 itself, so each case runs through tests/expect_exit.sh CODE REGEX -- cmd...

set(_input_expect sh ${CMAKE_CURRENT_LIST_DIR}/expect_exit.sh)
set(_input_tiny ${UAVRELAY_SCENARIOS}/example-tiny.json)
set(_input_zero_plan ${UAVRELAY_FIXTURES}/tiny-zero.plan.json)

# cli_input_<name>: `uavrelay evaluate <bad scenario fixture> <good plan>` exits 2, output matches regex.
function(uavrelay_bad_scenario_test name fixture regex)
  add_test(NAME cli_input_${name}
           COMMAND ${_input_expect} 2 "${regex}" -- ${UAVRELAY_CLI_EXE} evaluate ${UAVRELAY_FIXTURES}/${fixture}
                   ${_input_zero_plan})
endfunction()

# Regexes are bracket arguments: no CMake escaping inside [=[ ]=].
uavrelay_bad_scenario_test(malformed_json malformed.scenario.json [=[not valid JSON in .*malformed\.scenario\.json at line 6, column [0-9]+]=])
uavrelay_bad_scenario_test(truncated_json truncated.scenario.json [=[devices\[1\]\.data_mbit: not valid JSON.*truncated]=])
uavrelay_bad_scenario_test(nan nan.scenario.json [=[devices\[1\]\.data_mbit: not valid JSON.*NaN]=])
uavrelay_bad_scenario_test(overflow_number overflow.scenario.json [=[uav\.cache_mbit: not valid JSON.*1e400 is out of range]=])
uavrelay_bad_scenario_test(string_for_number string-number.scenario.json [=[devices\[0\]\.data_mbit: expected a number, got string "abc"]=])
uavrelay_bad_scenario_test(missing_field missing-field.scenario.json [=[slot_s: missing]=])
uavrelay_bad_scenario_test(negative_data negative-data.scenario.json [=[devices\[2\]\.data_mbit: must be > 0, got -5]=])
uavrelay_bad_scenario_test(window_past_end window-past-end.scenario.json [=[devices\[1\]\.end_slot: must be <= slots \(30\), got 31]=])
uavrelay_bad_scenario_test(window_reversed window-reversed.scenario.json [=[devices\[0\]\.end_slot: must be >= start_slot \(20\), got 14]=])
uavrelay_bad_scenario_test(unreachable_end unreachable.scenario.json [=[uav\.end_m: unreachable]=])
uavrelay_bad_scenario_test(duplicate_id duplicate-id.scenario.json [=[devices\[2\]\.id: duplicate id "d1"]=])
uavrelay_bad_scenario_test(missing_scenario_file no-such-scenario.json [=[no-such-scenario\.json: cannot open]=])

# Bad plans against the good tiny scenario.
add_test(NAME cli_input_plan_wrong_length
         COMMAND ${_input_expect} 2 [=[devices\[1\]\.uplink_power_w: expected 30 values]=] --
                 ${UAVRELAY_CLI_EXE} evaluate ${_input_tiny} ${UAVRELAY_FIXTURES}/bad-length.plan.json)
add_test(NAME cli_input_plan_null_value
         COMMAND ${_input_expect} 2 [=[devices\[2\]\.uplink_power_w\[17\]: expected a number, got null]=] --
                 ${UAVRELAY_CLI_EXE} evaluate ${_input_tiny} ${UAVRELAY_FIXTURES}/null-value.plan.json)
# The good pair the bad cases are built from: a valid all-zero plan that claims nothing.
add_test(NAME cli_input_good_pair_is_valid
         COMMAND ${_input_expect} 0 "^" -- ${UAVRELAY_CLI_EXE} evaluate ${_input_tiny} ${_input_zero_plan})

# `uavrelay generate` with bad requests.
function(uavrelay_bad_generate_test name regex)
  add_test(NAME cli_input_generate_${name} COMMAND ${_input_expect} 2 "${regex}" -- ${UAVRELAY_CLI_EXE} generate ${ARGN})
endfunction()
uavrelay_bad_generate_test(unknown_preset [=[--preset: unknown preset "nope"]=] --preset nope)
uavrelay_bad_generate_test(unknown_key [=[--set bogus: unknown key]=] --set bogus=1)
uavrelay_bad_generate_test(bad_value [=[--set K: expected a whole number]=] --set K=abc)
uavrelay_bad_generate_test(not_key_value [=[--set: expected key=value]=] --set K)
uavrelay_bad_generate_test(range_past_last_slot [=[--set end_max: must be <= N \(70\)]=] --set end_max=80)
uavrelay_bad_generate_test(unreachable_end [=[uav\.end_m: unreachable]=] --set N=5 --set start_max=3 --set end_min=4 --set end_max=5)
uavrelay_bad_generate_test(negative_seed [=[--seed: expected a whole number]=] --seed -1)
# An output that cannot be written is an I/O error (exit 4), not bad input.
add_test(NAME cli_input_generate_unwritable_output
         COMMAND ${_input_expect} 4 [=[nonexistent-dir/x\.json: cannot open file for writing]=] --
                 ${UAVRELAY_CLI_EXE} generate -o /nonexistent-dir/x.json)

# Good requests: --list works, and the same request writes the same bytes (another seed does not).
add_test(NAME cli_input_generate_list COMMAND ${_input_expect} 0 [=[fig11]=] -- ${UAVRELAY_CLI_EXE} generate --list)
add_test(NAME cli_input_generate_twice_same_bytes
         COMMAND sh -c [=[
exe=$0; dir=$1
"$exe" generate --preset fig3 --seed 1 -o "$dir/cli-generate-a.json" &&
"$exe" generate --preset fig3 --seed 1 -o "$dir/cli-generate-b.json" &&
"$exe" generate --preset fig3 --seed 2 -o "$dir/cli-generate-c.json" &&
cmp "$dir/cli-generate-a.json" "$dir/cli-generate-b.json" &&
! cmp -s "$dir/cli-generate-a.json" "$dir/cli-generate-c.json" &&
"$exe" generate --preset fig3 --seed 1 | cmp - "$dir/cli-generate-a.json"
]=] ${UAVRELAY_CLI_EXE} ${CMAKE_CURRENT_BINARY_DIR})
