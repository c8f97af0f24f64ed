#!/usr/bin/env bash
# Sets up a Debian 12 machine, builds everything (Release, -Wall -Wextra) and runs the whole test suite.
# Usage: bash scripts/run_tests.sh            (build dir: build/; G2T_SANITIZE=1 for ASan+UBSan in build-asan/)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
if [ "${G2T_SANITIZE:-0}" = "1" ]; then
  dir=build-asan
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DG2T_SANITIZE=ON -DG2T_BUILD_BENCH=OFF
else
  dir=build
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$dir" -j "$(nproc)"
ctest --test-dir "$dir" --output-on-failure -j "$(nproc)"
