#!/usr/bin/python3
"""Is a walk's gait stable? Its step-to-step map around a recorded toe-off, by finite differences.

    /usr/bin/python3 scripts/stride_map.py CONFIG WALK.h5 --toe-off K [--steps 2] [--eps 1e-7]
        [--tolerance 1e-10] [--set key=value ...] [--jobs 2] [--biped build/biped] [--trace] [--growth N] [--json]

The state z at a toe-off is the body's (hip height, the seven segment angles, the nine rates;
not the hip's forward position, which the walk does not depend on) and the torques u(k-1)
that the controller holds into the next sample. P maps z at the walk's toe-off K to z at the
toe-off --steps later (2: a stride, the same leg swinging again; an odd number reads the
later state with the legs swapped, so that swing leg maps onto swing leg). Each column of its
Jacobian is a central difference: the walk restarted from toe-off K (initial_state.posture:
recorded) with one coordinate moved by +eps and by -eps (initial_state.recorded.dq, dqdot, du;
eps in units of 1 m or rad, 10 m/s or rad/s and 100 N m; the contact anchors left where they
were), walked on, and read at the later toe-off. A coordinate the walk does not read (a torque
the controller resets at the toe-off: its column is exactly zero) only adds an eigenvalue 0
and is left out. The eigenvalues are the gait's Floquet multipliers at that toe-off: a steady
gait that a perturbation settles back onto (the paper's Sect. 3.1, "a steady state is reached
within 1 cycle") has them all inside the unit circle; one outside means a perturbation along
its eigenvector grows by that factor per --steps steps.

Every walk is integrated with the plant's and the controller's relative tolerance at
--tolerance (1e-10; absolute 1/100 of it) instead of the config's 1e-6: at 1e-6 the
integrators' own error is as large as a perturbation of 1e-7, and the differences are noise
(measured on the basic gait: at 1e-6 the multipliers change with --eps and the eigenpair check
fails; at 1e-9 and 1e-10 the dominant one agrees to a few per cent). The reference is the
restart with no perturbation (a restart differs from the original at rounding level). A
perturbation that moves the later toe-off to another controller sample makes the difference
meaningless: the script then stops and says so (use a smaller --eps).

The dominant eigenpair is checked by one more pair of walks along its eigenvector: their
difference divided by 2 eps should be the eigenvalue times the vector (`check`, the relative
error). It is large where the map is not smooth at this size of step (a kink: a contact event
that appears or vanishes, a QP constraint that becomes active, a grazing contact); the
multipliers are then not the map's. --trace walks that pair once more and prints, per step, the posture difference (per
unit of the eigenvector) at the toe-off, at the toe-off plus App. B's planned T, just before
the heel contact and at the next toe-off, with the swing foot's angle in it: where in the step
the mode grows. --growth N walks N steps on from a perturbation of the hip's forward rate by
+eps and -eps and prints, per step, half the difference of the heel-contact times and of the
posture at the next toe-off (while the toe-offs coincide).

It also prints the largest QP condition (/runs/0/samples/qp_condition) met before the
stride's end in any of its walks, and when (inf: a QP whose Hessian was numerically singular,
not solved). The QP's solution carries rounding of about
condition x 2.2e-16 relative; from about 1e10 on that can exceed a perturbation's effect, and
the differences then hit a floor (the walks differ by the same amount whatever eps is): the
check fails there for that reason, not because of a kink. With --set
controller.qp_square_root_condition=1e10 such QPs are solved from a QR factor of their
least-squares form instead (rounding about sqrt(condition) x 2.2e-16), and the floor goes.

Prints the multipliers (largest modulus first), how many lie outside the unit circle, the
dominant eigenvector's largest components, the check, and the --trace and --growth tables;
--json prints one object. Exit status 2 for bad arguments, 1 if biped could not be run or the
finite differences are not valid.
"""
import argparse
import concurrent.futures
import json
import math
import os
import subprocess
import sys
import tempfile
import threading

import h5py
import numpy as np

# z: hip y, the seven absolute segment angles (model/types.hpp), the nine rates, u(k-1)
SEGMENTS = ("trunk", "thigh_r", "shank_r", "foot_r", "thigh_l", "shank_l", "foot_l")
JOINTS = ("right_hip", "right_knee", "right_ankle", "left_hip", "left_knee", "left_ankle")
NAMES = (("hip_y",) + SEGMENTS + ("hip_x_rate", "hip_y_rate") + tuple(s + "_rate" for s in SEGMENTS) +
         tuple("u_" + j for j in JOINTS))
