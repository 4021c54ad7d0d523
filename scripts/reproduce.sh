#!/usr/bin/env bash
# Run every experiment of Sects. 3.1-3.3 of van der Kooij et al. (2003) and write
# output/reproduction.md (the table paper vs biped) and the figures output/<name>_*.png.
#
#   bash scripts/reproduce.sh [--quick] [--only NAME,...] [--biped PATH] [--out DIR] [--set KEY=VALUE]
#
# The work is scripts/reproduce.py (Debian's /usr/bin/python3: numpy, h5py, matplotlib);
# see its docstring for the options, the statuses and the exit codes.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! /usr/bin/python3 -c "import numpy, h5py" 2>/dev/null; then
  echo "reproduce.sh: /usr/bin/python3 lacks numpy/h5py (bash scripts/setup.sh, or apt install python3-h5py)" >&2
  exit 2
fi
exec /usr/bin/python3 scripts/reproduce.py "$@"
