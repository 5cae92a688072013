#!/bin/bash
# The landfish calibration study as a Slurm job array, one shard per array
# task:
#
#   sbatch --array=0-15 contrib/slurm/calibrate.sbatch SET COUNT OUT [calibrate options…]
#
# Task I of N runs the seeds of SET (calibration or validation) whose index
# is I mod N (`landfish calibrate --shard I/N`), appending each finished
# scenario to OUT/records-I-of-N.jsonl, where I is SLURM_ARRAY_TASK_ID −
# SLURM_ARRAY_TASK_MIN and N is SLURM_ARRAY_TASK_COUNT, so the array must
# be one contiguous range. A task that is requeued or submitted again skips
# the seeds its journal holds. Every task rewrites OUT/calibration.json and
# OUT/calibration.md from whatever shards OUT holds; when every task has
# ended, the summary of the whole study is
#
#   landfish calibrate --set SET --summarize --out OUT
#
# LANDFISH names the binary (default: `landfish` on PATH); each task uses
# its --cpus-per-task as threads (RAYON_NUM_THREADS).
#SBATCH --job-name=landfish-calibrate
#SBATCH --cpus-per-task=1
#SBATCH --output=landfish-calibrate-%A_%a.out
set -euo pipefail
usage="usage: sbatch --array=0-N calibrate.sbatch SET COUNT OUT [landfish calibrate options]"
set_name=${1:?$usage}
count=${2:?$usage}
out=${3:?$usage}
shift 3
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
    echo "calibrate.sbatch: not an array task; $usage" >&2
    exit 2
fi
if [ "${SLURM_ARRAY_TASK_STEP:-1}" != 1 ]; then
    echo "calibrate.sbatch: the array has a step of $SLURM_ARRAY_TASK_STEP; give one contiguous range" >&2
    exit 2
fi
index=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN))
shards=$SLURM_ARRAY_TASK_COUNT
mkdir -p "$out"
RAYON_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}" exec "${LANDFISH:-landfish}" calibrate \
    --set "$set_name" --count "$count" --out "$out" --shard "$index/$shards" "$@"
