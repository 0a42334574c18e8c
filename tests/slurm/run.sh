#!/usr/bin/env bash
# The sharded study on a real Slurm cluster: installs Slurm and munge from the system packages,
# starts a one-node cluster on localhost (munged, slurmctld, slurmd; every file in a temporary
# directory), submits a small sweep and a small capsize diagram, each as a job array with
# scripts/slurm/submit.sh, waits for the dependent merge jobs, and compares the merged outputs
# with the unsharded runs byte for byte.
# Every daemon it started is stopped on exit (trap). Skips, with a message saying why, when the
# machine cannot run it (not root, no apt-get, packages not installable).
#
#   bash tests/slurm/run.sh            # uses target/release/capsize (built if missing)
#   CAPSIZE=/path/to/capsize bash tests/slurm/run.sh
#
# Bounded in time: each wait has a limit (LIMIT_S for the jobs, default 120 s).
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
limit_s=${LIMIT_S:-120}

skip() {
    echo "slurm test SKIPPED: $*"
    echo "slurm: 0 passed, 0 failed, 1 skipped"
    exit 0
}
fail() {
    echo "slurm test FAILED: $*" >&2
    echo "slurm: 0 passed, 1 failed"
    exit 1
}

[ "$(id -u)" = 0 ] || skip "needs root to start slurmctld and slurmd (running as uid $(id -u))"
if ! command -v slurmctld > /dev/null || ! command -v slurmd > /dev/null \
    || ! command -v sbatch > /dev/null || ! command -v munged > /dev/null; then
    command -v apt-get > /dev/null || skip "Slurm is not installed and there is no apt-get to install it"
    echo "== installing slurmctld, slurmd, slurm-client and munge from the system packages"
    apt_log=$(mktemp)
    if ! { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
        --no-install-recommends slurmctld slurmd slurm-client munge; } > "$apt_log" 2>&1; then
        tail -n 5 "$apt_log"
        rm -f "$apt_log"
        skip "apt-get could not install slurmctld, slurmd, slurm-client and munge"
    fi
    rm -f "$apt_log"
fi

capsize=${CAPSIZE:-$root/target/release/capsize}
if [ ! -x "$capsize" ]; then
    cargo build --release --quiet
fi
capsize=$(cd "$(dirname "$capsize")" && pwd)/$(basename "$capsize")

tmp=$(mktemp -d /tmp/capsize-slurm.XXXXXX)
chmod 755 "$tmp"
export SLURM_CONF=$tmp/slurm.conf
# report.html records when it was written: one fixed time, so that merged and unsharded reports
# can be compared byte for byte.
export SOURCE_DATE_EPOCH=1797638400
munge_socket=$tmp/munge/munge.socket
jobs=""

