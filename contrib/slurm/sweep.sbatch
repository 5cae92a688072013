#!/bin/bash
# A landfish sweep as a Slurm job array, one shard per array task:
#
#   sbatch --array=0-15 contrib/slurm/sweep.sbatch SPEC OUT [sweep options…]
#
# Task I of N writes OUT/shard-I (`landfish sweep --shard I/N`), where I is
# SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN and N is
# SLURM_ARRAY_TASK_COUNT, so the array must be one contiguous range
# (0-15 or 1-16, not 0-15:2). SPEC is a built-in sweep or a spec file;
# options such as --engines pass through. A task that is requeued or
# submitted again continues its shard from its journal (--resume). When
# every task has ended, join the shards into OUT/merged:
#
#   sbatch --dependency=afterok:JOBID contrib/slurm/merge.sbatch OUT
#
# LANDFISH names the binary (default: `landfish` on PATH); each task uses
# its --cpus-per-task as threads.
#SBATCH --job-name=landfish-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=landfish-sweep-%A_%a.out
set -euo pipefail
usage="usage: sbatch --array=0-N sweep.sbatch SPEC OUT [landfish sweep options]"
spec=${1:?$usage}
out=${2:?$usage}
shift 2
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
    echo "sweep.sbatch: not an array task; $usage" >&2
    exit 2
fi
if [ "${SLURM_ARRAY_TASK_STEP:-1}" != 1 ]; then
    echo "sweep.sbatch: the array has a step of $SLURM_ARRAY_TASK_STEP; give one contiguous range" >&2
    exit 2
fi
index=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN))
count=$SLURM_ARRAY_TASK_COUNT
mkdir -p "$out"
exec "${LANDFISH:-landfish}" sweep --spec "$spec" --out "$out/shard-$index" \
    --shard "$index/$count" --resume --threads "${SLURM_CPUS_PER_TASK:-1}" "$@"