NQ, NU = 9, 6
NZ = (NQ - 1) + NQ + NU  # 23
# z with the legs swapped (right <-> left): an odd number of steps maps a state with one leg
# swinging onto one with the other leg swinging, so its map is read in the mirrored coordinates
MIRROR = np.array([0, 1, 5, 6, 7, 2, 3, 4, 8, 9, 10, 14, 15, 16, 11, 12, 13, 20, 21, 22, 17, 18, 19])
# the scale of each coordinate (eps and the eigenvectors are in these units): 1 m or rad,
# 10 m/s or rad/s, 100 N m, about a step's range of each
SCALE = np.array([1.0] * (NQ - 1) + [10.0] * NQ + [100.0] * NU)
# config units of initial_state.recorded.dq / dqdot: m, m, then deg (deg/s) for the angles
TO_CONFIG = np.array([1.0, 1.0] + [180.0 / math.pi] * 7)


# a QP condition from which its solution's rounding (cond x 2.2e-16 relative) reaches the size
# of a perturbation's effect (README "Walking": the floor at toe-offs 4, 5, 12 and 13)
NOISY_CONDITION = 1e10


class StrideMapError(Exception):
    pass


def perturbation_sets(dz):
    """The --set arguments that move the recorded start by dz (SI, z's order)."""
    dq = np.concatenate([[0.0], dz[:NQ - 1]]) * TO_CONFIG
    dqd = dz[NQ - 1:2 * NQ - 1] * TO_CONFIG
    du = dz[2 * NQ - 1:]
    fmt = lambda v: "[" + ",".join(f"{x:.17g}" for x in v) + "]"
    return [f"initial_state.recorded.dq={fmt(dq)}", f"initial_state.recorded.dqdot={fmt(dqd)}",
            f"initial_state.recorded.du={fmt(du)}"]


def tolerance_sets(rtol):
    """The integrators' tolerances for every walk (the plant's and the controller's prediction);
    0: the config's. A difference of two walks is only as good as their integration: at the
    default 1e-6 the integrators' error is about the size of the perturbation."""
    if rtol <= 0:
        return []
    return [f"{k}.relative_tolerance={rtol:g}" for k in ("integrator", "controller.prediction")] + \
           [f"{k}.absolute_tolerance={rtol * 1e-2:g}" for k in ("integrator", "controller.prediction")]


def state_at(group, t):
    """z at time t of a walk's file group (/runs/0): the last trajectory sample at t."""
    time = group["time"][:]
    rows = np.where(np.abs(time - t) <= 1e-9)[0]
    if len(rows) == 0:
        raise StrideMapError(f"no trajectory sample at t = {t:.6f} s")
    i = rows[-1]
    return np.concatenate([group["q"][i][1:], group["qd"][i], group["u"][i]])


