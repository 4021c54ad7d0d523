#!/usr/bin/python3
"""Where a walk's swing time goes: per swing phase (toe-off to the end of the swing), the
planned step time (App. B's T at toe-off) against the actual one, the CoM's horizontal speed
at toe-off, at the end of the swing and its mean, and the stance ankle's moments and work.

App. B plans each swing as an inverted pendulum about the stance ankle with no ankle moment.
A stance-ankle plantar-flexion moment M slows that pendulum by about M / (m l) (m the body
mass, l the ankle-CoM distance), so this table shows how far the walk departs from App. B's
assumption and what it costs in time.

Per swing also the stance knee's flexion at toe-off (deg) and its fastest extension during the
swing (deg/s): Table C2 drives that knee to 0 continuously from the first swing sample, and a
knee that starts far from straight is snapped onto its extension stop, which can throw the
body off the ground; with --json, `flight_s`, the longest flight phase (gait/flight.hpp) that
begins in the swing (0: none), when the file has /runs/0/flights.

Per swing also the swing femur against its end-point reference (Table C2's "Swing Femur R",
steps/swing_thigh_reference): the reference, the femur's largest angle in the swing and its
angle at the end (deg, forward +), and its rate and the swing foot's at the swing's first
sample (deg/s; the foot's < 0 toe down: how fast it leaves the ground); and the
swing hip's largest active moment in the swing (N m, flexion +). And where App. B's pendulum
starts and ends: the CoM's horizontal distance ahead of the stance ankle at toe-off and at the
end of the swing (m, < 0 behind; the ankle from q and the file's body geometry).

Usage: /usr/bin/python3 scripts/swing_report.py FILE.h5 [--skip N] [--json]
                                                [--push-off | --forces [--model MODEL.json]]

--push-off: per push-off phase (double support, heel contact to the back toe's lift-off)
instead: its duration, the CoM's horizontal speed at its start and end (V_TO) and its vertical
velocity there (vy; > 0 rising), the vertical impulse of the front and back feet's ground
reaction over it (Iy f, Iy b, N s: with the body weight's m g T_DS they give m Δvy), the front
foot's share of the two feet's normal force over each quarter of the double support (f load1
… f load4: who carries it; the human's front leg takes the weight), the front knee's mean
flexion (deg), and the active moments of the back and front legs' hips, knees and
ankles (mean, and with --json min and max): where a push-off gains or loses its speed, which
joints a torque limit holds, and whether it launches the body upward. Then what sets the next
swing's start: the front foot's angle at heel contact (deg, toe up +), the CoM's horizontal
travel over the double support, the front ankle's own move forward as that foot turns flat
about its heel, and the CoM ahead (+) of the front ankle at toe-off (= the next swing's
CoM-ank). And, as --forces does for a swing, the CoM's change of speed over the double
support (dvx, the ground's horizontal impulse / m) split by moments about the CoM itself
(an identity: c_y F_x = Σ (c_x − r_i,x) F_i,y + Σ r_i,y F_i,x + L'_c, r_i the contact points,
c_y the CoM's height): lean, the feet's force aimed at the CoM (the body leaning over its
feet), and spin, the rate of the body's angular momentum about its CoM (dvx = lean + spin).

--forces: per swing instead, where the CoM's horizontal speed goes. The ground's horizontal
force, integrated over the swing and divided by the body mass, is the CoM's change of speed
(dvx; gravity has no horizontal part). Taking moments about the stance ankle a (c the CoM,
r_i and F_i the contact points and their forces, F their sum, h = c_y − a_y),
    F_x = (c_x − a_x) F_y / h  −  M_a / h  +  L'_c / h,
    M_a = Σ (r_i − a) × F_i (the ground's moment about the ankle),  L'_c = Σ (r_i − c) × F_i,
an identity (over the single support: the swing's longest run of samples in which the swing
foot bears no force, which leaves out a toe that scrapes at the toe-off, a scuff, and the
landing): App. B's pendulum about the ankle (with the actual vertical force), the ankle's
share (a CoP ahead of the ankle, M_a > 0, brakes: the ankle's plantar-flexion moment), and
the rate of the body's angular momentum about its own CoM (the ground's force not aimed
along the ankle–CoM line: the swing leg's and the trunk's rotation). Each integrated over the
single support / m gives its share of dvx (pend, ankle, spin: m/s, they sum to dvx); and
Fy/mg, the mean vertical force over the body weight. App. B's pendulum has only the first.
The centroidal moment pivot (CMP, Herr & Popovic 2008, J. Exp. Biol. 211: 467), where the
line through the CoM along the ground's force meets the ground, over the samples that bear a
fifth of the body weight or more: its mean distance ahead of the stance ankle (CMP-ank, m),
the fraction of those samples with it outside the stance foot (heel to ball; CMP out) and
the farthest it lies outside (out max, m). It is the CoP where the body's angular momentum
about its CoM does not change; App. B's pendulum has it at the ankle, and in Herr & Popovic's
human subjects it never left the ground support base.
Columns: T, the swing; SS, the single support integrated (shorter where the swing foot
scuffs); the CoM's speed at its start and end (vx SS0, vx SS1); a swing whose foot never
leaves the ground is left out. With --model MODEL.json (`biped model CONFIG --json` of the
walk's config), also the change over the single support of the body's angular momentum about
its CoM (kg m²/s, counter-clockwise +: a body pitching forward loses it) by part: the trunk,
the swing leg and the stance leg (each segment's I ω + m (p − c) × (v − v_c)), their sum
(dL), and the ground's angular impulse about the CoM (ground), which by Euler's law is dL.

--skip N: leave out the first N swings (or push-offs) from the mean row (default 2: the
start's transient); when there are no more than N, the mean row is over all of them.
Signs as in the HDF5 file (biped's: ankle torque < 0 is plantar flexion). Work is
integral(moment x joint angular velocity) over the swing, the angular velocity from the
recorded joint angles (central differences). Exit code 2 on a usage or open error.
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def trapezoid(y, t, np):
    """The trapezoid rule's integral of y over the samples t."""
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)))


