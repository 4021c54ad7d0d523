#!/usr/bin/env bash
# The README's main command: install what is missing, build, run the default simulation.
#
#   bash scripts/run.sh
#
# 1. scripts/setup.sh installs biped's Debian dependencies where any is missing (apt; root or
#    sudo); 2. configure Release into build/ (as scripts/build.sh does) and build the biped
#    executable only — the tests and benchmarks are built by scripts/test.sh — about 2 minutes
#    from scratch on 2 cores; 3. the default run: the passive drop (configs/passive_drop.yaml)
#    written to output/passive_drop.h5, its summary printed (well under a second); 4. the
#    paper's basic gait (configs/basic_gait.yaml) by the QDMC walker into
#    output/basic_gait.h5 (about 3 s; README "Walking": it walks its 10 cycles), and its
#    figures by scripts/plot_gait.py into output/; 5. the small sweep (sweeps/small.yaml, 30
#    walks of 4 cycles over all cores, about 15 s on 2) into output/small.h5 (started afresh),
#    `biped analyze` on it and its Figs. 15-18 by scripts/plot_sweep.py into output/.
# Exit code: 1 if the build fails or a run fails numerically, 2 on bad input; a walk that
# ends with status "fell" is a result (printed), not a failure of this script.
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
[ "$rc" -eq 0 ] || exit "$rc"

# 4. the basic gait of Sect. 3.1 (exit 1 = fell or failed: the status line says which)
echo "run: build/biped simulate configs/basic_gait.yaml -o output/basic_gait.h5"
wrc=0
build/biped simulate configs/basic_gait.yaml -o output/basic_gait.h5 || wrc=$?
if [ "$wrc" -eq 2 ]; then exit 2; fi
if /usr/bin/python3 -c 'import numpy, h5py, matplotlib' 2>/dev/null; then
  echo "run: /usr/bin/python3 scripts/plot_gait.py output/basic_gait.h5 --out output"
  /usr/bin/python3 scripts/plot_gait.py output/basic_gait.h5 --out output > output/basic_gait_report.txt \
    && echo "run: figures output/basic_gait_*.png, report output/basic_gait_report.txt"
fi
if h5dump -a /runs/0/summary/status output/basic_gait.h5 2>/dev/null | grep -q '"failed"'; then exit 1; fi

# 5. the small sweep (Sect. 3.3.2's analysis on a 6 x 5 grid)
rm -f output/small.h5 output/small.h5.journal
echo "run: build/biped sweep sweeps/small.yaml -o output/small.h5 --threads $(nproc)"
src=0  # exit 1 = some points fell or failed: results, stored with their status
build/biped sweep sweeps/small.yaml -o output/small.h5 --threads "$(nproc)" || src=$?
if [ "$src" -eq 2 ] || [ ! -f output/small.h5 ]; then exit "${src/#0/1}"; fi
echo "run: build/biped analyze output/small.h5"
build/biped analyze output/small.h5
if /usr/bin/python3 -c 'import numpy, h5py, matplotlib' 2>/dev/null; then
  echo "run: /usr/bin/python3 scripts/plot_sweep.py output/small.h5"
  /usr/bin/python3 scripts/plot_sweep.py output/small.h5
fi
exit 0