class Walker:
    """Runs biped simulate from the recorded toe-off with a perturbation; returns what was walked."""

    def __init__(self, args, tmp):
        self.args, self.tmp = args, tmp
        with h5py.File(args.walk, "r") as f:
            t = f["/runs/0/steps/t_toe_off"][:]
        if not 1 <= args.toe_off <= len(t):
            raise StrideMapError(f"{args.walk} has {len(t)} toe-offs; --toe-off {args.toe_off} was asked")
        self.t_toe_off = float(t[args.toe_off - 1])
        self.count = 0  # walks run so far; also their files' names (under the lock: the pool's threads)
        self._lock = threading.Lock()
        self.worst_condition = (float("nan"), float("nan"), False)  # (cond, t_s, from a QR factor)

    def _note_condition(self, g, t_end):
        """Keeps the largest QP condition (/runs/0/samples/qp_condition) of the samples before
        t_end: the map's differences carry the QP's rounding, about cond x 1e-16 relative."""
        if "samples/qp_condition" not in g:
            return
        t = g["samples/time"][:]
        c = g["samples/qp_condition"][:][t < t_end - 1e-9]
        if len(c) == 0 or np.all(np.isnan(c)):
            return
        i = int(np.nanargmax(c))  # c is a prefix of the samples (t increases): i indexes them too
        root = bool(g["samples/qp_square_root"][i]) if "samples/qp_square_root" in g else False
        with self._lock:
            if not (self.worst_condition[0] >= c[i]):
                self.worst_condition = (float(c[i]), float(t[i]), root)

    def walk(self, dz, steps, trace=False):
        """Heel-contact times, toe-off times and z at each toe-off (from 0) of the walk from the
        start + dz; with trace, also its trajectory (time, q) and the steps' planned T."""
        with self._lock:
            self.count += 1
            i = self.count
        out = os.path.join(self.tmp, f"walk_{i}.h5")
        sets = ["initial_state.posture=recorded", f"initial_state.recorded.file={os.path.abspath(self.args.walk)}",
                f"initial_state.recorded.toe_off={self.args.toe_off}",
                # the walk stops at its (cycles + 1)-th right heel contact: after `steps` more toe-offs
                f"gait.cycles={max(1, -(-steps // 2))}"]
        sets += perturbation_sets(dz) + tolerance_sets(self.args.tolerance) + list(self.args.set)
        cmd = [self.args.biped, "simulate", self.args.config, "-o", out]
        for s in sets:
            cmd += ["--set", s]
        try:
            p = subprocess.run(cmd, capture_output=True, text=True)
        except OSError as e:
            raise StrideMapError(f"{cmd[0]}: {e.strerror}")
        if p.returncode not in (0, 1) or not os.path.exists(out):
            raise StrideMapError(f"{' '.join(cmd[:3])}: exit {p.returncode}: {p.stderr.strip()[-400:]}")
        try:
            with h5py.File(out, "r") as f:
                g = f["/runs/0"]
                to = g["steps/t_toe_off"][:]
                hc = g["steps/t_heel_contact"][:]
                n = min(len(to), steps + 1)
                z = [state_at(g, to[k]) for k in range(n)]
                self._note_condition(g, to[n - 1] if n == steps + 1 else math.inf)
                if trace:
                    tr = {"time": g["time"][:], "q": g["q"][:], "planned_T": g["steps/planned_step_time"][:],
                          "swing_side": g["steps/swing_side"][:]}
        finally:
            os.remove(out)
        if trace:
            return hc[:steps], to[:n], z, tr
        return hc[:steps], to[:n], z


def jacobian(fn, n, eps, jobs):
    """Central-difference Jacobian of fn (R^n -> R^m): columns (fn(+eps e_j) - fn(-eps e_j)) / 2 eps."""
    def column(j):
        e = np.zeros(n)
        e[j] = eps
        return (fn(e) - fn(-e)) / (2.0 * eps)
    with concurrent.futures.ThreadPoolExecutor(jobs) as ex:
        cols = list(ex.map(column, range(n)))
    return np.array(cols).T


def live(J):
    """The coordinates whose column is not exactly zero: a coordinate the walk does not read
    (a torque the controller resets at the toe-off) only adds an eigenvalue 0, and is left out."""
    return [j for j in range(J.shape[1]) if np.any(J[:, j] != 0.0)]


def multipliers(J):
    """Eigenvalues of J by decreasing modulus, and the eigenvector of the first (largest entry 1)."""
    w, V = np.linalg.eig(J)
    order = np.argsort(-np.abs(w), kind="stable")
    w, V = w[order], V[:, order]
    v = V[:, 0]
    v = v / v[np.argmax(np.abs(v))]
    return w, v


def trace_rows(a, b, hc, to, eps, steps):
    """Where a perturbation grows: for walks a and b from +eps v and -eps v, per step the
    posture difference (hip height and the seven angles, m and rad, divided by 2 eps) at the
    toe-off, at the toe-off plus the T App. B planned there (the per-sample re-plan moves the
    end points later), at the last sample before the heel contact, and the swing foot's angle
    difference at each of those."""
    time = a["time"]
    n = min(len(time), len(b["time"]))
    dq = (a["q"][:n] - b["q"][:n]) / (2.0 * eps)

    def at(t):
        i = min(int(np.searchsorted(time[:n], t - 1e-9)), n - 1)
        return i

    rows = []
    for k in range(min(steps, len(hc), len(to))):
        foot = 5 if int(a["swing_side"][k]) == 0 else 8  # q index of the swing foot's angle
        t_plan = to[k] + a["planned_T"][k]
        points = (("toe_off", to[k]), ("planned_end", t_plan), ("before_heel_contact", hc[k] - 0.002))
        row = {"step": k + 1, "t_toe_off_s": float(to[k]), "planned_T_s": float(a["planned_T"][k]),
               "T_s": float(hc[k] - to[k])}
        for name, t in points:
            i = at(t)
            row[name] = {"posture": float(np.linalg.norm(dq[i, 1:])), "swing_foot": float(dq[i, foot])}
        if k + 1 < len(to):
            i = at(to[k + 1])
            row["next_toe_off"] = {"posture": float(np.linalg.norm(dq[i, 1:]))}
        rows.append(row)
    return rows


