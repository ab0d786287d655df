#!/usr/bin/env bash
# Runs a groundstar sweep on a Slurm cluster: submits SHARDS array tasks (sweep.sbatch, one
# shard each, into OUT/shard-K) and a merge job (merge.sbatch, into OUT/merged) that starts
# only once every task has succeeded, and is cancelled if one fails. Prints both job ids.
#
#   scripts/slurm/submit-sweep.sh SWEEP OUT [SHARDS [SBATCH_OPTION...]]
#   scripts/slurm/submit-sweep.sh sweeps/big.yaml /shared/out/big 16 --cpus-per-task=8 --time=2:00:00
#
# SHARDS defaults to 4. SBATCH_OPTIONs go to both sbatch calls (partition, account, time...);
# sbatch's own SBATCH_* variables work too. GROUNDSTAR (default: groundstar on PATH, else this
# checkout's build/apps/groundstar) is the binary the jobs run. Logs: OUT/logs/.
# Output on stdout, for scripts: "array <id>" and "merge <id>" lines.
set -euo pipefail

usage() { echo "usage: $0 SWEEP OUT [SHARDS [SBATCH_OPTION...]]" >&2; exit 2; }
[ $# -ge 2 ] || usage
sweep=$1 out=$2 shards=${3:-4}
shift $(($# >= 3 ? 3 : 2))
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit-sweep: SHARDS=$shards is not a positive number" >&2; exit 2; }
[ -r "$sweep" ] || { echo "submit-sweep: $sweep: no such readable file" >&2; exit 2; }
command -v sbatch >/dev/null || { echo "submit-sweep: sbatch not found (is this a Slurm login node?)" >&2; exit 2; }

here=$(cd "$(dirname "$0")" && pwd)
# The jobs may run on other nodes from another directory: hand them absolute paths.
sweep=$(realpath "$sweep")
mkdir -p "$out/logs"
out=$(realpath "$out")
if [ -z "${GROUNDSTAR:-}" ]; then
  if command -v groundstar >/dev/null; then GROUNDSTAR=$(command -v groundstar)
  else GROUNDSTAR=$here/../../build/apps/groundstar; fi
fi
[ -x "$GROUNDSTAR" ] || { echo "submit-sweep: GROUNDSTAR=$GROUNDSTAR is not executable (build it, or set GROUNDSTAR)" >&2; exit 2; }
GROUNDSTAR=$(realpath "$GROUNDSTAR")

# SHARDS is exported too, so a task resubmitted on its own (--array=K) still knows N.
env=ALL,SWEEP=$sweep,OUT=$out,SHARDS=$shards,GROUNDSTAR=$GROUNDSTAR
array=$(sbatch --parsable --array="0-$((shards - 1))" --export="$env" \
  --output="$out/logs/sweep-%A_%a.out" "$@" "$here/sweep.sbatch")
array=${array%%;*} # --parsable prints "id;cluster" on multi-cluster setups
if ! merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --export="$env" --output="$out/logs/merge-%j.out" "$@" "$here/merge.sbatch"); then
  echo "submit-sweep: the array is job $array, but submitting its merge failed;" \
    "merge by hand later: OUT=$out SHARDS=$shards $here/merge.sbatch" >&2
  exit 1
fi
merge=${merge%%;*}

echo "array $array"
echo "merge $merge"
echo "submit-sweep: $shards shards of $sweep -> $out/shard-*, merged into $out/merged after job $array (merge job $merge); logs in $out/logs" >&2
