#!/usr/bin/env bash
# Builds the libFuzzer targets (clang-14, build-fuzz/) and runs each: first on its regression inputs
# (fuzz/regressions/<target>/: every input that once crashed), then fuzzing from the seeded corpus.
#   bash fuzz/run.sh SECONDS_PER_TARGET [extra libFuzzer flags]     e.g. bash fuzz/run.sh 45
# Fixed seed (-seed=1), one job each; exit non-zero on any crash, leak or timeout (> 30 s per input, wall clock).
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-45}
shift || true
dir=build-fuzz
targets=(library library_sealed pgm map_yaml scenario config)
# Fuzzed for SECONDS each (fuzz_library_sealed again since libraries are in HDF5's checksummed format and the
# old format is refused before HDF5: the known libhdf5 1.10.8 crash is no longer reachable, fuzz/README.md).
fuzzed=(library library_sealed pgm map_yaml scenario config)
mkdir -p "$dir"
if [ ! -f "$dir/CMakeCache.txt" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DG2T_FUZZ=ON \
    -DG2T_BUILD_TESTS=OFF -DG2T_BUILD_BENCH=OFF > "$dir/configure.log"
fi
cmake --build "$dir" -j "$(nproc)" --target "${targets[@]/#/fuzz_}" > "$dir/build.log"
# The library seed: the smallest valid library (fuzz/seed_library.yaml), made by the normal build's factory
# if there is one (the README's test command).
seed_lib=""
if [ -x build/factory/lattice-factory ]; then
  seed_lib=$dir/seed_library.h5
  # Rebuilt when the factory or the config is newer (a seed in an older file format would only test its refusal).
  { [ "$seed_lib" -nt build/factory/lattice-factory ] && [ "$seed_lib" -nt fuzz/seed_library.yaml ]; } ||
    build/factory/lattice-factory build fuzz/seed_library.yaml -o "$seed_lib" -j 1 > /dev/null 2>&1
fi
bash fuzz/seed.sh "$dir/seeds" "$seed_lib"
# HDF5 itself mallocs whatever size a damaged header states (seen: 1 TB in H5C_protect) and handles the
# failure; ASan would abort instead of returning NULL, so NULL is allowed (our code turns it into an error).
export ASAN_OPTIONS=${ASAN_OPTIONS:-allocator_may_return_null=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/cmake/lsan_libhdf5.supp}
status=0
for t in "${targets[@]}"; do
  exe=$dir/fuzz/fuzz_$t
  reg=fuzz/regressions/$t
  if [ -d "$reg" ] && [ -n "$(ls -A "$reg" 2>/dev/null)" ]; then
    "$exe" -runs=0 "$reg"/* > "$dir/fuzz_$t.regressions.log" 2>&1 || { echo "fuzz_$t: a regression input fails"; status=1; }
  fi
  case " ${fuzzed[*]} " in *" $t "*) ;; *) echo "fuzz_$t: regressions only"; continue ;; esac
  mkdir -p "$dir/corpus/$t" "$dir/artifacts/$t"
  max_len=131072
  case $t in library*) max_len=524288 ;; esac  # the seed library (~100 KB) whole, and room to grow: a cut one is only refused
  if "$exe" -seed=1 -max_total_time="$secs" -timeout=30 -rss_limit_mb=2048 -max_len="$max_len" \
       -artifact_prefix="$dir/artifacts/$t/" "$@" "$dir/corpus/$t" "$dir/seeds/$t" > "$dir/fuzz_$t.log" 2>&1; then
    echo "fuzz_$t: $(grep -E '^#[0-9]+' "$dir/fuzz_$t.log" | tail -1)"
  else
    echo "fuzz_$t: FAILED (see $dir/fuzz_$t.log; the input is in $dir/artifacts/$t/; copy it to $reg/)"
    status=1
  fi
done
exit $status
