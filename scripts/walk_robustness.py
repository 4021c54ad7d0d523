#!/usr/bin/python3
"""How robust is a walking config? Walks it from a grid of walking starts and counts the steps.

    /usr/bin/python3 scripts/walk_robustness.py CONFIG [--set key=value ...] [--label NAME]
        [--speeds 1.15,1.2,1.25,1.3,1.35] [--angles 13,15,17] [--jobs 2] [--biped build/biped]
        [--from WALK.h5 [--toe-offs 3-22]]

Each start is `initial_state.walking.speed` x `initial_state.walking.stance_leg_angle` (the
walking start's CoM speed and stance-leg angle, configs/defaults.yaml); with --from FILE.h5
[--toe-offs 3-22] each start is instead that recorded walk's state at one of its toe-offs
(initial_state.posture: recorded), i.e. the ensemble is of starts on the gait itself. For each walk it counts
the *good steps*: the steps, from the first one on, that land (heel contact) with a step
length within 10 % of the command, until the first that does not or the walk ends. A steady
gait that is robust to its start gives `gait.cycles` x 2 good steps from every start; the
paper reports convergence "within one step" from its initial conditions (Sect. 3.1).

Prints one line per start and a summary (mean, min, max good steps, how many starts reached
six, and how many walked all their cycles), and the means of the gait's figures (speed, S, T,
double support, V_TO, E_m, and `stride_change_deg`: per walk the median over strides 3 on of
the largest segment-angle change between same-leg heel contacts, 0 for a steady gait) with
their standard errors over the walks that walked all their cycles: the way to compare two settings of a chaotic walk; and how many of those walks had a
flight phase of 0.05 s or more (per start: `flights`, `longest_flight`), and where the falls
happen (`fell_by_steps`: how many fell after 0-3, 4-7, ... steps; `past_transient_walked` of
`past_transient`: of the starts that landed 8 steps or more, how many walked all their cycles,
the gait's own survival once the start's transient is over). --json prints the same as one JSON
object; --compare A.json B.json prints B's means against A's, in % of A's, with the standard
error of the difference.

    /usr/bin/python3 scripts/walk_robustness.py --compare A.json B.json
Exit status 2 for bad arguments, 1 if biped could not be run.
"""
import argparse
import concurrent.futures
import json
import math
import os
import subprocess
import sys
import tempfile


def good_steps(steps, commanded):
    n = 0
    for s in steps:
        if s["t_heel_contact"] > 0 and abs(s["step_length"] - commanded) <= 0.1 * commanded:
            n += 1
        else:
            break
    return n


# The gait figures of each walk (biped simulate --json) that the summary averages.
FLIGHT_S = 0.05  # s: a flight phase this long is not a hop at a toe-off (scripts/reproduce.py)
LAUNCH_FIGURES = ("com_vx_start_m_per_s", "com_vy_start_m_per_s", "com_vy_end_m_per_s", "front_vertical_impulse_Ns",
                  "back_vertical_impulse_Ns", "front_knee_flexion_mean_deg")
TOE_OFF_WINDOW_S = 0.02  # s: a flight that begins this soon after a toe-off is the push-off's
DESCRIPTORS = ("mean_speed", "step_length", "step_time", "double_support_time", "push_off_speed", "E_m",
               "stride_change_deg")
SETTLED_FROM_STRIDE = 3  # strides 1-2 carry the start-up; a steady gait's later ones are 0


def stride_change_deg(d):
    """The median, over strides 3 on, of the largest segment-angle change between same-leg heel
    contacts (biped simulate's `convergence`, gait/summary.hpp): what the gait keeps changing
    by once the start-up is over; 0 for a steady gait. None with fewer strides."""
    v = [c["angle_deg"] for c in (d.get("convergence") or [])[SETTLED_FROM_STRIDE - 1:]]
    return median(v) if v else None


TRANSIENT_STEPS = 8  # steps: four strides, past which a start's transient has mostly died out (session 20)
FALL_BINS = ((0, 3), (4, 7), (8, 11), (12, 15), (16, 19), (20, None))


def falls_by_steps(rows):
    """Where the falls happen: per bin of steps landed before the fall ("0-3", ..., "20+"), how
    many of the rows that did not walk all their cycles fell there; and of the starts that
    landed TRANSIENT_STEPS steps or more (the walks that walked included), how many then walked
    all their cycles. Falls in the first steps are the start's transient (the walking start's
    swing leg is not the gait's); the share walked of those past it is the cycle's own survival.
    Every walk that walked is past it, so past_transient_walked is starts_walked, kept beside
    past_transient so that the fraction reads from one place."""
    fell = [r for r in rows if r["status"] != "walked"]
    bins = {}
    for lo, hi in FALL_BINS:
        key = f"{lo}-{hi}" if hi is not None else f"{lo}+"
        bins[key] = sum(r["steps"] >= lo and (hi is None or r["steps"] <= hi) for r in fell)
    past = [r for r in rows if r["status"] == "walked" or r["steps"] >= TRANSIENT_STEPS]
    return {"fell_by_steps": bins, "past_transient": len(past),
            "past_transient_walked": sum(r["status"] == "walked" for r in past)}


def ensemble_means(rows):
    """Mean and standard error of each descriptor over the walks that walked all their cycles.

    A walk is a chaotic function of its start and of rounding (README "Speed"): two settings
    that differ by rounding only give different walks from the same start, so settings are
    compared by these means over many starts, not walk by walk."""
    out = {"walks": len(rows)}
    for k in DESCRIPTORS:
        v = [r[k] for r in rows if r.get(k) is not None]
        if not v:
            continue
        m = sum(v) / len(v)
        sd = (sum((x - m) ** 2 for x in v) / (len(v) - 1)) ** 0.5 if len(v) > 1 else 0.0
        out[k] = {"mean": m, "sem": sd / len(v) ** 0.5}
    return out


def compare(a, b):
    """Rows (descriptor, mean A, mean B, B − A in % of A, its standard error in %) of two
    summaries' walked_means: B against A."""
    rows = []
    for k in DESCRIPTORS:
        if k not in a or k not in b or a[k]["mean"] == 0:
            continue
        ma, mb = a[k]["mean"], b[k]["mean"]
        se = (a[k]["sem"] ** 2 + b[k]["sem"] ** 2) ** 0.5
        rows.append((k, ma, mb, 100.0 * (mb - ma) / abs(ma), 100.0 * se / abs(ma)))
    return rows


def print_compare(path_a, path_b):
    try:
        with open(path_a) as fa, open(path_b) as fb:
            da, db = json.load(fa), json.load(fb)
        wa, wb = da["walked_means"], db["walked_means"]
    except (OSError, ValueError, KeyError) as e:
        sys.stderr.write(f"walk_robustness.py --compare: {e}\n")
        sys.exit(2)
    print(f"A {path_a}: {da['starts_walked']}/{da['starts']} walked, good steps {da['mean_good_steps']:.2f}")
    print(f"B {path_b}: {db['starts_walked']}/{db['starts']} walked, good steps {db['mean_good_steps']:.2f}")
    print(f"  {'descriptor':22s} {'A':>10s} {'B':>10s} {'B - A':>9s} {'s.e.':>7s}")
    for k, ma, mb, d, se in compare(wa, wb):
        print(f"  {k:22s} {ma:10.4f} {mb:10.4f} {d:+8.2f}% {se:6.2f}%")


def flight_step(steps, t):
    """Where a flight phase that begins at t lies among a walk's steps (its JSON's
    steps_detail): ('double support', i) when between step i's heel contact and TOE_OFF_WINDOW_S
    after step i + 1's toe-off — the push-off launched the body (the CoM is already rising, and
    the walker times a toe-off at its sample, up to one sample time after the lift-off);
    ('swing', i) when later in step i's swing, before its heel contact; ('', None) otherwise.
    A heel contact of 0 (or missing, or not finite) is a step that did not land. Also used by
    scripts/reproduce.py."""
    def landed_at(a):
        x = a.get("t_heel_contact")
        return x if isinstance(x, (int, float)) and math.isfinite(x) else 0.0
    for i, (a, b) in enumerate(zip(steps, steps[1:])):
        if 0.0 < landed_at(a) <= t <= b["t_toe_off"] + TOE_OFF_WINDOW_S:
            return "double support", i
    for i, a in enumerate(steps):
        if a["t_toe_off"] <= t and (landed_at(a) <= 0.0 or t <= landed_at(a)):
            return "swing", i
    return "", None


