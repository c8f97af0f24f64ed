#!/usr/bin/env bash
# The benchmark job of issue 6: our lattice planner and the OMPL peer (SST, KPIECE1, RRT) on the paper's
# three scenarios, side by side in one process. Builds in Release with the benchmarks on, builds the
# paper library out/paper.h5 with lattice-factory if it is missing, runs bench/ompl's peer_benchmark and
# writes results/benchmark.md (Markdown tables) and results/benchmark.csv (results/ is git-ignored).
#
# Environment: G2T_BUILD_DIR (default build), G2T_LIBRARY (default out/paper.h5, built when absent),
# G2T_RESULTS (default results); quick tries: G2T_BENCH_REPS (our runs per scenario, default 20),
# G2T_OMPL_RUNS (default 10), G2T_OMPL_TIME_LIMIT (s, default 10), G2T_OMPL_PLANNERS (default
# SST,KPIECE1,RRT), G2T_SCENARIOS, G2T_OUR_TIME_LIMIT (s, default 120), G2T_OMPL_SEED.
# Needs libompl-dev (scripts/setup.sh installs it). Full run: about 20 min on 2 shared cores, most of
# it OMPL runs that hit the 10 s limit.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${G2T_BUILD_DIR:-build}"
library="${G2T_LIBRARY:-out/paper.h5}"
results="${G2T_RESULTS:-results}"
jobs="$(nproc)"

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DG2T_BUILD_BENCH=ON
cmake --build "$build" -j "$jobs" --target peer_benchmark
if [ ! -x "$build/bench/ompl/peer_benchmark" ]; then
  echo "run_bench: $build/bench/ompl/peer_benchmark was not built (is libompl-dev installed? see scripts/setup.sh)" >&2
  exit 1
fi

if [ ! -f "$library" ]; then
  echo "run_bench: $library missing; building it with lattice-factory (configs/paper.yaml)"
  cmake --build "$build" -j "$jobs" --target lattice-factory
  mkdir -p "$(dirname "$library")"
  "$build/factory/lattice-factory" build configs/paper.yaml -o "$library" -j "$jobs"
fi

# What was measured: the commit, and whether the working tree had uncommitted changes to the code.
source_rev="$(git describe --always --dirty 2>/dev/null || echo unknown)"
dirty="$(git status --porcelain -- model runtime schema 2>/dev/null | awk '{print $2}' | tr '\n' ' ')"

mkdir -p "$results"
"$build/bench/ompl/peer_benchmark" --library "$library" --out-dir "$results"
{
  echo
  echo "Source: \`$source_rev\`${dirty:+; uncommitted changes in: $dirty}. Command: \`scripts/run_bench.sh\`."
} >> "$results/benchmark.md"
echo "run_bench: wrote $results/benchmark.md and $results/benchmark.csv"
