#!/usr/bin/python3
"""Draw an S x V_TO sweep (an HDF5 file of `biped sweep`) as Figs. 15-18 of van der Kooij
et al. (2003), Sect. 3.3.2.

Usage: /usr/bin/python3 scripts/plot_sweep.py FILE.h5 [--out DIR]

Writes PNGs into DIR (default output/), named <stem>_<figure>.png, <stem> the file's name
without .h5:
  fig15_feasible        (a) step length S against stride frequency, one line per push-off
                        speed V_TO, walked points only (the paper's Fig. 15); (b) the
                        feasible region: every grid point (V_TO, S) by its outcome
  fig16_energy          E_m against S per V_TO (walked points), S* marked (Fig. 16)
  fig17_optimal_step    S* against the mean walking speed V at S* (diamonds), the least-
                        squares fit S* = a V + b, and the paper's line a = 0.31, b = 0.33
                        (Fig. 17)
  fig18_optimal_energy  E_m* against V (Fig. 18)
When /analysis was written with --replicates KEY, every figure shows the S x V_TO cells, each
the mean of its walking replicates (the analysis's rule, analysis/sweep_analysis.hpp).
S*, E_m*, V and the fit come from the file's /analysis group (`biped analyze FILE.h5`
writes it: S* refined by a parabola); without it they are the grid minima of E_m per line
and a numpy fit, and the figures say so. A file where nothing walked still gives the four
figures, each saying so, and a line on stderr; the exit code is 0.

Exit codes: 0 success; 2 bad usage, or FILE missing, unreadable or not a sweep file.
Needs numpy, h5py and matplotlib (Debian's /usr/bin/python3: python3-h5py, python3-matplotlib).
"""
import argparse
import math
import os
import sys

try:
    import numpy as np
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:  # pragma: no cover
    sys.stderr.write(f"plot_sweep: {e}; run with Debian's /usr/bin/python3 (python3-h5py, python3-matplotlib)\n")
    sys.exit(2)

S_KEY = "gait.step_length"
V_KEY = "gait.push_off_speed"
PAPER_A, PAPER_B = 0.31, 0.33
STATUS_NAMES = {-1: "not run", 0: "walked", 1: "fell", 2: "failed"}
STATUS_STYLE = {-1: ("lightgrey", "."), 0: ("tab:green", "o"), 1: ("tab:red", "x"), 2: ("black", "s")}


def fail(msg):
    sys.stderr.write(f"plot_sweep: {msg}\n")
    sys.exit(2)


def read(path):
    """The sweep's points and its /analysis (None when absent)."""
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        fail(f"cannot open '{path}': {e}")
    with f:
        if f.attrs.get("kind") != "sweep":
            fail(f"'{path}' is not a sweep file (no root attribute kind = 'sweep')")
        pts = f["points"]
        if S_KEY not in pts:
            fail(f"'{path}': the grid has no axis {S_KEY}")
        d = {
            "S": pts[S_KEY][:],
            "status": pts["status"][:].astype(int),
            "E_m": pts["E_m"][:],
            "speed": pts["mean_speed"][:],
            "freq": pts["stride_frequency"][:],
        }
        n = len(d["S"])
        if V_KEY in pts:
            d["V_TO"] = pts[V_KEY][:]
        else:
            d["V_TO"] = np.full(n, np.nan)
        d["analysis"] = None
        if "analysis/lines" in f:
            g = f["analysis"]
            L = g["lines"]
            d["analysis"] = {
                "V_TO": L["push_off_speed"][:],
                "has": L["has_optimum"][:].astype(bool),
                "S": L["optimal_step_length"][:],
                "E": L["optimal_E_m"][:],
                "V": L["speed_at_optimum"][:],
                "refined": L["refined"][:].astype(bool),
                "fit": (bool(g.attrs["fit_valid"]), float(g.attrs["fit_a"]), float(g.attrs["fit_b"]),
                        float(g.attrs["fit_r2"])),
            }
        # walked points that biped analyze --max-flight left out (a flight phase that long or
        # longer): drawn apart, not as walked
        d["flew"] = np.zeros(n, dtype=bool)
        d["max_flight"] = float(f["analysis"].attrs.get("max_flight", np.inf)) if "analysis" in f else np.inf
        if np.isfinite(d["max_flight"]) and "longest_flight" in pts:
            d["flew"] = (d["status"] == 0) & (pts["longest_flight"][:] >= d["max_flight"])
        d["title"] = str(f.attrs.get("description", "")) or os.path.basename(path)
        rkey = f["analysis"].attrs.get("replicate_key", "") if "analysis" in f else ""
        rkey = rkey.decode() if isinstance(rkey, bytes) else str(rkey)
        if rkey:
            flight = pts["longest_flight"][:] if "longest_flight" in pts else np.full(n, np.nan)
            d = replicate_cells(d, flight, float(f["analysis"].attrs.get("min_walked_fraction", 0.5)))
            d["title"] += f" (mean over the {rkey} replicates)"
    return d


