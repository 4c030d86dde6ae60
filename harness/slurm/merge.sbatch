#!/bin/bash
# Merges the N shards of a sweep into OUT/rows.csv (and the map OUT/rows.png):
#     sbatch --dependency=afterok:ARRAY_JOB_ID --kill-on-invalid-dep=yes merge.sbatch SPEC N OUT
# Refuses (exit 1, naming the missing runs and their shards) unless every
# run of SPEC is in OUT/shard-*-of-N.csv exactly once.
#SBATCH --job-name=knee-sweep-merge
#SBATCH --cpus-per-task=1
#SBATCH --open-mode=append
set -euo pipefail

if [ $# -ne 3 ]; then
    echo "usage: sbatch merge.sbatch SPEC N OUT" >&2
    exit 2
fi
SPEC=$1
N=$2
OUT=$3
HARNESS=${HARNESS:-$OUT/stage/bin/harness}
[ -x "$HARNESS" ] || HARNESS=$(command -v harness)

"$HARNESS" sweep status "$OUT" --spec "$SPEC" || true
shopt -s nullglob
shards=("$OUT"/shard-*-of-"$N".csv)
[ ${#shards[@]} -gt 0 ] || { echo "no shard files OUT/shard-*-of-$N.csv in $OUT" >&2; exit 1; }
exec "$HARNESS" sweep merge "${shards[@]}" --spec "$SPEC" --out "$OUT/rows.csv"
