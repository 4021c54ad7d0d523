#!/usr/bin/python3
"""Run the experiments of van der Kooij et al. (2003), Sects. 3.1-3.3, and compare them with
the paper.

Usage: /usr/bin/python3 scripts/reproduce.py [--biped PATH] [--out DIR] [--only NAME,...]
                                             [--quick] [--set KEY=VALUE ...] [--no-plots] [--no-settled]
                                             [--no-starts]

For every experiment (EXPERIMENTS below: the basic gait and configs/<name>.yaml of Sects. 3.2
and 3.3) it runs

    BIPED simulate configs/<name>.yaml --json -o DIR/<name>.h5 [--set ...]

reads the JSON summary it prints and the HDF5 file it writes, draws the run with
scripts/plot_gait.py into DIR/<name>_*.png, and writes DIR/reproduction.md: one table
(experiment, quantity, paper, biped, difference, status), the peak active torques of the basic
gait beside the paper's (Sect. 3.2.1), the outcome of every run with its message, the figures
drawn, and the wall time of the whole reproduction. Then every level-ground experiment once
more from the basic gait's walk at its toe-offs 10 and 11 (SETTLED_TOE_OFFS; --set
initial_state.posture=recorded ...; DIR/<name>_from_basic_<k>.h5) and a table of what those
walks did (--no-settled: not). Last, every experiment from each of the 49 walking starts of
START_SPEEDS x START_ANGLES (initial_state.walking.speed x stance_leg_angle, 10 cycles each,
scripts/walk_robustness.py's walk) and a table of how many walk all their cycles, how many
steps the others land and how they end (--no-starts: not): whether an experiment's outcome
belongs to its one start (the closed loop is chaotic, README "Walking") or to the experiment.

Status of a quantity:
  reproduced (within 10 %)   the run walked all its cycles and the measured value is within
                             10 % of the paper's (a qualitative outcome: it is the paper's)
  differs (+x %)             the run walked, the value is not within 10 %
  not reached: fell at t = ... s after N steps (message)
                             the run did not walk its cycles; the biped column then shows
                             what was measured before the fall (a transient, not a gait), or
                             "—" when nothing could be measured
  reproduced (fell ...)      for the experiment whose paper outcome is a fall

--quick: each walk gets `--set gait.cycles=1` (a short run, for tests), plots are skipped, and
the grid of starts is START_GRID_QUICK (two starts).
Exit codes: 0 the report was written (whatever the walks did: a fall is a result); 1 a run
could not be made or read (no binary, a crash, no JSON); 2 bad usage.
Needs /usr/bin/python3 with numpy and h5py (Debian: python3-h5py).
"""
import argparse
import collections
import concurrent.futures
import json
import math
import os
import platform
import re
import subprocess
import sys
import tempfile
import time

import walk_robustness  # scripts/: flight phases among the steps, and their threshold

try:
    import numpy as np
    import h5py
except ImportError as e:
    print(f"reproduce.py: {e}; run it with Debian's interpreter: /usr/bin/python3 scripts/reproduce.py",
          file=sys.stderr)
    sys.exit(2)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
TOLERANCE = 0.10  # "reproduced": within 10 % of the paper's value

# ---- the experiments -----------------------------------------------------------------------
# quantity: (label, json key or a function of the run, paper value, unit). A paper value that
# is a string is a qualitative outcome, compared by the function named in `check`.


def Q(label, key, paper, unit=""):
    return {"label": label, "key": key, "paper": paper, "unit": unit}


