#!/usr/bin/env bash
# Process start to first plan, and peak resident memory, of lattice-plan on the paper scenarios (issue 12):
#   bash bench/runtime/startup_memory.sh BUILD_DIR LIBRARY [RUNS]
# Each scenario is planned RUNS (default 5) times as a fresh process (no --json/--svg), the lattice plan only
# (--no-refine: the first plan; the refinement's own time is issue 11's figure); the table gives
# the median wall time from exec to exit (GNU time; the plan is the last thing the process does) and the
# median peak RSS. The library file is in the page cache after the first run (no root to drop caches), so
# "cold" here means a fresh process, not a cold disk.
set -euo pipefail
build="$1"
library="$2"
runs="${3:-5}"
plan="$build/runtime/apps/lattice-plan"
[ -x "$plan" ] || { echo "startup_memory: $plan not built" >&2; exit 1; }
command -v /usr/bin/time >/dev/null || { echo "startup_memory: GNU time (/usr/bin/time) missing: apt-get install time" >&2; exit 1; }
cd "$(dirname "$0")/../.."
echo "## lattice-plan: process start to first plan, peak memory (median of $runs fresh processes)"
echo
echo "| scenario | wall, ms | peak RSS, MiB | lattice-plan's own line |"
echo "|---|---|---|---|"
for s in open_area reverse_parking parking_lot; do
  walls=() rss=() line=""
  for _ in $(seq "$runs"); do
    out="$( { /usr/bin/time -f '%e %M' "$plan" --no-refine --library "$library" "configs/scenarios/$s.scenario.yaml" >/tmp/startup_memory.$$ ; } 2>&1 | tail -1)"
    line="$(head -1 /tmp/startup_memory.$$)"
    walls+=("$(awk '{printf "%.0f", $1 * 1000}' <<<"$out")")
    rss+=("$(awk '{printf "%.1f", $2 / 1024}' <<<"$out")")
  done
  rm -f /tmp/startup_memory.$$
  med() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
  echo "| $s | $(med "${walls[@]}") | $(med "${rss[@]}") | ${line#*: } |"
done
