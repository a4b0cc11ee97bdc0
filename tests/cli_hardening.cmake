# Command-line tests of issue 21's smaller cases (hardening, round 2): each case is a shell
# script run as `sh -c SCRIPT EXE TINY ZERO_PLAN WORK EXPERIMENT`, which builds its hostile file
# from the tiny scenario or the tiny experiment, runs uavrelay and checks the exit code and the
# output. Every script prints what it saw, so a failing case shows what happened.

# The shared runner and prelude are in shell_cases.cmake.
function(uavrelay_hardening_test name script)
  uavrelay_shell_case(hardening ${name} "${script}")
endfunction()
set(_hardening_prelude "${UAVRELAY_SHELL_PRELUDE}")

# `--run ""` used to run the whole experiment (exit 0); every other unknown id exits 2.
uavrelay_hardening_test(sweep_run_empty "${_hardening_prelude}
expect 2 '--run: no run \"\"' \"$exe\" sweep \"$experiment\" -o \"$w/s\" --run '' --dry-run
expect 2 '--run: no run \"\"' \"$exe\" sweep \"$experiment\" -o \"$w/s\" --run ''
[ ! -d \"$w/s/runs\" ] || { echo 'FAIL: the sweep ran'; exit 1; }
expect 2 '--run: no run \"nope\"' \"$exe\" sweep \"$experiment\" -o \"$w/s\" --run nope --dry-run
")

# A curve name too long for a run folder passed --dry-run and failed the sweep with exit 3.
uavrelay_hardening_test(sweep_long_curve_name "${_hardening_prelude}
long=$(awk 'BEGIN { while (length(s) < 250) s = s \"c\"; print s }')
sed \"s/\\\"name\\\": \\\"short\\\"/\\\"name\\\": \\\"$long\\\"/\" \"$experiment\" > \"$w/long.json\"
grep -q \"$long\" \"$w/long.json\" || { echo 'FAIL: the long name was not written'; exit 1; }
expect 2 'curves\\[0\\]\\.name: too long for a file name' \"$exe\" sweep \"$w/long.json\" -o \"$w/s\" --dry-run
")

# --seeds 1000000 listed every run in memory first (2.6 GB and 48 s for the tiny experiment);
# a seed count in the file likewise.
uavrelay_hardening_test(sweep_seed_cap "${_hardening_prelude}
expect 2 '--seeds: 1000000 seeds make 4000000 runs .*at most 100000 runs, so at most 25000 seeds' \"$exe\" sweep \"$experiment\" -o \"$w/s\" --seeds 1000000 --dry-run
expect 0 '100000 runs in the experiment' \"$exe\" sweep \"$experiment\" -o \"$w/s\" --seeds 25000 --dry-run
sed 's/\"seeds\": 2,/\"seeds\": 2000000000,/' \"$experiment\" > \"$w/many.json\"
expect 2 'seeds: must be <= 100000' \"$exe\" sweep \"$w/many.json\" -o \"$w/s\" --dry-run
")

# ipopt_options reach sweeps too: an option that writes a file is refused by the dry run.
uavrelay_hardening_test(sweep_ipopt_options "${_hardening_prelude}
echo keep > \"$w/victim.txt\"
sed \"s|\\\"solver\\\": {\\\"time_limit_s\\\": 60}|\\\"solver\\\": {\\\"time_limit_s\\\": 60, \\\"set\\\": {\\\"backend\\\": \\\"ipopt\\\", \\\"ipopt_options\\\": \\\"output_file=$w/victim.txt\\\"}}|\" \"$experiment\" > \"$w/opt.json\"
grep -q victim \"$w/opt.json\" || { echo 'FAIL: the option was not written'; exit 1; }
expect 2 'ipopt_options\\.output_file: refused' \"$exe\" sweep \"$w/opt.json\" -o \"$w/s\" --dry-run
expect 2 'ipopt_options\\.output_file: refused' \"$exe\" sweep \"$w/opt.json\" -o \"$w/s\" --limit 1
[ \"$(cat \"$w/victim.txt\")\" = keep ] || { echo 'FAIL: the file was overwritten'; exit 1; }
")

# Ipopt options from the command line: refused before any solve, naming the option.
uavrelay_hardening_test(solve_ipopt_options "${_hardening_prelude}
cp \"$tiny\" \"$w/v.json\"
expect 2 'ipopt_options\\.output_file: refused' \"$exe\" solve \"$w/v.json\" -q -o \"$w/p.json\" --set backend=ipopt --set ipopt_options=output_file=$w/v.json
cmp \"$tiny\" \"$w/v.json\" || { echo 'FAIL: the scenario was changed'; exit 1; }
expect 2 'ipopt_options\\.linear_solver: must be mumps, got \"ma97\"' \"$exe\" solve \"$w/v.json\" -q -o \"$w/p.json\" --set backend=ipopt --set ipopt_options=linear_solver=ma97
expect 2 'ipopt_options\\.max_iter: must be a whole number in \\[0, 2147483647\\]' \"$exe\" solve \"$w/v.json\" -q -o \"$w/p.json\" --set ipopt_options=max_iter=4294967297
expect 2 'ipopt_options\\.print_options_documentation: refused' \"$exe\" solve \"$w/v.json\" -q -o \"$w/p.json\" --set ipopt_options=print_options_documentation=yes
expect 2 'ipopt_options\\.derivative_test: refused' \"$exe\" solve \"$w/v.json\" -q -o \"$w/p.json\" --time-limit 10 --set backend=ipopt --set ipopt_options=derivative_test=second-order
[ ! -e \"$w/p.json\" ] || { echo 'FAIL: a plan was written'; exit 1; }
")

# `solve -o X --log X`: exit 0 and the history lost (the plan overwrote it).
uavrelay_hardening_test(solve_log_is_the_plan "${_hardening_prelude}
expect 2 '--log: .*X\\.json.* is also the -o file' \"$exe\" solve \"$tiny\" -q -o \"$w/X.json\" --log \"$w/X.json\"
[ ! -e \"$w/X.json\" ] || { echo 'FAIL: a file was written'; exit 1; }
mkdir -p \"$w/d\"
expect 2 '--log: .*is also the -o file' \"$exe\" solve \"$tiny\" -q -o \"$w/d/../Y.json\" --log \"$w/Y.json\"
")

# `merge ... -o FILE` ended with exit 3 \"filesystem error\"; sweep says exit 2 for the same mistake.
uavrelay_hardening_test(merge_output_is_a_file "${_hardening_prelude}
expect 0 '1 to do' \"$exe\" sweep \"$experiment\" -o \"$w/s\" --limit 1
echo keep > \"$w/FILE\"
expect 2 '-o: .*FILE is a file, not a sweep folder' \"$exe\" merge \"$w/s\" -o \"$w/FILE\"
[ \"$(cat \"$w/FILE\")\" = keep ] || { echo 'FAIL: the file was changed'; exit 1; }
")

# A key given twice in one object: the last silently won.
uavrelay_hardening_test(duplicate_keys "${_hardening_prelude}
sed 's/\"slots\": 30,/\"slots\": 2, \"slots\": 30,/' \"$tiny\" > \"$w/dup.json\"
grep -q '\"slots\": 2, \"slots\": 30' \"$w/dup.json\" || { echo 'FAIL: no duplicate written'; exit 1; }
expect 2 '^error: slots: the same key appears twice in one object' \"$exe\" evaluate \"$w/dup.json\" \"$zero\"
expect 2 'slots: the same key appears twice' \"$exe\" solve \"$w/dup.json\" -q -o \"$w/p.json\"
sed '0,/\"served\": false/s//\"served\": false, \"served\": true/' \"$zero\" > \"$w/dup.plan.json\"
expect 2 'devices\\[0\\]\\.served: the same key appears twice' \"$exe\" evaluate \"$tiny\" \"$w/dup.plan.json\"
sed 's/\"seeds\": 2,/\"seeds\": 2, \"seeds\": 3,/' \"$experiment\" > \"$w/dup-e.json\"
expect 2 'seeds: the same key appears twice' \"$exe\" sweep \"$w/dup-e.json\" -o \"$w/s\" --dry-run
")

# Device ids with a newline or a NUL broke the text report; refused with the field named.
uavrelay_hardening_test(control_characters "${_hardening_prelude}
sed 's/\"id\": \"d1\"/\"id\": \"d\\\\n1\"/' \"$tiny\" > \"$w/nl.json\"
sed 's/\"id\": \"d2\"/\"id\": \"d\\\\u00002\"/' \"$tiny\" > \"$w/nul.json\"
expect 2 'devices\\[0\\]\\.id: must not contain control characters \\(U\\+000A at byte 1\\)' \"$exe\" solve \"$w/nl.json\" -q -o \"$w/p.json\"
expect 2 'devices\\[1\\]\\.id: must not contain control characters \\(U\\+0000 at byte 1\\)' \"$exe\" solve \"$w/nul.json\" -q -o \"$w/p.json\"
[ ! -e \"$w/p.json\" ] || { echo 'FAIL: a plan was written'; exit 1; }
expect 2 '^error: name: must not contain control characters \\(U\\+001B at byte 1\\)' \"$exe\" generate --set \"name=a$(printf '\\033')b\" -o \"$w/g.json\"
")