EXPERIMENTS = [
    {"name": "basic_gait", "section": "3.1", "title": "basic gait (S 0.75 m, V_TO 1.25 m/s)",
     "quantities": [Q("step length S", "step_length", 0.75, "m"),
                    Q("push-off speed V_TO", "push_off_speed", 1.25, "m/s"),
                    Q("step time T", "step_time", 0.42, "s"),
                    Q("walking speed", "mean_speed", 1.28, "m/s"),
                    Q("E_m", "E_m", 1.79, "J/(kg m)"),
                    Q("positive work per cycle", "work_positive", 216.0, "J"),
                    Q("negative work per cycle", "work_negative", -164.0, "J"),
                    Q("cyclic gait", "cyclic", "yes")]},
    {"name": "torque_limits_60", "settled": True, "section": "3.2.1", "title": "|u| < 60 N m",
     "quantities": [Q("push-off speed V_TO", "push_off_speed", 1.18, "m/s"),
                    Q("walking speed", "mean_speed", 1.14, "m/s"),
                    Q("step length S", "step_length", 0.70, "m"),
                    Q("cyclic gait", "cyclic", "yes")]},
    {"name": "passive_ankle", "settled": True, "section": "3.2.2", "title": "passive left ankle (K 173, D 0.88)",
     "quantities": [Q("walking speed", "mean_speed", 1.13, "m/s"),
                    Q("step length S", "step_length", 0.78, "m"),
                    Q("step time T right", "step_time_right", 0.50, "s"),
                    Q("step time T left", "step_time_left", 0.55, "s")]},
    {"name": "passive_knee_ankle", "settled": True, "section": "3.2.3",
     "title": "passive left knee (locked in stance) and ankle, V_TO 1.1 / 1.0 m/s",
     "quantities": [Q("walking speed", "mean_speed", 1.03, "m/s"),
                    Q("step length S right", "step_length_right", 0.56, "m"),
                    Q("step length S left", "step_length_left", 0.67, "m"),
                    Q("step time T", "step_time", 0.38, "s")]},
    {"name": "passive_ankle_T_V", "settled": True, "section": "3.2.2",
     "title": "passive left ankle, T 0.42 s and V_TO 1.25 m/s commanded",
     "quantities": [Q("step times right/left", "symmetric_T", "symmetric"),
                    Q("step lengths right/left", "asymmetric_S", "asymmetric")]},
    {"name": "uphill_r01_shank", "section": "3.3.1",
     "title": "slope r 0.1, shank vertical at heel contact",
     "quantities": [Q("walking speed", "mean_speed", 1.05, "m/s"),
                    Q("step length S", "step_length", 0.51, "m"),
                    Q("E_m", "E_m", 5.27, "J/(kg m)")]},
    {"name": "uphill_r02_trunk10", "section": "3.3.1", "title": "slope r 0.2, trunk 10° forward",
     "quantities": [Q("walking speed", "mean_speed", 1.05, "m/s"),
                    Q("step length S", "step_length", 0.62, "m"),
                    Q("E_m", "E_m", 6.5, "J/(kg m)")]},
    {"name": "uphill_r02_upright", "section": "3.3.1", "title": "slope r 0.2, trunk upright",
     "quantities": [Q("outcome", "falls_backwards", "falls backwards")]},
    {"name": "asymmetric", "settled": True, "section": "3.3.2", "title": "asymmetric steps (Fig. 14)",
     "quantities": [Q("step length S left", "step_length_left", 0.89, "m"),
                    Q("step length S right", "step_length_right", 0.58, "m"),
                    Q("step time T left", "step_time_left", 0.42, "s"),
                    Q("step time T right", "step_time_right", 0.46, "s"),
                    Q("walking speed", "mean_speed", 1.23, "m/s")]},
]

# Every experiment is walking: a foot on the ground at every instant (Sect. 2.1 has double
# support and single support, no flight). biped reports each flight phase (gait/flight.hpp);
# one shorter than FLIGHT_NEGLIGIBLE_S (a few milliseconds' hop while the back toe lifts off)
# is not counted against the walk, a longer one (a push-off that launched the body: the
# "swing" after it is ballistic, 0.1-0.2 s) is.
FLIGHT_NEGLIGIBLE_S = walk_robustness.FLIGHT_S  # 0.05 s, the robustness script's threshold
for _e in EXPERIMENTS:
    _e["quantities"].append(Q("walking (no flight phase)", "no_flight", "yes"))

# The level-ground experiments ("settled": True) run a second time from the basic gait's own
# walk (initial_state.posture: recorded, DIR/basic_gait.h5) at these toe-offs, one per stance
# leg, after its first steps' transient: whether an experiment's fall comes from its start or
# from its own setting. --quick walks one cycle, so there the second and third toe-offs.
SETTLED_TOE_OFFS = (10, 11)
SETTLED_TOE_OFFS_QUICK = (2, 3)

# Every experiment runs once more from each start of this grid of walking starts
# (initial_state.walking.speed, m/s x initial_state.walking.stance_leg_angle, deg; --no-starts:
# not): the 7 x 7 grid on which sessions 4-10 counted the basic gait's robustness (README
# "Walking"), around the configs' own start, 1.25 m/s x 15 deg. --quick: two starts.
START_SPEEDS = (1.10, 1.15, 1.20, 1.25, 1.30, 1.35, 1.40)
START_ANGLES = (12.0, 13.0, 14.0, 15.0, 16.0, 17.0, 18.0)
START_GRID_QUICK = ((1.25,), (14.0, 16.0))

# Sect. 3.2.1: peak active torques of the basic gait without the 60 N m limit, N m, in the
# paper's sign convention (Figs. 9-11: hip flexion negative, knee flexion and ankle plantar
# flexion positive). biped's torques act in the direction of increasing joint angle (hip
# flexion +, knee extension +, ankle dorsiflexion +): the opposite sign at every joint.
PAPER_PEAK_TORQUES = {"hip": (92.0, -118.0), "knee": (17.0, -66.0), "ankle": (140.0, -7.0)}

# Figures drawn by plot_gait.py that each experiment's report points to.
FIGURES = {"3.1": ["stick", "moments"], "3.2.1": ["moments", "stick"], "3.2.2": ["moments", "stick"],
           "3.2.3": ["moments", "stick"], "3.3.1": ["stick"], "3.3.2": ["stick"]}


# ---- measuring -----------------------------------------------------------------------------

def number(x):
    return x if isinstance(x, (int, float)) and x is not None and math.isfinite(x) else None


def landed_steps(run):
    return [s for s in run.get("steps_detail", []) if number(s.get("t_heel_contact")) and s["t_heel_contact"] > 0]


