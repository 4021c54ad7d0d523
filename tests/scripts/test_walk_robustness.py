#!/usr/bin/python3
"""Smoke test of scripts/walk_robustness.py: one start of the basic gait, JSON and the text form,
and its good-step count against the walk's own step records."""
import json
import math
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
sys.path.insert(0, os.path.join(root, "scripts"))
import walk_robustness  # noqa: E402

biped = os.environ.get("BIPED_BINARY", os.path.join(root, "build", "biped"))
script = os.path.join(root, "scripts", "walk_robustness.py")

# the counting rule on synthetic steps: landed within 10 % of S, stopping at the first miss
steps = [{"t_heel_contact": 0.5, "step_length": 0.76}, {"t_heel_contact": 1.1, "step_length": 0.70},
         {"t_heel_contact": 1.7, "step_length": 0.60}, {"t_heel_contact": 2.3, "step_length": 0.75}]
assert walk_robustness.good_steps(steps, 0.75) == 2, walk_robustness.good_steps(steps, 0.75)
assert walk_robustness.good_steps([{"t_heel_contact": 0.0, "step_length": 0.0}], 0.75) == 0

# what a walk keeps changing by: the median over strides 3 on of the per-stride angle change
conv = [{"angle_deg": a} for a in (19.9, 3.1, 1.2, 1.9, 0.4, 2.0)]
assert abs(walk_robustness.stride_change_deg({"convergence": conv}) - 1.55) < 1e-12  # median of 1.2, 1.9, 0.4, 2.0
assert walk_robustness.stride_change_deg({"convergence": conv[:2]}) is None  # start-up strides only
assert walk_robustness.stride_change_deg({}) is None  # a passive run, or an old biped

# the ensemble means: over the walks given, with the sample standard error
rows = [{"mean_speed": 1.0, "E_m": 2.0}, {"mean_speed": 1.2, "E_m": 3.0}, {"mean_speed": 1.4, "E_m": None}]
m = walk_robustness.ensemble_means(rows)
assert m["walks"] == 3
assert abs(m["mean_speed"]["mean"] - 1.2) < 1e-12 and abs(m["mean_speed"]["sem"] - 0.2 / 3 ** 0.5) < 1e-12, m
assert abs(m["E_m"]["mean"] - 2.5) < 1e-12 and abs(m["E_m"]["sem"] - 0.5) < 1e-12, m  # None left out
assert "step_time" not in m and walk_robustness.ensemble_means([]) == {"walks": 0}

# where falls happen: by steps landed before the fall, and the survival past the transient
rows = [{"status": "fell", "steps": 2}, {"status": "fell", "steps": 3}, {"status": "fell", "steps": 4},
        {"status": "fell", "steps": 8}, {"status": "fell", "steps": 21}, {"status": "walked", "steps": 22},
        {"status": "failed", "steps": 12}]
fb = walk_robustness.falls_by_steps(rows)
assert fb["fell_by_steps"] == {"0-3": 2, "4-7": 1, "8-11": 1, "12-15": 1, "16-19": 0, "20+": 1}, fb
assert (fb["past_transient"], fb["past_transient_walked"]) == (4, 1), fb  # steps 8, 21, 12 and the walk
assert sum(fb["fell_by_steps"].values()) == 6
assert walk_robustness.falls_by_steps([]) == {"fell_by_steps": {k: 0 for k in fb["fell_by_steps"]},
                                              "past_transient": 0, "past_transient_walked": 0}

