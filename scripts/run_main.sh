#!/usr/bin/env bash
# The main job on the embedded default: set up, build, build the paper's primitive library
# (configs/paper.yaml) and plan the three paper scenarios, writing JSON plans and SVG pictures.
# Outputs go to out/ (override with G2T_OUT=dir).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)" --target lattice-factory lattice-plan   # the programs only; the tests build in run_tests.sh
out="${G2T_OUT:-out}"
mkdir -p "$out"
./build/factory/lattice-factory build configs/paper.yaml -o "$out/paper.h5" -j "$(nproc)"
./build/factory/lattice-factory inspect "$out/paper.h5" | head -n 8
./build/factory/lattice-factory plot "$out/paper.h5" --heading-index 0 --steering-index 1 -o "$out/primitives_h0_a0.svg"
if [ -x ./build/runtime/apps/lattice-plan ]; then
  status=0
  for s in open_area reverse_parking parking_lot; do
    # A generous search limit: planning speed is work in progress (see the issue notes).
    ./build/runtime/apps/lattice-plan --library "$out/paper.h5" "configs/scenarios/$s.scenario.yaml" --max-time 300 \
      --json "$out/$s.json" --svg "$out/$s.svg" || status=1
  done
  exit $status
fi