def step_means(run):
    """Per-side means of S and T over the landed steps (their swing's toe-off to heel contact)."""
    out = {}
    for side in ("right", "left"):
        st = [s for s in landed_steps(run) if s["swing"] == side]
        out[f"S_{side}"] = float(np.mean([s["step_length"] for s in st])) if st else None
        out[f"T_{side}"] = float(np.mean([s["t_heel_contact"] - s["t_toe_off"] for s in st])) if st else None
    return out


def falls_backwards(h5path):
    """True when the run ended moving backwards: the CoM's horizontal velocity averaged over
    the last 0.2 s is negative, or the trunk leans backwards (φ_trunk > 0) past 30°."""
    with h5py.File(h5path, "r") as f:
        t = f["runs/0/time"][()]
        v = f["runs/0/com_velocity"][()][:, 0]
        q = f["runs/0/q"][()]
    tail = t >= t[-1] - 0.2
    return bool(np.mean(v[tail]) < 0.0 or q[-1, 2] > math.radians(30.0)), float(np.mean(v[tail])), \
        float(math.degrees(q[-1, 2]))


def speed_to_last_contact(h5path, run):
    """(mean CoM horizontal speed from t = 0 to the last heel contact, that time), or None."""
    steps = landed_steps(run)
    if not steps:
        return None
    t_hc = max(s["t_heel_contact"] for s in steps)
    with h5py.File(h5path, "r") as f:
        t = f["runs/0/time"][()]
        x = f["runs/0/com"][()][:, 0]
    k = int(np.searchsorted(t, t_hc))
    k = min(k, len(t) - 1)
    return (float((x[k] - x[0]) / (t[k] - t[0])), float(t[k])) if t[k] > t[0] else None


# A walk is called cyclic when it walked all its cycles and its steps after the first two
# repeat: every step time within STEADY_T_S of their mean and every step length within
# STEADY_S_M (the paper: "a symmetric cyclic gait is generated within one step").
STEADY_T_S = 0.03
STEADY_S_M = 0.03


def steadiness(run):
    """(steady, text) of the landed steps after the first two (the walk's last, which ends it, included)."""
    st = landed_steps(run)[2:]
    if len(st) < 4:
        return False, "too few steps"
    T = [s["t_heel_contact"] - s["t_toe_off"] for s in st]
    S = [s["step_length"] for s in st]
    dT = max(abs(t - np.mean(T)) for t in T)
    dS = max(abs(x - np.mean(S)) for x in S)
    return dT <= STEADY_T_S and dS <= STEADY_S_M, f"T {min(T):.2f}-{max(T):.2f} s, S {min(S):.2f}-{max(S):.2f} m per step"


def long_flights(run):
    """The run's flight phases of FLIGHT_NEGLIGIBLE_S or more (None: the JSON has none)."""
    fl = run.get("flights_detail")
    return None if fl is None else [f for f in fl if f["duration"] >= FLIGHT_NEGLIGIBLE_S]


def flight_phase(run, t):
    """'double support' (the push-off launched the body), 'swing' or '': where a flight that
    begins at t lies among the run's steps (walk_robustness.flight_step)."""
    return walk_robustness.flight_step(run.get("steps_detail", []), t)[0]


def flight_text(run):
    fl = run.get("flights_detail")
    if fl is None:
        return "—"
    if not fl:
        return "yes: a foot on the ground throughout"
    f = max(fl, key=lambda x: x["duration"])
    n = len(fl)
    return (f"{'no' if long_flights(run) else 'yes'}: {n} flight{'s' if n != 1 else ''}, longest "
            f"{f['duration']:.3f} s from t = {f['t_start']:.2f} s (CoM rising at {f['takeoff_com_vy']:.2f} m/s)")


def value_of(key, run):
    """The biped's value of one quantity; (value, text) with text for qualitative ones."""
    if key == "no_flight":
        return None, flight_text(run)
    if key == "cyclic":
        if run["status"] != "walked":
            return None, "no"
        steady, text = steadiness(run)
        return None, ("yes" if steady else f"no: walked all cycles, not steady ({text})")
    if key == "symmetric_T":
        m = step_means(run)
        if m["T_right"] is None or m["T_left"] is None:
            return None, "—"
        return None, f"T {m['T_right']:.3f} / {m['T_left']:.3f} s"
    if key == "asymmetric_S":
        m = step_means(run)
        if m["S_right"] is None or m["S_left"] is None:
            return None, "—"
        return None, f"S {m['S_right']:.3f} / {m['S_left']:.3f} m"
    if key == "falls_backwards":
        if run["status"] == "walked":
            return None, "walked"
        back, v, trunk = run["_falls_backwards"]
        return None, f"fell {'backwards' if back else 'forwards'} (CoM {v:+.2f} m/s, trunk {trunk:+.0f}° at the end)"
    if run["status"] == "walked":
        return number(run.get(key)), None
    # the walk fell: S, T, V_TO from the steps that landed, the speed from the CoM between the
    # start and the last heel contact; the energies from the cycles measured before the fall
    if key in ("E_m", "work_positive", "work_negative"):
        n = run.get("cycles_measured", 0)
        if n >= 1 and number(run.get(key)) is not None:
            return number(run.get(key)), f"{n} cycle{'s' if n != 1 else ''} before the fall"
        return None, None
    m = step_means(run)
    steps = landed_steps(run)
    if key in ("step_length", "step_time") and steps:
        vals = [s["step_length"] if key == "step_length" else s["t_heel_contact"] - s["t_toe_off"] for s in steps]
        return float(np.mean(vals)), f"mean of {len(vals)} landed step{'s' if len(vals) != 1 else ''}"
    for side in ("right", "left"):
        if key == f"step_length_{side}" and m[f"S_{side}"] is not None:
            return m[f"S_{side}"], "mean of its landed steps"
        if key == f"step_time_{side}" and m[f"T_{side}"] is not None:
            return m[f"T_{side}"], "mean of its landed steps"
    if key == "push_off_speed":
        # the first step's V_TO is the walking start's speed, not a push-off
        v = [s["push_off_speed"] for s in run.get("steps_detail", [])[1:] if number(s.get("push_off_speed"))]
        if v:
            return float(np.mean(v)), f"mean of {len(v)} push-off{'s' if len(v) != 1 else ''}"
    if key == "mean_speed" and run.get("_speed_to_last_contact"):
        v, t = run["_speed_to_last_contact"]
        return v, f"CoM, t = 0 to the last heel contact at {t:.2f} s"
    return None, None


