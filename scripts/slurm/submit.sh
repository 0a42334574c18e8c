#!/usr/bin/env bash
# Submit a sharded capsize study to Slurm: a job array of N shards, then a merge job that runs
# only when every shard succeeded. Prints the two job ids (array, merge).
#
#   scripts/slurm/submit.sh N PARTS OUT CAPSIZE COMMAND SHIP [FLAGS...]
#   e.g. scripts/slurm/submit.sh 8 $PWD/parts $PWD/kg-study $PWD/capsize sweep ships/coaster45.toml \
#            --set hull.kg_m=2.9:3.5:0.05 --set bilge_keel.breadth_ratio=0,0.02,0.04
#
# Extra sbatch options (partition, account, time limit) go in $SBATCH_ARGS, e.g.
# SBATCH_ARGS="--partition=short --time=02:00:00".
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ $# -lt 6 ]; then
    echo "usage: $0 N PARTS OUT CAPSIZE COMMAND SHIP [FLAGS...]" >&2
    exit 1
fi
n=$1
parts=$2
out=$3
capsize=$4
shift 4
# shellcheck disable=SC2086 # SBATCH_ARGS is a list of options
array=$(sbatch --parsable ${SBATCH_ARGS:-} --array=0-$((n - 1)) \
    "$here/shard.sbatch" "$n" "$parts" "$capsize" "$@")
array=${array%%;*}
# shellcheck disable=SC2086
merge=$(sbatch --parsable ${SBATCH_ARGS:-} --dependency=afterok:"$array" --kill-on-invalid-dep=yes \
    "$here/merge.sbatch" "$n" "$parts" "$out" "$capsize")
merge=${merge%%;*}
echo "$array $merge"
