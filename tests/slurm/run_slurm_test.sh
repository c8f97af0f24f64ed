#!/usr/bin/env bash
# A real Slurm on this machine: starts munged, slurmctld and slurmd (Debian's packages, scripts/setup.sh)
# as root with a configuration generated into a temporary folder, submits tests/data/tiny_sweep.yaml as a
# 3-task job array plus the dependent merge (scripts/slurm/submit_sweep.sh), waits (bounded), and checks
#  - every array task and the merge job completed,
#  - the merged index is complete and equals a local unsharded sweep's (statuses, files, counts),
#  - every library equals the local sweep's (h5diff --exclude-path /provenance).
# Stops the daemons it started by their process ids on any exit.
# Usage (as root): bash tests/slurm/run_slurm_test.sh [BUILD_DIR (default build)]   ~1-2 min
set -euo pipefail
cd "$(dirname "$0")/../.."
root="$(pwd)"
build="$(realpath "${1:-build}")"
factory="$build/factory/lattice-factory"
timeout_s="${G2T_SLURM_TIMEOUT:-240}"
if [ "$(id -u)" -ne 0 ]; then
  # As setup.sh does: root through sudo when it needs no password, else a clear error.
  if command -v sudo > /dev/null && sudo -n true 2> /dev/null; then exec sudo -n -E bash "$0" "$build"; fi
  echo "slurm test: must run as root (it starts munged, slurmctld, slurmd)" >&2
  exit 2
fi
[ -x "$factory" ] || { echo "slurm test: no $factory (build first)" >&2; exit 2; }
for b in munged slurmctld slurmd sbatch squeue scontrol sinfo h5diff; do
  command -v "$b" > /dev/null || { echo "slurm test: $b not installed (bash scripts/setup.sh)" >&2; exit 2; }
done

