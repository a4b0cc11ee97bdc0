#!/bin/sh
# Runs a command and checks its exit code and output (CTest alone can only tell 0 from non-0).
#   expect_exit.sh CODE REGEX -- cmd args...
# Passes (exit 0) iff cmd exits with CODE and its stdout+stderr matches the extended regex
# REGEX (grep -E). Prints the output either way, so a failing test shows what happened.
if [ "$#" -lt 4 ] || [ "$3" != "--" ]; then
  echo "usage: expect_exit.sh CODE REGEX -- cmd args..." >&2
  exit 64
fi
expected_code=$1
regex=$2
shift 3

output=$("$@" 2>&1)
code=$?
printf '%s\n' "$output"

if [ "$code" -ne "$expected_code" ]; then
  echo "expect_exit.sh: exit code $code, expected $expected_code" >&2
  exit 1
fi
if ! printf '%s\n' "$output" | grep -Eq -- "$regex"; then
  echo "expect_exit.sh: output does not match /$regex/" >&2
  exit 1
fi
exit 0