def replicate_cells(d, flight, min_fraction):
    """The points of a sweep with a replicate axis (biped analyze --replicates) as its cells,
    by analysis/sweep_analysis.hpp's rule: a replicate walks when it walked without a flight
    of max_flight or more; a cell walks when at least min_fraction of its replicates do, with
    their means; else not run if any replicate was not run, fell if any fell, else failed."""
    keys = list(dict.fromkeys(zip(d["S"].tolist(), d["V_TO"].tolist())))
    out = {k: [] for k in ("S", "V_TO", "status", "E_m", "speed", "freq")}
    for S, V in keys:
        m = (d["S"] == S) & ((d["V_TO"] == V) | (np.isnan(V) & np.isnan(d["V_TO"])))
        st = d["status"][m]
        walk = (st == 0) & ~(flight[m] >= d["max_flight"])
        n = int(walk.sum())
        out["S"].append(S)
        out["V_TO"].append(V)
        if n >= 1 and n >= min_fraction * len(st) - 1e-12:
            out["status"].append(0)
            for k in ("E_m", "speed", "freq"):
                out[k].append(float(np.mean(d[k][m][walk])))
        else:
            out["status"].append(-1 if (st == -1).any() else 1 if (st == 1).any() else 2)
            for k in ("E_m", "speed", "freq"):
                out[k].append(np.nan)
    cells = dict(d)
    cells.update({k: np.array(v, dtype=int if k == "status" else float) for k, v in out.items()})
    cells["flew"] = np.zeros(len(keys), dtype=bool)  # the flight rule was applied per replicate
    return cells


def optima(d):
    """Per V_TO: (V_TO, S*, E_m*, V at S*); from /analysis, or the grid minima."""
    a = d["analysis"]
    if a is not None:
        rows = [(v, s, e, w) for v, h, s, e, w in zip(a["V_TO"], a["has"], a["S"], a["E"], a["V"]) if h]
        return rows, "from /analysis (S* refined by a parabola where possible)"
    rows = []
    for v in np.unique(d["V_TO"]):
        m = (d["V_TO"] == v) & (d["status"] == 0) & ~d["flew"] & np.isfinite(d["E_m"])
        if m.sum() < 2:
            continue
        i = np.flatnonzero(m)[np.argmin(d["E_m"][m])]
        rows.append((v, d["S"][i], d["E_m"][i], d["speed"][i]))
    return rows, "grid minima (run biped analyze for refined S*)"


def nothing(ax, d):
    counts = ", ".join(f"{np.sum(d['status'] == k)} {name}" for k, name in STATUS_NAMES.items() if np.sum(d["status"] == k))
    ax.text(0.5, 0.5, f"nothing walked\n({len(d['S'])} points: {counts})", transform=ax.transAxes, ha="center",
            va="center", fontsize=12, color="tab:red")


def lines_by_speed(d):
    vs = np.unique(d["V_TO"][np.isfinite(d["V_TO"])]) if np.isfinite(d["V_TO"]).any() else [np.nan]
    cmap = plt.get_cmap("viridis")
    return [(v, cmap(i / max(1, len(vs) - 1))) for i, v in enumerate(vs)]


