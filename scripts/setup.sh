#!/usr/bin/env bash
# Installs every Debian 12 package the build, the tests and the benchmarks need.
# Idempotent and non-interactive: packages already present are skipped; safe to run twice.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev               # model, runtime (header-only linear algebra, AutoDiff)
  coinor-libipopt-dev         # factory: Ipopt 3.11 with MUMPS (sequential)
  libtbb-dev                  # factory: task orchestration
  libhdf5-dev hdf5-tools      # schema/runtime: the primitive library format; h5dump for users
  zlib1g-dev                  # schema: CRC-32 of the library seal
  libsuitesparse-dev          # refine: SuiteSparse LDL + AMD factorise the refinement's sparse KKT systems
  libyaml-cpp-dev             # configs and scenario files
  libcli11-dev                # command-line programs
  nlohmann-json3-dev          # JSON output of plans and sweep indexes
  libspdlog-dev libfmt-dev    # logging and formatting
  libssl-dev                  # SHA-256 of configs (libcrypto)
  libgtest-dev libgmock-dev   # tests
  libbenchmark-dev            # benchmarks
  libompl-dev                 # benchmarks: OMPL peer (bench/ompl, optional; never linked by the runtime)
  slurmctld slurmd slurm-client munge python3   # tests/slurm: a single-node Slurm for the sharded-sweep test
  time                        # benchmarks: GNU time for bench/runtime/startup_memory.sh (peak RSS)
  clang-14 libfuzzer-14-dev   # fuzz/: libFuzzer targets (.ci/run)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
