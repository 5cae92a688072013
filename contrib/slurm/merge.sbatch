#!/bin/bash
# Joins the shards sweep.sbatch wrote under OUT into OUT/merged, the same
# cells.csv and cells.json one unsharded sweep writes; refuses missing,
# repeated or mismatched shards:
#
#   sbatch --dependency=afterok:JOBID contrib/slurm/merge.sbatch OUT
#
# LANDFISH names the binary (default: `landfish` on PATH).
#SBATCH --job-name=landfish-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=landfish-merge-%j.out
set -euo pipefail
out=${1:?usage: sbatch merge.sbatch OUT}
shopt -s nullglob
shards=("$out"/shard-*)
if [ ${#shards[@]} -eq 0 ]; then
    echo "merge.sbatch: no $out/shard-* directories" >&2
    exit 2
fi
exec "${LANDFISH:-landfish}" sweep merge "${shards[@]}" --out "$out/merged"