def fig15(d, out):
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.5))
    walked = (d["status"] == 0) & ~d["flew"]
    for v, c in lines_by_speed(d):
        m = walked & ((d["V_TO"] == v) | (np.isnan(v) & np.isnan(d["V_TO"]))) & np.isfinite(d["freq"])
        if m.any():
            o = np.argsort(d["freq"][m])
            a.plot(d["freq"][m][o], d["S"][m][o], "o-", color=c, ms=3, label=f"V_TO {v:.2f}")
    a.set_xlabel("stride frequency (Hz)")
    a.set_ylabel("step length S (m)")
    a.set_title("(a) S against stride frequency (walked)")
    if walked.any():
        a.legend(fontsize=7)
    else:
        nothing(a, d)
    for k, (color, marker) in STATUS_STYLE.items():
        m = (d["status"] == k) & ~d["flew"]
        if m.any():
            b.scatter(d["V_TO"][m], d["S"][m], c=color, marker=marker, s=14, label=STATUS_NAMES[k])
    if d["flew"].any():
        m = d["flew"]
        b.scatter(d["V_TO"][m], d["S"][m], c="#e08000", marker="^", s=18,
                  label=f"walked, a flight of {d['max_flight']:g} s or more (left out)")
    b.set_xlabel("push-off speed V_TO (m/s)")
    b.set_ylabel("commanded step length S (m)")
    b.set_title("(b) feasible region: outcome of every grid point")
    b.legend(fontsize=7)
    fig.suptitle(f"Fig. 15: {d['title']}", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def fig16(d, rows, source, out):
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    walked = (d["status"] == 0) & ~d["flew"]
    for v, c in lines_by_speed(d):
        m = walked & (d["V_TO"] == v) & np.isfinite(d["E_m"])
        if m.any():
            o = np.argsort(d["S"][m])
            ax.plot(d["S"][m][o], d["E_m"][m][o], "o-", color=c, ms=3, label=f"V_TO {v:.2f}")
    for v, s, e, _ in rows:
        ax.plot([s], [e], "kD", ms=5)
    if rows:
        ax.plot([], [], "kD", ms=5, label="S*, E_m*")
    ax.set_xlabel("step length S (m)")
    ax.set_ylabel("E_m (J/(kg m))")
    ax.set_title(f"Fig. 16: E_m(S) per V_TO; S* {source}", fontsize=9)
    if walked.any():
        ax.legend(fontsize=7)
    else:
        nothing(ax, d)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def fit_of(d, rows):
    a = d["analysis"]
    if a is not None:
        return a["fit"]
    v = np.array([r[3] for r in rows], dtype=float)
    s = np.array([r[1] for r in rows], dtype=float)
    ok = np.isfinite(v) & np.isfinite(s)
    if ok.sum() < 2 or np.ptp(v[ok]) == 0:
        return (False, math.nan, math.nan, math.nan)
    A, B = np.polyfit(v[ok], s[ok], 1)
    res = s[ok] - (A * v[ok] + B)
    tot = np.sum((s[ok] - s[ok].mean()) ** 2)
    return (True, A, B, 1 - np.sum(res**2) / tot if tot > 0 else math.nan)


def fig17(d, rows, source, out):
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    v = np.array([r[3] for r in rows], dtype=float)
    s = np.array([r[1] for r in rows], dtype=float)
    ax.plot(v, s, "D", color="tab:blue", label="S* (model)")
    lo = np.nanmin(v) if np.isfinite(v).any() else 0.8
    hi = np.nanmax(v) if np.isfinite(v).any() else 1.5
    xs = np.linspace(min(lo, 0.8) - 0.05, max(hi, 1.5) + 0.05, 50)
    ax.plot(xs, PAPER_A * xs + PAPER_B, "--", color="grey", label=f"paper: S* = {PAPER_A} V + {PAPER_B}")
    valid, A, B, r2 = fit_of(d, rows)
    if valid:
        ax.plot(xs, A * xs + B, "-", color="tab:blue", label=f"fit: S* = {A:.3f} V + {B:.3f} (r² {r2:.3f})")
    ax.set_xlabel("mean walking speed V at S* (m/s)")
    ax.set_ylabel("optimal step length S* (m)")
    ax.set_title(f"Fig. 17: S* against V; {source}", fontsize=9)
    ax.legend(fontsize=8)
    if not rows:
        nothing(ax, d)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def fig18(d, rows, source, out):
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    v = np.array([r[3] for r in rows], dtype=float)
    e = np.array([r[2] for r in rows], dtype=float)
    ax.plot(v, e, "D-", color="tab:blue", label="E_m* (model)")
    ax.set_xlabel("mean walking speed V at S* (m/s)")
    ax.set_ylabel("E_m* (J/(kg m))")
    ax.set_title(f"Fig. 18: E_m at S* against V; {source}", fontsize=9)
    ax.legend(fontsize=8)
    if not rows:
        nothing(ax, d)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description="Figs. 15-18 of a biped sweep file")
    p.add_argument("file")
    p.add_argument("-o", "--out", default="output", help="folder for the PNGs (default output/)")
    a = p.parse_args()
    if not os.path.exists(a.file):
        fail(f"'{a.file}' does not exist")
    d = read(a.file)
    os.makedirs(a.out, exist_ok=True)
    stem = os.path.splitext(os.path.basename(a.file))[0]
    rows, source = optima(d)
    outs = {name: os.path.join(a.out, f"{stem}_{name}.png")
            for name in ("fig15_feasible", "fig16_energy", "fig17_optimal_step", "fig18_optimal_energy")}
    fig15(d, outs["fig15_feasible"])
    fig16(d, rows, source, outs["fig16_energy"])
    fig17(d, rows, source, outs["fig17_optimal_step"])
    fig18(d, rows, source, outs["fig18_optimal_energy"])
    if not (d["status"] == 0).any():
        sys.stderr.write(f"plot_sweep: nothing walked in '{a.file}' ({len(d['S'])} points): the figures say so\n")
    for path in outs.values():
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
