#!/usr/bin/env bash
# Process start to first plan, and peak resident memory, of lattice-plan on the paper scenarios (issue 12):
#   bash bench/runtime/startup_memory.sh BUILD_DIR LIBRARY [RUNS]
# Each scenario is planned RUNS (default 5) times as a fresh process (no --json/--svg), twice over: the
# lattice plan only (--no-refine: the first plan) and the command as a user runs it (refinement on, the
# default; the refinement's own solve time is issue 11's figure). The table gives the median wall time
# from exec to exit (GNU time; the plan is the last thing the process does), the median CPU time (user +
# system: the figure to compare on a loaded machine) and the median peak RSS. The library file is in the
# page cache after the first run (no root to drop caches), so "cold" here means a fresh process, not a
# cold disk.
set -euo pipefail
build="$1"
library="$2"
runs="${3:-5}"
plan="$build/runtime/apps/lattice-plan"
[ -x "$plan" ] || { echo "startup_memory: $plan not built" >&2; exit 1; }
command -v /usr/bin/time >/dev/null || { echo "startup_memory: GNU time (/usr/bin/time) missing: apt-get install time" >&2; exit 1; }
cd "$(dirname "$0")/../.."
med() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
echo "## lattice-plan: process start to first plan, peak memory (median of $runs fresh processes)"
echo
echo "| scenario | mode | wall, ms | CPU, ms | peak RSS, MiB | lattice-plan's own line |"
echo "|---|---|---|---|---|---|"
for mode in --no-refine refine; do
  for s in open_area reverse_parking parking_lot; do
    walls=() cpus=() rss=() line=""
    args=(--library "$library" "configs/scenarios/$s.scenario.yaml")
    [ "$mode" = --no-refine ] && args=(--no-refine "${args[@]}")
    for _ in $(seq "$runs"); do
      out="$( { /usr/bin/time -f '%e %U %S %M' "$plan" "${args[@]}" >/tmp/startup_memory.$$ ; } 2>&1 | tail -1)"
      line="$(head -1 /tmp/startup_memory.$$)"
      walls+=("$(awk '{printf "%.0f", $1 * 1000}' <<<"$out")")
      cpus+=("$(awk '{printf "%.0f", ($2 + $3) * 1000}' <<<"$out")")
      rss+=("$(awk '{printf "%.1f", $4 / 1024}' <<<"$out")")
    done
    rm -f /tmp/startup_memory.$$
    echo "| $s | $mode | $(med "${walls[@]}") | $(med "${cpus[@]}") | $(med "${rss[@]}") | ${line#*: } |"
  done
done
