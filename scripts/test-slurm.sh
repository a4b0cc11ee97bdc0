#!/bin/bash
# A real Slurm run of docs/slurm-array.sbatch (docs/EXPERIMENTS.md, "Testing the Slurm path"):
# installs Debian's slurm-wlm and munge if missing, starts a one-node cluster on localhost
# (munged, slurmctld, slurmd; everything in a temporary folder), submits a 3-task array of the
# tiny experiment (tests/fixtures/tiny-experiment.json) plus the dependent merge job, waits
# (at most $SLURM_TEST_TIMEOUT seconds, default 600), and checks that the merged results.csv
# equals an unsharded sweep's (timing columns aside). Every daemon it started is stopped on
# exit. Needs root (apt-get, SlurmUser=root). Exit 0: passed; 1: failed, with the reason.
#
#   scripts/test-slurm.sh [BUILD_DIR]      (make test-slurm)
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${1:-$ROOT/build}
TIMEOUT_S=${SLURM_TEST_TIMEOUT:-600}
EXPERIMENT=$ROOT/tests/fixtures/tiny-experiment.json
SHARDS=3
# Ports of this test cluster, away from a real cluster's 6817/6818.
CTLD_PORT=${SLURM_TEST_CTLD_PORT:-16817}
SLURMD_PORT=${SLURM_TEST_SLURMD_PORT:-16818}

say() { echo "test-slurm: $*" >&2; }
fail() {
  say "FAILED: $*"
  exit 1
}

[ "$(id -u)" = 0 ] || fail "needs root (it installs slurm-wlm and munge and runs slurmd as SlurmUser=root)"
[ -x "$BUILD/uavrelay" ] || fail "no $BUILD/uavrelay: build first (make build)"
UAVRELAY=$(cd "$BUILD" && pwd)/uavrelay

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null ||
  ! command -v sbatch >/dev/null; then
  say "installing slurm-wlm and munge (apt-get)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y slurm-wlm munge >&2 || fail "apt-get install slurm-wlm munge failed"
fi

TMP=$(mktemp -d /tmp/uavrelay-slurm.XXXXXX)
chmod 755 "$TMP"
DAEMON_PIDS=()
PASSED=0

