#!/usr/bin/env bash
# Fleet-sweep benchmark (issue 14): the sweep of configs/sweeps/fleet.yaml (12 libraries)
#   1. unsharded with 1 and with 2 workers (fresh output folders), beside the machine's compute-loop
#      ceiling for 2 processes (factory_speedup's pure RK4 loop; the best a 2-worker sweep can reach);
#   2. sharded: 2 shards as 2 processes at once (1 worker each) into one folder + `lattice-factory index`,
#      against the unsharded 2-worker run; the merged libraries are checked equal to the unsharded ones
#      (h5diff --exclude-path /provenance).
# Prints a Markdown table on stdout. Separate from scripts/run_bench.sh because it takes long: three
# full sweeps of 12 paper-sized libraries (~10 min of both cores each on a quiet machine).
#   bash bench/factory/fleet_sweep.sh [BUILD_DIR (default build)]
# Knobs: G2T_FLEET_SWEEP (default configs/sweeps/fleet.yaml; tests/data/tiny_sweep.yaml for a quick try),
#        G2T_FLEET_VEHICLES (space-separated vehicle file stems, e.g. "paper_truck": run only the sweep's
#          points with these vehicles - a subset sweep file is written into the scratch folder; the report
#          then states the subset and scales its times by points_all / points_run as an estimate),
#        G2T_FLEET_OUT (scratch folder, kept; default a temporary one, removed at the end).
set -euo pipefail
cd "$(dirname "$0")/../.."
build="$(realpath "${1:-build}")"
factory="$build/factory/lattice-factory"
speedup="$build/bench/factory/factory_speedup"
sweep="${G2T_FLEET_SWEEP:-configs/sweeps/fleet.yaml}"
[ -x "$factory" ] && [ -x "$speedup" ] || { echo "fleet_sweep: build lattice-factory and factory_speedup first" >&2; exit 2; }
if [ -n "${G2T_FLEET_OUT:-}" ]; then
  scratch="$G2T_FLEET_OUT"  # kept, for inspecting the libraries
  mkdir -p "$scratch"
else
  scratch="$(mktemp -d /tmp/g2t-fleet-bench.XXXXXX)"
  trap 'rm -rf "$scratch"' EXIT
fi
load_start="$(cut -d' ' -f1-3 /proc/loadavg)"

# A subset: the same sweep file with only the chosen vehicles, its relative paths made absolute.
points_factor=1
if [ -n "${G2T_FLEET_VEHICLES:-}" ]; then
  src="$(realpath "$sweep")"
  sub="$scratch/subset.yaml"
  points_factor=$(python3 - "$src" "$sub" $G2T_FLEET_VEHICLES <<'PY'
import os, re, sys
src, dst, keep = sys.argv[1], sys.argv[2], sys.argv[3:]
here = os.path.dirname(src)
out, found, total = [], [], 0
for line in open(src):
    m = re.match(r'^(\s*vehicles:\s*)\[(.*)\](.*)$', line)
    if m:
        items = [v.strip() for v in m.group(2).split(',') if v.strip()]
        total = len(items)
        found = [v for v in items if os.path.splitext(os.path.basename(v))[0] in keep]
        if len(found) != len(keep):
            sys.exit("fleet_sweep: G2T_FLEET_VEHICLES %s: not all in %s (%s)" % (keep, src, items))
        line = m.group(1) + '[' + ', '.join(os.path.normpath(os.path.join(here, v)) for v in found) + ']' + m.group(3) + '\n'
    else:
        line = re.sub(r'^(\s*base:\s*)(\S+)', lambda k: k.group(1) + os.path.normpath(os.path.join(here, k.group(2))), line)
    out.append(line)
if not found:
    sys.exit("fleet_sweep: %s has no one-line 'vehicles: [...]' list to take a subset of" % src)
open(dst, 'w').writelines(out)
print('%g' % (total / len(found)))
PY
)
  sweep="$sub"
