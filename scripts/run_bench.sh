#!/usr/bin/env bash
# The benchmark job of issue 6, one command: builds in Release with the benchmarks on, then runs
#   1. bench/ompl peer_benchmark: our lattice planner on the paper's three scenarios beside the paper's
#      figures, and OMPL's SST, KPIECE1, RRT on the same problem (ratios ours / OMPL);
#   2. bench_runtime and bench_ocp (Google Benchmark): collision check, A* (per expansion), HLUT look-up,
#      OCP solve, medians over repetitions;
#   3. bench/factory factory_speedup: primitives and OCPs per second with 1 and all workers, beside a pure
#      compute loop's speed-up (the machine's ceiling), and the per-OCP solve-time distribution;
#   4. bench/refine bench_refine: the optimal-control refinement on the paper scenarios and seeded
#      off-lattice variants (results/refine.md, results/refine.csv);
#   5. g2t-check-plans: the paper library's plans of the three scenarios judged by the independent checker
#      (tests/support/plan_check.hpp), appended to results/benchmark.md (a failed check is warned about);
#   6. bench/runtime bench_context and startup_memory.sh: first plan on a fresh map vs a repeated plan at
#      0.05-0.25 m with origin offsets, plans per second on 1 and 2 threads sharing one PlanningContext
#      beside the compute-loop ceiling, lattice-plan's process start to first plan and peak memory;
#   7. bench/yards bench_yards (issue 15): generated cluttered yards (bench/yards/seeds.txt, 7 classes x 20 by
#      default, G2T_YARDS_COUNT=100 for the issue's full run),
#      ours beside the paper's method, outcomes checked on a subset; written to results/yards.md, .csv and
#      yards_instances.csv (a table of its own, not folded into benchmark.md);
# and folds everything (bench/report/make_report.py) into results/benchmark.md and results/benchmark.csv
# (results/ is git-ignored), headed by the machine, the load average and the git revision.
# Full run: about 25 min of both cores, most of it OMPL runs that hit their limit. Quick try (a minute
# or two; the report says it is one):
#   G2T_BENCH_REPS=3 G2T_OMPL_RUNS=2 G2T_OMPL_TIME_LIMIT=2 G2T_MICRO_REPS=3 G2T_MICRO_MIN_TIME=0.05 \
#   G2T_FACTORY_CONFIG=tests/data/tiny_factory.yaml G2T_YARDS_COUNT=3 bash scripts/run_bench.sh
#
# Environment (defaults in brackets, and why):
#   G2T_BUILD_DIR        [build] the project's usual build directory; reconfigured to Release + benchmarks
#   G2T_BUILD_JOBS       [nproc] compile jobs; use 1 on a machine someone else is timing on
#   G2T_LIBRARY          [out/paper.h5, run_main.sh's] the paper library; built with lattice-factory if absent
#   G2T_RESULTS          [results] where benchmark.md and benchmark.csv go
#   G2T_RAW_DIR          [unset: a temporary directory, removed at exit] set it to keep every program's raw
#                        output (peer CSV/MD, factory CSV/MD, Google Benchmark JSON)
#   Planner / OMPL (read by peer_benchmark; bench/ompl/README.md explains the OMPL choices):
#   G2T_BENCH_REPS       [20] our runs per scenario: the issue's minimum for median/min/max
#   G2T_OMPL_RUNS        [10] runs per OMPL planner and scenario: the issue's minimum for a success rate
#   G2T_OMPL_TIME_LIMIT  [10] s per OMPL run: the issue's limit
#   G2T_OMPL_PLANNERS    [SST,KPIECE1,RRT] the issue's three
#   G2T_SCENARIOS        [open_area,reverse_parking,parking_lot] the paper's three
#   G2T_OUR_TIME_LIMIT   [120] s per lattice plan: far above any paper time, only stops a runaway search
#   G2T_OMPL_STEP_M      [0.2] OMPL propagation step, m: below the maps' 0.25 m cell
#   G2T_OMPL_CONTROL_M   [1,10] m a control is held (min,max): see bench/ompl/rig_ompl.hpp
#   G2T_OMPL_GOAL_BIAS   [0.05] all three planners: OMPL's default and recommendation
#   G2T_OMPL_SEED        [unset: OMPL seeds itself] set to repeat OMPL's runs exactly
#   Micro-benchmarks:
#   G2T_MICRO_REPS       [10] --benchmark_repetitions; the table reports medians: 10 keeps one or two
#                        disturbed repetitions on a shared machine from moving the median
#   G2T_MICRO_MIN_TIME   [0.5] s, --benchmark_min_time per repetition (Google Benchmark's default): long
#                        enough for a few OCP solves (~0.1 s each) per repetition
#   Factory:
#   G2T_FACTORY_CONFIG   [configs/paper.yaml] the paper library's config (the issue's subject);
#                        tests/data/tiny_factory.yaml for a quick try
#   G2T_FACTORY_WORKERS  [nproc] "all workers"
#   G2T_FACTORY_REPEATS  [1] build pairs (1 worker, all workers); one pair of the paper library already
#                        takes minutes; 3 gives medians robust to one disturbed build
#   Cluttered yards (bench/yards; limits in expansions, so that load changes times, not outcomes):
#   G2T_YARDS_COUNT        [20] instances per class (estimated ~15 min of one core); 100 (the seeds file's) for the
#                          issue's full run, which is bench/yards/full_run.sh on its own (the same limits for
#                          every class, shards on every core, folded by bench_yards --fold), 3 for a quick try
#   G2T_YARDS_OUR_EXP      [200000] expansions per plan of ours: the same outcomes on a loaded and an idle machine
#   G2T_YARDS_PAPER_EVERY  [1] the paper's method on every k-th instance (0: never): the ratio ours / paper
#                          is taken over the instances both ran; it needs ~1-2 s per plan (its limit)
#   G2T_YARDS_PAPER_EXP    [30000] expansions per paper-method plan (~2-3 s of one core)
#   G2T_YARDS_CHECK_EVERY  [10] the reference check (paper's method, large limit) on every k-th instance
#   G2T_YARDS_CHECK_EXP    [150000] expansions per reference plan (~10 s of one core)
#   G2T_YARDS_OUR_LIMIT    [120] s per plan of ours (wall; only stops a runaway, G2T_YARDS_OUR_EXP decides)
# Needs: cmake, a C++17 compiler, the project's dependencies, libbenchmark-dev, libompl-dev and python3
# (scripts/setup.sh installs them).
set -euo pipefail
cd "$(dirname "$0")/.."
load_at_start="$(cut -d' ' -f1-3 /proc/loadavg)"  # before our own build adds to it