tmp="$(mktemp -d /tmp/g2t-slurm.XXXXXX)"
chmod 755 "$tmp"
pids=()
cleanup() {
  local rc=$?
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$p" 2> /dev/null || true
  done
  if [ "$rc" -ne 0 ]; then
    echo "slurm test: FAILED (rc $rc); logs:" >&2
    for f in "$tmp"/log/* "$tmp"/out/slurm/*; do [ -f "$f" ] && { echo "== $f" >&2; tail -n 30 "$f" >&2; }; done
  fi
  rm -rf "$tmp"
  exit "$rc"
}
trap cleanup EXIT

# Free TCP ports for slurmctld and slurmd (so a system Slurm, if any, is not disturbed).
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
node="$(hostname -s)"
cpus="$(nproc)"
mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024 ))
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/log" "$tmp/munge"

# munge: a fresh key, its own socket.
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 700 "$tmp/munge"
chmod 400 "$tmp/munge/munge.key"
munged -F -f --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.sock" --pid-file="$tmp/munge/munged.pid" \
  --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/munged.seed" > "$tmp/log/munged.stdout" 2>&1 &
pids+=($!)

cat > "$tmp/slurm.conf" <<CONF
ClusterName=g2ttest
SlurmctldHost=${node}(127.0.0.1)
SlurmctldPort=${ctld_port}
SlurmdPort=${slurmd_port}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=${tmp}/munge/munge.sock
StateSaveLocation=${tmp}/state
SlurmdSpoolDir=${tmp}/spool
SlurmctldPidFile=${tmp}/slurmctld.pid
SlurmdPidFile=${tmp}/slurmd.pid
SlurmctldLogFile=${tmp}/log/slurmctld.log
SlurmdLogFile=${tmp}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MinJobAge=600
NodeName=${node} NodeAddr=127.0.0.1 CPUs=${cpus} RealMemory=${mem_mb} State=UNKNOWN
PartitionName=test Nodes=${node} Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"

for _ in $(seq 50); do [ -S "$tmp/munge/munge.sock" ] && break; sleep 0.1; done
[ -S "$tmp/munge/munge.sock" ] || { echo "slurm test: munged did not start" >&2; exit 1; }
slurmctld -D -i -f "$SLURM_CONF" > "$tmp/log/slurmctld.stdout" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$node" > "$tmp/log/slurmd.stdout" 2>&1 &
pids+=($!)

t0=$(date +%s)
elapsed() { echo $(( $(date +%s) - t0 )); }
until [ "$(sinfo -h -n "$node" -o %T 2> /dev/null | head -n1)" = "idle" ]; do
  [ "$(elapsed)" -lt 60 ] || { echo "slurm test: the node did not become idle in 60 s" >&2; sinfo >&2 || true; exit 1; }
  sleep 1
done
echo "slurm test: single-node Slurm up in $(elapsed) s (node $node, $cpus CPUs)"

# The sharded sweep on Slurm: 3 array tasks of 1 CPU each, then the merge.
ids=$(G2T_FACTORY="$factory" G2T_CPUS=1 G2T_MEM=1G G2T_TIME=00:10:00 \
  bash scripts/slurm/submit_sweep.sh tests/data/tiny_sweep.yaml "$tmp/out" 3)
echo "slurm test: submitted: $ids"
array=$(echo "$ids" | awk '{print $2}')
merge=$(echo "$ids" | awk '{print $4}')

# Meanwhile the same sweep locally, unsharded (exit 3: the sweep's impossible point).
rc=0
"$factory" sweep tests/data/tiny_sweep.yaml -o "$tmp/local" -j 2 > "$tmp/log/local.out" 2>&1 || rc=$?
[ "$rc" -eq 0 ] || [ "$rc" -eq 3 ] || { echo "slurm test: the local sweep failed (rc $rc)" >&2; cat "$tmp/log/local.out" >&2; exit 1; }

state_of() { scontrol -o show job "$1" 2> /dev/null | grep -o 'JobState=[A-Z_]*' | sort -u | tr '\n' ' '; }
while :; do
  s=$(state_of "$merge")
  case "$s" in
    *COMPLETED*) break ;;
    *FAILED*|*CANCELLED*|*TIMEOUT*|*NODE_FAIL*|*OUT_OF_MEMORY*)
      echo "slurm test: merge job $merge ended: $s (array: $(state_of "$array"))" >&2; exit 1 ;;
  esac
  [ "$(elapsed)" -lt "$timeout_s" ] || { echo "slurm test: timeout after ${timeout_s} s (merge: $s, array: $(state_of "$array"))" >&2; squeue >&2 || true; exit 1; }
  sleep 2
done
array_states=$(state_of "$array")
[ "$array_states" = "JobState=COMPLETED " ] || { echo "slurm test: array tasks: $array_states" >&2; exit 1; }
echo "slurm test: array $array and merge $merge completed in $(elapsed) s"

# The index: complete, the local one's rows (without build times).
for k in 0 1 2; do [ -f "$tmp/out/index.d/shard-$k-of-3.json" ] || { echo "slurm test: no partial index of shard $k" >&2; exit 1; }; done
python3 - "$tmp/out/index.json" "$tmp/local/index.json" <<'PY'
import json, sys
got, want = (json.load(open(p)) for p in sys.argv[1:3])
strip = lambda rows: [{k: v for k, v in r.items() if k != "build_time_s"} for r in rows]
assert [r["point"] for r in got] == list(range(len(want))), "index incomplete: points %s" % [r["point"] for r in got]
assert strip(got) == strip(want), "index differs from the local sweep's:\n%s\n%s" % (strip(got), strip(want))
print("slurm test: index complete, %d points, equal to the local sweep's" % len(got))
PY
[ "$(wc -l < "$tmp/out/index.csv")" -eq "$(wc -l < "$tmp/local/index.csv")" ] || { echo "slurm test: index.csv row counts differ" >&2; exit 1; }

# The libraries: the same content apart from /provenance (h5diff exits 1 on a difference; it only notes
# empty datasets, e.g. a tiny library's /primitives/replaced_by, as "not comparable").
n=0
for f in "$tmp"/local/*.h5; do
  b="$(basename "$f")"
  [ -f "$tmp/out/$b" ] || { echo "slurm test: $b missing from the Slurm sweep" >&2; exit 1; }
  h5diff --exclude-path /provenance "$f" "$tmp/out/$b" > "$tmp/log/h5diff.out" 2>&1 ||
    { cat "$tmp/log/h5diff.out" >&2; echo "slurm test: $b differs from the local build" >&2; exit 1; }
  n=$((n + 1))
done
# The comparison can fail: two different libraries of the sweep do differ.
set -- "$tmp"/local/*.h5
if h5diff -q --exclude-path /provenance "$1" "$tmp/out/$(basename "$2")" > /dev/null 2>&1; then
  echo "slurm test: h5diff finds no difference between two different libraries" >&2
  exit 1
fi
[ "$n" -ge 2 ] || { echo "slurm test: only $n libraries compared" >&2; exit 1; }
[ "$(ls "$tmp"/out/*.h5 | wc -l)" -eq "$n" ] || { echo "slurm test: the Slurm sweep has extra libraries" >&2; exit 1; }
echo "slurm test: PASSED ($n libraries equal to the local sweep's, $(elapsed) s)"
