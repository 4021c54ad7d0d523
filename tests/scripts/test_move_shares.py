#!/usr/bin/python3
"""scripts/move_shares.py: its sums and leg roles on a synthetic BIPED_DEBUG=3 log with known
answers, then a one-cycle walk of the basic gait (every sample's shares sum to the printed
unconstrained move, and the phases' sums to the QP's own moves where no limit is active)."""
import json
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
script = os.path.join(root, "scripts", "move_shares.py")
biped = os.environ.get("BIPED_BINARY", os.path.join(root, "build", "biped"))


def run(*args):
    r = subprocess.run([sys.executable, script, *args, "--json", "--skip", "0"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def line(t, stance, names, shares):
    """One debug line: shares[j] = the list of per-objective shares of joint j (plus input weight)."""
    parts = []
    for j, sh in enumerate(shares):
        s = sum(sh)
        parts.append("j%d:%s,sum=%.3f,qp=%.3f" % (j, ",".join("%.3f" % v for v in sh), s, s - 0.5))
    return "t=%.3f P=5 st=0 qp=0 | y0=0 ref=0; CONTRIB %s STANCE%d%d NAMES%s; u=0 0 0 0 0 0" % (
        t, " ".join(parts), stance[0], stance[1], ",".join(names))


with tempfile.TemporaryDirectory() as tmp:
    # Synthetic: a right-stance swing (2 samples), a double support with the left leg in front
    # (1 sample), then a left-stance swing (1 sample). Joint j's share of objective r is
    # 10 j + r, so the right ankle (j 2) and the left ankle (j 5) are told apart.
    sw = ["swing_knee_flexion", "swing_thigh_angle"]
    ds = ["com_velocity_x"]
    def shares(n):
        return [[10 * j + r for r in range(n)] + [0.0] for j in range(6)]
    log = os.path.join(tmp, "debug.log")
    with open(log, "w") as f:
        f.write("some other stderr line\n")
        f.write(line(0.0, (1, 0), sw, shares(2)) + "\n")
        f.write(line(0.015, (1, 0), sw, shares(2)) + "\n")
        f.write(line(0.030, (1, 1), ds, shares(1)) + "\n")
        f.write(line(0.045, (0, 1), sw, shares(2)) + "\n")
    d = run("--log", log, "--joint", "stance_ankle")
    assert [p["samples"] for p in d["phases"]] == [2, 1], d
    assert d["phases"][0]["shares"] == {"swing_knee_flexion": 40.0, "swing_thigh_angle": 42.0, "input_weight": 0.0}, d
    assert d["phases"][1]["shares"]["swing_thigh_angle"] == 51.0, d  # the left ankle, j 5
    assert abs(d["phases"][0]["sum"] - 82.0) < 1e-9 and abs(d["phases"][0]["qp"] - 81.0) < 1e-9, d
    assert abs(d["mean"]["shares"]["swing_knee_flexion"] - 45.0) < 1e-9, d
    # in double support the front leg is the one that swung before: the left (j 3..5)
    d = run("--log", log, "--joint", "front_hip")
    assert len(d["phases"]) == 1 and d["phases"][0]["shares"]["com_velocity_x"] == 30.0, d
    d = run("--log", log, "--joint", "back_ankle")
    assert d["phases"][0]["shares"]["com_velocity_x"] == 20.0, d
    d = run("--log", log, "--joint", "swing_hip")
    assert d["phases"][0]["shares"]["swing_thigh_angle"] == 62.0, d  # right stance: the left hip, 2 samples
    r = subprocess.run([sys.executable, script, "--log", log, "--joint", "elbow"], capture_output=True, text=True)
    assert r.returncode == 2 and "--joint" in r.stderr, r.stderr

    # A real walk: one cycle of the basic gait, every joint; the stance hip's λ at 1, no human
    # passive moments, the front hip's λ in double support as the back hip's and the front foot
    # left to fall flat by itself (sessions 15-17's gait, where the last check below was
    # measured: at the config's 0.25 a limit is active long enough in one of the four swings to
    # part the QP's total from the split's by 19 N m, and with session 23's Riener & Edrich
    # moments by 5.1 N m, which only says that a limit was active)
    env = dict(os.environ, BIPED_DEBUG="3")
    r = subprocess.run([biped, "simulate", os.path.join(root, "configs", "basic_gait.yaml"), "-o",
                        os.path.join(tmp, "walk.h5"), "--set", "gait.cycles=1",
                        "--set", "controller.move_suppression.stance_hip=1",
                        "--set", "physics.riener_edrich=none",
                        "--set", "controller.move_suppression.push_off_front_hip=0.3",
                        "--set", "gait.front_foot_flat_weight=0"],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr[-2000:]
    with open(log, "w") as f:
        f.write(r.stderr)
    n_lines = sum(1 for l in r.stderr.splitlines() if "CONTRIB" in l)
    assert n_lines > 50, n_lines
    # every sample: the shares add up to the printed unconstrained move
    for l in r.stderr.splitlines():
        if "CONTRIB" not in l:
            continue
        body = l.split("CONTRIB", 1)[1].split(" STANCE", 1)[0]
        for part in body.split():
            fields = part.split(":", 1)[1].split(",")
            vals = [float(v) for v in fields if "=" not in v]
            total = float(fields[-2].split("=")[1])
            assert abs(sum(vals) - total) < 2e-3 * (1 + len(vals)), part  # printed to 3 decimals
    for joint in ("stance_ankle", "swing_hip", "front_knee", "back_ankle"):
        d = run("--log", log, "--joint", joint)
        assert d["phases"], joint
        for p in d["phases"]:
            assert abs(sum(p["shares"].values()) - p["sum"]) < 0.05 * (1 + p["samples"]), (joint, p)
    # the stance ankle's swing shares: the QP's own total is the unconstrained one to within a
    # few N m in a swing (only the clearance limits are there, and rarely active)
    d = run("--log", log, "--joint", "stance_ankle")
    assert all(abs(p["sum"] - p["qp"]) < 5.0 for p in d["phases"]), d["phases"]
print("ok")
