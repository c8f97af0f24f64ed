#!/usr/bin/env bash
# Submits a factory sweep to Slurm as a job array of N shards plus a merge job that runs when every shard
# succeeded (afterok):
#   bash scripts/slurm/submit_sweep.sh SWEEP.yaml OUT_DIR N [extra sbatch options, e.g. --partition=long]
# OUT_DIR must be on a file system every node sees (the shards write their libraries and partial indexes
# there; several at once is safe). Prints "array <id> merge <id>"; the merged index is OUT_DIR/index.csv.
# Resources per array task (override through the environment):
#   G2T_CPUS  solver processes per shard = --cpus-per-task (default 2)
#   G2T_MEM   --mem per task (default 4G: the paper-sized table needs ~0.5 GB per thread, Ipopt workers
#             ~50 MB each)
#   G2T_TIME  --time per task (default 02:00:00; a paper-sized point takes ~15 s on 2 cores)
#   G2T_FACTORY  the lattice-factory binary, on the shared file system (default: build/factory/lattice-factory)
# Slurm logs: OUT_DIR/slurm/shard-<K>.out, OUT_DIR/slurm/merge.out. Resubmitting resumes: shards skip the
# libraries already built.
set -euo pipefail
if [ "$#" -lt 3 ]; then
  echo "usage: $0 SWEEP.yaml OUT_DIR N [sbatch options...]" >&2
  exit 2
fi
here="$(cd "$(dirname "$0")" && pwd)"
sweep="$(realpath "$1")"
out="$(realpath -m "$2")"
shards="$3"
shift 3
if ! [[ "$shards" =~ ^[1-9][0-9]*$ ]]; then
  echo "$0: N must be a positive integer, got '$shards'" >&2
  exit 2
fi
[ -f "$sweep" ] || { echo "$0: no such sweep file: $sweep" >&2; exit 2; }
factory="$(realpath "${G2T_FACTORY:-$here/../../build/factory/lattice-factory}")"
[ -x "$factory" ] || { echo "$0: lattice-factory not found at $factory (set G2T_FACTORY)" >&2; exit 2; }
mkdir -p "$out/slurm"
array=$(G2T_FACTORY="$factory" G2T_SWEEP="$sweep" G2T_OUT="$out" G2T_SHARDS="$shards" \
  sbatch --parsable --job-name=g2t-sweep --array="0-$((shards - 1))" \
    --cpus-per-task="${G2T_CPUS:-2}" --mem="${G2T_MEM:-4G}" --time="${G2T_TIME:-02:00:00}" \
    --output="$out/slurm/shard-%a.out" --export=ALL "$@" "$here/sweep_shard.sbatch")
array="${array%%;*}"
merge=$(sbatch --parsable --job-name=g2t-sweep-index --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --cpus-per-task=1 --mem=1G --time=00:30:00 --output="$out/slurm/merge.out" "$@" \
  --wrap="$(printf '%q index %q' "$factory" "$out")")
merge="${merge%%;*}"
echo "array $array merge $merge"
