#!/bin/bash
# A Slurm job array that runs one experiment (a figure) as N shards, one shard per task.
# Every task is `uavrelay sweep EXPERIMENT -o OUT/shard-I --shard I/N`, resumable like any sweep;
# `uavrelay merge OUT/shard-* -o OUT/merged` then joins them (docs/EXPERIMENTS.md).
#
#   mkdir -p logs
#   jid=$(sbatch --parsable --array=1-20 docs/slurm-array.sbatch experiments/fig6.json out/fig6)
#   sbatch --dependency=afterany:$jid --wrap "build/uavrelay merge out/fig6/shard-* -o out/fig6/merged"
#   build/uavrelay plot out/fig6/merged --out docs/figures
#
# A task that was killed (time limit, preemption, node failure) keeps its finished runs:
# submit the same array again and each shard does only what is left. Re-running a single
# task: sbatch --array=7 docs/slurm-array.sbatch experiments/fig6.json out/fig6
# with the shard count given, since the array is then 7-7:
#   sbatch --array=7 --export=ALL,UAVRELAY_SHARDS=20 docs/slurm-array.sbatch experiments/fig6.json out/fig6
#
# Each task runs $SLURM_CPUS_PER_TASK worker processes (uavrelay sweep --jobs). PBS/Torque:
# the same with "#PBS -J 1-20" and PBS_ARRAY_INDEX in place of SLURM_ARRAY_TASK_ID.
# Tested on a real one-node Slurm cluster by scripts/test-slurm.sh (make test-slurm).
#
#SBATCH --job-name=uavrelay-sweep
#SBATCH --array=1-4
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --mem-per-cpu=1G
#SBATCH --time=24:00:00
#SBATCH --output=logs/%x-%A_%a.out
#SBATCH --signal=B:TERM@60

set -euo pipefail

EXPERIMENT=${1:?usage: sbatch --array=1-N slurm-array.sbatch EXPERIMENT.json OUT_DIR}
OUT=${2:?usage: sbatch --array=1-N slurm-array.sbatch EXPERIMENT.json OUT_DIR}
UAVRELAY=${UAVRELAY:-build/uavrelay}

# Shard I of N: I is the task id, N the largest task id (--array=1-N, throttled 1-N%K alike)
# unless UAVRELAY_SHARDS says otherwise.
: "${SLURM_ARRAY_TASK_ID:?not run as a job array task (sbatch --array=1-N)}"
I=$SLURM_ARRAY_TASK_ID
N=${UAVRELAY_SHARDS:-$SLURM_ARRAY_TASK_MAX}
JOBS=${SLURM_CPUS_PER_TASK:-1}

echo "$(date -Is) $(hostname): shard $I/$N of $EXPERIMENT, $JOBS worker(s), into $OUT/shard-$I"
# exec: Slurm's TERM (time limit, scancel, --signal) reaches the sweep itself, which stops its
# workers cleanly; the runs it cut off are redone when the array is submitted again.
exec "$UAVRELAY" sweep "$EXPERIMENT" -o "$OUT/shard-$I" --shard "$I/$N" --jobs "$JOBS" --progress-every 60
