#!/bin/bash
# One shard of a sharded sweep per array task:
#     sbatch --array=0-15 sweep-array.sbatch SPEC N OUT
# SPEC: the staged spec (OUT/stage/spec.toml from `harness sweep stage`, or
# submit.sh), N: the shard count (task I runs shard I/N; a resubmission may
# list only some tasks, e.g. --array=3,7), OUT: the shared output folder.
# HARNESS names the harness binary (default: OUT/stage/bin/harness, else the
# one on PATH). The shard file appears only when the whole shard is done
# (temporary file + rename); a cancelled, failed or requeued task leaves at
# most its journal OUT/shard-I-of-N.csv.partial, whose finished runs the next
# attempt reuses (--resume) instead of running them again.
#SBATCH --job-name=knee-sweep
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail

if [ $# -ne 3 ]; then
    echo "usage: sbatch --array=LIST sweep-array.sbatch SPEC N OUT" >&2
    exit 2
fi
SPEC=$1
N=$2
OUT=$3
: "${SLURM_ARRAY_TASK_ID:?not an array task (submit with sbatch --array=...)}"
HARNESS=${HARNESS:-$OUT/stage/bin/harness}
[ -x "$HARNESS" ] || HARNESS=$(command -v harness)
# Each node unpacks the staged archive once into its own local cache.
export FMI_IMPORT_CACHE=${FMI_IMPORT_CACHE:-${TMPDIR:-/tmp}/fmi_import-$(id -u)}

echo "task $SLURM_ARRAY_JOB_ID[$SLURM_ARRAY_TASK_ID] on $(hostname): shard $SLURM_ARRAY_TASK_ID/$N of $SPEC"
exec "$HARNESS" sweep "$SPEC" --out "$OUT" --shard "$SLURM_ARRAY_TASK_ID/$N" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" --resume
