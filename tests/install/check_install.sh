#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, builds tests/install/consumer against it with
# find_package(g2t), and checks that the consumer links g2t::runtime alone: no Ipopt, TBB, yaml-cpp.
set -euo pipefail
build_dir="$1"; src_dir="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" > /dev/null
cmake -S "$src_dir/tests/install/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" > /dev/null
cmake --build "$work/build" > /dev/null
if ldd "$work/build/consumer" | grep -Ei 'ipopt|tbb|yaml|mumps'; then
  echo "the runtime pulled in a factory dependency" >&2
  exit 1
fi
grep -Eiq 'ipopt|tbb|yaml' "$work/prefix/lib/cmake/g2t/g2tTargets.cmake" && { echo "exported targets mention factory dependencies" >&2; exit 1; }
echo "consumer built against the installed package"
