#!/usr/bin/env bash
# One shard of a groundstar sweep, as a task of a Slurm job array: task K of an array
# 0..N-1 runs `groundstar sweep SWEEP --shard K/N` into OUT/shard-K. Merge the shards
# afterwards with merge.sbatch (submit-sweep.sh submits both, the merge after the array).
#
#   sbatch --array=0-3 --cpus-per-task=4 \
#     --export=ALL,SWEEP=/abs/path/sweep.yaml,OUT=/abs/path/out scripts/slurm/sweep.sbatch
#
# (logs: slurm-<array id>_<task>.out in the submit directory; pass --output to move them, to
# a directory that exists). submit-sweep.sh does all this, and the merge, in one command.
#
# Environment:
#   SWEEP       sweep file (required)
#   OUT         output directory, on a file system the compute nodes share (required)
#   SHARDS      number of shards N (default: the array's task count, if the array is 0..N-1;
#               set it when resubmitting only some tasks, e.g. --array=2 of a 4-shard sweep)
#   GROUNDSTAR  the groundstar binary (default: groundstar on PATH, else
#               $SLURM_SUBMIT_DIR/build/apps/groundstar)
#   JOBS        worker threads (default: $SLURM_CPUS_PER_TASK, else 1: what Slurm gave the task)
# Use absolute paths: the task runs from a copy of this script, perhaps on another node.
# A resubmitted shard skips the cases it already finished (the sweep is resumable).
#SBATCH --job-name=gs-sweep
#SBATCH --ntasks=1
set -euo pipefail

die() { echo "sweep.sbatch: error: $*" >&2; exit 2; }

[ -n "${SWEEP:-}" ] || die "SWEEP is not set (sbatch --export=ALL,SWEEP=/path/sweep.yaml,OUT=/path/out ...)"
[ -n "${OUT:-}" ] || die "OUT is not set (sbatch --export=ALL,SWEEP=/path/sweep.yaml,OUT=/path/out ...)"
[ -r "$SWEEP" ] || die "SWEEP=$SWEEP: no such readable file (on $(hostname -s))"
[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || die "not an array task: submit with sbatch --array=0-(N-1)"

shard=$SLURM_ARRAY_TASK_ID
if [ -n "${SHARDS:-}" ]; then
  shards=$SHARDS
else
  # The task count is the shard count only for a plain 0..N-1 array (not 0-7:2, not 1,3).
  shards=${SLURM_ARRAY_TASK_COUNT:-0}
  if [ "${SLURM_ARRAY_TASK_MIN:-}" != 0 ] || [ "${SLURM_ARRAY_TASK_MAX:-}" != "$((shards - 1))" ]; then
    die "array task ids ${SLURM_ARRAY_TASK_MIN:-?}..${SLURM_ARRAY_TASK_MAX:-?} ($shards tasks) are not 0..N-1: set SHARDS=N"
  fi
fi
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || die "SHARDS=$shards is not a positive number"
[ "$shard" -lt "$shards" ] || die "array task $shard is outside shards 0..$((shards - 1))"

if [ -z "${GROUNDSTAR:-}" ]; then
  if command -v groundstar >/dev/null; then GROUNDSTAR=groundstar
  else GROUNDSTAR=${SLURM_SUBMIT_DIR:-.}/build/apps/groundstar; fi
fi
command -v "$GROUNDSTAR" >/dev/null || die "GROUNDSTAR=$GROUNDSTAR: not found (on $(hostname -s))"

jobs=${JOBS:-${SLURM_CPUS_PER_TASK:-1}}
echo "sweep.sbatch: shard $shard/$shards of $SWEEP on $(hostname -s), $jobs worker(s), into $OUT/shard-$shard"
exec "$GROUNDSTAR" sweep "$SWEEP" -o "$OUT/shard-$shard" --shard "$shard/$shards" --jobs "$jobs" -q