def ankles(run, np, g=None):
    """(x of the right ankle, x of the left ankle) per sample, from q and the file's body
    geometry g (file_geometry(run) when not given: plot_gait.py reads it from the resolved
    config); None without q."""
    if "q" not in run:
        return None
    _, ankle = contact_points(run["q"][:], g if g is not None else file_geometry(run), np)
    return [ankle[side][0] for side in (0, 1)]


def file_geometry(run):
    """The body geometry of the walk's resolved config (plot_gait.py's reading of it)."""
    import plot_gait
    text = run.file.attrs.get("config_yaml", "")
    text = text.decode() if isinstance(text, bytes) else str(text)
    return plot_gait.geometry_from(plot_gait.parse_config(text))


def contact_points(q, g, np):
    """{(side, "heel" | "ball"): (x, y)} per row of q (side 0 right, 1 left), from each foot's
    ankle and angle (foot frame: x forward, y up), and {side: (ankle x, ankle y)}."""
    points, ankle = {}, {}
    for side in (0, 1):
        sx = q[:, 0] + g["thigh"] * np.sin(q[:, 3 + 3 * side]) + g["shank"] * np.sin(q[:, 4 + 3 * side])
        sy = q[:, 1] - g["thigh"] * np.cos(q[:, 3 + 3 * side]) - g["shank"] * np.cos(q[:, 4 + 3 * side])
        ankle[side] = (sx, sy)
        phi = q[:, 5 + 3 * side]
        for name in ("heel", "ball"):
            px, py = g[name]
            points[(side, name)] = (sx + np.cos(phi) * px - np.sin(phi) * py, sy + np.sin(phi) * px + np.cos(phi) * py)
    return points, ankle


