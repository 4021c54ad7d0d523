#!/usr/bin/python3
"""Which objective asks for a joint's torque: each objective's share of that joint's moves,
summed over each phase of a walk.

Unconstrained, QDMC's first move is linear in the objectives' errors (Eq. 14), so it splits
exactly into one term per objective (and one for the input weight, when there is one):
control/qdmc.hpp, QdmcSolver::first_move_shares. `BIPED_DEBUG=3 biped simulate` prints the
split at every sample; this script runs that (or reads a saved stderr log) and adds the
shares of one joint's moves over each swing or double-support phase. A torque built up over a
phase is the sum of its moves, so the row says which objectives built it. `sum` is the
unconstrained total and `qp` the QP's own (they differ where a limit was active: the torque
limit, the clearance limits, the stance forces' limits).

Joints by role: in the swing phase stance_hip/knee/ankle and swing_hip/knee/ankle, in double
support front_* and back_* (the front leg is the one that has just landed).

Usage:
  /usr/bin/python3 scripts/move_shares.py CONFIG [--set key=value ...] [--joint stance_ankle]
                                          [--skip N] [--json] [--biped build/biped]
  /usr/bin/python3 scripts/move_shares.py --log FILE [--joint ...]   # a saved BIPED_DEBUG=3 stderr

The mean row is over the phases of the joint's kind after the first N (default 2, the start).
A walk that falls is read up to its fall. Exit code 2 on a usage error, an unreadable log or
a config that biped rejects (its message on stderr).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

ROLES = {"swing": ("stance", "swing"), "double_support": ("front", "back")}
TYPES = {"hip": 0, "knee": 1, "ankle": 2}


def parse_line(line):
    """(t, stance flags, names, {joint index: (shares, sum, qp)}) of one CONTRIB line, or None."""
    if "CONTRIB" not in line:
        return None
    t = float(re.search(r"t=([-\d.]+)", line).group(1))
    tail = line.split("CONTRIB", 1)[1]
    body, rest = tail.split(" STANCE", 1)
    stance = (rest[0] == "1", rest[1] == "1")
    names = rest.split("NAMES", 1)[1].split(";", 1)[0].split(",")
    joints = {}
    for m in re.finditer(r"j(\d+):(\S+)", body):
        fields = m.group(2).split(",")
        shares = [float(v) for v in fields if "=" not in v]
        total = float(fields[-2].split("=")[1])
        qp = float(fields[-1].split("=")[1])
        joints[int(m.group(1))] = (shares, total, qp)
    return t, stance, names, joints


def phases_of(lines):
    """Phases in order: dicts with the stance flags, t0, the leg sides by role and the samples."""
    phases, cur, last_swing_leg = [], None, None
    for line in lines:
        rec = parse_line(line)
        if rec is None:
            continue
        t, stance, names, joints = rec
        ds = stance[0] and stance[1]
        if cur is None or cur["stance"] != stance:  # a phase lasts as long as its stance feet
            if ds:
                front = last_swing_leg if last_swing_leg is not None else 0
                sides = {"front": front, "back": 1 - front}
            else:
                st = 0 if stance[0] else 1
                sides = {"stance": st, "swing": 1 - st}
                last_swing_leg = 1 - st
            cur = {"stance": stance, "t0": t, "sides": sides, "samples": []}
            phases.append(cur)
        cur["samples"].append((names, joints))
    return phases


def shares_of(phase, joint):
    role, typ = joint.split("_", 1)
    if role not in phase["sides"]:
        return None
    j = 3 * phase["sides"][role] + TYPES[typ]
    acc, total, qp = {}, 0.0, 0.0
    for names, joints in phase["samples"]:
        shares, s, q = joints[j]
        for name, v in zip(names + ["input_weight"], shares):
            acc[name] = acc.get(name, 0.0) + v
        total += s
        qp += q
    return {"t0": phase["t0"], "samples": len(phase["samples"]), "shares": acc, "sum": total, "qp": qp}


def fail(message):
    print("move_shares.py: " + message, file=sys.stderr)
    sys.exit(2)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("config", nargs="?")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--log")
    ap.add_argument("--joint", default="stance_ankle")
    ap.add_argument("--skip", type=int, default=2)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--biped", default=os.environ.get("BIPED_BINARY", "build/biped"))
    a = ap.parse_args()
    role, _, typ = a.joint.partition("_")
    if typ not in TYPES or not any(role in r for r in ROLES.values()):
        fail("--joint must be one of stance_, swing_, front_, back_ + hip, knee, ankle")
    if a.log:
        try:
            with open(a.log) as f:
                lines = f.readlines()
        except OSError as e:
            fail("cannot read %s: %s" % (a.log, e))
        status = None
    else:
        if not a.config:
            fail("give CONFIG or --log FILE")
        with tempfile.TemporaryDirectory() as tmp:
            cmd = [a.biped, "simulate", a.config, "--json", "-o", os.path.join(tmp, "walk.h5")]
            for kv in a.set:
                cmd += ["--set", kv]
            env = dict(os.environ, BIPED_DEBUG="3")
            run = subprocess.run(cmd, capture_output=True, text=True, env=env)
        if run.returncode not in (0, 1):
            sys.stderr.write(run.stderr[-2000:])
            sys.exit(run.returncode)
        lines = run.stderr.splitlines()
        try:
            status = json.loads(run.stdout).get("status")
        except json.JSONDecodeError:
            status = None
    rows = [r for r in (shares_of(p, a.joint) for p in phases_of(lines)) if r is not None]
    if not rows:
        fail("no phase with a %s in the log (was it BIPED_DEBUG=3?)" % a.joint)
    names = []
    for r in rows:
        for n in r["shares"]:
            if n not in names:
                names.append(n)
    used = rows[a.skip:] if len(rows) > a.skip else rows
    mean = {n: sum(r["shares"].get(n, 0.0) for r in used) / len(used) for n in names}
    mean_row = {"shares": mean, "sum": sum(r["sum"] for r in used) / len(used),
                "qp": sum(r["qp"] for r in used) / len(used), "phases": len(used)}
    if a.json:
        print(json.dumps({"joint": a.joint, "status": status, "phases": rows, "mean": mean_row}, indent=1))
        return
    print("%s: each objective's share of its moves, summed over each phase (N m)%s"
          % (a.joint, "" if status is None else "; walk " + status))
    # limits (weight 0) never have a share; the input weight's only where one is set
    names = [n for n in names if any(r["shares"].get(n, 0.0) != 0.0 for r in rows)]
    short = [n.replace("_flexion", "").replace("_dorsiflexion", "")[:14] for n in names]
    print("%-8s %4s " % ("t0 (s)", "n") + " ".join("%14s" % s for s in short) + " %8s %8s" % ("sum", "qp"))
    for r in rows:
        print("%-8.3f %4d " % (r["t0"], r["samples"]) + " ".join(
            "%14.1f" % r["shares"].get(n, 0.0) for n in names) + " %8.1f %8.1f" % (r["sum"], r["qp"]))
    print("%-8s %4s " % ("mean", "") + " ".join("%14.1f" % mean[n] for n in names)
          + " %8.1f %8.1f   (%d phases, the first %d left out)" % (mean_row["sum"], mean_row["qp"],
                                                                 len(used), len(rows) - len(used)))


if __name__ == "__main__":
    main()
