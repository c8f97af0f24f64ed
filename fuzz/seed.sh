#!/usr/bin/env bash
# Seeds the fuzz corpora from the repository's real files: fuzz/seed.sh CORPUS_DIR [LIBRARY.h5]
# The loaders resolve relative paths, and the targets provide m.pgm / m.yaml / v.yaml next to their
# input: seeds that name those keep reaching the deep code.
set -euo pipefail
cd "$(dirname "$0")/.."
out=$1
lib=${2:-}
mkdir -p "$out"/{library,library_sealed,pgm,map_yaml,scenario,config}
if [ -n "$lib" ] && [ -f "$lib" ]; then
  cp "$lib" "$out/library/seed.h5"
  tail -c +513 "$lib" > "$out/library_sealed/seed.h5"  # the HDF5 bytes behind the 512-byte seal
fi
for f in configs/scenarios/*.yaml; do
  case "$f" in
    *.scenario.yaml) sed -E 's|^map: .*|map: m.yaml|' "$f" > "$out/scenario/$(basename "$f")" ;;
    *) sed -E 's|^image: .*|image: m.pgm|' "$f" > "$out/map_yaml/$(basename "$f")" ;;
  esac
done
# PGM: the header and first rows of each real map (the whole maps are 0.2-0.4 MB), plus P2 and 16-bit.
for f in configs/scenarios/*.pgm; do
  head -c 2048 "$f" > "$out/pgm/$(basename "$f")"
done
printf 'P2\n# ascii\n3 2\n255\n0 128 255\n255 0 7\n' > "$out/pgm/ascii.pgm"
printf 'P5 2 1 65535\n\x00\x01\xff\xfe' > "$out/pgm/sixteen.pgm"
for f in configs/paper.yaml tests/data/tiny_factory.yaml; do
  sed -E 's|^vehicle: .*|vehicle: v.yaml|' "$f" > "$out/config/$(basename "$f")"
done
for f in configs/vehicles/*.yaml; do  # inline vehicles
  { echo "name: inline"; echo "vehicle:"; sed 's/^/  /' "$f"; sed -n '/^lattice:/,$p' configs/paper.yaml; } > "$out/config/inline_$(basename "$f")"
done