def ground_moment(points, grf, px, py, np):
    """Σ (r_i − p) × F_i over the four contact points (r_i from contact_points, F_i the rows
    of /runs/0/grf), about the point p = (px, py) per sample, counter-clockwise +."""
    moment = np.zeros(len(grf))
    for side in (0, 1):
        for k, name in enumerate(("heel", "ball")):
            rx, ry = points[(side, name)]
            moment += (rx - px) * grf[:, 2 * side + k, 1] - (ry - py) * grf[:, 2 * side + k, 0]
    return moment


def swings(run, np):
    """One dict per swing phase that ended (toe-off to heel contact / rest)."""
    t = run["time"][:]
    u = run["u"][:]
    passive = run["passive_moment"][:]
    angle = run["joint_angle"][:]
    vx = run["com_velocity"][:, 0]
    rate = np.gradient(angle, t, axis=0)
    steps = run["steps"]
    flights = None
    if "flights" in run:
        flights = list(zip(run["flights/t_start"][:], run["flights/duration"][:]))
    ankle_x = ankles(run, np)
    com_x = run["com"][:, 0] if "com" in run else None
    q = run["q"][:] if "q" in run else None
    # the segment rates: q̇ when the file has it, else the central difference of q
    q_rate = None if q is None else run["qd"][:] if "qd" in run else np.gradient(q, t, axis=0)
    out = []
    for i in range(len(steps["t_toe_off"])):
        t0 = float(steps["t_toe_off"][i])
        t1 = float(steps["t_heel_contact"][i])
        if not t1 > t0:
            continue
        swing_side = int(steps["swing_side"][i])
        ankle = 3 * (1 - swing_side) + 2  # the stance leg's ankle column
        m = (t >= t0) & (t < t1)
        if m.sum() < 2:
            continue
        def work(moment):
            return trapezoid(moment[m, ankle] * rate[m, ankle], t[m], np)
        out.append({
            "step": i + 1,
            "swing_side": "left" if swing_side else "right",
            "T_actual_s": t1 - t0,
            "T_planned_s": float(steps["planned_step_time"][i]),
            "com_vx_toe_off_m_per_s": float(vx[m][0]),
            "com_vx_end_m_per_s": float(vx[m][-1]),
            "com_vx_mean_m_per_s": float(vx[m].mean()),
            "stance_ankle_active_mean_Nm": float(u[m, ankle].mean()),
            "stance_ankle_passive_mean_Nm": float(passive[m, ankle].mean()),
            "stance_ankle_active_work_J": work(u),
            "stance_ankle_total_work_J": work(u + passive),
            # the stance knee: its flexion at toe-off and its fastest extension in the swing
            # (biped's knee angle is < 0 in flexion, so extension is a positive rate)
            "stance_knee_flexion_toe_off_deg": float(-np.degrees(angle[m, ankle - 1][0])),
            "stance_knee_peak_extension_rate_deg_per_s": float(np.degrees(rate[m, ankle - 1].max())),
            # the swing hip's largest active moment in the swing (flexion +, N m)
            "swing_hip_peak_Nm": float(u[m, 3 * swing_side].max()),
        })
        if q is not None and "swing_thigh_reference" in steps:
            # the swing femur against its end-point reference (Table C2, reconstructed): its
            # largest angle during the swing and its angle at the swing's end (deg, forward +),
            # and how fast the push-off hands it over: its rate at the swing's first sample
            thigh = np.degrees(q[m, 3 + 3 * swing_side])
            out[-1]["swing_thigh_reference_deg"] = float(steps["swing_thigh_reference"][i])
            out[-1]["swing_thigh_peak_deg"] = float(thigh.max())
            out[-1]["swing_thigh_end_deg"] = float(thigh[-1])
            out[-1]["swing_thigh_rate_toe_off_deg_per_s"] = float(np.degrees(q_rate[m, 3 + 3 * swing_side][0]))
            # and the swing foot's rate there (toe down < 0): how fast it leaves the ground
            out[-1]["swing_foot_rate_toe_off_deg_per_s"] = float(np.degrees(q_rate[m, 5 + 3 * swing_side][0]))
        if ankle_x is not None and com_x is not None:
            # where App. B's pendulum starts and ends: the CoM ahead (+) of the stance ankle
            x = com_x[m] - ankle_x[1 - swing_side][m]
            out[-1]["com_ahead_of_ankle_toe_off_m"] = float(x[0])
            out[-1]["com_ahead_of_ankle_end_m"] = float(x[-1])
        if flights is not None:
            # the longest flight phase that begins in this swing (0: none)
            out[-1]["flight_s"] = max([float(d) for a, d in flights if t0 <= a < t1] or [0.0])
    return out


JOINTS = ("hip", "knee", "ankle")


def angular_momentum(run, np, model):
    """{segment name: its angular momentum about the whole body's CoM per sample, kg m²/s}
    (I ω + m (p − c) × (v − v_c), p and v the segment's CoM, from q, q̇ and the segments of
    `model`, the JSON of `biped model CONFIG --json`)."""
    seg = {s["name"]: s for s in model["segments"]}
    t = run["time"][:]
    q = run["q"][:]
    qd = run["qd"][:] if "qd" in run else np.gradient(q, t, axis=0)
    c = run["com"][:]
    vc = run["com_velocity"][:]

    def at(origin, j, local):
        # a point fixed in segment j (coordinate j of q), from its origin (position, velocity)
        r = np.stack([np.cos(q[:, j]) * local[0] - np.sin(q[:, j]) * local[1],
                      np.sin(q[:, j]) * local[0] + np.cos(q[:, j]) * local[1]], axis=1)
        w = qd[:, j:j + 1]
        return origin[0] + r, origin[1] + w * np.stack([-r[:, 1], r[:, 0]], axis=1)
    hip = (q[:, :2], qd[:, :2])
    pos = {"trunk": (at(hip, 2, seg["trunk"]["com_local_m"]), 2)}
    for side, k in (("r", 3), ("l", 6)):
        knee = at(hip, k, (0.0, -seg["thigh_" + side]["length_m"]))
        ankle = at(knee, k + 1, (0.0, -seg["shank_" + side]["length_m"]))
        for name, origin, j in (("thigh", hip, k), ("shank", knee, k + 1), ("foot", ankle, k + 2)):
            pos[name + "_" + side] = (at(origin, j, seg[name + "_" + side]["com_local_m"]), j)
    out = {}
    for name, ((p, v), j) in pos.items():
        d, dv = p - c, v - vc
        out[name] = seg[name]["inertia_kgm2"] * qd[:, j] + seg[name]["mass_kg"] * (d[:, 0] * dv[:, 1] - d[:, 1] * dv[:, 0])
    return out


