# Command-line tests of hostile but fair input and output (issue 12): each case is a shell
# script run as `sh -c SCRIPT EXE TINY ZERO_PLAN WORK EXPERIMENT`, which builds its hostile file
# from the tiny scenario, runs uavrelay and checks the exit code and the output itself.
# Every script prints what it saw, so a failing case shows what happened.

# The shared runner and prelude are in shell_cases.cmake; the hostile cases add with_deep.
function(uavrelay_hostile_test name script)
  uavrelay_shell_case(hostile ${name} "${script}")
endfunction()

set(_hostile_prelude "${UAVRELAY_SHELL_PRELUDE}")
string(APPEND _hostile_prelude [=[
# with_deep IN KEY PREFIX OUT: IN with the literal text KEY replaced by PREFIX and 131072
# levels of [ ] (nlohmann copies values recursively: this used to overflow the stack).
with_deep() {
  awk -v key="$2" -v prefix="$3" '
    BEGIN { o = "["; while (length(o) < 100000) o = o o; c = o; gsub(/\[/, "]", c); d = o c }
    { i = index($0, key); if (i) $0 = substr($0, 1, i - 1) prefix d substr($0, i + length(key)); print }' "$1" > "$4"
}
]=])

# Defect 1: deep nesting inside a known field and inside an unknown one, for every reader.
uavrelay_hostile_test(deep_nesting "${_hostile_prelude}
with_deep \"$tiny\" '\"altitude_m\": 100.0' '\"altitude_m\": ' \"$w/deep-field.json\"
with_deep \"$tiny\" '\"name\": \"example-tiny\"' '\"name\": \"x\", \"junk\": ' \"$w/deep-unknown.json\"
expect 2 'uav\\.altitude_m.*nested deeper than 64 levels' \"$exe\" evaluate \"$w/deep-field.json\" \"$zero\"
expect 2 'junk.*nested deeper than 64 levels' \"$exe\" evaluate \"$w/deep-unknown.json\" \"$zero\"
expect 2 'junk.*nested deeper than 64 levels' \"$exe\" simulate \"$w/deep-unknown.json\" \"$zero\" --trials 1
expect 2 'junk.*nested deeper than 64 levels' \"$exe\" solve \"$w/deep-unknown.json\" -q -o \"$w/p.json\"
with_deep \"$zero\" '\"objective\": \"max-served\"' '\"objective\": \"max-served\", \"junk\": ' \"$w/deep.plan.json\"
expect 2 'junk.*nested deeper than 64 levels' \"$exe\" evaluate \"$tiny\" \"$w/deep.plan.json\"
")

# Defect 2: devices that are numbers or nulls: one line per device, at most 50 problems plus a
# count, and never a placeholder value (nan, -2147483648) that is not in the file.
uavrelay_hostile_test(device_flood "${_hostile_prelude}
ones=$(awk 'BEGIN { for (i = 0; i < 100; i++) printf (i ? \",1\" : \"1\") }')
nulls=$(awk 'BEGIN { for (i = 0; i < 30; i++) printf (i ? \",null\" : \"null\") }')
awk -v d=\"[$ones]\" '/\"devices\": \\[/ { print \" \\\"devices\\\": \" d \"}\"; exit } { print }' \"$tiny\" > \"$w/ones.json\"
awk -v d=\"[$nulls]\" '/\"devices\": \\[/ { print \" \\\"devices\\\": \" d \"}\"; exit } { print }' \"$tiny\" > \"$w/nulls.json\"
expect 2 'devices\\[99\\]|and 50 more problems' \"$exe\" evaluate \"$w/ones.json\" \"$zero\"
lines=$(wc -l < \"$w/out\"); [ \"$lines\" -eq 51 ] || { echo \"FAIL: $lines lines for 100 number devices, expected 50 + 1\"; exit 1; }
! grep -Eq 'nan|2147483648' \"$w/out\" || { echo 'FAIL: a placeholder value was printed'; exit 1; }
expect 2 'devices\\[29\\]: expected an object, got null' \"$exe\" evaluate \"$w/nulls.json\" \"$zero\"
lines=$(wc -l < \"$w/out\"); [ \"$lines\" -eq 30 ] || { echo \"FAIL: $lines lines for 30 null devices, expected 30\"; exit 1; }
! grep -Eq 'nan|2147483648' \"$w/out\" || { echo 'FAIL: a placeholder value was printed'; exit 1; }
")

# Defect 5: an output path that is an input is refused before anything is written.
uavrelay_hostile_test(output_onto_input "${_hostile_prelude}
cp \"$tiny\" \"$w/v.json\"
expect 2 '-o: .*is an input file' \"$exe\" solve \"$w/v.json\" -q -o \"$w/v.json\"
cmp \"$tiny\" \"$w/v.json\" || { echo 'FAIL: the scenario was changed'; exit 1; }
ln -s v.json \"$w/link.json\"
expect 2 '-o: .*is an input file' \"$exe\" solve \"$w/v.json\" -q -o \"$w/link.json\"
cp \"$experiment\" \"$w/e.json\"
expect 2 '-o: .*e\\.json is a file, not a sweep folder \\(it is the experiment file\\)' \"$exe\" sweep \"$w/e.json\" -o \"$w/e.json\" --limit 1
cmp \"$experiment\" \"$w/e.json\" || { echo 'FAIL: the experiment was changed'; exit 1; }
expect 2 '--log: .*is an input file' \"$exe\" solve \"$w/v.json\" -q -o \"$w/p.json\" --log \"$w/v.json\"
cmp \"$tiny\" \"$w/v.json\" || { echo 'FAIL: the scenario was changed'; exit 1; }
")

# Defect 6: a write that fails (file size limit: the same EFBIG/ENOSPC path as a full disk)
# exits 4, keeps the previous file whole and leaves no temporary file.
uavrelay_hostile_test(atomic_write "${_hostile_prelude}
echo previous > \"$w/s.json\"
echo previous > \"$w/p.json\"
expect 4 's\\.json: error while writing' sh -c 'trap \"\" XFSZ; ulimit -f 1; exec \"$0\" generate --preset paper-default -o \"$1\"' \"$exe\" \"$w/s.json\"
[ \"$(cat \"$w/s.json\")\" = previous ] || { echo 'FAIL: the previous scenario file was lost'; exit 1; }
expect 4 'p\\.json: error while writing' sh -c 'trap \"\" XFSZ; ulimit -f 1; exec \"$0\" solve \"$1\" -q --set compute_bound=false -o \"$2\"' \"$exe\" \"$tiny\" \"$w/p.json\"
[ \"$(cat \"$w/p.json\")\" = previous ] || { echo 'FAIL: the previous plan file was lost'; exit 1; }
[ -z \"$(ls \"$w\" | grep tmp)\" ] || { echo 'FAIL: a temporary file was left'; ls \"$w\"; exit 1; }
# Through a symbolic link the file it points to is replaced; the link stays a link.
ln -s s.json \"$w/link.json\"
\"$exe\" generate --preset paper-default -o \"$w/link.json\" || { echo 'FAIL: generate through a link'; exit 1; }
[ -L \"$w/link.json\" ] || { echo 'FAIL: the link was replaced by a file'; exit 1; }
grep -q uavrelay-scenario \"$w/s.json\" || { echo 'FAIL: the linked file was not written'; exit 1; }
")

# Defect 7: output that cannot be written exits non-zero with a message.
uavrelay_hostile_test(write_failure_exit "${_hostile_prelude}
[ -w /dev/full ] || { echo '/dev/full is missing: skipped'; exit 0; }
expect 4 'cannot write to standard output' sh -c 'exec \"$0\" generate > /dev/full' \"$exe\"
expect 4 'cannot write to standard output' sh -c 'exec \"$0\" evaluate --json \"$1\" \"$2\" > /dev/full' \"$exe\" \"$tiny\" \"$zero\"
expect 4 'cannot write to standard output' sh -c 'exec \"$0\" simulate --json --trials 10 \"$1\" \"$2\" > /dev/full' \"$exe\" \"$tiny\" \"$zero\"
expect 4 '/dev/full: error while writing' \"$exe\" solve \"$tiny\" -q -o \"$w/p.json\" --log /dev/full
")

# Defect 8: a folder given as a file is named as a folder.
uavrelay_hostile_test(folder_as_file "${_hostile_prelude}
mkdir -p \"$w/dir.json\"
expect 2 'dir\\.json: is a folder, not a file' \"$exe\" evaluate \"$w/dir.json\" \"$zero\"
expect 2 'dir\\.json: is a folder, not a file' \"$exe\" evaluate \"$tiny\" \"$w/dir.json\"
expect 2 'dir\\.json: is a folder, not a file' \"$exe\" solve \"$w/dir.json\" -q
")

# Defect 9: simulate evaluates first; an invalid plan exits 1 with the evaluator's reasons
# unless --allow-invalid is given (then every row is whole).
uavrelay_hostile_test(simulate_invalid_plan "${_hostile_prelude}
sed 's/\"uplink_bandwidth\": \\[0.0,/\"uplink_bandwidth\": [1e300,/' \"$zero\" > \"$w/bad.plan.json\"
expect 1 'not simulated' \"$exe\" simulate \"$tiny\" \"$w/bad.plan.json\" --trials 10
grep -q 'INVALID' \"$w/out\" || { echo 'FAIL: no evaluator report'; exit 1; }
expect 0 'Served: planned' \"$exe\" simulate \"$tiny\" \"$w/bad.plan.json\" --trials 10 --allow-invalid
expect 0 'Served: planned' \"$exe\" simulate \"$tiny\" \"$zero\" --trials 10
")

# Defect 11 and 12 (slots 2e9): sizes outside the documented limits exit 2 naming the field.
uavrelay_hostile_test(size_limits "${_hostile_prelude}
sed 's/\"data_mbit\": 12.852/\"data_mbit\": 1e-300/' \"$tiny\" > \"$w/tiny-data.json\"
expect 2 'devices\\[0\\]\\.data_mbit: must be >= 1e-06 \\(1 bit\\), got 1e-300' \"$exe\" evaluate \"$w/tiny-data.json\" \"$zero\"
sed 's/\"slots\": 30/\"slots\": 2000000000/' \"$tiny\" > \"$w/huge-slots.json\"
expect 2 'slots: must be <= 1000000' \"$exe\" solve \"$w/huge-slots.json\" -q -o \"$w/p.json\"
! grep -q bad_alloc \"$w/out\" || exit 1
expect 2 '--set K: K \\* N must be <= 20000000' \"$exe\" generate --set K=100000 --set N=1000
")

# Defect 12: sweeps. A second sweep on a folder whose lock is held is refused, naming the PID
# in the lock file; a certified run whose plan.json was deleted is redone; a run that could not
# write its files exits 4 and is not recorded (it is redone next time, not a permanent error).
uavrelay_hostile_test(sweep_lock "${_hostile_prelude}
mkdir -p \"$w/s\"
echo 4242 > \"$w/s/sweep.lock\"
expect 2 'another sweep \\(PID 4242\\) is running' flock \"$w/s/sweep.lock\" \"$exe\" sweep \"$experiment\" -o \"$w/s\" --limit 1
[ ! -d \"$w/s/runs\" ] || { echo 'FAIL: the refused sweep ran'; exit 1; }
expect 0 '1 to do' \"$exe\" sweep \"$experiment\" -o \"$w/s\" --limit 1
")
uavrelay_hostile_test(sweep_stale_plan "${_hostile_prelude}
expect 0 '1 to do' \"$exe\" sweep \"$experiment\" -o \"$w/s\" --limit 1
rm \"$w\"/s/runs/*/plan.json
expect 0 'plan\\.json is missing; redone' \"$exe\" sweep \"$experiment\" -o \"$w/s\" --limit 1
ls \"$w\"/s/runs/*/plan.json || { echo 'FAIL: plan.json was not written again'; exit 1; }
")
uavrelay_hostile_test(sweep_io_error "${_hostile_prelude}
expect 0 '1 to do' \"$exe\" sweep \"$experiment\" -o \"$w/s\" --limit 1
expect 4 'could not write their files' bash -c 'trap \"\" XFSZ; ulimit -f 1; exec \"$0\" sweep \"$1\" -o \"$2\" --limit 2' \"$exe\" \"$experiment\" \"$w/s\"
[ \"$(ls \"$w\"/s/runs/*/result.json | wc -l)\" -eq 1 ] || { echo 'FAIL: the failed run left a result'; exit 1; }
expect 0 '1 already done, 1 to do' \"$exe\" sweep \"$experiment\" -o \"$w/s\" --limit 2
")

# Defect 10: a failed subproblem whose certified point serves nobody (every device 1e15 m
# away: even the straight-line floor serves none) exits 3 and writes no plan. (With the upper
# bound on, the bound proves 0 optimal and the empty plan is the answer: exit 0.)
uavrelay_hostile_test(solver_failure_exit "${_hostile_prelude}
awk '{ if (after) { sub(/[-0-9.]+,/, \"1e15,\"); after = 0 } if (index($0, \"position_m\")) after = 1; print }' \"$tiny\" > \"$w/far.json\"
grep -c 1e15 \"$w/far.json\"
expect 3 'solver failed \\(subproblem-failed\\).*serves no device' \"$exe\" solve \"$w/far.json\" -q --set compute_bound=false -o \"$w/far.plan.json\"
[ ! -e \"$w/far.plan.json\" ] || { echo 'FAIL: a plan was written'; exit 1; }
")
