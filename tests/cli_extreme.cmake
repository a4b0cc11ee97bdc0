# Command-line tests of extreme scenario values (issue 21): files whose numbers are legal JSON
# and were valid before the ranges of docs/FILES.md ("Ranges"). Beyond the ranges `solve` and
# `bound` refuse the file (exit 2, the field named); at the edges of the ranges they run and
# `solve` writes a plan the evaluator passes. Never a crash (it used to be a segfault).
set(_extreme_work ${CMAKE_CURRENT_BINARY_DIR}/cli_extreme)
file(MAKE_DIRECTORY ${_extreme_work})

# uavrelay_extreme_test(name edit code regex): the script gets $0 = the CLI, $1 = the tiny
# scenario, $2 = a work folder; `edit` (shell, from "$1" to "$w/s.json") makes the file.
function(uavrelay_extreme_test name edit code regex)
  set(script [=[
exe=$0; tiny=$1; w=$2
rm -rf "$w"; mkdir -p "$w"
]=])
  string(APPEND script "${edit}\n")
  string(APPEND script "code=${code}; regex='${regex}'\n")
  string(APPEND script [=[
for command in solve bound; do
  if [ "$command" = solve ]; then "$exe" solve "$w/s.json" -q -o "$w/s.plan.json" > "$w/out" 2>&1; rc=$?
  else "$exe" bound "$w/s.json" > "$w/out" 2>&1; rc=$?; fi
  cat "$w/out"
  [ "$rc" -eq "$code" ] || { echo "FAIL: $command exit $rc, expected $code"; exit 1; }
  if [ "$command" = solve ] || [ "$code" -ne 0 ]; then
    grep -Eq -- "$regex" "$w/out" || { echo "FAIL: $command output does not match /$regex/"; exit 1; }
  fi
done
if [ "$code" -eq 0 ]; then
  "$exe" evaluate "$w/s.json" "$w/s.plan.json" > "$w/out" 2>&1 || { cat "$w/out"; echo "FAIL: the plan is not valid"; exit 1; }
else
  [ ! -e "$w/s.plan.json" ] || { echo "FAIL: a plan was written"; exit 1; }
fi
]=])
  add_test(NAME cli_extreme_${name}
           COMMAND sh -c "set -u\n${script}" ${UAVRELAY_CLI_EXE} ${UAVRELAY_SCENARIOS}/example-tiny.json
                   ${_extreme_work}/${name})
  set_tests_properties(cli_extreme_${name} PROPERTIES TIMEOUT 120)
endfunction()

# Beyond the ranges: refused, naming the field.
uavrelay_extreme_test(noise_far_below_any_receiver
  [=[sed 's/"noise_dbm": -100.9897/"noise_dbm": -3000/' "$1" > "$w/s.json"]=]
  2 [=[channel\.noise_dbm: must be between -300 dBm and 300 dBm]=])
uavrelay_extreme_test(device_at_1e200_m
  [=[awk '{ if (after) { sub(/[-0-9.]+,/, "1e200,"); after = 0 } if (index($0, "position_m")) after = 1; print }' "$1" > "$w/s.json"]=]
  2 [=[devices\[0\]\.position_m: each coordinate must be within]=])
uavrelay_extreme_test(altitude_1e300_m
  [=[sed 's/"altitude_m": 100.0/"altitude_m": 1e300/' "$1" > "$w/s.json"]=]
  2 [=[uav\.altitude_m: must be between]=])
uavrelay_extreme_test(band_1e200_hz
  [=[sed 's/"bandwidth_hz": 20000000.0/"bandwidth_hz": 1e200/' "$1" > "$w/s.json"]=]
  2 [=[channel\.bandwidth_hz: must be at most 1e\+?15 Hz]=])
uavrelay_extreme_test(powers_of_2000_dbm
  [=[sed 's/"power_dbm": [0-9.]*/"power_dbm": 2000/' "$1" > "$w/s.json"]=]
  2 [=[devices\[2\]\.power_dbm: must be between -300 dBm and 300 dBm]=])
uavrelay_extreme_test(pathloss_exponent_14
  [=[sed 's/"pathloss_exponent": 2.4/"pathloss_exponent": 14/' "$1" > "$w/s.json"]=]
  2 [=[channel\.pathloss_exponent: must be at most 10,]=])

# At the edges of the ranges: solved, a valid plan.
uavrelay_extreme_test(noise_at_minus_300_dbm
  [=[sed 's/"noise_dbm": -100.9897/"noise_dbm": -300/' "$1" > "$w/s.json"]=]
  0 [=[status +[a-z]+]=])
uavrelay_extreme_test(devices_at_1e15_m
  [=[awk '{ if (after) { sub(/[-0-9.]+,/, "1e15,"); after = 0 } if (index($0, "position_m")) after = 1; print }' "$1" > "$w/s.json"]=]
  0 [=[status +[a-z]+]=])
uavrelay_extreme_test(altitude_1e8_m
  [=[sed 's/"altitude_m": 100.0/"altitude_m": 1e8/' "$1" > "$w/s.json"]=]
  0 [=[status +[a-z]+]=])
uavrelay_extreme_test(band_1e15_hz
  [=[sed 's/"bandwidth_hz": 20000000.0/"bandwidth_hz": 1e15/' "$1" > "$w/s.json"]=]
  0 [=[status +[a-z]+]=])
uavrelay_extreme_test(every_extreme_at_once
  [=[sed 's/"altitude_m": 100.0/"altitude_m": 1e-3/; s/"pathloss_exponent": 2.4/"pathloss_exponent": 10/; s/"ref_gain_db": -30.0/"ref_gain_db": 300/; s/"noise_dbm": -100.9897/"noise_dbm": -300/; s/"power_dbm": [0-9.]*/"power_dbm": 300/' "$1" > "$w/s.json"]=]
  0 [=[status +[a-z]+]=])