def force_splits(run, np, model=None):
    """One dict per swing that ended: the CoM's horizontal change of speed split by the
    ground's force into the pendulum's, the ankle's and the spin's shares (--forces); with
    `model`, also the change of each part's angular momentum about the CoM over it."""
    g = file_geometry(run)
    t = run["time"][:]
    q = run["q"][:]
    c = run["com"][:]
    vx = run["com_velocity"][:, 0]
    grf = run["grf"][:]  # sample x (heel_r, ball_r, heel_l, ball_l) x (fx, fy)
    steps = run["steps"]
    mass = g["mass"]
    L = angular_momentum(run, np, model) if model else None
    out = []
    for i in range(len(steps["t_toe_off"])):
        t0 = float(steps["t_toe_off"][i])
        t1 = float(steps["t_heel_contact"][i])
        swing_side = int(steps["swing_side"][i])
        st = 1 - swing_side
        # single support: from the toe-off to the first sample at which the swing foot bears
        # a force (its landing, or a scuff), so that no impact spike enters the integrals
        window = np.flatnonzero((t >= t0) & (t <= t1))
        loaded = np.abs(grf[window, 2 * swing_side:2 * swing_side + 2, :]).sum(axis=(1, 2)) > 0.0
        if not t1 > t0 or (~loaded).sum() < 2:
            continue
        # the longest run of samples with the swing foot unloaded
        edges = np.flatnonzero(np.diff(np.concatenate([[1], loaded.astype(int), [1]])))
        runs = list(zip(edges[0::2], edges[1::2]))  # [start, stop) of each unloaded run
        start, stop = max(runs, key=lambda r: r[1] - r[0])
        m = np.zeros(len(t), dtype=bool)
        m[window[start:stop]] = True
        if m.sum() < 2:
            continue
        points, ankle = contact_points(q[m], g, np)
        ax, ay = ankle[st]
        F = grf[m].sum(axis=1)
        Ma = ground_moment(points, grf[m], ax, ay, np)
        Lc = ground_moment(points, grf[m], c[m, 0], c[m, 1], np)
        h = c[m, 1] - ay
        tm = t[m]
        # the centroidal moment pivot (Herr & Popovic 2008): where the line through the CoM
        # along the ground's force meets the ground (y = slope x), where it bears at least a
        # fifth of the body weight (the CMP of a near-flight is meaningless)
        bears = F[:, 1] > 0.2 * mass * g["gravity"]
        r = g["slope"]
        with np.errstate(divide="ignore", invalid="ignore"):
            s = (r * c[m, 0] - c[m, 1]) / (F[:, 1] - r * F[:, 0])
            cmp = np.where(bears, c[m, 0] + s * F[:, 0], np.nan)
        outside = np.maximum(points[(st, "heel")][0] - cmp, 0.0) + np.maximum(cmp - points[(st, "ball")][0], 0.0)
        integral = lambda y: trapezoid(y, tm, np) / mass
        out.append({
            "step": i + 1, "swing_side": "left" if swing_side else "right", "T_actual_s": t1 - t0,
            "single_support_s": float(tm[-1] - tm[0]),
            "com_vx_toe_off_m_per_s": float(vx[m][0]), "com_vx_end_m_per_s": float(vx[m][-1]),
            "dvx_m_per_s": integral(F[:, 0]),
            "dvx_pendulum_m_per_s": integral((c[m, 0] - ax) * F[:, 1] / h),
            "dvx_ankle_m_per_s": integral(-Ma / h),
            "dvx_spin_m_per_s": integral(Lc / h),
            "fy_over_body_weight": float(F[:, 1].mean() / (mass * g["gravity"])),
            "cmp_ahead_of_ankle_m": float(np.mean((cmp - ax)[bears])) if bears.any() else float("nan"),
            "cmp_outside_foot_fraction": float(np.mean(outside[bears] > 0.0)) if bears.any() else float("nan"),
            "cmp_outside_foot_max_m": float(np.max(outside[bears])) if bears.any() else float("nan"),
        })
        if L is not None:
            # the body's angular momentum about its CoM, its change over the single support by
            # part (kg m²/s), and the ground's angular impulse about the CoM (Euler: the same)
            a, b = np.flatnonzero(m)[[0, -1]]
            legs = {"swing": "rl"[swing_side], "stance": "rl"[st]}
            change = lambda names: float(sum(L[n][b] - L[n][a] for n in names))
            out[-1]["dL_trunk"] = change(["trunk"])
            for role, sfx in legs.items():
                out[-1]["dL_%s_leg" % role] = change([p + "_" + sfx for p in ("thigh", "shank", "foot")])
            out[-1]["dL_total"] = change(list(L))
            out[-1]["ground_angular_impulse"] = trapezoid(Lc, tm, np)
    return out


