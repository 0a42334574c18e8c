#!/usr/bin/env bash
# One shard of a capsize study, run as one task of a Slurm job array.
#
#   sbatch --array=0-$((N-1)) shard.sbatch N PARTS CAPSIZE COMMAND SHIP [FLAGS...]
#
# Task I (= $SLURM_ARRAY_TASK_ID) runs
#   CAPSIZE COMMAND SHIP [FLAGS...] --shard I/N --out PARTS/shard-I --threads C --quiet
# where C is the task's --cpus-per-task. N is given explicitly (not read from the array size) so
# that a resubmission of a few failed tasks (`--array=3,7`) still runs shards of the same study.
# PARTS and CAPSIZE must be paths every compute node sees (a shared file system).
# After the array: merge.sbatch, submitted with `--dependency=afterok:ARRAY_JOB_ID`.
#SBATCH --job-name=capsize-shard
#SBATCH --cpus-per-task=2
#SBATCH --output=capsize-shard-%A_%a.out
set -euo pipefail
usage="usage: sbatch --array=0-\$((N-1)) shard.sbatch N PARTS CAPSIZE COMMAND SHIP [FLAGS...]"
if [ $# -lt 5 ]; then
    echo "$usage" >&2
    exit 1
fi
n=$1
parts=$2
shift 2
i=${SLURM_ARRAY_TASK_ID:-}
if [ -z "$i" ]; then
    echo "shard.sbatch: not running as a Slurm array task (\$SLURM_ARRAY_TASK_ID unset); $usage" >&2
    exit 1
fi
if ! [[ $n =~ ^[1-9][0-9]*$ ]] || [ "$i" -ge "$n" ]; then
    echo "shard.sbatch: array task $i does not fit $n shard(s): submit with --array=0-$((n - 1))" >&2
    exit 1
fi
mkdir -p "$parts"
exec "$@" --shard "$i/$n" --out "$parts/shard-$i" --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet
