#!/bin/bash
# Submits a sharded sweep to Slurm: stages the spec, its system (.ssp, with
# its FMUs) and the harness binary once into OUT/stage/, submits one array
# task per shard that is not complete yet, and the merge after them
# (--dependency=afterok). Run it again after a failed or cancelled task: it
# resubmits only the shards with missing runs (a task resumes from its
# journal), and the merge again.
#     harness/slurm/submit.sh SPEC N OUT [SBATCH OPTION...]
# e.g. harness/slurm/submit.sh harness/sweeps/effort-friction-cosim.toml 16 \
#          /shared/$USER/effort-friction --partition=short --time=00:30:00
# Prints the array and merge job ids (`array JOBID`, `merge JOBID`). HARNESS
# names the binary to stage (default: the harness on PATH); the sbatch
# options go to both jobs.
set -euo pipefail

if [ $# -lt 3 ]; then
    echo "usage: $0 SPEC N OUT [SBATCH OPTION...]" >&2
    exit 2
fi
SPEC=$1
N=$2
OUT=$3
shift 3
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
HARNESS=${HARNESS:-$(command -v harness || true)}
[ -n "$HARNESS" ] && [ -x "$HARNESS" ] || { echo "$0: set HARNESS to the harness binary (none on PATH)" >&2; exit 2; }
case "$N" in '' | *[!0-9]* | 0) echo "$0: N = '$N' must be a positive integer" >&2; exit 2 ;; esac

mkdir -p "$OUT/logs"
OUT=$(cd "$OUT" && pwd)
STAGE="$OUT/stage"
if [ -f "$STAGE/spec.toml" ]; then
    echo "reusing the staged inputs in $STAGE"
else
    mkdir -p "$STAGE/bin"
    cp "$HARNESS" "$STAGE/bin/.harness.tmp" && mv "$STAGE/bin/.harness.tmp" "$STAGE/bin/harness"
    "$STAGE/bin/harness" sweep stage "$SPEC" --to "$STAGE" >/dev/null
    echo "staged $SPEC, its system and the harness binary in $STAGE"
fi
H="$STAGE/bin/harness"
STAGED="$STAGE/spec.toml"

todo=$("$H" sweep status "$OUT" --spec "$STAGED" --missing-shards "$N")
common=(--parsable --export=ALL,HARNESS="$H" --chdir="$OUT" "$@")
if [ -n "$todo" ]; then
    array=$(sbatch "${common[@]}" --array="$todo" --output="$OUT/logs/%x-%A_%a.out" \
        "$here/sweep-array.sbatch" "$STAGED" "$N" "$OUT")
    array=${array%%;*}
    echo "array $array"
    dep=(--dependency=afterok:"$array" --kill-on-invalid-dep=yes)
else
    echo "every shard is complete"
    dep=()
fi
merge=$(sbatch "${common[@]}" "${dep[@]}" --output="$OUT/logs/%x-%j.out" \
    "$here/merge.sbatch" "$STAGED" "$N" "$OUT")
echo "merge ${merge%%;*}"