FORCE_COLUMNS = [("T_actual_s", "T (s)", "%.3f"), ("single_support_s", "SS (s)", "%.3f"),
                 ("com_vx_toe_off_m_per_s", "vx SS0", "%.2f"), ("com_vx_end_m_per_s", "vx SS1", "%.2f"), ("dvx_m_per_s", "dvx", "%+.3f"),
                 ("dvx_pendulum_m_per_s", "pend", "%+.3f"), ("dvx_ankle_m_per_s", "ankle", "%+.3f"),
                 ("dvx_spin_m_per_s", "spin", "%+.3f"), ("fy_over_body_weight", "Fy/mg", "%.3f"),
                 ("cmp_ahead_of_ankle_m", "CMP-ank", "%+.3f"), ("cmp_outside_foot_fraction", "CMP out", "%.2f"),
                 ("cmp_outside_foot_max_m", "out max", "%.3f"),
                 ("dL_trunk", "dL trunk", "%+.2f"), ("dL_swing_leg", "dL swing", "%+.2f"),
                 ("dL_stance_leg", "dL stance", "%+.2f"), ("dL_total", "dL", "%+.2f"),
                 ("ground_angular_impulse", "ground", "%+.2f")]


def push_offs(run, np):
    """One dict per push-off phase that ended (heel contact to the next toe-off)."""
    t = run["time"][:]
    u = run["u"][:]
    vx = run["com_velocity"][:, 0]
    vy = run["com_velocity"][:, 1]
    grf = run["grf"][:] if "grf" in run else None
    angle = run["joint_angle"][:] if "joint_angle" in run else None
    foot_angle = run["q"][:] if "q" in run else None
    g = file_geometry(run) if foot_angle is not None else None  # the config parsed once
    ankle_x = ankles(run, np, g)
    com = run["com"][:] if "com" in run else None
    com_x = com[:, 0] if com is not None else None
    steps = run["steps"]
    out = []
    for i in range(len(steps["t_heel_contact"])):
        t0 = float(steps["t_heel_contact"][i])
        t1 = float(steps["t_next_toe_off"][i])
        if not (t0 > 0.0 and t1 > t0):
            continue
        m = (t >= t0) & (t <= t1)
        if m.sum() < 2:
            continue
        front = int(steps["swing_side"][i])  # the leg that just landed
        row = {"step": i + 1, "front_side": "left" if front else "right", "duration_s": t1 - t0,
               "com_vx_start_m_per_s": float(vx[m][0]), "com_vx_end_m_per_s": float(vx[m][-1]),
               "com_vy_start_m_per_s": float(vy[m][0]), "com_vy_end_m_per_s": float(vy[m][-1])}
        if grf is not None:
            # vertical impulse of each foot's ground reaction (heel + ball) over the double
            # support, trapezoid rule on the recorded samples
            tm = t[m]
            fy = {}  # each foot's normal force (heel + ball), by role
            for role, side in (("back", 1 - front), ("front", front)):
                fy[role] = grf[m, 2 * side, 1] + grf[m, 2 * side + 1, 1]
                row["%s_vertical_impulse_Ns" % role] = trapezoid(fy[role], tm, np)
            # who carries the double support: the front foot's share of the two feet's normal
            # force, summed over each quarter of the phase's samples (None where neither
            # foot carries any); the paper's and the human's front leg takes the weight
            for k, (fq, bq) in enumerate(zip(np.array_split(fy["front"], 4), np.array_split(fy["back"], 4))):
                total = (fq + bq).sum()
                row["front_load_share_q%d" % (k + 1)] = float(fq.sum() / total) if total > 0 else None
            if com is not None and foot_angle is not None:
                # the CoM's change of speed split about the CoM itself (an identity, as --forces):
                # c_y F_x = Σ (c_x − r_ix) F_iy + Σ r_iy F_ix + L'_c, the force aimed from the
                # feet at the CoM (lean) and the body's spin about its CoM (spin)
                # (lean is minus the feet's moment about the point on the ground below the CoM)
                points, _ = contact_points(foot_angle[m], g, np)
                c = com[m]
                lean = -ground_moment(points, grf[m], c[:, 0], 0.0, np)
                Lc = ground_moment(points, grf[m], c[:, 0], c[:, 1], np)
                integral = lambda y: trapezoid(y, tm, np) / g["mass"]
                row["dvx_m_per_s"] = integral(grf[m, :, 0].sum(axis=1))
                row["dvx_lean_m_per_s"] = integral(lean / c[:, 1])
                row["dvx_spin_m_per_s"] = integral(Lc / c[:, 1])
        if angle is not None:
            row["front_knee_flexion_mean_deg"] = float(-np.degrees(angle[m, 3 * front + 1]).mean())
        if ankle_x is not None and com_x is not None:
            # the next swing's pendulum start is the CoM against the front ankle at toe-off: the
            # CoM's travel over the double support, less the front ankle's own move forward as
            # the foot, landed toe-up, turns flat about its heel
            a, c = ankle_x[front][m], com_x[m]
            row["front_foot_angle_hc_deg"] = float(math.degrees(foot_angle[m, 5 + 3 * front][0]))
            row["com_travel_m"] = float(c[-1] - c[0])
            row["front_ankle_shift_m"] = float(a[-1] - a[0])
            row["com_ahead_of_front_ankle_toe_off_m"] = float(c[-1] - a[-1])
        for role, side in (("back", 1 - front), ("front", front)):
            for j, name in enumerate(JOINTS):
                col = u[m, 3 * side + j]
                row["%s_%s_mean_Nm" % (role, name)] = float(col.mean())
                row["%s_%s_min_Nm" % (role, name)] = float(col.min())
                row["%s_%s_max_Nm" % (role, name)] = float(col.max())
        out.append(row)
    return out


