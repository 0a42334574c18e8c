#!/usr/bin/env bash
# Byte-identity check for behaviour-preserving refactors: runs the README's and .ci/run's commands
# (and sharded runs merged) on small grids, hashes every file written and every stdout and stderr,
# and compares with tests/house/hashes.txt.
#
#   bash tests/house/hashes.sh            # compare (exit 1 and a diff on any change)
#   bash tests/house/hashes.sh --record   # rewrite hashes.txt (only on a commit known to be right)
#   CAPSIZE=/path/to/capsize bash tests/house/hashes.sh
#   KEEP=1 bash tests/house/hashes.sh     # keep the temporary folder of outputs to look at
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
list=$root/tests/house/hashes.txt
capsize=${CAPSIZE:-$root/target/release/capsize}
[ -x "$capsize" ] || { echo "no binary at $capsize: run cargo build --release" >&2; exit 2; }
export SOURCE_DATE_EPOCH=1700000000
tmp=$(mktemp -d /tmp/capsize-hashes.XXXXXX)
trap '[ -n "${KEEP:-}" ] || rm -rf "$tmp"' EXIT
cd "$root"

n=0
# run NAME ARGS...: one command, its stdout, stderr and exit code kept under $tmp/stdio/NAME.
run() {
    local name=$1 rc=0
    shift
    mkdir -p "$tmp/stdio"
    "$capsize" "$@" > "$tmp/stdio/$name.out" 2> "$tmp/stdio/$name.err" || rc=$?
    echo "$rc" > "$tmp/stdio/$name.rc"
    n=$((n + 1))
}
o=$tmp/out
s=ships
run assess-45 assess $s/coaster45.toml --grid 20 --duration 100 --out "$o/a" --quiet
run sweep-45 sweep $s/coaster45.toml --set bilge_keel.breadth_ratio=0,0.02 --heights 0:4:2 \
    --grid 20 --duration 100 --out "$o/s" --quiet
run check-45 check $s/coaster45.toml --baseline "$o/a/survivability.csv" --grid 20 --duration 100 --quiet
run check-45-ci check $s/coaster45.toml --baseline "$o/a/survivability.csv" --quiet
run criteria-52 criteria $s/coaster52.toml
run criteria-52-json criteria $s/coaster52.toml --json
run criteria-52-sgisc criteria $s/coaster52.toml --rules sgisc-dead-ship-l1
run criteria-45-kg criteria $s/coaster45.toml --set hull.kg_m=3.4
run coefficients-45 coefficients $s/coaster45.toml --roll-amplitude-deg 15
run coefficients-45-json coefficients $s/coaster45.toml --json
run basin-imo3 basin $s/imo3_exact.toml --height 1 --grid 20 --out "$o/b.csv"
run basin-imo3-json basin $s/imo3_exact.toml --height 1 --grid 20 --ship imo --json
run kg-limit-45 kg-limit $s/coaster45.toml
run kg-limit-45-json kg-limit $s/coaster45.toml --json --out "$o/k45"
run kg-limit-barge kg-limit $s/box_barge.toml --out "$o/k"
run diagram-52 diagram $s/coaster52.toml --frequency-ratios 0.8,1.0 --grid 20 --duration 100 --out "$o/d" --quiet
run simulate-52 simulate $s/coaster52.toml --height 2 --initial 10,0 --grid 16 --duration 100 --out "$o/sim" --quiet
run simulate-jonswap simulate $s/coaster52_jonswap.toml --height 3 --realisations 2 --grid 12 --duration 60 --out "$o/simj" --quiet
run assess-jonswap assess $s/coaster52_jonswap.toml --grid 16 --duration 60 --heights 0,1 --out "$o/j" --quiet
run polar-52 polar $s/coaster52.toml --headings 0:180:45 --speeds-kn 0,8 --grid 16 --duration 100 \
    --height-tolerance 0.2 --out "$o/p" --quiet
for sh in bash zsh fish; do run "completions-$sh" completions "$sh"; done
run man man
# Every command's flags and help text, short and long.
run help --help
for c in assess criteria coefficients basin sweep check kg-limit diagram simulate polar merge \
    completions man; do
    run "help-$c" "$c" --help
    run "help-$c-short" "$c" -h
done

# Sharded studies and their merges (tests/slurm/run.sh's studies, without Slurm).
sweep=(sweep $s/coaster45.toml --set bilge_keel.breadth_ratio=0,0.02,0.04 --heights 0:2:1 --grid 16 --duration 60 --quiet)
diagram=(diagram $s/coaster45.toml --frequency-ratios 0.8,1,1.2 --grid 16 --duration 60 --quiet)
sea=(assess $s/coaster52_jonswap.toml --grid 12 --duration 60 --heights 0,1,2 --set waves.realisations=3 --quiet)
kg=(kg-limit $s/box_barge.toml)
for study in sweep diagram sea kg; do
    declare -n args=$study
    shards=3
    [ "$study" = sea ] && shards=2
    for ((i = 0; i < shards; i++)); do
        run "$study-shard-$i" "${args[@]}" --shard "$i/$shards" --out "$o/parts-$study/shard-$i"
    done
    run "$study-merge" merge "$o/parts-$study"/shard-* --out "$o/merged-$study"
done

# A bad input: the error text and exit code are output too.
run assess-missing assess $s/no_such_ship.toml --out "$o/none" --quiet
run assess-barge assess $s/box_barge.toml --grid 12 --duration 60 --out "$o/barge" --quiet --prepared-by A --checked-by B
run criteria-barge criteria $s/box_barge.toml --json

# Hash every file written (paths relative to $tmp). Before hashing, the temporary path and the
# measured wall times (the only outputs that vary from run to run) are replaced by fixed words,
# and so is `results_sha256` of a spectral partial, which covers its per-case wall times.
find "$tmp/out" "$tmp/stdio" -type f ! -name '*.png' -exec sed -E -i \
    -e "s#$tmp#TMP#g" \
    -e 's/("(wall_s|wall_s_sum|run_time_s|seconds)": )[-+0-9.eE]+/\1T/g' \
    -e 's/("results_sha256": )"[0-9a-f]+"/\1"H"/g' \
    -e 's/ in [0-9.]+ s\b/ in T s/g' \
    -e 's/add up to [0-9.]+ s/add up to T s/g' \
    -e 's/time [-+0-9.eE]+ s on/time T s on/g' \
    -e 's/\([-+0-9.eE]+ point-steps\/s\)/(T point-steps\/s)/g' {} +
actual=$tmp/hashes.txt
(cd "$tmp" && find out stdio -type f -print0 | sort -z | xargs -0 sha256sum) > "$actual"
if [ "${1:-}" = --record ]; then
    cp "$actual" "$list"
    echo "recorded $(wc -l < "$list") hashes of $n commands in $list"
    exit 0
fi
if diff -u "$list" "$actual"; then
    echo "byte-identical: $(wc -l < "$list") files of $n commands"
else
    echo "outputs differ from $list (above: - recorded, + now); a change meant to alter them" >&2
    echo "records the new list with: bash tests/house/hashes.sh --record (and says so in its commit)" >&2
    exit 1
fi