build="${G2T_BUILD_DIR:-build}"
jobs="${G2T_BUILD_JOBS:-$(nproc)}"
library="${G2T_LIBRARY:-out/paper.h5}"
results="${G2T_RESULTS:-results}"
export G2T_BENCH_REPS="${G2T_BENCH_REPS:-20}"
export G2T_OMPL_RUNS="${G2T_OMPL_RUNS:-10}"
export G2T_OMPL_TIME_LIMIT="${G2T_OMPL_TIME_LIMIT:-10}"
micro_reps="${G2T_MICRO_REPS:-10}"
micro_min_time="${G2T_MICRO_MIN_TIME:-0.5}"
factory_config="${G2T_FACTORY_CONFIG:-configs/paper.yaml}"
factory_workers="${G2T_FACTORY_WORKERS:-$(nproc)}"
factory_repeats="${G2T_FACTORY_REPEATS:-1}"

die() {
  echo "run_bench: $*" >&2
  exit 1
}
command -v cmake >/dev/null || die "cmake not found (scripts/setup.sh installs it)"
command -v python3 >/dev/null || die "python3 not found: it merges the parts into one report (apt-get install python3)"
[ -f "$factory_config" ] || die "factory config $factory_config not found (G2T_FACTORY_CONFIG)"

if [ -n "${G2T_RAW_DIR:-}" ]; then
  raw="$G2T_RAW_DIR"
  mkdir -p "$raw"
else
  raw="$(mktemp -d)"
  trap 'rm -rf "$raw"' EXIT
fi

# ---- build ----
# G2T_BUILD_TESTS=ON: bench_runtime uses the synthetic library of the test helpers.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DG2T_BUILD_BENCH=ON -DG2T_BUILD_TESTS=ON -DG2T_BUILD_FACTORY=ON
targets="$(cmake --build "$build" --target help)"
has_target() { grep -Eq "(^|[ .:])$1(\$|[ :])" <<<"$targets"; }
if ! has_target peer_benchmark; then
  die "OMPL is missing: CMake found no omplConfig.cmake, so bench/ompl/peer_benchmark is not built. It needs" \
      "libompl-dev (OMPL 1.5, headers in /usr/include/ompl-1.5, libompl.so): apt-get install libompl-dev" \
      "(scripts/setup.sh does), then run this again."
fi
for t in factory_speedup bench_ocp bench_runtime lattice-factory g2t-check-plans bench_yards; do
  has_target "$t" || die "target $t is not configured in $build (see the cmake messages above)"
done
cmake --build "$build" -j "$jobs" --target peer_benchmark factory_speedup bench_runtime bench_ocp bench_refine lattice-factory \
  g2t-check-plans bench_context lattice-plan bench_yards

if [ ! -f "$library" ]; then
  echo "run_bench: $library missing; building it with lattice-factory (configs/paper.yaml)"
  mkdir -p "$(dirname "$library")"
  "$build/factory/lattice-factory" build configs/paper.yaml -o "$library" -j "$(nproc)"
fi

# What was measured: the commit, and whether the working tree had uncommitted changes to measured code.
source_rev="$(git describe --always --dirty 2>/dev/null || echo unknown)"
dirty="$(git status --porcelain -- model runtime schema factory bench configs 2>/dev/null | awk '{print $2}' | xargs || true)"
load_at_measure="$(cut -d' ' -f1-3 /proc/loadavg)"

