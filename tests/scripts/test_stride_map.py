#!/usr/bin/python3
"""scripts/stride_map.py: its finite differences and eigenvalues on linear maps with known
answers, the units of the perturbations it asks biped for, then a real run on a short walk of
the basic gait (the restart's toe-off, the coordinates the walk does not read, the ordering of
the multipliers, the trace's step against the recorded one, a refused --eps)."""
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
sys.path.insert(0, os.path.join(root, "scripts"))
import stride_map as sm  # noqa: E402

biped = os.environ.get("BIPED_BINARY", os.path.join(root, "build", "biped"))

# 1. A linear map with known eigenvalues 3, -0.5 and 0.2 +- 0.1i, and a fourth coordinate it
# does not read (a zero column, as a torque the controller resets): central differences give
# the matrix to rounding, live() drops the unread coordinate, multipliers() orders by modulus.
A = np.array([[3.0, 0.0, 0.0, 0.0, 0.0],
              [1.0, -0.5, 0.0, 0.0, 0.0],
              [0.0, 2.0, 0.2, -0.1, 0.0],
              [0.0, 0.0, 0.1, 0.2, 0.0],
              [5.0, 1.0, 0.0, 0.0, 0.0]])
J = sm.jacobian(lambda x: A @ x + 7.0, 5, 1e-3, 2)
assert np.allclose(J, A, atol=1e-9), J
keep = sm.live(J)
assert keep == [0, 1, 2, 3], keep
mu, v = sm.multipliers(J[np.ix_(keep, keep)])
assert abs(mu[0] - 3.0) < 1e-9 and abs(mu[1] + 0.5) < 1e-9, mu
assert abs(abs(mu[2]) - math.hypot(0.2, 0.1)) < 1e-9 and abs(mu[2].imag) > 0.09, mu
B = J[np.ix_(keep, keep)]
assert np.allclose(B @ v, mu[0] * v) and abs(np.max(np.abs(v)) - 1.0) < 1e-12, v

# 2. The perturbation in biped's config units: m for the hip, deg and deg/s for the segments, N m.
dz = np.zeros(sm.NZ)
dz[0] = 0.001                      # hip y, m
dz[1] = math.radians(0.5)          # trunk, rad -> 0.5 deg
dz[sm.NQ - 1] = 0.02               # hip x rate, m/s
dz[sm.NQ - 1 + 4] = math.radians(3.0)  # shank_r rate -> 3 deg/s
dz[2 * sm.NQ - 1 + 4] = 2.5        # u left knee, N m
sets = sm.perturbation_sets(dz)
vals = {s.split("=")[0].rsplit(".", 1)[1]: [float(x) for x in s.split("=")[1].strip("[]").split(",")] for s in sets}
assert np.allclose(vals["dq"], [0, 0.001, 0.5, 0, 0, 0, 0, 0, 0]), vals["dq"]
assert np.allclose(vals["dqdot"], [0.02, 0, 0, 0, 3.0, 0, 0, 0, 0]), vals["dqdot"]
assert np.allclose(vals["du"], [0, 0, 0, 0, 2.5, 0]), vals["du"]
# the mirror swaps the legs and is its own inverse
assert [sm.NAMES[i] for i in sm.MIRROR][2:5] == ["thigh_l", "shank_l", "foot_l"]
assert list(sm.MIRROR[sm.MIRROR]) == list(range(sm.NZ))

# 3. A real run: the basic gait's first steps, the map over one step from toe-off 3. The
# integrators at 1e-8 instead of the script's 1e-10 keep it short (about 20 s): this checks
# the machinery, not the multipliers' values (README "Why the gait does not settle").
with tempfile.TemporaryDirectory() as tmp:
    walk = os.path.join(tmp, "walk.h5")
    cfg = os.path.join(root, "configs", "basic_gait.yaml")
    r = subprocess.run([biped, "simulate", cfg, "--set", "gait.cycles=2", "-o", walk], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    with h5py.File(walk, "r") as f:
        t_to = f["/runs/0/steps/t_toe_off"][:]
        swing = f["/runs/0/steps/swing_side"][:]
    r = subprocess.run([sys.executable, os.path.join(root, "scripts", "stride_map.py"), cfg, walk, "--toe-off", "3",
                        "--steps", "1", "--jobs", "2", "--tolerance", "1e-8", "--biped", biped, "--trace", "--json"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    # the restart from toe-off 3 reaches the next toe-off on the same controller sample as the walk did
    assert abs(j["t_end_s"] - (t_to[3] - t_to[2])) < 1e-9, (j["t_end_s"], t_to[:4])
    # left out: the torques the walker resets at a toe-off (the new swing leg's three and the
    # stance ankle: relax_swing_leg_at_toe_off, relax_stance_ankle_at_toe_off); the stance hip
    # and knee carry theirs into the swing and are read
    sw = "right" if swing[2] == 0 else "left"
    st = "left" if sw == "right" else "right"
    left_out = set(sm.NAMES) - set(j["coordinates"])
    assert left_out == {f"u_{sw}_hip", f"u_{sw}_knee", f"u_{sw}_ankle", f"u_{st}_ankle"}, left_out
    assert len(j["multipliers"]) == len(j["coordinates"]) == sm.NZ - 4
    mods = [m["abs"] for m in j["multipliers"]]
    assert mods == sorted(mods, reverse=True) and all(math.isfinite(m) for m in mods), mods
    assert j["walks"] == 1 + 2 * sm.NZ + 2 + 2, j["walks"]
    wc = j["worst_qp_condition"]  # the largest QP condition before the stride's end, and when
    assert (wc["singular"] or wc["value"] >= 1.0) and 0.0 <= wc["t_s"] <= j["t_end_s"], wc
    # the trace's step is the restart's: its swing time is the recorded step's, its plan App. B's
    with h5py.File(walk, "r") as f:
        t_hc = f["/runs/0/steps/t_heel_contact"][:]
        t_plan = f["/runs/0/steps/planned_step_time"][:]
    tr = j["trace"][0]
    assert abs(tr["T_s"] - (t_hc[2] - t_to[2])) < 1e-5 and abs(tr["planned_T_s"] - t_plan[2]) < 1e-6, (tr, t_hc[:3])
    assert tr["toe_off"]["posture"] > 0 and "next_toe_off" in tr, tr
    print("multipliers (one step, toe-off 3):", " ".join(f"{m:.3g}" for m in mods[:6]),
          "check", j["eigenpair_check"])

    # a --eps that moves the toe-off to another sample is refused, not differenced
    r = subprocess.run([sys.executable, os.path.join(root, "scripts", "stride_map.py"), cfg, walk, "--toe-off", "3",
                        "--steps", "1", "--eps", "0.2", "--tolerance", "1e-8", "--jobs", "2", "--biped", biped], capture_output=True, text=True)
    assert r.returncode == 1 and "moved toe-off" in r.stderr, (r.returncode, r.stderr[-300:])
print("ok")