def complex_json(c):
    return {"re": float(np.real(c)), "im": float(np.imag(c)), "abs": float(abs(c))}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("config")
    ap.add_argument("walk", help="a walk's HDF5 file (biped simulate -o)")
    ap.add_argument("--toe-off", type=int, required=True, help="the toe-off (1: the walk's first) the map starts at")
    ap.add_argument("--steps", type=int, default=2, help="steps the map spans (2: a stride)")
    ap.add_argument("--eps", type=float, default=1e-7, help="finite-difference step, in units of 1 m or rad, 10 m/s or rad/s, 100 N m")
    ap.add_argument("--set", action="append", default=[], help="key=value for every walk (as biped's)")
    ap.add_argument("--tolerance", type=float, default=1e-10,
                    help="relative tolerance of both integrators for every walk (absolute: 1/100 of it); 0: the config's")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--biped", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "biped"))
    ap.add_argument("--growth", type=int, default=0, help="also walk N steps from a hip-rate perturbation")
    ap.add_argument("--trace", action="store_true",
                    help="also where the dominant mode grows: the posture difference along its eigenvector, per step")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    if args.steps < 1 or args.eps <= 0 or args.jobs < 1 or args.growth < 0:
        ap.error("--steps and --jobs must be >= 1, --eps > 0, --growth >= 0")
    for path in (args.config, args.walk):
        if not os.path.isfile(path):
            ap.error(f"{path}: no such file")

    try:
        with tempfile.TemporaryDirectory(prefix="stride_map_") as tmp:
            w = Walker(args, tmp)
            t_walk = w.t_toe_off
            _, to_ref, z_ref = w.walk(np.zeros(NZ), args.steps)
            if len(to_ref) < args.steps + 1:
                raise StrideMapError(f"the walk from toe-off {args.toe_off} ends before {args.steps} more toe-offs")
            t_end = to_ref[args.steps]

            def later(ds):  # ds in SCALE units; z returned in them too
                _, to, z = w.walk(ds * SCALE, args.steps)
                if len(to) < args.steps + 1 or abs(to[args.steps] - t_end) > 1e-9:
                    got = f"{to[args.steps]:.4f} s" if len(to) > args.steps else "none"
                    raise StrideMapError(f"a perturbation of {args.eps:g} moved toe-off {args.steps} after the start "
                                         f"from {t_end:.4f} s to {got}: the map is not smooth at this --eps; "
                                         "try a smaller one")
                out = z[args.steps][MIRROR] if args.steps % 2 else z[args.steps]
                return out / SCALE

            J = jacobian(later, NZ, args.eps, args.jobs)
            keep = live(J)
            mu, v_live = multipliers(J[np.ix_(keep, keep)])
            v = np.zeros(NZ, dtype=complex)
            v[keep] = v_live
            # the eigenpair, checked along its own (real part of the) eigenvector
            vr = np.real(v)
            resp = (later(args.eps * vr) - later(-args.eps * vr))[keep] / (2.0 * args.eps)
            vr_live = vr[keep]
            check = float(np.linalg.norm(resp - np.real(mu[0]) * vr_live) / np.linalg.norm(np.real(mu[0]) * vr_live)) \
                if abs(np.imag(mu[0])) < 1e-12 else None
            trace = []
            if args.trace:
                vs = vr * SCALE * args.eps
                hp, tp, _, ta = w.walk(vs, args.steps, trace=True)
                _, _, _, tb = w.walk(-vs, args.steps, trace=True)
                trace = trace_rows(ta, tb, hp, tp, args.eps, args.steps)
            growth = []
            if args.growth:
                e = np.zeros(NZ)
                e[NQ - 1] = args.eps * SCALE[NQ - 1]  # the hip's forward rate
                hp, tp, zp = w.walk(e, args.growth)
                hm, tm, zm = w.walk(-e, args.growth)
                for k in range(min(len(hp), len(hm), args.growth)):
                    row = {"step": k + 1, "heel_contact_difference_s": float(0.5 * (hp[k] - hm[k]))}
                    if k + 1 < min(len(tp), len(tm)) and abs(tp[k + 1] - tm[k + 1]) <= 1e-9:
                        row["posture_difference"] = float(0.5 * np.linalg.norm((zp[k + 1] - zm[k + 1])[:NQ - 1]))
                    growth.append(row)
            walks = w.count
            worst = w.worst_condition
    except StrideMapError as e:
        print(f"stride_map.py: {e}", file=sys.stderr)
        return 1

    top = np.argsort(-np.abs(vr))[:6]
    res = {"config": args.config, "walk": args.walk, "toe_off": args.toe_off, "steps": args.steps, "eps": args.eps,
           "sets": args.set, "tolerance": args.tolerance, "t_toe_off_in_walk_s": t_walk, "t_end_s": float(t_end), "walks": walks,
           "coordinates": [NAMES[j] for j in keep], "multipliers": [complex_json(c) for c in mu],
           "dominant_eigenvector": {NAMES[i]: float(vr[i]) for i in top},
           "dominant_eigenvector_si": [float(x) for x in vr * SCALE],
           "jacobian_scaled": [[float(x) for x in row] for row in J[np.ix_(keep, keep)]],
           "eigenpair_check": check, "growth": growth, "trace": trace,
           "worst_qp_condition": {"value": worst[0] if math.isfinite(worst[0]) else None,
                                  "singular": math.isinf(worst[0]), "square_root": worst[2],
                                  "t_s": worst[1] if not math.isnan(worst[1]) else None}}
    if args.json:
        print(json.dumps(res, indent=1))
        return 0
    print(f"stride_map: {args.walk}, toe-off {args.toe_off} (t = {t_walk:.3f} s), map over {args.steps} steps "
          f"(the restart's toe-off {args.steps} at {t_end:.3f} s), eps {args.eps:g}, tolerance {args.tolerance:g}, "
          f"{walks} walks")
    fmt = lambda c: f"{np.real(c):.3g}" if abs(np.imag(c)) < 1e-12 else f"{np.real(c):.3g}{np.imag(c):+.3g}i"
    print("  multipliers    " + "  ".join(f"{fmt(c)} (|{abs(c):.3g}|)" for c in mu[:8]))
    print(f"  outside the unit circle: {int(np.sum(np.abs(mu) > 1.0))} of {len(mu)} "
          f"(left out, not read by the walk: {', '.join(NAMES[j] for j in range(NZ) if j not in keep) or 'none'})")
    print("  dominant eigenvector (largest entries, largest 1): " +
          ", ".join(f"{NAMES[i]} {vr[i]:+.3f}" for i in top))
    print("  eigenpair check: " + (f"{check:.2g} (relative error along the eigenvector)" if check is not None
                                   else "complex pair, not checked"))
    if not math.isnan(worst[0]):
        if worst[2]:
            note = (" (solved again from its QR factor, controller.qp_square_root_condition: rounding about "
                    f"{math.sqrt(worst[0]) * 2.2e-16:.0e} relative)")
        elif math.isinf(worst[0]):
            note = (" (numerically singular: that QP was not solved and the inputs were held one sample; "
                    "--set controller.qp_square_root_condition=1e10 solves it from a QR factor)")
        elif worst[0] >= NOISY_CONDITION:
            note = (f" (rounding in the QP's solution, about {worst[0] * 2.2e-16:.0e} relative, may be above the "
                    "perturbation's effect: a failed check can be this floor; --set "
                    "controller.qp_square_root_condition=1e10 removes it)")
        else:
            note = ""
        print(f"  worst QP condition in the stride's walks: {worst[0]:.2g} at t = {worst[1]:.3f} s{note}")
    if trace:
        print("  along the dominant eigenvector, per unit: posture difference (m, rad) and the swing foot's angle in it")
        print("    step  T (s)  plan T   at toe-off      at TO + plan T   before heel contact   at the next toe-off")
        for r in trace:
            nxt = r.get("next_toe_off", {}).get("posture")
            print(f"    {r['step']:4d}  {r['T_s']:.3f}  {r['planned_T_s']:.3f}  " +
                  "  ".join(f"{r[p]['posture']:6.2f} ({r[p]['swing_foot']:+6.2f})" for p in ("toe_off", "planned_end", "before_heel_contact")) +
                  (f"   {nxt:6.2f}" if nxt is not None else ""))
    for row in growth:
        sd = row.get("posture_difference")
        print(f"  growth step {row['step']:2d}: heel contact {row['heel_contact_difference_s']:+.2e} s" +
              (f", posture at the next toe-off {sd:.2e} (m, rad)" if sd is not None else ", toe-offs part"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