# --compare's rows: B against A in % of A, with the standard error of the difference
a = {"walks": 2, "E_m": {"mean": 2.0, "sem": 0.03}, "mean_speed": {"mean": 1.0, "sem": 0.0}}
b = {"walks": 3, "E_m": {"mean": 2.1, "sem": 0.04}}
rows = walk_robustness.compare(a, b)
assert len(rows) == 1 and rows[0][0] == "E_m", rows  # mean_speed is not in b
k, ma, mb, d, se = rows[0]
assert (ma, mb) == (2.0, 2.1) and abs(d - 5.0) < 1e-9 and abs(se - 2.5) < 1e-9, rows
with tempfile.TemporaryDirectory() as tmp:
    pa, pb = os.path.join(tmp, "a.json"), os.path.join(tmp, "b.json")
    for path, w in ((pa, a), (pb, b)):
        with open(path, "w") as f:
            json.dump({"starts": 3, "starts_walked": w["walks"], "mean_good_steps": 1.0, "walked_means": w}, f)
    r = subprocess.run([sys.executable, script, "--compare", pa, pb], capture_output=True, text=True)
    assert r.returncode == 0 and "+5.00%" in r.stdout and "2.50%" in r.stdout, r.stdout + r.stderr
    r = subprocess.run([sys.executable, script, "--compare", pa, os.path.join(tmp, "none.json")],
                       capture_output=True, text=True)
    assert r.returncode == 2, r.returncode
r = subprocess.run([sys.executable, script], capture_output=True, text=True)
assert r.returncode == 2, r.returncode  # neither a config nor --compare

cfg = os.path.join(root, "configs", "basic_gait.yaml")
r = subprocess.run([sys.executable, script, cfg, "--speeds", "1.25", "--angles", "15", "--jobs", "1", "--json",
                    "--biped", biped, "--set", "gait.cycles=1"], capture_output=True, text=True)
assert r.returncode == 0, r.stderr
d = json.loads(r.stdout)
assert d["starts"] == 1 and len(d["runs"]) == 1
run = d["runs"][0]
assert run["speed"] == 1.25 and run["stance_leg_angle"] == 15
assert 0 <= run["good_steps"] <= run["steps"]
assert run["good_steps"] >= 1, run  # the first step of the basic gait lands within 10 % (GaitWalk tests)
assert run["status"] in ("walked", "fell") and all(k in run for k in walk_robustness.DESCRIPTORS), run
assert d["walked_means"]["walks"] == (run["status"] == "walked")
# one cycle: 4 steps, 2 strides compared, both start-up: no settled stride change yet
assert run["stride_change_deg"] is None, run
# flight phases as the walk's JSON gives them; the one-cycle basic gait's only one is a short hop
assert run["flights"] >= 0 and 0.0 <= run["longest_flight"] < walk_robustness.FLIGHT_S, run
assert d["walked_with_flight"] == 0, d["walked_with_flight"]
assert sum(d["fell_by_steps"].values()) == (run["status"] != "walked") and d["past_transient"] <= 1, d
assert run["first_long_flight"] is None and run["first_long_flight_in"] == "", run
# where a walk's first long flight begins (steps: swing 0-0.5 s, double support 0.5-0.7 s, swing 0.7-1.2 s)
steps = [{"t_toe_off": 0.0, "t_heel_contact": 0.5}, {"t_toe_off": 0.7, "t_heel_contact": 1.2}]
hop = {"t_start": 0.3, "duration": 0.02}
for t, where in ((0.6, "double support"), (0.7, "double support"), (0.715, "double support"), (0.9, "swing"),
                 (0.2, "swing")):
    got = walk_robustness.first_long_flight({"steps_detail": steps, "flights_detail": [hop, {"t_start": t, "duration": 0.1}]})
    assert got == (t, where), (t, got)
