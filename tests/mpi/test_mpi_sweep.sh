#!/usr/bin/env bash
# The MPI sweep (BIPED_MPI builds; ctest MpiSweep, README "Sweeps over MPI"), on a 6-point grid
# of one-cycle walks (tests/data/sweep/base.yaml) that stores trajectories:
#   1. `mpirun -n 2` gives /points bit-identical to the single-process sweep (every dataset
#      but cpu_seconds, which is marked reproducible = 0), every point's /runs/<p>, and both
#      ranks computed points;
#   2. a worker rank SIGKILLed mid-sweep: mpirun ends the job, rank 0 says which points were in
#      flight, the journal holds every point finished before the kill, and `mpirun ... --resume`
#      computes exactly the others and ends with the same /points.
# Needs BIPED_BINARY (an MPI build of biped), MPIEXEC (OpenMPI's mpirun) and /usr/bin/python3
# with h5py (skipped, exit 77, without h5py).
set -euo pipefail
: "${BIPED_BINARY:?set BIPED_BINARY to an MPI build of biped}"
MPIEXEC=${MPIEXEC:-mpirun}
SRC=${BIPED_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
PY=/usr/bin/python3
if ! "$PY" -c "import h5py, numpy" 2>/dev/null; then echo "SKIP: no h5py"; exit 77; fi

# OpenMPI in CI: root, 2 cores for 2 ranks (+ ctest's other tests), containers without ptrace
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_btl_vader_single_copy_mechanism=none
export OMP_NUM_THREADS=1
MPIRUN=("$MPIEXEC" -n 2 --oversubscribe)

work=$(mktemp -d /tmp/biped_mpi_sweep.XXXXXX)
trap 'rm -rf "$work"' EXIT
cat > "$work/six.yaml" <<YAML
description: six points for the MPI test
base: $SRC/tests/data/sweep/base.yaml
grid:
  gait.push_off_speed: [1.1, 1.25]
  gait.step_length: {from: 0.65, to: 0.75, step: 0.05}
store_trajectories: true
YAML

fail() { echo "FAIL: $*" >&2; exit 1; }
# exit 0 (all walked) or 1 (some fell: a result) are a finished sweep; anything else is not
run_ok() { local rc=0; "$@" || rc=$?; [ "$rc" -le 1 ] || fail "exit $rc: $*"; }

# point records in a journal (sweep/journal.hpp: magic, type, n, payload, crc)
journal_points() {
  "$PY" - "$1" <<'PY'
import struct, sys
d = open(sys.argv[1], 'rb').read(); i = n = 0
while i + 12 <= len(d):
    magic, typ, ln = struct.unpack_from('<III', d, i)
    if magic != 0x524A5342 or i + 16 + ln > len(d): break
    n += typ == 3; i += 16 + ln
print(n)
PY
}

# /points of two files, bit for bit (cpu_seconds excepted); with a third argument the runs too
compare() {
  "$PY" - "$@" <<'PY'
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], 'r'), h5py.File(sys.argv[2], 'r')
pa, pb = a['points'], b['points']
assert sorted(pa) == sorted(pb), (sorted(pa), sorted(pb))
for k in pa:
    if pa[k].attrs.get('reproducible', 1) == 0: continue
    x, y = pa[k][()], pb[k][()]
    if x.dtype.kind == 'f':
        same = x.tobytes() == y.tobytes()
    else:
        same = list(x) == list(y)
    assert same, f'/points/{k} differs: {x} vs {y}'
assert b.attrs['status'] in (b'complete', 'complete'), b.attrs['status']
n = pa['status'].shape[0]
assert (pb['status'][()] >= 0).all(), 'points not run'
if len(sys.argv) > 3:
    for p in range(n):
        assert f'runs/{p}/time' in b, f'/runs/{p} missing'
        assert np.array_equal(a[f'runs/{p}/time'][()], b[f'runs/{p}/time'][()]), f'/runs/{p}/time differs'
print(f'same /points ({len(pa)} datasets, {n} points)')
PY
}