def qualitative_ok(key, run):
    if key == "no_flight":
        return long_flights(run) == []
    if key == "cyclic":
        return run["status"] == "walked" and steadiness(run)[0]
    if key == "symmetric_T":
        m = step_means(run)
        return m["T_right"] is not None and m["T_left"] is not None and abs(m["T_right"] - m["T_left"]) <= 0.02
    if key == "asymmetric_S":
        m = step_means(run)
        return m["S_right"] is not None and m["S_left"] is not None and abs(m["S_right"] - m["S_left"]) > 0.02
    if key == "falls_backwards":
        return run["status"] != "walked" and run["_falls_backwards"][0]
    raise KeyError(key)


def fell_text(run):
    n = len(landed_steps(run))
    return (f"not reached: {run['status']} at t = {run['t_end']:.2f} s after {n} step{'s' if n != 1 else ''} "
            f"({reason(run.get('message') or run['status'])})")


def reason(msg):
    """The walker's message without its details: up to ' at t =' or the first ':'; numbers
    such as 60.000000 shortened."""
    msg = " ".join(str(msg).split())
    cut = [i for i in (msg.find(" at t ="), msg.find(":")) if i > 0]
    msg = msg[: min(cut)] if cut else msg
    return re.sub(r"(\d+\.\d*?)0+\b", lambda m: m.group(1).rstrip("."), msg)


def end_kind(run):
    """How a walk ended, for counting ends: its status and reason() without the measured values
    (numbers with three decimals or more, and their unit), e.g. "fell: hip height below 0.6 of
    standing"."""
    text = reason(run.get("message") or run["status"])
    text = re.sub(r"\s*[-+]?\d+\.\d{3,}(?:e[-+]?\d+)?(?: ?(?:m/s|deg|m|s|N m|N))?(?=\s|$|[,;)])", "", text)
    return f"{run['status']}: {' '.join(text.split())}"


def short(msg, n=70):
    msg = " ".join(str(msg).split())
    return msg if len(msg) <= n else msg[: n - 1] + "…"


def status_of(q, value, text, run):
    """(difference text, status text) of one quantity of one run."""
    walked = run["status"] == "walked"
    if isinstance(q["paper"], str):
        if q["key"] == "falls_backwards":
            if walked:
                return "", "differs: it walked"
            ok = qualitative_ok(q["key"], run)
            return "", (f"reproduced ({run['status']} at t = {run['t_end']:.2f} s)" if ok else
                        f"differs: fell, but not backwards ({reason(run.get('message', ''))})")
        if q["key"] == "no_flight":
            longf = long_flights(run)
            if longf is None:
                return "", "not measured"
            if not longf:
                return "", "reproduced" if walked else "reproduced (before the fall)"
            f = max(longf, key=lambda x: x["duration"])
            where = flight_phase(run, f["t_start"])
            why = {"double support": " (the push-off launched the body)",
                   "swing": " (the stance foot left the ground in a swing)"}.get(where, "")
            return "", f"differs: a {f['duration']:.2f} s flight{why}"
        if not walked and q["key"] != "cyclic":
            return "", fell_text(run)
        return "", ("reproduced" if qualitative_ok(q["key"], run) else
                    (fell_text(run) if not walked else "differs"))
    if value is None:
        return "—", (fell_text(run) if not walked else "not measured")
    diff = (value - q["paper"]) / abs(q["paper"])
    dtext = f"{diff * 100:+.0f} %"
    if not walked:
        return dtext, fell_text(run)
    return dtext, (f"reproduced (within {TOLERANCE * 100:.0f} %)" if abs(diff) <= TOLERANCE else f"differs ({dtext})")


def fmt_value(v, unit):
    if v is None:
        return "—"
    digits = 1 if unit == "J" else (2 if unit == "J/(kg m)" else 3)
    return f"{v:.{digits}f} {unit}".strip()


