#!/usr/bin/env bash
# The approximation options of the controller against CPU and the first two steps:
#   controller.move_blocks 0 | 4 | 6, controller.prediction.relative_tolerance 1e-6 | 1e-4,
#   controller.iterations 1 | 2 | 3, controller.step_response linearized | nonlinear
# each on top of CONFIG (default configs/basic_gait.yaml), one option changed at a time, by
# `biped bench CONFIG --set key=value --json --repeat R` (the fastest of R walks). Prints a
# markdown table (option, CPU s, real-time factor, CPU per sample, steps landed, outcome, and
# S / T / V_TO of the first two steps) and keeps the JSON in output/bench_options/.
# V_TO of a step is the CoM speed at its toe-off: for step 1 that is the walking start's
# speed, for step 2 the first push-off's outcome. While the walk falls, an option that
# changes the gait changes how long it walks, so CPU per sample is the figure to compare,
# not CPU per walk.
#
#   bash scripts/bench_options.sh [CONFIG] [REPEAT]       (BIPED=path/to/biped to choose the binary)
set -euo pipefail
cd "$(dirname "$0")/.."
BIPED=${BIPED:-build/biped}
CONFIG=${1:-configs/basic_gait.yaml}
REPEAT=${2:-3}
PY=/usr/bin/python3
[[ -x "$BIPED" ]] || { echo "bench_options.sh: no biped binary at $BIPED (build it, or set BIPED=...)" >&2; exit 2; }
[[ -f "$CONFIG" ]] || { echo "bench_options.sh: no config $CONFIG" >&2; exit 2; }
[[ "$REPEAT" =~ ^[1-9][0-9]*$ ]] || { echo "bench_options.sh: REPEAT must be a positive integer, got '$REPEAT'" >&2; exit 2; }
dir=output/bench_options
mkdir -p "$dir"
variants=(
  "baseline|"
  "move_blocks=4|controller.move_blocks=4"
  "move_blocks=6|controller.move_blocks=6"
  "prediction rtol=1e-4|controller.prediction.relative_tolerance=1e-4"
  "iterations=2|controller.iterations=2"
  "iterations=3|controller.iterations=3"
  "step_response=nonlinear|controller.step_response=nonlinear"
)
files=()
for v in "${variants[@]}"; do
  name=${v%%|*}; set_=${v#*|}
  f="$dir/$(printf '%s' "$name" | tr -c 'A-Za-z0-9_.=-' '_').json"
  args=("$CONFIG" --json --repeat "$REPEAT")
  [[ -n "$set_" ]] && args+=(--set "$set_")
  rc=0; "$BIPED" bench "${args[@]}" >"$f" || rc=$?
  [[ $rc -le 1 ]] || { echo "bench_options.sh: biped bench ${args[*]} exited $rc" >&2; exit "$rc"; }
  files+=("$name|$f")
done
"$PY" - "${files[@]}" <<'PYEOF'
import json, sys
def f3(x, fmt="{:.3f}"):
    return "—" if x is None else fmt.format(x)
print("| option | CPU s | real-time factor | ms CPU / sample | samples | steps landed | outcome | step 1: S, T, V_TO | step 2: S, T, V_TO |")
print("|---|---|---|---|---|---|---|---|---|")
for arg in sys.argv[1:]:
    name, path = arg.split("|", 1)
    j = json.load(open(path))
    steps = j["steps_detail"]
    def st(i):
        if i >= len(steps): return "—"
        s = steps[i]
        if s["step_length"] is None:
            return f"no heel contact, V_TO {f3(s['push_off_speed'])} m/s"
        return f"{f3(s['step_length'])} m, {f3(s['step_time'])} s, {f3(s['push_off_speed'])} m/s"
    out = j["status"] + ("" if j["identical"] else " (repeats differ!)")
    if j["status"] != "walked":
        out += f" at {j['t_end']:.2f} s"
    print(f"| {name} | {j['cpu_seconds']:.3f} | {j['real_time_factor']:.2f} | {j['cpu_per_sample_ms']:.2f} | {j['samples']} | "
          f"{j['steps_landed']} | {out} | {st(0)} | {st(1)} |")
PYEOF
