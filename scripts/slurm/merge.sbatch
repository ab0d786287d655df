#!/usr/bin/env bash
# Merges the shards of a groundstar sweep (OUT/shard-*, from sweep.sbatch) into OUT/merged,
# whose results.csv and results.jsonl equal a local run's. Submit it after the array:
#
#   sbatch --dependency=afterok:<array job id> --kill-on-invalid-dep=yes \
#     --export=ALL,OUT=/abs/path/out,SHARDS=4 scripts/slurm/merge.sbatch
#
# Environment:
#   OUT         the sweep's output directory (required)
#   SHARDS      number of shards N: merge exactly OUT/shard-0..N-1 (default: every OUT/shard-*)
#   MERGED      where to merge to (default: OUT/merged)
#   GROUNDSTAR  the groundstar binary (default: groundstar on PATH, else
#               $SLURM_SUBMIT_DIR/build/apps/groundstar)
# The merge itself fails if any case of the sweep has no result in the shards.
#SBATCH --job-name=gs-merge
#SBATCH --ntasks=1
set -euo pipefail

die() { echo "merge.sbatch: error: $*" >&2; exit 2; }

[ -n "${OUT:-}" ] || die "OUT is not set (sbatch --export=ALL,OUT=/path/out ...)"
[ -d "$OUT" ] || die "OUT=$OUT: no such directory (on $(hostname -s))"
merged=${MERGED:-$OUT/merged}

dirs=()
if [ -n "${SHARDS:-}" ]; then
  [[ "$SHARDS" =~ ^[1-9][0-9]*$ ]] || die "SHARDS=$SHARDS is not a positive number"
  for ((k = 0; k < SHARDS; k++)); do
    [ -d "$OUT/shard-$k" ] || die "$OUT/shard-$k is missing: shard $k of $SHARDS has not run"
    dirs+=("$OUT/shard-$k")
  done
else
  for d in "$OUT"/shard-*; do [ -d "$d" ] && dirs+=("$d"); done
  [ ${#dirs[@]} -gt 0 ] || die "no $OUT/shard-* directories: run sweep.sbatch first"
fi

if [ -z "${GROUNDSTAR:-}" ]; then
  if command -v groundstar >/dev/null; then GROUNDSTAR=groundstar
  else GROUNDSTAR=${SLURM_SUBMIT_DIR:-.}/build/apps/groundstar; fi
fi
command -v "$GROUNDSTAR" >/dev/null || die "GROUNDSTAR=$GROUNDSTAR: not found (on $(hostname -s))"

echo "merge.sbatch: ${#dirs[@]} shard(s) of $OUT into $merged"
exec "$GROUNDSTAR" sweep merge "${dirs[@]}" -o "$merged"