def rows_of(exp, run):
    """Table rows (experiment, quantity, paper, biped, difference, status) of one run."""
    rows = []
    for q in exp["quantities"]:
        value, text = value_of(q["key"], run)
        diff, status = status_of(q, value, text, run)
        paper = q["paper"] if isinstance(q["paper"], str) else fmt_value(q["paper"], q["unit"])
        if isinstance(q["paper"], str):
            biped = text
        else:
            biped = fmt_value(value, q["unit"]) + (f" ({text})" if text and value is not None else "")
        rows.append((f"{exp['section']} {exp['name']}", q["label"], paper, biped, diff, status))
    return rows


def peak_torques(h5path, t_max=None):
    """{joint: (max, min)} of the active torques u over both sides, in the paper's sign
    convention (the negative of biped's), up to t_max (s) when given."""
    with h5py.File(h5path, "r") as f:
        t = f["runs/0/time"][()]
        u = f["runs/0/u"][()]
    if t_max is not None:
        u = u[t <= t_max]
    out = {}
    for j, name in enumerate(("hip", "knee", "ankle")):
        paper_sign = -np.concatenate([u[:, j], u[:, j + 3]])
        out[name] = (float(paper_sign.max()), float(paper_sign.min()))
    return out


def second_step_end(h5path):
    """The end of the second step's double support (s), or None."""
    with h5py.File(h5path, "r") as f:
        if "runs/0/steps/t_next_toe_off" not in f:
            return None
        t = f["runs/0/steps/t_next_toe_off"][()]
    return float(t[1]) if len(t) > 1 and t[1] > 0 else None


# ---- the report ----------------------------------------------------------------------------

def md_table(header, rows):
    def cell(x):
        return str(x).replace("|", "\\|")
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def report(results, peaks, wall_s, meta):
    """The text of reproduction.md. results: list of (exp, run or None, error); peaks: None or
    (whole_run, first_two_steps, t_two_steps)."""
    rows = []
    for exp, run, err in results:
        if run is None:
            for q in exp["quantities"]:
                paper = q["paper"] if isinstance(q["paper"], str) else fmt_value(q["paper"], q["unit"])
                rows.append((f"{exp['section']} {exp['name']}", q["label"], paper, "—", "—", f"not run: {err}"))
        else:
            rows.extend(rows_of(exp, run))
    out = ["# Reproduction of van der Kooij et al. (2003), Sects. 3.1–3.3", ""]
    out.append(f"Made by `{meta['command']}` on {meta['when']} ({meta['machine']}), biped {meta['version']}; "
               f"wall time of the whole run {wall_s:.0f} s.")
    out.append(f"A quantity is *reproduced* when the run walked all its cycles and the value is within "
               f"{TOLERANCE * 100:.0f} % of the paper's; the biped column of a run that fell shows what was "
               "measured before the fall (a transient, not a steady gait).")
    if meta.get("quick"):
        out.append("")
        out.append("**Quick mode** (`--quick`: one gait cycle per walk): not the reproduction.")
    out += ["", md_table(("experiment", "quantity", "paper", "biped", "difference", "status"), rows), ""]
    if peaks is not None:
        whole, two, t2 = peaks
        out.append("## Peak active torques of the basic gait (Sect. 3.2.1: \"without limits\")")
        out.append("")
        out.append("In the paper's sign convention (hip flexion −, knee flexion +, ankle plantar flexion +; "
                   "biped's torques have the opposite sign at every joint). biped's basic gait runs with "
                   "`controller.torque_limit: 250`, which its torques do not reach unless the column says 250.")
        out.append("")
        prow = []
        for j in ("hip", "knee", "ankle"):
            p = PAPER_PEAK_TORQUES[j]
            a = two[j] if two else (None, None)
            prow.append((j, f"{p[0]:.0f} / {p[1]:.0f}",
                         f"{a[0]:.0f} / {a[1]:.0f}" if two else "—",
                         f"{whole[j][0]:.0f} / {whole[j][1]:.0f}"))
        label2 = f"biped, first two steps (t ≤ {t2:.2f} s)" if two else "biped, first two steps"
        out.append(md_table(("joint", "paper max / min (N m)", label2 + " max / min", "biped, whole run max / min"),
                            prow))
        out.append("")
    out.append("## Runs")
    out.append("")
    for exp, run, err in results:
        if run is None:
            out.append(f"- **{exp['name']}** (Sect. {exp['section']}, {exp['title']}): not run: {err}")
            continue
        n = len(landed_steps(run))
        line = (f"- **{exp['name']}** (Sect. {exp['section']}, {exp['title']}): {run['status']} at "
                f"t = {run['t_end']:.2f} s, {n} steps landed, {run.get('cycles', 0)} cycles; "
                f"{run['_wall_s']:.1f} s wall; `{run['output']}`")
        if run.get("unplanned_swings"):
            u = run["unplanned_swings"]
            line += (f"; {u} swing{'s' if u != 1 else ''} begun on the previous plan (App. B reached no heel "
                     "contact: `controller.swing_without_reachable_contact`)")
        if run.get("message"):
            line += f". Message: {' '.join(str(run['message']).split())}"
        figs = [f"`{os.path.basename(p)}`" for p in run.get("_figures", [])]
        if figs:
            line += ". Figures: " + ", ".join(figs)
        out.append(line)
    out.append("")
    return "\n".join(out)


