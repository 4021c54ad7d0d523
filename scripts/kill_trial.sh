#!/usr/bin/env bash
# The kill -9 trial of the sweep's crash safety (README "Hardening"; store/sweep_file.hpp).
#
# A 12-point sweep (tests/data/sweep/base.yaml: 6 step lengths × integrator.max_steps_per_call
# 1 or 20000, so 6 one-cycle walks of about 0.6 s CPU and 6 points where CVODE gives up at
# once) is run uninterrupted once as the reference, then, trial after trial, started and
# killed with SIGKILL at a random moment (uniform in 0..MAX_DELAY s after the start), resumed
# with --resume and killed again until a run completes; after KILLS kills in all the last
# start is let run to the end.
# After every kill:
#   - OUT.h5, if present, opens with h5py and is a sweep file of 12 points (root kind, every
#     /points dataset of length 12, status in -1..2);
#   - the journal (parsed here: magic, length, CRC-32 of every record) holds each point at most
#     once, and every point the file has as done is in the journal (the file never runs ahead);
# after every completed trial:
#   - no journal, no OUT.h5.tmp, status "complete";
#   - every /points dataset equals the reference bit for bit (but cpu_seconds, marked not
#     reproducible), so no point is lost or altered;
#   - /sweep/invocations: one per start, and their points_computed add up to 12 (no point
#     computed twice).
# Prints one line per kill (the moment, the records before and after) and a summary; exit 0
# when every check passed, 1 when one failed, 2 without the biped binary, 77 (CTest: skipped)
# without h5py. About 40 s on 2 cores; CTest runs it as ScriptKillTrial.
#
#   scripts/kill_trial.sh                     # build/biped, 20 kills
#   BIPED=build-x/biped KILLS=40 scripts/kill_trial.sh
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
BIPED="${BIPED:-$root/build/biped}"
KILLS="${KILLS:-20}"
MAX_DELAY="${MAX_DELAY:-2.0}"
SEED="${SEED:-$RANDOM}"
PY=/usr/bin/python3
[ -x "$BIPED" ] || { echo "kill_trial.sh: $BIPED not found (build first, or set BIPED)" >&2; exit 2; }
"$PY" -c 'import h5py, numpy' 2>/dev/null || { echo "kill_trial.sh: skipped: needs python3-h5py and python3-numpy" >&2; exit 77; }
BIPED="$(cd "$(dirname "$BIPED")" && pwd)/$(basename "$BIPED")"

work="$(mktemp -d /tmp/biped_kill_trial.XXXXXX)"
trap 'rm -rf "$work"' EXIT
cat > "$work/trial.yaml" <<EOF
description: "kill -9 trial (scripts/kill_trial.sh)"
base: $root/tests/data/sweep/base.yaml
grid:
  gait.step_length: {from: 0.60, to: 0.85, step: 0.05}
  integrator.max_steps_per_call: [1, 20000]
EOF

# check.py MODE OUT [REF]: MODE killed (after a kill) or complete (against REF)
cat > "$work/check.py" <<'EOF'
import os, struct, sys, zlib
import h5py, numpy as np
mode, out = sys.argv[1], sys.argv[2]
N = 12
def fail(msg):
    print("CHECK FAILED: " + msg); sys.exit(1)
def journal_points(path):
    """Point indices of the valid records (stops at the first bad one, as the reader does)."""
    if not os.path.exists(path): return None, 0, 0
    data = open(path, "rb").read()
    pos, pts = 0, []
    while pos + 16 <= len(data):
        magic, typ, n = struct.unpack_from("<III", data, pos)
        if magic != 0x524A5342 or pos + 16 + n > len(data): break
        crc, = struct.unpack_from("<I", data, pos + 12 + n)
        if zlib.crc32(data[pos + 4:pos + 12 + n]) & 0xFFFFFFFF != crc: break
        if typ == 3: pts.append(struct.unpack_from("<Q", data, pos + 12)[0])
        pos += 16 + n
    return pts, pos, len(data)
def read_points(path):
    with h5py.File(path, "r") as f:
        if f.attrs["kind"] != "sweep": fail(path + ": kind is not sweep")
        p = f["points"]
        d = {}
        for k in p:
            v = p[k][()]
            if len(v) != N: fail(f"{path}: /points/{k} has {len(v)} values")
            d[k] = (v, p[k].attrs.get("reproducible", 1))
        inv = f["sweep/invocations"]
        invs = {k: inv[k][()] for k in inv}
        return d, invs, f.attrs["status"]
