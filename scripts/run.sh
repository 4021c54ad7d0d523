#!/usr/bin/env bash
# The README's main command: install what is missing, build, run the default simulation.
#
#   bash scripts/run.sh
#
# 1. scripts/setup.sh installs biped's Debian dependencies where any is missing (apt; root or
#    sudo); 2. configure Release into build/ (as scripts/build.sh does) and build the biped
#    executable only — the tests and benchmarks are built by scripts/test.sh — about 2 minutes
#    from scratch on 2 cores; 3. the default run: the passive drop (configs/passive_drop.yaml)
#    written to output/passive_drop.h5, its summary printed (well under a second).
# Exit code: 1 if the build fails, else that of `biped simulate` (0 ok, 1 the run failed,
# 2 bad input).
set -euo pipefail
cd "$(dirname "$0")/.."

# 1. dependencies
bash scripts/setup.sh

# 2. build
mkdir -p build
echo "run: building build/biped (Release; a first build takes a few minutes)"
if ! cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build/run-configure.log 2>&1; then
  cat build/run-configure.log
  exit 1
fi
if ! cmake --build build -j"$(nproc)" --target biped > build/run-build.log 2>&1; then
  tail -n 40 build/run-build.log
  exit 1
fi

# 3. the default simulation
mkdir -p output
echo "run: build/biped simulate configs/passive_drop.yaml -o output/passive_drop.h5"
rc=0
build/biped simulate configs/passive_drop.yaml -o output/passive_drop.h5 || rc=$?
echo "run: to see what the file holds: /usr/bin/python3 scripts/read_run.py output/passive_drop.h5"
exit "$rc"