# ---- 1. the single-process sweep against mpirun -n 2 ----
run_ok "$BIPED_BINARY" sweep "$work/six.yaml" -o "$work/one.h5" --threads 2 > "$work/one.out" 2> "$work/one.err"
run_ok "${MPIRUN[@]}" "$BIPED_BINARY" sweep "$work/six.yaml" -o "$work/mpi.h5" --threads 1 \
  > "$work/mpi.out" 2> "$work/mpi.err"
cat "$work/mpi.out"
grep -q "on 2 MPI ranks" "$work/mpi.out" || fail "the sweep did not run on 2 ranks"
stats=$(grep "rank 0 wrote" "$work/mpi.err") || { cat "$work/mpi.err"; fail "no writer statistics"; }
echo "$stats"
remote=$(sed -E 's/.*wrote 6 results \(([0-9]+) from other ranks\).*/\1/' <<<"$stats")
[ "$remote" -ge 1 ] && [ "$remote" -le 5 ] || fail "rank 1 computed $remote of 6 points: the queue did not share them"
compare "$work/one.h5" "$work/mpi.h5" runs
"$PY" -c "
import h5py, sys
f = h5py.File('$work/mpi.h5', 'r'); inv = f['sweep/invocations']
assert int(inv['threads'][0]) == 2, inv['threads'][()]
assert 'runs_pending' not in f.attrs or not f.attrs['runs_pending']
" || fail "/sweep/invocations does not record 2 threads"
[ ! -e "$work/mpi.h5.journal" ] && [ ! -e "$work/mpi.h5.runs" ] || fail "journal or runs folder left behind"

# ---- 2. a worker rank killed, then --resume ----
"${MPIRUN[@]}" "$BIPED_BINARY" sweep "$work/six.yaml" -o "$work/kill.h5" --threads 1 \
  > "$work/kill.out" 2> "$work/kill.err" &
launcher=$!
worker=""
for _ in $(seq 1 600); do  # up to 60 s for the first journaled point
  if [ -z "$worker" ]; then
    for p in $(pgrep -P "$launcher" || true); do
      if tr '\0' '\n' < "/proc/$p/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=1"; then worker=$p; fi
    done
  fi
  if [ -n "$worker" ] && [ -e "$work/kill.h5.journal" ] && [ "$(journal_points "$work/kill.h5.journal")" -ge 1 ]; then break; fi
  sleep 0.1
done
[ -n "$worker" ] || fail "no rank 1 process under mpirun"
kill -9 "$worker"
rc=0; wait "$launcher" || rc=$?
cat "$work/kill.err"
[ "$rc" -ne 0 ] || fail "mpirun exited 0 although rank 1 was killed"
[ -e "$work/kill.h5.journal" ] || fail "no journal after the kill"
done_before=$(journal_points "$work/kill.h5.journal")
echo "killed rank 1 (pid $worker): mpirun exit $rc, $done_before of 6 points journaled"
[ "$done_before" -ge 1 ] && [ "$done_before" -lt 6 ] || fail "$done_before points journaled before the kill"
grep -q "terminated by SIGTERM" "$work/kill.err" || fail "rank 0 did not say it was terminated"
"$PY" -c "import h5py; h5py.File('$work/kill.h5', 'r')['points/status'][()]" || fail "kill.h5 unreadable after the kill"

run_ok "${MPIRUN[@]}" "$BIPED_BINARY" sweep "$work/six.yaml" -o "$work/kill.h5" --threads 1 --resume \
  > "$work/resume.out" 2> "$work/resume.err"
cat "$work/resume.out"
grep -q "resuming '$work/kill.h5': $done_before of 6 points done, $((6 - done_before)) to compute" "$work/resume.err" \
  || { cat "$work/resume.err"; fail "resume did not find the journaled points"; }
grep -q "($done_before done before this run, $((6 - done_before)) computed now" "$work/resume.out" \
  || fail "resume computed other than the missing points"
compare "$work/one.h5" "$work/kill.h5" runs
echo "PASS"