def first_long_flight(d):
    """(t_start, 'double support' | 'swing' | '') of the walk's first flight phase of FLIGHT_S
    or more, from its JSON (flights_detail against steps_detail, flight_step); (None, '') if
    none."""
    long = [f for f in d.get("flights_detail", []) if f["duration"] >= FLIGHT_S]
    if not long:
        return None, ""
    t = long[0]["t_start"]
    return t, flight_step(d.get("steps_detail", []), t)[0]


def swing_flight_knee(d, h5path):
    """For a walk whose first flight of FLIGHT_S or more begins in a swing: the stance knee's
    flexion at that swing's toe-off (deg) and its fastest extension from the toe-off to the
    flight (deg/s), from the walk's file (the definitions of swing_report.py); None when the
    flight is not in a swing, or h5py is missing."""
    t_flight, _ = first_long_flight(d)
    where, i = flight_step(d.get("steps_detail", []), t_flight) if t_flight is not None else ("", None)
    if where != "swing":
        return None
    try:
        import h5py
        import numpy as np
    except ImportError:
        return None
    step = d["steps_detail"][i]
    stance = 0 if step["swing"] == "left" else 1
    with h5py.File(h5path, "r") as f:
        t = f["runs/0/time"][:]
        knee = f["runs/0/joint_angle"][:, 3 * stance + 1]
    m = (t >= step["t_toe_off"]) & (t <= t_flight)
    if m.sum() < 2:
        return None
    rate = np.degrees(np.gradient(knee, t))[m]
    return {"knee_flexion_toe_off_deg": float(-np.degrees(knee[m][0])), "knee_peak_extension_rate_deg_per_s": float(rate.max())}


def push_off_launch(d, h5path):
    """For a walk whose first flight of FLIGHT_S or more begins in a double support (a push-off
    that launched the body): that push-off's row of swing_report.py --push-off (the CoM's speed
    and vertical velocity at heel contact and toe-off, the feet's vertical impulses, the front
    knee's flexion, the joints' moments); None otherwise, or without h5py."""
    t_flight, _ = first_long_flight(d)
    where, i = flight_step(d.get("steps_detail", []), t_flight) if t_flight is not None else ("", None)
    if where != "double support":
        return None
    try:
        import h5py
        import numpy as np
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import swing_report
    except ImportError:
        return None
    with h5py.File(h5path, "r") as f:
        rows = swing_report.push_offs(f["runs/0"], np)
    # the push-off after step i's heel contact (swing_report numbers steps from 1)
    return next((r for r in rows if r["step"] == i + 1), None)


def median(v):
    v = sorted(v)
    n = len(v)
    return None if n == 0 else (v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2]))


def grid_start(speed, angle):
    """A walking-posture start: (its fields in the row, its --set overrides, its name)."""
    return ({"speed": speed, "stance_leg_angle": angle},
            [f"initial_state.walking.speed={speed}", f"initial_state.walking.stance_leg_angle={angle}"],
            f"speed {speed:.2f} angle {angle:4.1f}")


def recorded_start(path, toe_off):
    """A start from a recorded walk's toe-off (initial_state.posture: recorded)."""
    return ({"toe_off": toe_off},
            ["initial_state.posture=recorded", f"initial_state.recorded.file={path}",
             f"initial_state.recorded.toe_off={toe_off}"],
            f"toe-off {toe_off:3d}")


def toe_off_list(text):
    """'3-22' or '3,5,9' (or both, comma-separated) -> [3, ..., 22]."""
    out = []
    for part in text.split(","):
        lo, _, hi = part.strip().partition("-")
        a, b = int(lo), int(hi) if hi else int(lo)
        if a < 1 or b < a:
            raise ValueError(part)
        out += range(a, b + 1)
    return out


