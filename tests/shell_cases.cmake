# Shell-script CLI cases shared by cli_hostile.cmake and cli_hardening.cmake (included by
# tests/CMakeLists.txt before every cli_*.cmake).
#
# uavrelay_shell_case(group name script) adds CTest case cli_<group>_<name>: the script runs as
# `sh -c SCRIPT EXE TINY ZERO_PLAN WORK EXPERIMENT`, with $0 = the CLI, $1 = the tiny scenario,
# $2 = its all-zero plan, $3 = a work folder of its own, $4 = the tiny experiment.
function(uavrelay_shell_case group name script)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/cli_${group})
  file(MAKE_DIRECTORY ${work})
  add_test(NAME cli_${group}_${name}
           COMMAND sh -c "set -u\n${script}" ${UAVRELAY_CLI_EXE} ${UAVRELAY_SCENARIOS}/example-tiny.json
                   ${UAVRELAY_FIXTURES}/tiny-zero.plan.json ${work}/${name}
                   ${UAVRELAY_FIXTURES}/tiny-experiment.json)
  set_tests_properties(cli_${group}_${name} PROPERTIES TIMEOUT 120)
endfunction()

# The start of every such script: names for the arguments, a fresh work folder, and
# `expect CODE REGEX cmd...`, which runs cmd (output in $w/out), prints it and checks both.
set(UAVRELAY_SHELL_PRELUDE [=[
exe=$0; tiny=$1; zero=$2; w=$3; experiment=$4
rm -rf "$w"; mkdir -p "$w"
expect() {
  code=$1; regex=$2; shift 2
  "$@" > "$w/out" 2>&1; rc=$?
  cat "$w/out"
  [ "$rc" -eq "$code" ] || { echo "FAIL: exit $rc, expected $code: $*"; exit 1; }
  grep -Eq -- "$regex" "$w/out" || { echo "FAIL: output does not match /$regex/: $*"; exit 1; }
}
]=])
