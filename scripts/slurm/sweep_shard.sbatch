#!/usr/bin/env bash
# One array task of a sharded factory sweep (submitted by scripts/slurm/submit_sweep.sh, which sets the
# resources): task K builds shard K of N into the shared output folder and writes its partial index.
# Environment (exported by submit_sweep.sh): G2T_FACTORY (lattice-factory), G2T_SWEEP (sweep file),
# G2T_OUT (output folder on a shared file system), G2T_SHARDS (N).
set -euo pipefail
: "${G2T_FACTORY:?}" "${G2T_SWEEP:?}" "${G2T_OUT:?}" "${G2T_SHARDS:?}" "${SLURM_ARRAY_TASK_ID:?not an array task}"
jobs="${SLURM_CPUS_PER_TASK:-1}"
echo "g2t sweep shard ${SLURM_ARRAY_TASK_ID}/${G2T_SHARDS} on $(hostname) with ${jobs} solver processes"
rc=0
"$G2T_FACTORY" sweep "$G2T_SWEEP" -o "$G2T_OUT" -j "$jobs" --shard "${SLURM_ARRAY_TASK_ID}/${G2T_SHARDS}" || rc=$?
# Exit status 3: some points failed (a config without the requested equilibrium, ...); they are recorded in
# the partial index with their reason, so the shard itself succeeded and the merge must run.
if [ "$rc" -eq 3 ]; then rc=0; fi
exit "$rc"
