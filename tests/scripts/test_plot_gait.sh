#!/usr/bin/env bash
# Smoke test of scripts/plot_gait.py: draws a walking run (qdmc; it may fall: that is what the
# diagnostic figure is for) and a passive run (no steps, no controller samples), checks the
# exit codes, the PNGs and the printed tables, and the exit code 2 on bad files.
#
#   bash tests/scripts/test_plot_gait.sh        (needs build/biped; skips without h5py etc.)
set -euo pipefail
cd "$(dirname "$0")/../.."
PY=/usr/bin/python3
if ! "$PY" -c "import numpy, h5py, matplotlib" 2>/dev/null; then
  echo "SKIP: $PY lacks numpy/h5py/matplotlib"; exit 0
fi
BIN=${BIPED_BINARY:-build/biped}   # ctest passes the built binary
[ -x "$BIN" ] || { echo "FAIL: $BIN missing (bash scripts/build.sh)"; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

rc=0; "$BIN" simulate configs/basic_gait.yaml -o "$tmp/walk.h5" >/dev/null 2>&1 || rc=$?
[ "$rc" -le 1 ] || fail "simulate basic_gait exit $rc"
"$BIN" simulate configs/passive_drop.yaml -o "$tmp/drop.h5" >/dev/null

"$PY" scripts/plot_gait.py "$tmp/walk.h5" --out "$tmp/out" >"$tmp/walk.txt" || fail "plot walk exit $?"
"$PY" scripts/plot_gait.py "$tmp/drop.h5" --out "$tmp/out" >"$tmp/drop.txt" || fail "plot drop exit $?"
for stem in walk drop; do
  for fig in stick phase angles moments grf diagnostic; do
    f="$tmp/out/${stem}_${fig}.png"
    [ -s "$f" ] || fail "$f not written"
    head -c 8 "$f" | grep -q PNG || fail "$f is not a PNG"
  done
done
grep -q "Table 1 human" "$tmp/walk.txt" || fail "walk: no work table"
grep -q "steps (from /runs/0/steps)" "$tmp/walk.txt" || fail "walk: no step table"
grep -q "steps: none" "$tmp/drop.txt" || fail "drop: should say it has no steps"

rc=0; "$PY" scripts/plot_gait.py "$tmp/missing.h5" --out "$tmp/out" 2>/dev/null || rc=$?
[ "$rc" -eq 2 ] || fail "missing file: exit $rc, expected 2"
echo "not hdf5" >"$tmp/junk.h5"
rc=0; "$PY" scripts/plot_gait.py "$tmp/junk.h5" --out "$tmp/out" 2>/dev/null || rc=$?
[ "$rc" -eq 2 ] || fail "unreadable file: exit $rc, expected 2"
echo "PASS: plot_gait.py"
