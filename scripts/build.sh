#!/usr/bin/env bash
# Configures and builds ilgap (Release) in build/, with MPI where it is installed:
# every target, or only the targets named as arguments (scripts/main.sh: ilgap).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# Sweeps across MPI ranks (and their tests) wherever OpenMPI is installed.
mpi=OFF
if command -v mpicxx >/dev/null && command -v mpirun >/dev/null; then mpi=ON; fi
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release -DILGAP_WITH_MPI=$mpi >/dev/null
targets=()
if (($# > 0)); then targets=(--target "$@"); fi
cmake --build "$root/build" -j "$(nproc)" "${targets[@]}"
