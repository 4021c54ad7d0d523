#!/usr/bin/python3
"""scripts/swing_report.py: its work integral and means on a synthetic file with known answers,
then a real one-cycle walk of the basic gait (its rows against the file's own step records);
the same for --push-off."""
import json
import math
import os
import subprocess
import sys
import tempfile

try:
    import h5py
    import numpy as np
except ImportError:
    print("skipped: Debian's python3-h5py / python3-numpy missing")
    sys.exit(77)

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
script = os.path.join(root, "scripts", "swing_report.py")
biped = os.environ.get("BIPED_BINARY", os.path.join(root, "build", "biped"))


def report(path, *extra):
    r = subprocess.run([sys.executable, script, path, "--json", *extra], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


with tempfile.TemporaryDirectory() as tmp:
    # Synthetic: 1 kHz, 2 s. Swing 1 (left swings, right ankle = column 2 is the stance ankle)
    # from 0.2 to 0.7 s, swing 2 (right swings, column 5) from 1.0 to 1.4 s. The stance
    # ankle turns at a constant 0.5 rad/s under a constant moment, so its work is
    # moment x 0.5 rad/s x (duration - 1 ms: the last sample before the end is excluded).
    t = np.arange(0, 2.0005, 1e-3)
    n = len(t)
    u = np.zeros((n, 6))
    passive = np.zeros((n, 6))
    angle = np.zeros((n, 6))
    u[:, 2] = -40.0
    passive[:, 2] = -6.0
    angle[:, 2] = 0.5 * t
    u[:, 5] = -10.0
    # the swing hips, only inside their swings: the left (swing 1's) largest at its last
    # sample, 0.699 s; the right (swing 2's) 30 N m at 1.2 s
    u[:, 3] = np.where((t >= 0.2) & (t < 0.7), 50.0 * t, 0.0)
    u[:, 0] = np.where((t >= 1.0) & (t < 1.4), 30.0 - 10.0 * np.abs(t - 1.2), 0.0)
    angle[:, 1] = -0.3 + 0.2 * t  # swing 1's stance (right) knee extends at 0.2 rad/s from 0.26 rad flexed
    angle[:, 5] = -0.2 * t
    vx = 1.0 + 0.1 * t
    path = os.path.join(tmp, "synthetic.h5")
    with h5py.File(path, "w") as f:
        r = f.create_group("runs/0")
        r["time"] = t
        r["u"] = u
        r["passive_moment"] = passive
        r["joint_angle"] = angle
        r["com_velocity"] = np.stack([vx, 0.3 - 0.5 * t], axis=1)
        # ground reaction: the left heel (point 2) carries 500 N, the right ball (point 1) 300 N
        grf = np.zeros((n, 4, 2))
        grf[:, 2, 1] = 500.0
        grf[:, 1, 1] = 300.0
        r["grf"] = grf
        fl = r.create_group("flights")  # one flight in each swing, one after them
        fl["t_start"] = [0.3, 1.1, 1.5]
        fl["duration"] = [0.05, 0.02, 0.1]
        s = r.create_group("steps")
        s["t_toe_off"] = [0.2, 1.0]
        s["t_heel_contact"] = [0.7, 1.4]
        s["swing_side"] = [1.0, 0.0]
        s["planned_step_time"] = [0.45, 0.38]
        s["swing_thigh_reference"] = [25.0, 24.0]
        # push-offs: after step 1 (left landed at 0.7 s) to 0.85 s, after step 2 (right landed
        # at 1.4 s) to 1.6 s; the second step's t_next_toe_off of 0 (the walk ended) is no push-off
        s["t_next_toe_off"] = [0.85, 1.6]
    # no q or com: the geometry columns are left out
    assert "com_ahead_of_ankle_toe_off_m" not in report(path, "--skip", "0")["swings"][0]
    with h5py.File(path, "a") as f:
        # every ankle under the hip (legs vertical; the left one bent, for its lengths in plot_gait.py's
        # defaults, since the file has no config), the hip moving
        # at 1 m/s from x = 1, the CoM 0.2 m behind it; the left foot 0.5 rad toe-up until 0.75 s
        q = np.zeros((n, 9))
        q[:, 0] = 1.0 + t
        q[:, 8] = np.where(t < 0.75, 0.5, 0.0)
        q[:, 6] = 0.2 - 0.5 * np.abs(t - 0.5)  # the left thigh: forward to 0.2 rad at 0.5 s, then back,
        q[:, 7] = -np.arcsin(0.4655 / 0.4674 * np.sin(q[:, 6]))  # the shank so that the ankle stays under the hip
        f["runs/0/q"] = q
        f["runs/0/com"] = np.stack([q[:, 0] - 0.2, np.ones(n)], axis=1)
    d = report(path, "--skip", "0")
    rows = d["swings"]
    assert len(rows) == 2, rows
    a, b = rows
    assert a["swing_side"] == "left" and b["swing_side"] == "right"
    assert abs(a["T_actual_s"] - 0.5) < 1e-12 and abs(b["T_actual_s"] - 0.4) < 1e-12
    assert a["T_planned_s"] == 0.45
    assert abs(a["stance_ankle_active_mean_Nm"] + 40.0) < 1e-12
    assert abs(a["stance_ankle_passive_mean_Nm"] + 6.0) < 1e-12
    # samples 200..699: 500 samples, 499 intervals of 1 ms
    assert abs(a["stance_ankle_active_work_J"] - (-40.0 * 0.5 * 0.499)) < 1e-9, a
    assert abs(a["stance_ankle_total_work_J"] - (-46.0 * 0.5 * 0.499)) < 1e-9, a
    assert abs(b["stance_ankle_active_work_J"] - (-10.0 * -0.2 * 0.399)) < 1e-9, b
    assert abs(a["com_vx_toe_off_m_per_s"] - 1.02) < 1e-12 and abs(a["com_vx_end_m_per_s"] - 1.0699) < 1e-9
    assert abs(a["stance_knee_flexion_toe_off_deg"] - math.degrees(0.26)) < 1e-9, a
    assert abs(a["stance_knee_peak_extension_rate_deg_per_s"] - math.degrees(0.2)) < 1e-6, a
    assert b["stance_knee_peak_extension_rate_deg_per_s"] == 0.0, b  # the left knee does not move
    assert (a["flight_s"], b["flight_s"]) == (0.05, 0.02), (a, b)
    assert abs(a["com_ahead_of_ankle_toe_off_m"] + 0.2) < 1e-12 and abs(a["com_ahead_of_ankle_end_m"] + 0.2) < 1e-12, a
    # the swing femur (left thigh, q column 6): its peak at 0.5 s, its last swing sample at 0.699 s
    assert a["swing_thigh_reference_deg"] == 25.0
    assert abs(a["swing_thigh_peak_deg"] - math.degrees(0.2)) < 1e-6, a
    assert abs(a["swing_thigh_end_deg"] - math.degrees(0.2 - 0.5 * 0.199)) < 1e-6, a
    # its rate at toe-off (0.2 s, no qd in the file: the central difference of q): +0.5 rad/s
    assert abs(a["swing_thigh_rate_toe_off_deg_per_s"] - math.degrees(0.5)) < 1e-6, a
    assert abs(a["swing_hip_peak_Nm"] - 50.0 * 0.699) < 1e-9 and abs(b["swing_hip_peak_Nm"] - 30.0) < 1e-9, (a, b)
    with h5py.File(path, "a") as f:  # with q̇ in the file, the rate is q̇'s
        qd = np.zeros((n, 9))
        qd[:, 6] = 0.7
        qd[:, 8] = -20.0  # the left foot, toe down
        f["runs/0/qd"] = qd
    a = report(path, "--skip", "0")["swings"][0]
    assert abs(a["swing_thigh_rate_toe_off_deg_per_s"] - math.degrees(0.7)) < 1e-9, a
    assert abs(a["swing_foot_rate_toe_off_deg_per_s"] - math.degrees(-20.0)) < 1e-9, a
    assert abs(d["mean"]["T_actual_s"] - 0.45) < 1e-12 and d["mean"]["swings"] == 2
    assert abs(report(path)["mean"]["T_actual_s"] - 0.45) < 1e-12  # skip 2 of 2: all kept

    # --push-off: the back leg is the one that did not just land (right after step 1: column
    # 2's −40 N m; left after step 2: column 5's −10), the front the other
    d = report(path, "--push-off", "--skip", "0")
    p1, p2 = d["push_offs"]
    assert p1["front_side"] == "left" and p2["front_side"] == "right"
    assert abs(p1["duration_s"] - 0.15) < 1e-12 and abs(p2["duration_s"] - 0.2) < 1e-12
    assert p1["back_ankle_mean_Nm"] == -40.0 and p1["front_ankle_mean_Nm"] == -10.0, p1
    assert p2["back_ankle_mean_Nm"] == -10.0 and p2["front_ankle_mean_Nm"] == -40.0, p2
    assert p1["back_hip_mean_Nm"] == 0.0 and p1["back_ankle_min_Nm"] == p1["back_ankle_max_Nm"] == -40.0
    assert abs(p1["com_vx_start_m_per_s"] - 1.07) < 1e-9 and abs(p1["com_vx_end_m_per_s"] - 1.085) < 1e-9
    assert d["mean"]["push_offs"] == 2 and abs(d["mean"]["duration_s"] - 0.175) < 1e-12
    assert abs(p1["com_vy_start_m_per_s"] + 0.05) < 1e-9 and abs(p1["com_vy_end_m_per_s"] + 0.125) < 1e-9, p1
    # impulses over [HC, TO], to within one 1 ms sample at either end: front (left) 500 N x
    # 0.15 s, back (right) 300 N x 0.15 s; after step 2 the roles swap over 0.2 s
    assert abs(p1["front_vertical_impulse_Ns"] - 75.0) < 1.0 and abs(p1["back_vertical_impulse_Ns"] - 45.0) < 0.6, p1
    assert abs(p2["front_vertical_impulse_Ns"] - 60.0) < 0.6 and abs(p2["back_vertical_impulse_Ns"] - 100.0) < 1.0, p2
    # who carries it: the front foot's share of the normal force, 500 / 800 in every quarter
    # after step 1 (the left heel in front), 300 / 800 after step 2 (the right ball)
    for k in (1, 2, 3, 4):
        assert abs(p1["front_load_share_q%d" % k] - 0.625) < 1e-12 and abs(p2["front_load_share_q%d" % k] - 0.375) < 1e-12
    # the front knee (left after step 1: column 4, angle 0) is not flexed
    assert p1["front_knee_flexion_mean_deg"] == 0.0
    # the front (left) foot lands 0.5 rad toe-up; CoM and front ankle both travel 0.15 m
    assert abs(p1["front_foot_angle_hc_deg"] - math.degrees(0.5)) < 1e-9, p1
    assert abs(p1["com_travel_m"] - 0.15) < 1e-9 and abs(p1["front_ankle_shift_m"] - 0.15) < 1e-9, p1
    assert abs(p1["com_ahead_of_front_ankle_toe_off_m"] + 0.2) < 1e-12, p1
    # the speed split about the CoM: no horizontal force, so dvx = 0 and the lean's share is
    # the spin's with the sign changed; the lean by hand: the CoM (0.2 m behind both ankles,
    # 1 m up) against the left heel (500 N; the foot 0.5 rad toe-up until 0.75 s) and the
    # right ball (300 N), / (80 kg x 1 m), trapezoid on the push-off's samples
    tm = t[(t >= 0.7) & (t <= 0.85)]
    phi = np.where(tm < 0.75, 0.5, 0.0)
    heel = np.cos(phi) * -0.0631 - np.sin(phi) * -0.0741
    lean = ((-0.2 - heel) * 500.0 + (-0.2 - 0.1649) * 300.0) / 80.0
    lean = float(np.sum(0.5 * (lean[1:] + lean[:-1]) * np.diff(tm)))
    assert p1["dvx_m_per_s"] == 0.0 and abs(p1["dvx_lean_m_per_s"] - lean) < 1e-12, (p1, lean)
    assert abs(p1["dvx_spin_m_per_s"] + lean) < 1e-12 and lean < -0.02, (p1, lean)

    # the shares by quarter on a load that moves from the back foot to the front one: over
    # push-off 1's 151 samples (0.70-0.85 s) the front (left) heel carries 800 s and the back
    # (right) ball 800 (1 - s), s from 0 to 1; quarters of 38, 38, 38 and 37 samples (numpy's
    # array_split), so each share is the mean of s over its quarter; a quarter with no load
    # on either foot is None, and the mean row leaves it out
    moved = os.path.join(tmp, "moved.h5")
    with h5py.File(path, "r") as src, h5py.File(moved, "w") as dst:
        src.copy("runs", dst)
        g2 = dst["runs/0/grf"][...]
        w = (t >= 0.7) & (t <= 0.85)
        ramp = np.linspace(0.0, 1.0, int(w.sum()))
        g2[w, 2, 1] = 800.0 * ramp
        g2[w, 1, 1] = 800.0 * (1.0 - ramp)
        w2 = (t >= 1.4) & (t <= 1.6)
        g2[w2, :, 1] = 0.0  # push-off 2: no load at all
        del dst["runs/0/grf"]
        dst["runs/0/grf"] = g2
    po = report(moved, "--push-off", "--skip", "0")
    q1 = po["push_offs"][0]
    for k, part in enumerate(np.array_split(ramp, 4)):
        assert abs(q1["front_load_share_q%d" % (k + 1)] - part.mean()) < 1e-12, (k, q1)
    assert q1["front_load_share_q1"] < 0.2 and q1["front_load_share_q4"] > 0.8, q1
    assert all(po["push_offs"][1]["front_load_share_q%d" % k] is None for k in (1, 2, 3, 4)), po["push_offs"][1]
    assert abs(po["mean"]["front_load_share_q2"] - q1["front_load_share_q2"]) < 1e-12, po["mean"]
    r = subprocess.run([sys.executable, script, moved, "--push-off", "--skip", "0"], capture_output=True, text=True)
    assert r.returncode == 0 and "—" in r.stdout, r.stdout + r.stderr

    # --forces on a static synthetic stance: right leg vertical, its ankle at the origin
    # (hip at thigh + shank, plot_gait.py's default lengths), the CoM at (0.1, 1.0), the right
    # ball (0.1649, -0.0741 from the ankle) pushing (-50, 700) N for the swing 0.2-0.7 s
    # (on the recorded samples). Moments about the ankle: M_a = 0.1649 x 700 - (-0.0741)(-50);
    # about the CoM: (0.1649 - 0.1) x 700 - (-0.0741 - 1.0)(-50); the pendulum 0.1 x 700 / 1.0.
    fpath = os.path.join(tmp, "forces.h5")
    with h5py.File(fpath, "w") as f:
        r = f.create_group("runs/0")
        r["time"] = t
        qf = np.zeros((n, 9))
        qf[:, 1] = 0.4655 + 0.4674
        r["q"] = qf
        r["com"] = np.tile([0.1, 1.0], (n, 1))
        r["com_velocity"] = np.stack([1.2 - 50.0 / 80.0 * t, np.zeros(n)], axis=1)
        g = np.zeros((n, 4, 2))
        g[:, 1] = (-50.0, 700.0)
        r["grf"] = g
        s = r.create_group("steps")
        s["t_toe_off"] = [0.2]
        s["t_heel_contact"] = [0.7]
        s["swing_side"] = [1.0]
    a = report(fpath, "--forces")["swings"][0]
    span = t[(t >= 0.2) & (t <= 0.7)]
    span = span[-1] - span[0]  # the samples' span (0.499 s: t's 0.7 is a hair above 0.7)
    Ma = 0.1649 * 700.0 - (-0.0741) * (-50.0)
    Lc = (0.1649 - 0.1) * 700.0 - (-0.0741 - 1.0) * (-50.0)
    assert abs(a["dvx_m_per_s"] - (-50.0 * span / 80.0)) < 1e-9, a
    assert abs(a["dvx_pendulum_m_per_s"] - 70.0 * span / 80.0) < 1e-9, a
    assert abs(a["dvx_ankle_m_per_s"] - (-Ma * span / 80.0)) < 1e-9, a
    assert abs(a["dvx_spin_m_per_s"] - (Lc * span / 80.0)) < 1e-9, a
    assert abs(a["fy_over_body_weight"] - 700.0 / (80.0 * 9.81)) < 1e-12, a
    assert abs(a["dvx_m_per_s"] - (a["com_vx_end_m_per_s"] - a["com_vx_toe_off_m_per_s"])) < 1e-9, a
    # the CMP: the line from the CoM (0.1, 1.0) along (-50, 700) meets y = 0 at 0.1 + 50/700,
    # 0.0065 m past the ball (0.1649) at every sample
    assert abs(a["cmp_ahead_of_ankle_m"] - (0.1 + 50.0 / 700.0)) < 1e-12, a
    assert a["cmp_outside_foot_fraction"] == 1.0, a
    assert abs(a["cmp_outside_foot_max_m"] - (0.1 + 50.0 / 700.0 - 0.1649)) < 1e-12, a
    # a file without q, com or grf, and --forces with --push-off: usage errors
    bare = os.path.join(tmp, "bare.h5")
    with h5py.File(bare, "w") as f:
        f["runs/0/time"] = t
    for bad in ([bare, "--forces"], [fpath, "--forces", "--push-off"]):
        r = subprocess.run([sys.executable, script, *bad], capture_output=True, text=True)
        assert r.returncode == 2, (bad, r.returncode, r.stderr)
    # a file with q, com and grf but no step records (a run without the walking controller):
    # a clear error in every mode, not a traceback
    stepless = os.path.join(tmp, "stepless.h5")
    with h5py.File(stepless, "w") as f:
        for k in ("time", "q", "com", "grf"):
            f["runs/0/" + k] = np.zeros((3, 2))
    for extra in ([], ["--forces"], ["--push-off"]):
        r = subprocess.run([sys.executable, script, stepless, *extra], capture_output=True, text=True)
        assert r.returncode == 2 and "steps" in r.stderr and "Traceback" not in r.stderr, (extra, r.stderr)

    # A real walk: one row per landed step, T as the step records give it.
    out = os.path.join(tmp, "walk.h5")
    r = subprocess.run([biped, "simulate", os.path.join(root, "configs", "basic_gait.yaml"), "-o", out,
                        "--set", "gait.cycles=1"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    d = report(out)
    with h5py.File(out, "r") as f:
        s = f["runs/0/steps"]
        landed = [(a, b) for a, b in zip(s["t_toe_off"][:], s["t_heel_contact"][:]) if b > a]
    assert len(d["swings"]) == len(landed) >= 2, (d["swings"], landed)
    for row, (t0, t1) in zip(d["swings"], landed):
        assert abs(row["T_actual_s"] - (t1 - t0)) < 1e-12
        assert row["swing_thigh_peak_deg"] >= row["swing_thigh_end_deg"] and 0 < row["swing_thigh_reference_deg"] < 60, row
        assert 0.2 < row["T_actual_s"] < 1.0 and 0.5 < row["com_vx_toe_off_m_per_s"] < 2.0, row
    # --forces: the three shares sum to the ground's horizontal impulse / m exactly (an
    # identity), and that is the CoM's change of speed (momentum) to the accuracy of the
    # trapezoid rule on the 1 kHz samples of the contact's force: within 0.005 m/s in 16 of the
    # basic gait's 22 single supports, at most 0.026 where an impact (the stance foot landing
    # again after a flight) falls between two samples
    fr = report(out, "--forces", "--skip", "0")["swings"]
    assert 1 <= len(fr) <= len(landed), fr
    errors = []
    for row in fr:
        parts = row["dvx_pendulum_m_per_s"] + row["dvx_ankle_m_per_s"] + row["dvx_spin_m_per_s"]
        assert abs(parts - row["dvx_m_per_s"]) < 1e-12, row
        errors.append(abs(row["dvx_m_per_s"] - (row["com_vx_end_m_per_s"] - row["com_vx_toe_off_m_per_s"])))
        assert 0.5 < row["fy_over_body_weight"] < 1.5, row
    assert max(errors) < 0.05 and sum(e < 0.01 for e in errors) >= len(errors) / 2, errors
    # --push-off's split of the double support: the same identity (lean + spin = the ground's
    # impulse / m), and the momentum check on the CoM's change of speed over it where the
    # samples resolve the force. A double support can hold a contact impact shorter than a
    # 1 ms sample (a toe slapping down: a one-sample spike of 4-38 kN in the basic gait), whose
    # trapezoid impulse is then wrong by up to 0.23 m/s; where the horizontal force never jumps
    # by two body weights between samples, the check holds to 0.02 (measured at most 0.016 over
    # the basic gait's 21 double supports, 14-15 of them so resolved, sessions 17 and 18)
    out5 = os.path.join(tmp, "walk5.h5")  # more double supports than the one-cycle walk's 3
    r = subprocess.run([biped, "simulate", os.path.join(root, "configs", "basic_gait.yaml"), "-o", out5,
                        "--set", "gait.cycles=5"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    po = report(out5, "--push-off", "--skip", "0")["push_offs"]
    assert len(po) >= 8, po
    with h5py.File(out5, "r") as f:
        tt, fx = f["runs/0/time"][:], f["runs/0/grf"][:, :, 0].sum(axis=1)
        s = f["runs/0/steps"]
        windows = {i + 1: (a, b) for i, (a, b) in enumerate(zip(s["t_heel_contact"][:], s["t_next_toe_off"][:]))}
    resolved = 0
    for row in po:
        assert abs(row["dvx_lean_m_per_s"] + row["dvx_spin_m_per_s"] - row["dvx_m_per_s"]) < 1e-12, row
        a, b = windows[row["step"]]
        w = (tt >= a) & (tt <= b)
        if np.abs(np.diff(fx[w])).max() < 2 * 80.0 * 9.81:
            resolved += 1
            assert abs(row["dvx_m_per_s"] - (row["com_vx_end_m_per_s"] - row["com_vx_start_m_per_s"])) < 0.02, row
    assert resolved >= 3, (resolved, po)
    # --model: the body's angular momentum about its CoM from the segments (q, q̇, the model's
    # masses and inertias) changes over a single support by the ground's angular impulse about
    # the CoM (Euler's law), to the same sampling of impacts (the basic gait's 22: 0.0-2.1 of
    # 4-31 kg m²/s, the mean -23.21 against -23.27); the parts sum to the whole
    model = os.path.join(tmp, "model.json")
    r = subprocess.run([biped, "model", os.path.join(root, "configs", "basic_gait.yaml"), "--json"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    with open(model, "w") as f:
        f.write(r.stdout)
    for row in report(out, "--forces", "--model", model, "--skip", "0")["swings"]:
        parts = row["dL_trunk"] + row["dL_swing_leg"] + row["dL_stance_leg"]
        assert abs(parts - row["dL_total"]) < 1e-9 * (1 + abs(row["dL_total"])), row
        assert abs(row["dL_total"] - row["ground_angular_impulse"]) < 0.1 * abs(row["dL_total"]) + 0.5, row
    r = subprocess.run([sys.executable, script, out, "--model", model], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr  # --model only with --forces
    # its push-offs: one per landed step followed by a toe-off, as long as the double support
    d = report(out, "--push-off")
    with h5py.File(out, "r") as f:
        s = f["runs/0/steps"]
        ds = [b - a for a, b in zip(s["t_heel_contact"][:], s["t_next_toe_off"][:]) if a > 0 and b > a]
    assert len(d["push_offs"]) == len(ds) >= 1, (d["push_offs"], ds)
    for row, dur in zip(d["push_offs"], ds):
        assert abs(row["duration_s"] - dur) < 1e-12 and 0.1 < dur < 0.3, row
        assert row["back_ankle_min_Nm"] <= row["back_ankle_mean_Nm"] <= row["back_ankle_max_Nm"]
    # a push-off's end is the next swing's start: the CoM against the same (front, then stance)
    # ankle at the same toe-off sample
    swing_start = {r["step"]: r["com_ahead_of_ankle_toe_off_m"] for r in report(out, "--skip", "0")["swings"]}
    checked = 0
    for row in d["push_offs"]:
        if row["step"] + 1 in swing_start:
            assert abs(row["com_ahead_of_front_ankle_toe_off_m"] - swing_start[row["step"] + 1]) < 1e-12, row
            checked += 1
        assert 0.0 < row["com_travel_m"] < 0.4 and -0.3 < row["com_ahead_of_front_ankle_toe_off_m"] < 0.1, row
    assert checked >= 1

    # usage errors
    for bad in ([], [path, "--skip"], [path, "--skip", "x"], [os.path.join(tmp, "missing.h5")]):
        r = subprocess.run([sys.executable, script, *bad], capture_output=True, text=True)
        assert r.returncode == 2, (bad, r.returncode)
# scripts/pendulum_time.py: for small angles the pendulum is linear, x(t) = x0 cosh(wt) +
# (v/w) sinh(wt) with w = sqrt(g/l); and a start too slow to pass the top falls back (exit 2)
sys.path.insert(0, os.path.join(root, "scripts"))
import pendulum_time  # noqa: E402
l, x0, xe, v = 50.0, -0.05, 0.05, 0.2
w = math.sqrt(9.81 / l)
lo, hi = 0.0, 5.0
for _ in range(200):
    mid = 0.5 * (lo + hi)
    lo, hi = (mid, hi) if x0 * math.cosh(w * mid) + v / w * math.sinh(w * mid) < xe else (lo, mid)
t_lin = 0.5 * (lo + hi)
t = pendulum_time.swing_time(x0, v, l, xe)
assert t is not None and abs(t - t_lin) < 1e-3 * t_lin, (t, t_lin)
assert pendulum_time.swing_time(-0.3, 0.3, 1.0, 0.3) is None  # stops short of the top
assert pendulum_time.swing_time(-0.15, 1.24, 1.029, 0.323) < pendulum_time.swing_time(-0.213, 1.24, 1.029, 0.323)
r = subprocess.run([sys.executable, os.path.join(root, "scripts", "pendulum_time.py"), "-0.213"],
                   capture_output=True, text=True)
assert r.returncode == 0 and "T 0.459 s" in r.stdout, r.stdout + r.stderr
r = subprocess.run([sys.executable, os.path.join(root, "scripts", "pendulum_time.py"), "-0.3", "--v", "0.3",
                    "--l", "1", "--end", "0.3"], capture_output=True, text=True)
assert r.returncode == 2 and "falls back" in r.stdout, r.stdout
print("ok")
