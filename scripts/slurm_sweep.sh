#!/usr/bin/env bash
# A drillbond sweep as a Slurm job array: each array task runs one shard (`drillbond sweep --shard
# K/N`), a last job merges the shards into OUT/sweep.csv and fails if any point is missing.
#
#   jid=$(sbatch --parsable --array=1-8 --cpus-per-task=4 scripts/slurm_sweep.sh OUT MODEL.xml \
#           --range WOB=0:400e3:41 --range RPM=40:200:17 --analysis simulate --metric 'peak=max_abs(F_c)')
#   sbatch --dependency=afterok:$jid scripts/slurm_sweep.sh --merge OUT
#
# Shard K of N comes from Slurm's array variables: N = SLURM_ARRAY_TASK_COUNT and K = (ID - MIN) /
# STEP + 1 with ID = SLURM_ARRAY_TASK_ID, MIN = SLURM_ARRAY_TASK_MIN, STEP = SLURM_ARRAY_TASK_STEP
# (1 if unset), so --array=1-8, --array=0-7 and --array=10-24:2 all work; the array must be one
# evenly stepped range (not a list like 1,5,9). Threads per shard: SLURM_CPUS_PER_TASK (default 1).
# The CLI is $DRILLBOND if set, else `drillbond` on PATH. Every shard's rows also stream to
# OUT/sweep.shard-K-of-N.partial.csv; a failed shard can be rerun alone (sbatch --array=K ...
# needs the same N: set SLURM_ARRAY_TASK_COUNT/MIN by hand, or rerun the whole array).
# Docs: docs/distributed.md.
set -euo pipefail
drillbond="${DRILLBOND:-drillbond}"

if [ "${1:-}" = "--merge" ]; then
  out="${2:?usage: slurm_sweep.sh --merge OUT}"
  shopt -s nullglob
  shards=()
  for f in "$out"/sweep.shard-*-of-*.csv; do
    case "$f" in *.partial.csv) ;; *) shards+=("$f") ;; esac
  done
  [ "${#shards[@]}" -gt 0 ] || { echo "slurm_sweep.sh: no shard files in $out" >&2; exit 1; }
  log=$(mktemp)
  trap 'rm -f "$log"' EXIT
  "$drillbond" merge "${shards[@]}" -o "$out/sweep.csv" 2> "$log" || { cat "$log" >&2; exit 1; }
  cat "$log" >&2
  # merge writes what it has and warns about missing points; as the array's last step that is a failure.
  if grep -q "missing" "$log"; then echo "slurm_sweep.sh: the merged sweep is incomplete" >&2; exit 1; fi
  exit 0
fi

out="${1:?usage: slurm_sweep.sh OUT MODEL.xml [drillbond sweep options...] | --merge OUT}"
model="${2:?usage: slurm_sweep.sh OUT MODEL.xml [drillbond sweep options...]}"
shift 2
: "${SLURM_ARRAY_TASK_ID:?not in a Slurm job array (submit with sbatch --array=1-N)}"
: "${SLURM_ARRAY_TASK_COUNT:?SLURM_ARRAY_TASK_COUNT is not set}"
min="${SLURM_ARRAY_TASK_MIN:-1}"
step="${SLURM_ARRAY_TASK_STEP:-1}"
n="$SLURM_ARRAY_TASK_COUNT"
offset=$(( SLURM_ARRAY_TASK_ID - min ))
if [ "$offset" -lt 0 ] || [ $(( offset % step )) -ne 0 ] || [ $(( offset / step )) -ge "$n" ]; then
  echo "slurm_sweep.sh: task $SLURM_ARRAY_TASK_ID is not in an evenly stepped array of $n from $min (step $step)" >&2
  exit 2
fi
if [ -n "${SLURM_ARRAY_TASK_MAX:-}" ] && [ $(( min + (n - 1) * step )) -ne "$SLURM_ARRAY_TASK_MAX" ]; then
  echo "slurm_sweep.sh: the array is not one evenly stepped range ($n tasks from $min to $SLURM_ARRAY_TASK_MAX, step $step)" >&2
  exit 2
fi
k=$(( offset / step + 1 ))
exec "$drillbond" sweep "$model" --shard "$k/$n" -j "${SLURM_CPUS_PER_TASK:-1}" -o "$out" -q --no-plots "$@"
