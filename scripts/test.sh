#!/usr/bin/env bash
# The README's test command: set up, build, run the whole CTest suite; then the fast tests
# again under AddressSanitizer + UndefinedBehaviorSanitizer (scripts/test_sanitized.sh,
# the `asan` preset in build-asan/). From scratch on 2 cores: 15 min 49 s in session 19's clean
# clone (the Release build 4.7 min, its tests 1.9, the sanitized build 7.7, its tests 1.6) beside
# another tenant's load; 11 min 44 s on the quiet machine.
# build/ is the MPI build (OpenMPI installed, -DBIPED_MPI=ON: ctest's MpiSweep runs mpirun -n 2
# against the single-process sweep), build-asan/ the default one without MPI: CI builds both
# configurations and no third build dir.
set -euo pipefail
cd "$(dirname "$0")/.."
BIPED_MPI=1 bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
bash scripts/test_sanitized.sh