# ---- 1. planner and OMPL peer ----
"$build/bench/ompl/peer_benchmark" --library "$library" --out-dir "$raw/peer" >/dev/null ||
  die "peer_benchmark failed (a library of another schema_version? rebuild $library or point G2T_LIBRARY elsewhere)"

# ---- 2. micro-benchmarks: aggregates (median, cv) only, JSON for the report ----
export G2T_LIBRARY="$library"  # bench_runtime's paper-library benchmarks use the same library
for prog in runtime/bench_runtime factory/bench_ocp; do
  echo "run_bench: $prog, $micro_reps repetitions x >= $micro_min_time s"
  "$build/bench/$prog" --benchmark_repetitions="$micro_reps" --benchmark_report_aggregates_only=true \
    --benchmark_min_time="$micro_min_time" --benchmark_out="$raw/$(basename "$prog").json" \
    --benchmark_out_format=json
done

# ---- 3. factory: 1 worker and all workers, beside the compute-loop ceiling ----
echo "run_bench: factory_speedup $factory_config, 1 and $factory_workers workers, $factory_repeats repeat(s)"
"$build/bench/factory/factory_speedup" --config "$factory_config" --workers "$factory_workers" \
  --repeats "$factory_repeats" --csv "$raw/factory.csv" >"$raw/factory.md"

# ---- 4. refinement: paper scenarios + seeded off-lattice variants (G2T_REFINE_VARIANTS, default 20) ----
echo "run_bench: bench_refine, ${G2T_REFINE_VARIANTS:-20} variants per scenario"
mkdir -p "$results"
"$build/bench/refine/bench_refine" --csv "$results/refine.csv" >"$results/refine.md"

# ---- 6. the runtime in the vehicle: fresh maps, threads on one context, start-up, memory ----
echo "run_bench: bench_context and startup_memory.sh"
"$build/bench/runtime/bench_context" >"$raw/context.md"
bash bench/runtime/startup_memory.sh "$build" "$library" 5 >"$raw/startup.md"

# ---- 7. cluttered yards ----
echo "run_bench: bench_yards (bench/yards/seeds.txt, bench/yards/full_run.sh)"
mkdir -p "$results"
G2T_LIBRARY="$library" G2T_YARDS_COUNT="${G2T_YARDS_COUNT:-20}" bash bench/yards/full_run.sh "$build" "$raw/yards" \
  >/dev/null 2>"$raw/yards.log" ||
  die "bench_yards failed or found a disagreement with the reference (see $raw/yards/yards.md; log: G2T_RAW_DIR)"
cp "$raw/yards/yards.md" "$raw/yards/yards.csv" "$raw/yards/yards_instances.csv" "$results/"

# ---- one report ----
settings=(G2T_BENCH_REPS G2T_OMPL_RUNS G2T_OMPL_TIME_LIMIT G2T_OMPL_PLANNERS G2T_SCENARIOS G2T_OUR_TIME_LIMIT
          G2T_OMPL_STEP_M G2T_OMPL_CONTROL_M G2T_OMPL_GOAL_BIAS G2T_OMPL_SEED)
setting_args=()
for s in "${settings[@]}"; do
  if [ -n "${!s:-}" ]; then setting_args+=(--setting "$s=${!s}"); fi
done
setting_args+=(--setting "G2T_MICRO_REPS=$micro_reps" --setting "G2T_MICRO_MIN_TIME=$micro_min_time"
               --setting "G2T_FACTORY_CONFIG=$factory_config" --setting "G2T_FACTORY_WORKERS=$factory_workers"
               --setting "G2T_FACTORY_REPEATS=$factory_repeats" --setting "G2T_LIBRARY=$library")
PYTHONDONTWRITEBYTECODE=1 python3 bench/report/make_report.py --peer-dir "$raw/peer" \
  --factory-md "$raw/factory.md" --factory-csv "$raw/factory.csv" \
  --micro-json "$raw/bench_runtime.json" --micro-json "$raw/bench_ocp.json" \
  --extra-md "$raw/context.md" --extra-md "$raw/startup.md" \
  --load "$load_at_start (script start), $load_at_measure (measurements start, after the build)" \
  --source "$source_rev" --dirty "$dirty" "${setting_args[@]}" --out-dir "$results" >/dev/null
# ---- 5. the plans of the paper scenarios, judged by the independent checker (tests/support/plan_check.hpp) ----
echo "run_bench: g2t-check-plans on the paper scenarios with $library"
check_status=0
{
  echo
  echo "## Plan check (g2t-check-plans: re-simulation of eq. (1), bounds of eq. (4), exact footprint)"
  echo
  "$build/tests/support/g2t-check-plans" --library "$library" configs/scenarios/open_area.scenario.yaml \
    configs/scenarios/reverse_parking.scenario.yaml configs/scenarios/parking_lot.scenario.yaml || check_status=$?
} >>"$results/benchmark.md"
echo "run_bench: wrote $results/benchmark.md, $results/benchmark.csv and $results/refine.{md,csv} and $results/yards.{md,csv}"
[ "$check_status" = 0 ] || echo "run_bench: WARNING: a paper-scenario plan failed the independent check (see $results/benchmark.md)" >&2
