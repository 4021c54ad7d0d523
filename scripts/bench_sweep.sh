#!/usr/bin/env bash
# Sweep throughput: `biped sweep SWEEP --threads 1` and `--threads 2` (default
# sweeps/small.yaml, 30 walks), wall clock of each, runs per minute, the parallel speed-up
# and efficiency (speed-up / threads), the CPU per point, and a check that the two files'
# /points are bit-identical (every dataset under /points compared as raw bytes, NaNs
# included, strings as strings, with /usr/bin/python3 and h5py; cpu_seconds, marked
# reproducible = 0 in the file, is a timing and left out).
#
#   bash scripts/bench_sweep.sh [SWEEP] [THREADS...]     (default: sweeps/small.yaml 1 2)
#   BIPED=build-exp/biped bash scripts/bench_sweep.sh
#
# Files: output/bench_sweep_t<N>.h5 (replaced). Exit 0 when the files agree, 1 when they
# differ, 2 on bad usage. Wall times are of this machine as loaded at the time: run it on an
# idle machine for figures to compare.
set -euo pipefail
cd "$(dirname "$0")/.."
BIPED=${BIPED:-build/biped}
PY=/usr/bin/python3
SWEEP=${1:-sweeps/small.yaml}
shift || true
THREADS=("$@")
[[ ${#THREADS[@]} -gt 0 ]] || THREADS=(1 2)
[[ -x "$BIPED" ]] || { echo "bench_sweep.sh: no biped binary at $BIPED (build it, or set BIPED=...)" >&2; exit 2; }
[[ -f "$SWEEP" ]] || { echo "bench_sweep.sh: no sweep file $SWEEP" >&2; exit 2; }
for t in "${THREADS[@]}"; do
  [[ "$t" =~ ^[1-9][0-9]*$ ]] || { echo "bench_sweep.sh: threads must be positive integers, got '$t'" >&2; exit 2; }
done
"$PY" -c "import h5py, numpy" 2>/dev/null || { echo "bench_sweep.sh: $PY lacks h5py/numpy (apt install python3-h5py)" >&2; exit 2; }
mkdir -p output
echo "bench_sweep: $SWEEP on $(lscpu | sed -n 's/^Model name: *//p') ($(nproc) CPUs), load average $(cut -d' ' -f1-3 /proc/loadavg)"
args=()
for t in "${THREADS[@]}"; do
  out=output/bench_sweep_t$t.h5
  rm -f "$out" "$out.journal" "$out.tmp"
  start=$(date +%s.%N)
  rc=0; "$BIPED" sweep "$SWEEP" -o "$out" --threads "$t" >/dev/null 2>output/bench_sweep_t$t.log || rc=$?
  end=$(date +%s.%N)
  [[ $rc -le 1 ]] || { echo "bench_sweep.sh: biped sweep --threads $t exited $rc (output/bench_sweep_t$t.log)" >&2; exit 1; }
  args+=("$t" "$out" "$(echo "$end - $start" | bc -l)")
done
"$PY" - "${args[@]}" <<'PYEOF'
import sys
import h5py, numpy as np
a = sys.argv[1:]
runs = [(int(a[i]), a[i + 1], float(a[i + 2])) for i in range(0, len(a), 3)]
def points(path):
    with h5py.File(path, "r") as f:
        d = {}
        def keep(n, o):  # datasets marked reproducible = 0 (cpu_seconds, a timing) are left out
            if isinstance(o, h5py.Dataset) and int(o.attrs.get("reproducible", 1)) != 0:
                d[n] = o[()]
        f["points"].visititems(keep)
        st = f["points/status"][()]
        cpu = f["points/cpu_seconds"][()] if "cpu_seconds" in f["points"] else None
        return d, st, cpu
base_t, base_wall = runs[0][0], runs[0][2]
ref, _, _ = points(runs[0][1])
print("| threads | points | walked / fell / failed | wall s | runs/min | speed-up | efficiency | CPU s per point (mean) | /points |")
print("|---|---|---|---|---|---|---|---|---|")
ok = True
for t, path, wall in runs:
    d, st, cpu = points(path)
    same = d.keys() == ref.keys() and all(
        d[k].dtype == ref[k].dtype and d[k].shape == ref[k].shape and
        (d[k].tobytes() == ref[k].tobytes() if d[k].dtype.kind != "O" else list(d[k]) == list(ref[k]))
        for k in d)
    ok = ok and same
    n = len(st)
    speedup = base_wall / wall * 1.0
    # efficiency relative to the first thread count: speed-up / (threads / base threads)
    eff = speedup / (t / base_t)
    cpu_mean = float(np.nanmean(cpu)) if cpu is not None else float("nan")
    print(f"| {t} | {n} | {(st == 0).sum()} / {(st == 1).sum()} / {(st == 2).sum()} | {wall:.1f} | {n / wall * 60:.1f} | "
          f"{speedup:.2f} | {eff * 100:.0f} % | {cpu_mean:.2f} | {'bit-identical' if same else 'DIFFER'} |")
sys.exit(0 if ok else 1)
PYEOF