# ---- running -------------------------------------------------------------------------------

def experiment_config(exp):
    """(configs/<name>.yaml, None), or (None, why not) when there is no such file."""
    config = os.path.join(ROOT, "configs", exp["name"] + ".yaml")
    return (config, None) if os.path.isfile(config) else (None, f"no config {os.path.relpath(config, ROOT)}")


def experiment_sets(args, extra_sets=()):
    """The --set overrides of every walk: the command line's, then extra_sets, then --quick's one cycle."""
    return list(args.set or []) + list(extra_sets) + (["gait.cycles=1"] if args.quick else [])


def run_experiment(exp, args, extra_sets=(), stem=None, plots=True):
    config, err = experiment_config(exp)
    if config is None:
        return None, err
    out_h5 = os.path.join(args.out, (stem or exp["name"]) + ".h5")
    cmd = [args.biped, "simulate", config, "--json", "-o", out_h5]
    for s in experiment_sets(args, extra_sets):
        cmd += ["--set", s]
    t0 = time.monotonic()
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if p.returncode not in (0, 1):
        return None, f"biped simulate exited {p.returncode}: {short(p.stderr.strip(), 200)}"
    try:
        run = json.loads(p.stdout)
    except json.JSONDecodeError:
        return None, f"biped simulate printed no JSON (exit {p.returncode}): {short(p.stderr.strip(), 200)}"
    run["_wall_s"] = wall
    run["output"] = os.path.relpath(out_h5, ROOT) if out_h5.startswith(ROOT) else out_h5
    run["_speed_to_last_contact"] = speed_to_last_contact(out_h5, run)
    if "falls_backwards" in [q["key"] for q in exp["quantities"]]:
        run["_falls_backwards"] = falls_backwards(out_h5)
    run["_figures"] = []
    if plots and not args.no_plots and not args.quick:
        pp = subprocess.run(["/usr/bin/python3", os.path.join(HERE, "plot_gait.py"), out_h5, "--out", args.out],
                            cwd=ROOT, capture_output=True, text=True)
        if pp.returncode == 0:
            stem = os.path.join(args.out, exp["name"])
            run["_figures"] = [f"{stem}_{k}.png" for k in FIGURES.get(exp["section"], ["stick"])
                               if os.path.exists(f"{stem}_{k}.png")]
        else:
            print(f"reproduce.py: plot_gait.py {out_h5} failed: {short(pp.stderr.strip(), 200)}", file=sys.stderr)
    return run, None


def run_settled(exp, args, basic_h5, toe_off):
    """The experiment from the basic gait's walk at one toe-off (DIR/<name>_from_basic_<k>.h5)."""
    sets = ["initial_state.posture=recorded", f"initial_state.recorded.file={basic_h5}",
            f"initial_state.recorded.toe_off={toe_off}"]
    return run_experiment(exp, args, sets, stem=f"{exp['name']}_from_basic_{toe_off}", plots=False)


def toe_off_times(h5path):
    """{k: (t, stance side)} of the walk's toe-offs, k from 1."""
    with h5py.File(h5path, "r") as f:
        t = f["runs/0/steps/t_toe_off"][()]
        sw = f["runs/0/steps/swing_side"][()]
    return {i + 1: (float(t[i]), "left" if sw[i] == 0 else "right") for i in range(len(t))}


def settled_row(exp, toe_off, when, run, err):
    """One row of the settled table: what the walk from the basic gait's toe-off did."""
    start = f"{toe_off} (t = {when[0]:.2f} s, {when[1]} stance)" if when else str(toe_off)
    if run is None:
        return (f"{exp['section']} {exp['name']}", start, f"not run: {err}", "—", "—", "—", "—")
    m = step_means(run)
    n = len(landed_steps(run))
    pair = lambda a, b, u: ("—" if a is None and b is None else
                            f"{'—' if a is None else f'{a:.3f}'} / {'—' if b is None else f'{b:.3f}'} {u}")
    if run["status"] == "walked":
        outcome = f"walked {run.get('cycles', 0)} cycles ({n} steps)"
    else:
        outcome = f"{run['status']} at t = {run['t_end']:.2f} s after {n} step{'s' if n != 1 else ''} ({reason(run.get('message', ''))})"
    fl = run.get("flights_detail") or []
    longest = max((f["duration"] for f in fl), default=0.0)
    # the push-offs of this walk: the V_TO of every swing start after the first (its own start)
    pushes = [x["push_off_speed"] for x in run.get("steps_detail", [])[1:] if number(x.get("push_off_speed"))]
    return (f"{exp['section']} {exp['name']}", start, outcome, pair(m["S_right"], m["S_left"], "m"),
            pair(m["T_right"], m["T_left"], "s"), f"{np.mean(pushes):.3f} m/s" if pushes else "—",
            f"{longest:.3f} s" if fl else "none")