assert walk_robustness.first_long_flight({"steps_detail": steps, "flights_detail": [hop]}) == (None, "")
assert run["swing_flight_knee"] is None  # no long flight
assert walk_robustness.median([3.0, 1.0, 2.0]) == 2.0 and walk_robustness.median([4.0, 1.0]) == 2.5
assert walk_robustness.median([]) is None
# the knee figures of a swing flight, on a synthetic file: the right leg swings from 0.7 s, so
# the left knee (column 4) is the stance knee: flexed 0.5 rad at 0.7 s, extending at 2 rad/s
with tempfile.TemporaryDirectory() as tmp:
    import h5py
    import numpy as np
    t = np.arange(0, 1.2005, 1e-3)
    angle = np.zeros((len(t), 6))
    angle[:, 4] = -0.5 + 2.0 * np.clip(t - 0.7, 0, None)
    path = os.path.join(tmp, "k.h5")
    with h5py.File(path, "w") as f:
        f["runs/0/time"] = t
        f["runs/0/joint_angle"] = angle
    dd = {"steps_detail": [dict(steps[0], swing="left"), dict(steps[1], swing="right")],
         "flights_detail": [{"t_start": 0.9, "duration": 0.1}]}
    k = walk_robustness.swing_flight_knee(dd, path)
    assert abs(k["knee_flexion_toe_off_deg"] - math.degrees(0.5)) < 1e-9, k
    assert abs(k["knee_peak_extension_rate_deg_per_s"] - math.degrees(2.0)) < 1e-6, k
    dd["flights_detail"] = [{"t_start": 0.6, "duration": 0.1}]  # in the double support: none
    assert walk_robustness.swing_flight_knee(dd, path) is None
if run["status"] == "walked":
    assert d["walked_means"]["E_m"]["mean"] == run["E_m"] and d["walked_means"]["E_m"]["sem"] == 0.0
# a push-off launch: the passive-ankle walk with T and V_TO commanded (README "Reproduction")
# flies 0.24 s after its first push-off over the passive foot (session 15; until then the
# passive-ankle walk with S and V_TO did, which no longer flies from this start); the run's
# push_off_launch is that push-off's swing_report.py row; with the stance hip's λ at 1, the
# gait of sessions 15-17 (at the config's 0.25, session 18's, it falls at 1.11 s without a flight)
pa = os.path.join(root, "configs", "passive_ankle_T_V.yaml")
r = subprocess.run([sys.executable, script, pa, "--speeds", "1.25", "--angles", "15", "--jobs", "1", "--json",
                    "--biped", biped, "--set", "controller.move_suppression.stance_hip=1"], capture_output=True, text=True)
assert r.returncode == 0, r.stderr
d = json.loads(r.stdout)
run = d["runs"][0]
assert run["first_long_flight_in"] == "double support", run
la = run["push_off_launch"]
assert la is not None and la["com_vy_end_m_per_s"] > 0.0 and la["front_vertical_impulse_Ns"] > 0.0, la
assert d["fell_after_push_off_launch"]["com_vy_end_m_per_s"] == la["com_vy_end_m_per_s"]
r = subprocess.run([sys.executable, script, cfg, "--speeds", "x"], capture_output=True, text=True)
assert r.returncode == 2, r.returncode

# starts on the gait itself: a recorded walk's toe-offs (--from), each walked on for one cycle
assert walk_robustness.toe_off_list("3-5,9") == [3, 4, 5, 9]
for bad in ("0-2", "5-3", "x"):
    try:
        walk_robustness.toe_off_list(bad)
        raise AssertionError(bad)
    except ValueError:
        pass
with tempfile.TemporaryDirectory() as tmp:
    rec = os.path.join(tmp, "basic.h5")
    r = subprocess.run([biped, "simulate", cfg, "-o", rec, "--set", "gait.cycles=1"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([sys.executable, script, cfg, "--from", rec, "--toe-offs", "2-3", "--jobs", "2", "--json",
                        "--biped", biped, "--set", "gait.cycles=1"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["starts"] == 2 and [x["toe_off"] for x in d["runs"]] == [2, 3], d["runs"]
    assert d["from"] == rec and all("speed" not in x and "_name" not in x for x in d["runs"])
    assert all(x["good_steps"] >= 1 for x in d["runs"]), d["runs"]  # it goes on walking the gait
    r = subprocess.run([sys.executable, script, cfg, "--from", rec, "--toe-offs", "2", "--jobs", "1",
                        "--biped", biped, "--set", "gait.cycles=1"], capture_output=True, text=True)
    assert r.returncode == 0 and "  toe-off   2:" in r.stdout, r.stdout + r.stderr
    r = subprocess.run([sys.executable, script, cfg, "--from", rec, "--toe-offs", "99", "--biped", biped],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "toe-off 99 was asked" in r.stderr, r.stderr  # biped's own refusal
print("ok")