cleanup() {
  local rc=$?
  set +e
  if [ -f "$TMP/slurm.conf" ] && [ "${#JOB_IDS[@]}" -gt 0 ]; then
    # Our cluster's jobs only (SLURM_CONF names it): cancelled before their daemons go.
    SLURM_CONF=$TMP/slurm.conf scancel --quiet --full "${JOB_IDS[@]}" 2>/dev/null
    sleep 1
  fi
  # Daemons in reverse order of start: slurmd, slurmctld, munged; each by its own PID.
  for ((i = ${#DAEMON_PIDS[@]} - 1; i >= 0; i--)); do
    kill "${DAEMON_PIDS[i]}" 2>/dev/null
  done
  for pid in "${DAEMON_PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2>/dev/null && { say "daemon $pid did not stop on TERM: KILL"; kill -9 "$pid" 2>/dev/null; }
  done
  if [ "$PASSED" = 1 ]; then
    rm -rf "$TMP"
  else
    say "logs and outputs kept in $TMP"
  fi
  exit "$rc"
}
JOB_IDS=()
trap cleanup EXIT
trap 'exit 130' INT TERM HUP

# Prints the last lines of a log (on failure).
show_log() {
  [ -f "$1" ] && { echo "---- $1 (last 25 lines)" >&2; tail -n 25 "$1" >&2; }
  return 0
}

# Waits up to $2 seconds for the command "$3..." to succeed.
wait_for() {
  local what=$1 seconds=$2
  shift 2
  local end=$((SECONDS + seconds))
  while ! "$@" >/dev/null 2>&1; do
    [ "$SECONDS" -lt "$end" ] || return 1
    sleep 0.5
  done
  say "$what"
}

# ---- munge: this cluster's own key and socket ----
mkdir -p "$TMP/munge" && chmod 700 "$TMP/munge"
mungekey --create --keyfile="$TMP/munge/munge.key" >&2 2>/dev/null ||
  dd if=/dev/urandom of="$TMP/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$TMP/munge/munge.key"
MUNGE_SOCKET=$TMP/munge/munge.socket
munged --foreground --force --key-file="$TMP/munge/munge.key" --socket="$MUNGE_SOCKET" \
  --pid-file="$TMP/munge/munged.pid" --log-file="$TMP/munge/munged.log" --seed-file="$TMP/munge/munged.seed" \
  >"$TMP/munge/munged.out" 2>&1 &
DAEMON_PIDS+=($!)
wait_for "munged up ($MUNGE_SOCKET)" 20 sh -c "munge -n -S '$MUNGE_SOCKET' | unmunge -S '$MUNGE_SOCKET'" || {
  show_log "$TMP/munge/munged.out"
  show_log "$TMP/munge/munged.log"
  fail "munged did not start (munge -n | unmunge fails)"
}

# ---- slurm.conf: one node, localhost, 2 CPUs, no cgroups, no accounting ----
mkdir -p "$TMP/state" "$TMP/spool" "$TMP/log"
MEM_MB=$(awk '/^MemTotal:/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)
CPUS=2
cat >"$TMP/slurm.conf" <<EOF
ClusterName=uavrelay-test
SlurmctldHost=localhost
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCKET
StateSaveLocation=$TMP/state
SlurmdSpoolDir=$TMP/spool/slurmd-%n
SlurmctldPidFile=$TMP/slurmctld.pid
SlurmdPidFile=$TMP/slurmd-%n.pid
SlurmctldLogFile=$TMP/log/slurmctld.log
SlurmdLogFile=$TMP/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
MinJobAge=600
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$TMP/slurm.conf

slurmctld -D -i -f "$SLURM_CONF" >"$TMP/log/slurmctld.out" 2>&1 &
DAEMON_PIDS+=($!)
wait_for "slurmctld up (port $CTLD_PORT)" 30 scontrol ping || {
  show_log "$TMP/log/slurmctld.out"
  show_log "$TMP/log/slurmctld.log"
  fail "slurmctld did not answer scontrol ping within 30 s"
}
slurmd -D -N localhost -f "$SLURM_CONF" >"$TMP/log/slurmd.out" 2>&1 &
SLURMD_PID=$!
DAEMON_PIDS+=($SLURMD_PID)
node_idle() { sinfo -h -n localhost -o %T | grep -qx idle; }
if ! wait_for "slurmd up: node localhost idle" 60 node_idle; then
  kill -0 "$SLURMD_PID" 2>/dev/null || say "slurmd exited"
  show_log "$TMP/log/slurmd.out"
  show_log "$TMP/log/slurmd.log"
  scontrol show node localhost >&2 || true
  fail "the node did not become idle within 60 s (slurmd could not run here; see its log above)"
fi

# ---- the reference: the unsharded sweep, run directly ----
WORK=$TMP/work
mkdir -p "$WORK/logs"
say "unsharded sweep of $EXPERIMENT (reference)"
"$UAVRELAY" sweep "$EXPERIMENT" -o "$WORK/whole" --jobs 2 2>"$WORK/logs/whole.err" || {
  show_log "$WORK/logs/whole.err"
  fail "the unsharded sweep failed"
}

# ---- the array and the merge, as docs/EXPERIMENTS.md shows them ----
cd "$WORK"
export UAVRELAY
jid=$(sbatch --parsable --array=1-$SHARDS "$ROOT/docs/slurm-array.sbatch" "$EXPERIMENT" out) ||
  fail "sbatch of docs/slurm-array.sbatch failed"
jid=${jid%%;*}
JOB_IDS+=("$jid")
mid=$(sbatch --parsable --dependency=afterany:$jid --output=logs/merge-%j.out \
  --wrap "'$UAVRELAY' merge out/shard-* -o out/merged") || fail "sbatch of the merge job failed"
mid=${mid%%;*}
JOB_IDS+=("$mid")
say "submitted array $jid (tasks 1-$SHARDS) and merge $mid (afterany:$jid); waiting at most $TIMEOUT_S s"

submitted=$SECONDS
end=$((SECONDS + TIMEOUT_S))
last=""
while :; do
  # The whole queue of this private cluster: only our jobs.
  queue=$(squeue -h -o '%i %T %R' 2>/dev/null | sort | tr '\n' ';')
  [ -n "$queue" ] || break
  if [ "$queue" != "$last" ]; then
    say "$((SECONDS - submitted)) s: $queue"
    last=$queue
  fi
  if [ "$SECONDS" -ge "$end" ]; then
    scontrol show node localhost >&2 || true
    for f in logs/*.out; do show_log "$f"; done
    show_log "$TMP/log/slurmd.log"
    fail "jobs not finished after $TIMEOUT_S s: $queue"
  fi
  sleep 2
done
say "all jobs left the queue"

# Each job's end state (kept by slurmctld for MinJobAge seconds).
states=$( (scontrol -o show job "$jid"; scontrol -o show job "$mid") 2>/dev/null |
  sed -n 's/^JobId=\([0-9]*\) .*JobState=\([A-Z_]*\) .*ExitCode=\([0-9:]*\).*/\1 \2 \3/p')
say "job states: $(echo "$states" | tr '\n' ';')"
bad=$(echo "$states" | awk '$2 != "COMPLETED" || $3 != "0:0"')
if [ -n "$bad" ] || [ "$(echo "$states" | grep -c .)" -ne $((SHARDS + 1)) ]; then
  for f in logs/*.out; do show_log "$f"; done
  show_log "$TMP/log/slurmd.log"
  fail "expected $((SHARDS + 1)) jobs COMPLETED with exit 0:0; got: $(echo "$states" | tr '\n' ';')"
fi

for i in $(seq $SHARDS); do
  [ -f "out/shard-$i/results.csv" ] || fail "task $i wrote no out/shard-$i/results.csv"
done
[ -f out/merged/results.csv ] || { for f in logs/merge-*.out; do show_log "$f"; done; fail "the merge job wrote no out/merged/results.csv"; }

# Same rows, timing columns (the last two) aside.
strip_timing() { sed 's/,[^,]*,[^,]*$//' "$1"; }
if ! diff <(strip_timing whole/results.csv) <(strip_timing out/merged/results.csv) >&2; then
  fail "the merged table differs from the unsharded sweep's (diff above: < unsharded, > merged)"
fi
rows=$(($(wc -l <whole/results.csv) - 1))
per_shard=$(for i in $(seq $SHARDS); do echo -n "$(($(wc -l <"out/shard-$i/results.csv") - 1)) "; done)
PASSED=1
say "PASSED: $SHARDS array tasks (rows per shard: $per_shard) merged by job $mid equal the unsharded sweep ($rows rows, timing aside)"