def settled_section(rows, toe_offs):
    out = ["## From the basic gait's settled walk", "",
           "Each level-ground experiment again, started from the basic gait's own walk "
           "(`initial_state.posture: recorded`, `basic_gait.h5` of this report) at its toe-offs "
           f"{' and '.join(str(k) for k in toe_offs)}, one per stance leg, after its first steps' transient: the "
           "state, contacts and torques of that instant, then the experiment's own settings (limits, passive "
           "joints, commands). The slopes are not among them: a level-ground state does not fit their ground. "
           "S and T: means of the landed steps (right / left swing); V_TO: mean of the push-offs after the "
           "start.", "",
           md_table(("experiment", "from toe-off", "outcome", "S right / left", "T right / left", "V_TO",
                     "longest flight"), rows), ""]
    return out


def run_starts(exp, args):
    """The experiment from every start of the walking-start grid, walked as
    walk_robustness.py walks them (its walk: `biped simulate --json` with the start's --set,
    the file read for the flight figures and removed) on all CPUs: (the list of JSON
    summaries, None) or (None, error)."""
    config, err = experiment_config(exp)
    if config is None:
        return None, err
    speeds, angles = START_GRID_QUICK if args.quick else (START_SPEEDS, START_ANGLES)
    starts = [walk_robustness.grid_start(v, g) for v in speeds for g in angles]
    sets = experiment_sets(args)
    try:
        with tempfile.TemporaryDirectory() as tmp, \
                concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as ex:
            runs = list(ex.map(lambda st: walk_robustness.walk(args.biped, config, sets, st, tmp,
                                                               inspect=fall_direction), starts))
    except SystemExit as e:  # walk_robustness.walk exits 1 (no JSON) or 2 (bad input)
        return None, f"biped simulate failed on a start (exit {e.code}; its message above)"
    return runs, None


def fall_direction(run, h5path):
    """For a walk that did not walk: "backwards" or "forwards" by falls_backwards; None else."""
    if run["status"] == "walked":
        return None
    return "backwards" if falls_backwards(h5path)[0] else "forwards"


def starts_row(exp, runs, err):
    """One row of the starts table: (experiment, starts walked, steps landed, how the others
    ended, how many of them fell backwards (falls_backwards, through fall_direction), falls after
    a flight, the walked starts' means)."""
    name = f"{exp['section']} {exp['name']}"
    if runs is None:
        return (name, f"not run: {err}", "—", "—", "—", "—", "—")
    n = len(runs)
    walked = [d for d in runs if d["status"] == "walked"]
    ended = [d for d in runs if d["status"] != "walked"]
    landed = [len(landed_steps(d)) for d in runs]
    landed_text = f"{np.mean(landed):.1f} (max {max(landed)})"
    if ended:
        counts = collections.Counter(end_kind(d) for d in ended)
        how = "; ".join(f"{k} {v}" for k, v in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])))
        first = [walk_robustness.first_long_flight(d) for d in ended]
        where = collections.Counter(place for t, place in first if t is not None)
        flights = (f"{sum(where.values())} of {len(ended)} (in a double support {where.get('double support', 0)}, "
                   f"in a swing {where.get('swing', 0)})")
        backwards = f"{sum(d.get('_inspect') == 'backwards' for d in ended)} of {len(ended)}"
    else:
        how, flights, backwards = "—", "—", "—"
    if walked:
        m = lambda k: float(np.mean([d[k] for d in walked if number(d.get(k))]))
        means = (f"speed {m('mean_speed'):.3f} m/s, S {m('step_length'):.3f} m, T {m('step_time'):.3f} s, "
                 f"E_m {m('E_m'):.2f} J/(kg m)")
    else:
        means = "—"
    return (name, f"{len(walked)} of {n}", landed_text, how, backwards, flights, means)


