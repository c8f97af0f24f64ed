#!/usr/bin/env bash
# The cluttered-yard benchmark's full run (issue 15) as one command: every class of bench/yards/seeds.txt
# with the same limits, ours + the paper's method + the reference check, split into shards that run at
# the same time (bench_yards --shard I/N, one per core by default) and folded into one table by
# bench_yards --fold. Limits are in expansions, so the outcomes do not depend on the machine's load; the
# times to quote are the CPU columns.
#
# Usage: bash bench/yards/full_run.sh BUILD_DIR OUT_DIR [more bench_yards arguments, given to every shard]
# Writes OUT_DIR/yards.md, yards.csv, yards_instances.csv (the folded table, its CSV, one line per instance)
# and OUT_DIR/shard_I.{md,csv,log} (each shard's own table, per-instance lines and progress).
# Environment (defaults in brackets):
#   G2T_LIBRARY            [/work/libs/paper.h5 if present, else out/paper.h5] the paper library
#   G2T_YARDS_COUNT        [100] instances per class (the seeds file's count; 3 for a quick try)
#   G2T_YARDS_SHARDS       [nproc] processes at once
#   G2T_YARDS_OUR_EXP      [200000] expansions per plan of ours
#   G2T_YARDS_OUR_LIMIT    [120] s of wall time per plan of ours (only stops a runaway; the expansions decide)
#   G2T_YARDS_PAPER_EVERY  [1] the paper's method on every k-th instance (0: never)
#   G2T_YARDS_PAPER_EXP    [30000] expansions per paper-method plan
#   G2T_YARDS_CHECK_EVERY  [10] the reference check on every k-th instance (0: never)
#   G2T_YARDS_CHECK_EXP    [150000] expansions per reference plan
# Exit status: 0 done and every checked outcome agrees; 1 a shard failed or a disagreement; 64 usage.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: bash bench/yards/full_run.sh BUILD_DIR OUT_DIR [bench_yards arguments]" >&2
  exit 64
fi
build="$1"
out="$2"
shift 2
bin="$build/bench/yards/bench_yards"
[ -x "$bin" ] || { echo "full_run: $bin not built (cmake --build $build --target bench_yards)" >&2; exit 1; }
library="${G2T_LIBRARY:-}"
if [ -z "$library" ]; then
  if [ -f /work/libs/paper.h5 ]; then library=/work/libs/paper.h5; else library=out/paper.h5; fi
fi
[ -f "$library" ] || { echo "full_run: library $library not found (G2T_LIBRARY)" >&2; exit 1; }
shards="${G2T_YARDS_SHARDS:-$(nproc)}"
args=(--library "$library" --count "${G2T_YARDS_COUNT:-100}"
      --our-max-exp "${G2T_YARDS_OUR_EXP:-200000}" --our-limit-s "${G2T_YARDS_OUR_LIMIT:-120}"
      --paper-every "${G2T_YARDS_PAPER_EVERY:-1}" --paper-max-exp "${G2T_YARDS_PAPER_EXP:-30000}"
      --check-every "${G2T_YARDS_CHECK_EVERY:-10}" --check-max-exp "${G2T_YARDS_CHECK_EXP:-150000}"
      --paper-limit-s 600 --check-limit-s 3600 "$@")
mkdir -p "$out"
echo "full_run: $shards shards, bench_yards ${args[*]}; load at start $(cut -d' ' -f1-3 /proc/loadavg)" >&2
pids=()
for ((i = 0; i < shards; i++)); do
  "$bin" "${args[@]}" --shard "$i/$shards" --md "$out/shard_$i.md" --instances-csv "$out/shard_$i.csv" \
    >/dev/null 2>"$out/shard_$i.log" &
  pids+=("$!")
done
status=0
for ((i = 0; i < shards; i++)); do
  # 1 = a disagreement with the reference (the shard still wrote its files); anything else is a failure.
  if ! wait "${pids[$i]}"; then
    status=1
    [ -f "$out/shard_$i.csv" ] || { echo "full_run: shard $i failed (see $out/shard_$i.log)" >&2; exit 1; }
  fi
done
files=()
for ((i = 0; i < shards; i++)); do files+=("$out/shard_$i.csv"); done
fold_list="$(IFS=,; echo "${files[*]}")"
"$bin" --fold "$fold_list" --md "$out/yards.md" --csv "$out/yards.csv" --instances-csv "$out/yards_instances.csv" \
  >/dev/null || status=1
{
  echo
  echo "Run: bench/yards/full_run.sh, bench_yards ${args[*]}, $shards shards; $(git rev-parse --short HEAD 2>/dev/null || echo '?');"
  echo "load at the end $(cut -d' ' -f1-3 /proc/loadavg); finished $(date -u +%Y-%m-%dT%H:%MZ)."
} >>"$out/yards.md"
cat "$out/yards.md"
exit "$status"
