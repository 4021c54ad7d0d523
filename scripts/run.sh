#!/usr/bin/env bash
# The README's main command: install what is missing, build, run the default simulation.
#
#   bash scripts/run.sh
#
# 1. scripts/setup.sh installs biped's Debian dependencies where any is missing (apt; root or
#    sudo), 2. scripts/build.sh configures and builds Release into build/, 3. the default run:
#    the passive drop (configs/passive_drop.yaml) written to output/passive_drop.h5, and its
#    summary printed. Exit code: that of `biped simulate` (0 ok, 1 the run failed, 2 bad input).
set -euo pipefail
cd "$(dirname "$0")/.."

# 1 + 2. dependencies and build (build.sh runs setup.sh first)
bash scripts/build.sh

# 3. the default simulation
mkdir -p output
echo "run: build/biped simulate configs/passive_drop.yaml -o output/passive_drop.h5"
rc=0
build/biped simulate configs/passive_drop.yaml -o output/passive_drop.h5 || rc=$?
echo "run: to see what the file holds: /usr/bin/python3 scripts/read_run.py output/passive_drop.h5"
exit "$rc"