def starts_section(rows, quick):
    speeds, angles = START_GRID_QUICK if quick else (START_SPEEDS, START_ANGLES)
    grid = lambda v: ", ".join(f"{x:g}" for x in v)
    n = len(speeds) * len(angles)
    out = [f"## From {n} walking starts" if not quick else "## From the walking starts", "",
           f"Each experiment again from every start of a grid of {n} walking starts "
           f"(`initial_state.walking.speed` {grid(speeds)} m/s × `stance_leg_angle` {grid(angles)}°; the "
           "configs' own start is 1.25 m/s × 15°, the basic gait's 1.275 m/s × 15°), with its own settings "
           "and cycles: how many walk all their cycles, the steps the starts land (mean, most), how the others "
           "end (the walker's status and message), how many of them fell backwards (the CoM moving back over "
           "the last 0.2 s, or the trunk past 30° backwards, at the end), how many of those ends came after a "
           "flight of "
           f"{FLIGHT_NEGLIGIBLE_S:g} s or more and where it began, and the means over the starts that walked.", "",
           md_table(("experiment", "walked all cycles", "steps landed", "how the others ended", "fell backwards",
                     f"ended after a flight ≥ {FLIGHT_NEGLIGIBLE_S:g} s", "walked starts: means"), rows), ""]
    return out


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--biped", default=os.environ.get("BIPED", os.path.join(ROOT, "build", "biped")),
                    help="the biped binary (default $BIPED or build/biped)")
    ap.add_argument("--out", default=os.path.join(ROOT, "output"), help="folder for files and the report")
    ap.add_argument("--only", help="comma-separated experiment names (default: all)")
    ap.add_argument("--quick", action="store_true", help="one gait cycle per walk, no plots (tests)")
    ap.add_argument("--set", action="append", help="KEY=VALUE passed to every biped simulate")
    ap.add_argument("--no-plots", action="store_true", help="do not call plot_gait.py")
    ap.add_argument("--no-settled", action="store_true",
                    help="do not run the level-ground experiments again from the basic gait's walk")
    ap.add_argument("--no-starts", action="store_true",
                    help="do not run every experiment again from the grid of 49 walking starts")
    args = ap.parse_args(argv)
    names = [e["name"] for e in EXPERIMENTS]
    chosen = EXPERIMENTS
    if args.only:
        want = [n.strip() for n in args.only.split(",") if n.strip()]
        bad = [n for n in want if n not in names]
        if bad or not want:
            print(f"reproduce.py: --only: unknown experiment {', '.join(bad) or '(none)'}; expected some of "
                  f"{', '.join(names)}", file=sys.stderr)
            return 2
        chosen = [e for e in EXPERIMENTS if e["name"] in want]
    if not (os.path.isfile(args.biped) and os.access(args.biped, os.X_OK)):
        print(f"reproduce.py: no biped binary at {args.biped} (build it: bash scripts/build.sh, or --biped PATH)",
              file=sys.stderr)
        return 1
    os.makedirs(args.out, exist_ok=True)
    args.out = os.path.abspath(args.out)
    t0 = time.monotonic()
    results = []
    failed = False
    for exp in chosen:
        print(f"reproduce: {exp['name']} ...", file=sys.stderr, flush=True)
        run, err = run_experiment(exp, args)
        if run is None:
            failed = True
            print(f"reproduce: {exp['name']}: {err}", file=sys.stderr)
        else:
            print(f"reproduce: {exp['name']}: {run['status']} at t = {run['t_end']:.2f} s ({run['_wall_s']:.1f} s)",
                  file=sys.stderr)
        results.append((exp, run, err))
    settled = None
    basic_h5 = os.path.join(args.out, "basic_gait.h5")
    have_basic = any(e["name"] == "basic_gait" and r is not None for e, r, _ in results)
    if not args.no_settled and have_basic and any(e.get("settled") for e in chosen):
        toe_offs = SETTLED_TOE_OFFS_QUICK if args.quick else SETTLED_TOE_OFFS
        times = toe_off_times(basic_h5)
        settled = []
        for exp in [e for e in chosen if e.get("settled")]:
            for k in toe_offs:
                print(f"reproduce: {exp['name']} from the basic gait's toe-off {k} ...", file=sys.stderr, flush=True)
                if k not in times:
                    run, err = None, f"the basic gait's walk has {len(times)} toe-offs"
                else:
                    run, err = run_settled(exp, args, basic_h5, k)
                if run is None:
                    failed = True
                    print(f"reproduce: {exp['name']} from toe-off {k}: {err}", file=sys.stderr)
                settled.append(settled_row(exp, k, times.get(k), run, err))
    starts = None
    if not args.no_starts:
        starts = []
        for exp in chosen:
            print(f"reproduce: {exp['name']} from the grid of walking starts ...", file=sys.stderr, flush=True)
            runs, err = run_starts(exp, args)
            if runs is None:
                failed = True
                print(f"reproduce: {exp['name']} from the walking starts: {err}", file=sys.stderr)
            starts.append(starts_row(exp, runs, err))
    peaks = None
    basic = next((r for e, r, _ in results if e["name"] == "basic_gait" and r is not None), None)
    if basic is not None:
        h5 = os.path.join(args.out, "basic_gait.h5")
        t2 = second_step_end(h5)
        peaks = (peak_torques(h5), peak_torques(h5, t2) if t2 else None, t2)
    wall = time.monotonic() - t0
    version = subprocess.run([args.biped, "--version"], capture_output=True, text=True).stdout.strip()
    cpu = platform.processor()
    if os.path.exists("/proc/cpuinfo"):
        with open("/proc/cpuinfo") as f:
            cpu = next((l.split(":", 1)[1].strip() for l in f if l.startswith("model name")), cpu)
    meta = {"command": "bash scripts/reproduce.sh" + (" " + " ".join(argv) if argv else ""),
            "when": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
            "machine": f"{cpu}, {os.cpu_count()} CPUs", "version": version, "quick": args.quick}
    text = report(results, peaks, wall, meta)
    if settled is not None:
        text = text.rstrip("\n") + "\n\n" + "\n".join(settled_section(settled, toe_offs))
    if starts is not None:
        text = text.rstrip("\n") + "\n\n" + "\n".join(starts_section(starts, args.quick))
    path = os.path.join(args.out, "reproduction.md")
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)
    print(f"reproduce: {path} ({wall:.0f} s)", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