PUSH_OFF_COLUMNS = [("duration_s", "DS (s)", "%.3f"), ("com_vx_start_m_per_s", "vx HC", "%.2f"),
                    ("com_vx_end_m_per_s", "vx TO", "%.2f"), ("com_vy_start_m_per_s", "vy HC", "%.2f"),
                    ("com_vy_end_m_per_s", "vy TO", "%.2f"), ("front_vertical_impulse_Ns", "Iy f", "%.1f"),
                    ("back_vertical_impulse_Ns", "Iy b", "%.1f")] + [
    ("front_load_share_q%d" % k, "f load%d" % k, "%.2f") for k in (1, 2, 3, 4)] + [
    ("front_knee_flexion_mean_deg", "f knee°", "%.1f")] + [
    ("%s_%s_mean_Nm" % (role, name), "%s %s" % (role[0], name), "%.1f")
    for role in ("back", "front") for name in JOINTS] + [
    ("front_foot_angle_hc_deg", "foot HC°", "%.1f"), ("com_travel_m", "CoM dx", "%.3f"),
    ("front_ankle_shift_m", "ank dx", "%+.3f"), ("com_ahead_of_front_ankle_toe_off_m", "CoM-ank", "%+.3f"),
    ("dvx_m_per_s", "dvx", "%+.3f"), ("dvx_lean_m_per_s", "lean", "%+.3f"), ("dvx_spin_m_per_s", "spin", "%+.3f")]

COLUMNS = [("T_actual_s", "T (s)", "%.3f"), ("T_planned_s", "App. B T", "%.3f"),
           ("com_vx_toe_off_m_per_s", "vx TO", "%.2f"), ("com_vx_end_m_per_s", "vx end", "%.2f"),
           ("com_vx_mean_m_per_s", "vx mean", "%.2f"),
           ("stance_ankle_active_mean_Nm", "ankle u", "%.1f"),
           ("stance_ankle_passive_mean_Nm", "passive", "%.1f"),
           ("stance_ankle_active_work_J", "W_u (J)", "%.1f"),
           ("stance_ankle_total_work_J", "W (J)", "%.1f"),
           ("stance_knee_flexion_toe_off_deg", "knee TO", "%.1f"),
           ("stance_knee_peak_extension_rate_deg_per_s", "knee°/s", "%.0f"),
           ("com_ahead_of_ankle_toe_off_m", "CoM-ank", "%+.3f"), ("com_ahead_of_ankle_end_m", "at end", "%+.3f"),
           ("swing_thigh_reference_deg", "thigh ref", "%.1f"), ("swing_thigh_peak_deg", "peak", "%.1f"),
           ("swing_thigh_end_deg", "at end", "%.1f"), ("swing_thigh_rate_toe_off_deg_per_s", "thigh°/s", "%.0f"),
           ("swing_foot_rate_toe_off_deg_per_s", "foot°/s", "%.0f"),
           ("swing_hip_peak_Nm", "hip pk", "%.1f")]


