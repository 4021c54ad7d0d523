#!/usr/bin/env bash
# Installs missing dependencies, then configures and builds biped (Release) into build/.
# BIPED_MPI=1: with OpenMPI and -DBIPED_MPI=ON (README "Sweeps over MPI"; scripts/test.sh and
# so CI build so); unset, build/ keeps what it was configured with.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
MPI_FLAG=()
if [ "${BIPED_MPI:-0}" = "1" ]; then MPI_FLAG=(-DBIPED_MPI=ON); fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${MPI_FLAG[@]}" > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j"$(nproc)" 2>&1 | tail -n 5
rm -f build.log