def walk(biped, config, sets, start, workdir, inspect=None):
    """One start: biped simulate's JSON summary, with the flight figures read from its file
    (then removed); inspect(summary, file), when given, is called before the removal and its
    answer kept as summary["_inspect"] (scripts/reproduce.py: which way a fall went)."""
    fields, start_sets, name = start
    out = os.path.join(workdir, "walk_" + "_".join(str(v) for v in fields.values()) + ".h5")
    cmd = [biped, "simulate", config, "--json", "-o", out]
    for s in sets + start_sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode == 2:
        sys.stderr.write(r.stderr)
        sys.exit(2)
    try:
        d = json.loads(r.stdout)
    except json.JSONDecodeError:
        sys.stderr.write(f"biped gave no JSON for {name}: {r.stderr}\n")
        sys.exit(1)
    if os.path.exists(out):
        d["_swing_flight_knee"] = swing_flight_knee(d, out)
        d["_push_off_launch"] = push_off_launch(d, out)
        if inspect is not None:
            d["_inspect"] = inspect(d, out)
        os.remove(out)
    return d


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("config", nargs="?")
    ap.add_argument("--set", action="append", default=[], metavar="key=value")
    ap.add_argument("--label", default="")
    ap.add_argument("--speeds", default="1.15,1.2,1.25,1.3,1.35")
    ap.add_argument("--angles", default="13,15,17")
    ap.add_argument("--from", dest="from_file", metavar="FILE.h5",
                    help="start from this recorded walk's toe-offs instead of the speed x angle grid")
    ap.add_argument("--toe-offs", default="3-22", help="with --from: which toe-offs, e.g. 3-22 or 5,9,12")
    ap.add_argument("--step-length", type=float, default=0.75, help="the commanded S (m)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--biped", default=os.path.join(os.path.dirname(__file__), "..", "build", "biped"))
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--compare", nargs=2, metavar=("A.json", "B.json"),
                    help="compare two --json summaries: the walked means of B against A")
    a = ap.parse_args()
    if a.compare:
        print_compare(*a.compare)
        return
    if not a.config:
        ap.error("a config is needed (or --compare A.json B.json)")
    try:
        speeds = [float(x) for x in a.speeds.split(",")]
        angles = [float(x) for x in a.angles.split(",")]
    except ValueError:
        ap.error("--speeds and --angles take comma-separated numbers")
    if not os.path.exists(a.biped):
        ap.error(f"{a.biped} not found (build it first: bash scripts/build.sh)")
    if a.from_file:
        try:
            toe_offs = toe_off_list(a.toe_offs)
        except ValueError:
            ap.error("--toe-offs takes whole numbers from 1, e.g. 3-22 or 5,9,12")
        starts = [recorded_start(os.path.abspath(a.from_file), k) for k in toe_offs]
    else:
        starts = [grid_start(v, g) for v in speeds for g in angles]
    with tempfile.TemporaryDirectory() as tmp, concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        runs = list(ex.map(lambda s: walk(a.biped, a.config, a.set, s, tmp), starts))
    rows = []
    for (fields, _, name), d in zip(starts, runs):
        rows.append({
            **fields, "_name": name, "status": d["status"], "t_end": d["t_end"],
            "steps": d["steps"], "good_steps": good_steps(d["steps_detail"], a.step_length),
            "push_off_speeds": [round(s["push_off_speed"], 3) for s in d["steps_detail"]],
            "step_lengths": [round(s["step_length"], 3) for s in d["steps_detail"]],
            "flights": d.get("flights"), "longest_flight": d.get("longest_flight"),
            **dict(zip(("first_long_flight", "first_long_flight_in"), first_long_flight(d))),
            "swing_flight_knee": d.get("_swing_flight_knee"),
            "push_off_launch": d.get("_push_off_launch"),
            **{k: d.get(k) for k in DESCRIPTORS},
            "stride_change_deg": stride_change_deg(d),  # derived, not a key of biped's JSON
        })
    goods = [r["good_steps"] for r in rows]
    summary = {
        "config": a.config, "label": a.label, "set": a.set, "starts": len(rows),
        "mean_good_steps": sum(goods) / len(goods), "min_good_steps": min(goods), "max_good_steps": max(goods),
        "starts_with_6_good_steps": sum(g >= 6 for g in goods),
        "starts_walked": sum(r["status"] == "walked" for r in rows),
        "walked_means": ensemble_means([r for r in rows if r["status"] == "walked"]),
        # walks that walked all their cycles but had a flight phase of FLIGHT_S or more
        # (gait/flight.hpp: a push-off that launched the body; shorter hops are not counted)
        "walked_with_flight": sum(r["status"] == "walked" and (r["longest_flight"] or 0.0) >= FLIGHT_S for r in rows),
        # falls after such a flight, and how soon: a launch followed by a landing App. B cannot
        # recover from
        "fell_after_flight": sum(r["status"] != "walked" and r["first_long_flight"] is not None for r in rows),
        "fell_within_half_a_second_of_flight": sum(
            r["status"] != "walked" and r["first_long_flight"] is not None and r["t_end"] - r["first_long_flight"] <= 0.5
            for r in rows),
        "fell_after_flight_in": {where: sum(r["status"] != "walked" and r["first_long_flight_in"] == where for r in rows)
                                 for where in ("double support", "swing")},
        # those falls whose flight began in a swing: the stance knee at that swing's toe-off
        "fell_after_swing_flight_knee": {
            k: median([r["swing_flight_knee"][k] for r in rows
                       if r["status"] != "walked" and r["swing_flight_knee"] is not None])
            for k in ("knee_flexion_toe_off_deg", "knee_peak_extension_rate_deg_per_s")},
        # ... and those launched by a push-off: that push-off (swing_report.py --push-off)
        "fell_after_push_off_launch": {
            k: median([r["push_off_launch"][k] for r in rows
                       if r["status"] != "walked" and r["push_off_launch"] is not None])
            for k in LAUNCH_FIGURES},
        # where the falls happen: in the start's transient or on the gait's own cycle
        **falls_by_steps(rows),
        "from": os.path.abspath(a.from_file) if a.from_file else None,
        "runs": rows,
    }
    names = [r.pop("_name") for r in rows]
    if a.json:
        print(json.dumps(summary, indent=1))
        return
    for name, r in zip(names, rows):
        print(f"  {name}: {r['good_steps']:2d} good of "
              f"{r['steps']:2d} steps, {r['status']} at {r['t_end']:.2f} s; S {r['step_lengths']}")
    print(f"{a.label or a.config}: good steps mean {summary['mean_good_steps']:.2f}, min {min(goods)}, "
          f"max {max(goods)}; {summary['starts_with_6_good_steps']}/{len(rows)} starts with >= 6, "
          f"{summary['starts_walked']} walked all cycles ({summary['walked_with_flight']} of them with a flight "
          f"of {FLIGHT_S} s or more)")
    falls = len(rows) - summary["starts_walked"]
    if falls:
        fi = summary["fell_after_flight_in"]
        print(f"  {summary['fell_after_flight']} of the {falls} falls came after a flight of {FLIGHT_S} s or more "
              f"({summary['fell_within_half_a_second_of_flight']} within 0.5 s of it; it began in double support "
              f"{fi['double support']} times, in a swing {fi['swing']} times)")
        fb = summary["fell_by_steps"]
        print("  falls after " + ", ".join(f"{k}: {v}" for k, v in fb.items()) + " steps; of the "
              f"{summary['past_transient']} starts that landed {TRANSIENT_STEPS} steps or more, "
              f"{summary['past_transient_walked']} walked all cycles")
        la = summary["fell_after_push_off_launch"]
        if la["com_vx_start_m_per_s"] is not None:
            print(f"  in double support (medians): CoM at heel contact {la['com_vx_start_m_per_s']:.2f} m/s, "
                  f"vy {la['com_vy_start_m_per_s']:+.2f}; at toe-off vy {la['com_vy_end_m_per_s']:+.2f} m/s; vertical "
                  f"impulse front {la['front_vertical_impulse_Ns']:.1f}, back {la['back_vertical_impulse_Ns']:.1f} N s; "
                  f"front knee {la['front_knee_flexion_mean_deg']:.1f} deg")
        kn = summary["fell_after_swing_flight_knee"]
        if kn["knee_flexion_toe_off_deg"] is not None:
            print(f"  in a swing: the stance knee flexed a median {kn['knee_flexion_toe_off_deg']:.1f} deg at its toe-off, "
                  f"extended at up to a median {kn['knee_peak_extension_rate_deg_per_s']:.0f} deg/s before the flight")
    wm = summary["walked_means"]
    if wm["walks"]:
        print("  means over the walks that walked (± standard error): " + ", ".join(
            f"{k} {wm[k]['mean']:.4f} ± {wm[k]['sem']:.4f}" for k in DESCRIPTORS if k in wm))


if __name__ == "__main__":
    main()