def mean_row(rows, skip, columns=None, count="swings"):
    columns = columns or COLUMNS
    kept = rows[skip:] if len(rows) > skip else rows
    if not kept:
        return None
    def mean(key):  # over the rows that have a value (a load share is None where no foot is loaded)
        values = [r[key] for r in kept if r[key] is not None]
        return sum(values) / len(values) if values else None
    return {key: mean(key) for key, _, _ in columns} | {count: len(kept)}


def main(argv):
    args = argv[1:]
    as_json = "--json" in args
    push_off = "--push-off" in args
    forces = "--forces" in args
    args = [a for a in args if a not in ("--json", "--push-off", "--forces")]
    skip = 2
    if "--skip" in args:
        k = args.index("--skip")
        try:
            skip = int(args[k + 1])
        except (IndexError, ValueError):
            print("swing_report.py: --skip needs a whole number", file=sys.stderr)
            return 2
        del args[k:k + 2]
    model = None
    if "--model" in args:
        k = args.index("--model")
        try:
            with open(args[k + 1]) as mf:
                model = json.load(mf)
            model["segments"]
        except (IndexError, OSError, ValueError, KeyError, TypeError) as e:
            print("swing_report.py: --model needs the JSON of `biped model CONFIG --json` (%s)" % e, file=sys.stderr)
            return 2
        del args[k:k + 2]
    if len(args) != 1 or skip < 0 or (push_off and forces) or (model is not None and not forces):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    try:
        import h5py
        import numpy as np
    except ImportError:
        print("swing_report.py: h5py / numpy missing (apt-get install python3-h5py)", file=sys.stderr)
        return 2
    try:
        f = h5py.File(args[0], "r")
    except OSError as e:
        print("swing_report.py: cannot open %s: %s" % (args[0], e), file=sys.stderr)
        return 2
    with f:
        if "runs/0" not in f:
            print("swing_report.py: %s holds no runs/0 (a `biped simulate` file)" % args[0], file=sys.stderr)
            return 2
        run = f["runs/0"]
        if "steps" not in run:
            print("swing_report.py: %s holds no /runs/0/steps (the step records of a walk, "
                  "controller.type qdmc)" % args[0], file=sys.stderr)
            return 2
        if forces and not all(k in run for k in ("q", "com", "grf")):
            print("swing_report.py: --forces needs /runs/0/q, com and grf", file=sys.stderr)
            return 2
        rows = push_offs(run, np) if push_off else force_splits(run, np, model) if forces else swings(run, np)
    columns, kind, side_key = (PUSH_OFF_COLUMNS, "push_offs", "front_side") if push_off else \
        (FORCE_COLUMNS, "swings", "swing_side") if forces else (COLUMNS, "swings", "swing_side")
    columns = [c for c in columns if all(c[0] in r for r in rows)]  # a file without q or com: fewer
    mean = mean_row(rows, skip, columns, kind)
    if as_json:
        print(json.dumps({kind: rows, "mean": mean, "skip": skip}, indent=1))
        return 0
    print("%-5s %-5s " % ("step", "front" if push_off else "leg") + " ".join("%8s" % h for _, h, _ in columns))
    for r in rows:
        print("%-5d %-5s " % (r["step"], r[side_key]) +
              " ".join("%8s" % ("—" if r[k] is None else fmt % r[k]) for k, _, fmt in columns))
    if mean:
        print("%-11s " % ("mean %d on" % (skip + 1) if len(rows) > skip else "mean") +
              " ".join("%8s" % ("—" if mean[k] is None else fmt % mean[k]) for k, _, fmt in columns))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