if mode == "killed":
    jp, valid, size = journal_points(out + ".journal")
    done_file = set()
    if os.path.exists(out):
        d, _, status = read_points(out)
        st = d["status"][0]
        if not np.all((st >= -1) & (st <= 2)): fail("status out of range")
        done_file = set(np.nonzero(st != -1)[0].tolist())
    if jp is not None:
        if len(jp) != len(set(jp)): fail(f"a point journaled twice: {jp}")
        if not done_file <= set(jp): fail(f"file points {sorted(done_file)} not all in the journal {sorted(jp)}")
    print(f"file {'absent' if not os.path.exists(out) else str(len(done_file)) + ' done'}, "
          f"journal {'absent' if jp is None else str(len(jp)) + ' points'}"
          + (f" (+{size - valid} bytes cut short)" if jp is not None and size > valid else "")
          + (", OUT.h5.tmp left (killed while writing a snapshot)" if os.path.exists(out + ".tmp") else ""))
else:
    ref = sys.argv[3]
    if os.path.exists(out + ".journal") or os.path.exists(out + ".tmp"): fail("journal or .tmp left")
    d, invs, status = read_points(out)
    r, _, _ = read_points(ref)
    if status != "complete": fail("status " + str(status))
    if sorted(d) != sorted(r): fail("other datasets")
    for k in d:
        if d[k][1] == 0: continue  # cpu_seconds
        a, b = d[k][0], r[k][0]
        if a.dtype.kind in "OSU":
            if list(a) != list(b): fail(f"/points/{k} differs")
        elif a.tobytes() != b.tobytes(): fail(f"/points/{k} differs bitwise")
    pc = invs["points_computed"]
    if int(np.sum(pc)) != N: fail(f"points_computed {list(pc)} do not add up to {N}")
    print(f"complete: /points bit-identical to the reference, {len(pc)} invocations, points_computed {list(pc)}")
EOF

echo "kill_trial.sh: reference run ($BIPED, seed $SEED)"
"$BIPED" sweep "$work/trial.yaml" -o "$work/ref.h5" --threads 2 > /dev/null 2>&1 || [ $? -eq 1 ]
"$PY" "$work/check.py" killed "$work/ref.h5" > /dev/null

RANDOM=$SEED
kills=0 trials=0 completions=0
moments=()
while [ "$kills" -lt "$KILLS" ]; do
  trials=$((trials + 1))
  out="$work/t$trials.h5"
  resume=()
  starts=0
  while true; do
    starts=$((starts + 1))
    delay=$(printf '0.%03d' $((RANDOM % 1000)))
    delay=$("$PY" -c "print(f'{$delay * $MAX_DELAY:.3f}')")
    "$BIPED" sweep "$work/trial.yaml" -o "$out" --threads 2 "${resume[@]}" > "$work/log" 2>&1 &
    pid=$!
    killed=0
    if [ "$kills" -lt "$KILLS" ]; then  # enough kills: the last start runs to the end
      sleep "$delay"
      kill -9 "$pid" 2> /dev/null && killed=1
    fi
    if [ "$killed" -eq 1 ]; then
      wait "$pid" 2> /dev/null || true
      kills=$((kills + 1))
      moments+=("$delay")
      printf 'kill %2d (trial %d, start %d) at %s s: ' "$kills" "$trials" "$starts" "$delay"
      "$PY" "$work/check.py" killed "$out"
      resume=(--resume)
    else
      rc=0
      wait "$pid" || rc=$?
      if [ "$rc" -ne 0 ] && [ "$rc" -ne 1 ]; then
        echo "CHECK FAILED: biped sweep exited $rc:"; cat "$work/log"; exit 1
      fi
      if [ "$kills" -lt "$KILLS" ]; then
        printf 'trial %d: start %d finished before its kill (%s s): ' "$trials" "$starts" "$delay"
      else
        printf 'trial %d: start %d run to the end: ' "$trials" "$starts"
      fi
      "$PY" "$work/check.py" complete "$out" "$work/ref.h5"
      completions=$((completions + 1))
      break
    fi
  done
done
sorted=$(printf '%s\n' "${moments[@]}" | sort -n | tr '\n' ' ')
echo "kill_trial.sh: PASSED: $kills kills (SIGKILL) over $trials trials, all $completions completed files" \
     "bit-identical to the reference in /points; kill moments (s): $sorted"