cleanup() {
    local status=$?
    set +e
    if [ -f "$SLURM_CONF" ]; then
        if [ -n "$jobs" ]; then
            # shellcheck disable=SC2086 # a list of job ids
            scancel $jobs 2> /dev/null
            for _ in $(seq 50); do
                [ -z "$(squeue -h 2> /dev/null)" ] && break
                sleep 0.2
            done
        fi
        scontrol shutdown > /dev/null 2>&1
    fi
    # scontrol shutdown stops both daemons; wait for them, then make sure.
    for pidfile in "$tmp/slurmctld.pid" "$tmp/slurmd.pid" "$tmp/munge/munged.pid"; do
        [ -f "$pidfile" ] || continue
        pid=$(cat "$pidfile")
        if [ "$pidfile" = "$tmp/munge/munged.pid" ]; then
            munged --stop --socket="$munge_socket" > /dev/null 2>&1
        fi
        for _ in $(seq 50); do
            kill -0 "$pid" 2> /dev/null || break
            sleep 0.1
        done
        if kill -0 "$pid" 2> /dev/null; then
            kill -KILL "$pid" 2> /dev/null
        fi
    done
    if [ "$status" != 0 ]; then
        for log in "$tmp"/log/*.log; do
            [ -f "$log" ] || continue
            echo "--- $log (last lines)"
            tail -n 15 "$log"
        done
        for out in "$tmp"/work/*.out; do
            [ -f "$out" ] || continue
            echo "--- $out"
            cat "$out"
        done
    fi
    rm -rf "$tmp"
    exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# A free TCP port on 127.0.0.1, from a range that nothing standard uses.
free_port() {
    local p
    for _ in $(seq 50); do
        p=$((20000 + RANDOM % 20000))
        if ! (: < "/dev/tcp/127.0.0.1/$p") 2> /dev/null; then
            echo "$p"
            return
        fi
    done
    fail "no free TCP port found on 127.0.0.1"
}

echo "== starting munged, slurmctld and slurmd in $tmp"
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/log" "$tmp/work"
chmod 711 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 600 "$tmp/munge/munge.key"
munged --force --key-file="$tmp/munge/munge.key" --socket="$munge_socket" \
    --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/log/munged.log" \
    --seed-file="$tmp/munge/munged.seed"

ctld_port=$(free_port)
slurmd_port=$(free_port)
[ "$ctld_port" != "$slurmd_port" ] || slurmd_port=$((ctld_port + 1))
# The node as slurmd sees this machine, renamed localhost.
node=$(slurmd -C | head -n 1 | sed -e 's/^NodeName=[^ ]*/NodeName=localhost NodeAddr=127.0.0.1/')
cat > "$SLURM_CONF" << CONF
ClusterName=capsizetest
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$munge_socket
CredType=cred/munge
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
MailProg=/bin/true
$node State=UNKNOWN
PartitionName=capsize Nodes=localhost Default=YES MaxTime=10 State=UP
CONF
slurmctld
for _ in $(seq 100); do
    scontrol ping 2> /dev/null | grep -q UP && break
    sleep 0.2
done
scontrol ping | grep -q UP || fail "slurmctld did not answer within 20 s"
slurmd -N localhost
for _ in $(seq 100); do
    [ "$(sinfo -h -n localhost -o %T 2> /dev/null)" = idle ] && break
    sleep 0.2
done
state=$(sinfo -h -n localhost -o %T)
[ "$state" = idle ] || fail "node localhost is '$state', not idle, 20 s after slurmd started"
sinfo

# The studies: a sweep of 3 cases and a diagram of 3 periods, each run as 3 shards, a spectral
# assessment of 2 heights x 3 realisations (and the regular-wave comparison) as 2 shards, and
# the same studies unsharded.
work=$tmp/work
cd "$work"
study=(sweep "$root/ships/coaster45.toml" --set bilge_keel.breadth_ratio=0,0.02,0.04
    --heights 0:2:1 --grid 16 --duration 60)
diagram=(diagram "$root/ships/coaster45.toml" --frequency-ratios 0.8,1,1.2 --grid 16 --duration 60)
sea=(assess "$root/ships/coaster52_jonswap.toml" --grid 12 --duration 60 --heights 0,1,2
    --set waves.realisations=3)
n=3
echo "== sbatch: a job array of $n shards and a dependent merge, for a sweep and for a diagram; 2 shards for a spectral assessment"
ids=$(SBATCH_ARGS="--cpus-per-task=1" "$root/scripts/slurm/submit.sh" "$n" "$work/parts" \
    "$work/merged" "$capsize" "${study[@]}")
read -r array merge <<< "$ids"
jobs="$array $merge"
ids=$(SBATCH_ARGS="--cpus-per-task=1" "$root/scripts/slurm/submit.sh" "$n" "$work/parts-diagram" \
    "$work/merged-diagram" "$capsize" "${diagram[@]}")
read -r array_d merge_d <<< "$ids"
jobs="$jobs $array_d $merge_d"
ids=$(SBATCH_ARGS="--cpus-per-task=1" "$root/scripts/slurm/submit.sh" 2 "$work/parts-sea" \
    "$work/merged-sea" "$capsize" "${sea[@]}")
read -r array_s merge_s <<< "$ids"
jobs="$jobs $array_s $merge_s"
echo "sweep: array job $array, merge job $merge; diagram: array job $array_d, merge job $merge_d; spectral assess: array job $array_s, merge job $merge_s"

"$capsize" "${study[@]}" --out "$work/whole" --quiet > /dev/null
"$capsize" "${diagram[@]}" --out "$work/whole-diagram" --quiet > /dev/null
"$capsize" "${sea[@]}" --out "$work/whole-sea" --quiet > /dev/null 2>&1

job_state() {
    scontrol show job -o "$1" 2> /dev/null | grep -o 'JobState=[A-Z_]*' | head -n 1 | cut -d= -f2
}
deadline=$((SECONDS + limit_s))
for job in "$merge" "$merge_d" "$merge_s"; do
    while :; do
        state=$(job_state "$job")
        case "$state" in
        COMPLETED) break ;;
        FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | BOOT_FAIL | DEADLINE)
            squeue
            fail "merge job $job ended $state" ;;
        esac
        [ $SECONDS -lt $deadline ] || { squeue; fail "merge job $job still '$state' after $limit_s s"; }
        sleep 1
    done
    echo "merge job $job completed after $((SECONDS - deadline + limit_s)) s"
done

for i in $(seq 0 $((n - 1))); do
    [ -f "$work/parts/shard-$i/partial.json" ] || fail "sweep shard $i wrote no partial.json"
    [ -f "$work/parts-diagram/shard-$i/partial.json" ] || fail "diagram shard $i wrote no partial.json"
done
for f in sweep.csv sweep_limits.csv summary.json sweep.png; do
    cmp "$work/whole/$f" "$work/merged/$f" || fail "$f of the merged job array differs from the unsharded sweep"
done
for f in diagram.csv diagram.png summary.json; do
    cmp "$work/whole-diagram/$f" "$work/merged-diagram/$f" || fail "$f of the merged job array differs from the unsharded diagram"
done
for i in 0 1; do
    [ -f "$work/parts-sea/shard-$i/partial.json" ] || fail "spectral assess shard $i wrote no partial.json"
done
sea_files=0
for path in "$work/whole-sea"/*; do
    f=$(basename "$path")
    [ "$f" = timings.json ] && continue
    cmp "$path" "$work/merged-sea/$f" || fail "$f of the merged job array differs from the unsharded spectral assess"
    sea_files=$((sea_files + 1))
done
[ "$sea_files" -ge 12 ] || fail "the unsharded spectral assess wrote only $sea_files files"
echo "slurm test passed: $n shards on Slurm, merged, byte-identical to the unsharded sweep (sweep.csv, sweep_limits.csv, summary.json, sweep.png), diagram (diagram.csv, diagram.png, summary.json) and spectral assess ($sea_files files: CSVs, summary.json, pictures, report.html)"
echo "slurm: 1 passed, 0 failed"