fi

now() { date +%s.%N; }
calc() { awk "BEGIN { printf \"%.4f\", $1 }"; }
# A sweep exits 3 when some of its points fail in a reported way (tiny_sweep.yaml has one on purpose).
run() { local rc=0; "$@" > /dev/null 2>> "$scratch/log" || rc=$?; [ "$rc" -eq 0 ] || [ "$rc" -eq 3 ] || { tail "$scratch/log" >&2; exit 1; }; }

t=$(now); run "$factory" sweep "$sweep" -o "$scratch/w1" -j 1; w1=$(calc "$(now) - $t")
echo "fleet_sweep: 1 worker $w1 s (load $(cut -d' ' -f1-3 /proc/loadavg))" >&2
t=$(now); run "$factory" sweep "$sweep" -o "$scratch/w2" -j 2; w2=$(calc "$(now) - $t")
echo "fleet_sweep: 2 workers $w2 s (load $(cut -d' ' -f1-3 /proc/loadavg))" >&2
t=$(now)
run "$factory" sweep "$sweep" -o "$scratch/sh" -j 1 --shard 0/2 &
p0=$!
run "$factory" sweep "$sweep" -o "$scratch/sh" -j 1 --shard 1/2 &
p1=$!
wait "$p0"
wait "$p1"
"$factory" index "$scratch/sh" > /dev/null
ws=$(calc "$(now) - $t")
echo "fleet_sweep: 2 shards $ws s (load $(cut -d' ' -f1-3 /proc/loadavg))" >&2
same=0
for f in "$scratch"/w2/*.h5; do
  h5diff -q --exclude-path /provenance "$f" "$scratch/sh/$(basename "$f")" > /dev/null 2>&1 || { echo "fleet_sweep: $(basename "$f") differs" >&2; exit 1; }
  same=$((same + 1))
done
# The ceiling: factory_speedup's compute loop in 1 and 2 processes (its tiny build is a few seconds).
ceiling=$("$speedup" --config tests/data/tiny_factory.yaml --workers 2 --repeats 1 2> /dev/null |
  awk -F'|' '/pure compute loop/ {gsub(/[ x]/, "", $5); print $5}')
libs=$(ls "$scratch"/w2/*.h5 | wc -l)
printf '## Fleet sweep (%s%s, %d libraries; load average at start %s, at end %s)\n\n' \
  "${G2T_FLEET_SWEEP:-configs/sweeps/fleet.yaml}" "${G2T_FLEET_VEHICLES:+, vehicles $G2T_FLEET_VEHICLES only}" "$libs" \
  "$load_start" "$(cut -d' ' -f1-3 /proc/loadavg)"
printf '| run | wall s | speed-up vs 1 worker |\n| --- | --- | --- |\n'
printf '| unsharded, 1 worker | %.1f | 1.00x |\n' "$w1"
printf '| unsharded, 2 workers | %.1f | %.2fx |\n' "$w2" "$(calc "$w1 / $w2")"
printf '| 2 shards as 2 processes (1 worker each) + merge | %.1f | %.2fx |\n' "$ws" "$(calc "$w1 / $ws")"
printf '| compute-loop ceiling, 2 processes | | %sx |\n\n' "${ceiling:-n/a}"
printf 'Sharded / unsharded (2 workers) wall: %.2f; %d merged libraries equal to the unsharded ones.\n' \
  "$(calc "$ws / $w2")" "$same"
if [ "$points_factor" != 1 ]; then
  printf 'Estimate for the whole sweep (times x %s, the ratio of its vehicles to those run; assumes the vehicles cost alike): 1 worker %.0f s, 2 workers %.0f s, 2 shards %.0f s.\n' \
    "$points_factor" "$(calc "$w1 * $points_factor")" "$(calc "$w2 * $points_factor")" "$(calc "$ws * $points_factor")"
fi
