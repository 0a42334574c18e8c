#!/usr/bin/env bash
# Merge the partial results of a capsize job array into the output the unsharded command writes.
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID --kill-on-invalid-dep=yes merge.sbatch N PARTS OUT CAPSIZE
#
# Runs `CAPSIZE merge PARTS/shard-0 ... PARTS/shard-(N-1) --out OUT`. Every shard directory is
# named, so a missing one is reported by name; `afterok` starts the merge only when every task of
# the array succeeded, and `--kill-on-invalid-dep=yes` cancels it when one failed.
#SBATCH --job-name=capsize-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=capsize-merge-%j.out
set -euo pipefail
if [ $# -ne 4 ]; then
    echo "usage: sbatch --dependency=afterok:ARRAY_JOB_ID merge.sbatch N PARTS OUT CAPSIZE" >&2
    exit 1
fi
n=$1
parts=$2
out=$3
capsize=$4
dirs=()
for ((i = 0; i < n; i++)); do
    dirs+=("$parts/shard-$i")
done
exec "$capsize" merge "${dirs[@]}" --out "$out"
