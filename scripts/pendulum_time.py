#!/usr/bin/python3
"""App. B's swing time for a given pendulum start: how long a point-mass inverted pendulum
(massless rod of length l on the stance ankle, no ankle moment) takes to carry the CoM from
x0 to x_end (horizontal distances ahead of the ankle, m; < 0 behind), starting with
horizontal speed v.

    /usr/bin/python3 scripts/pendulum_time.py X0 [X0 ...] [--v 1.24] [--l 1.029] [--end 0.323]

    theta'' = (g / l) sin(theta),  theta(0) = asin(x0 / l),  theta'(0) = v / (l cos theta(0))

integrated by classical RK4 (step 1e-5 s) to the first time theta reaches asin(x_end / l).
The defaults are the basic gait's swings (scripts/swing_report.py on output/basic_gait.h5,
means from swing 3 on: the CoM 1.029 m from the stance ankle, V_TO 1.24 m/s, +0.323 m ahead of
it at the swing's end). biped's own App. B (src/gait/reconstruction.hpp) finds the end from the
heel-contact pose instead, so its T differs a little (0.472 s there against 0.459 s here for
x0 = -0.213 m); this script is for what-ifs about the start. Exit code 2 for bad arguments
or an end the pendulum never reaches (it falls back).
"""
import argparse
import math
import sys

G = 9.81


def swing_time(x0, v, l, x_end, h=1e-5, t_max=3.0):
    """Seconds from x0 to x_end, or None if the pendulum does not get there within t_max."""
    th, w = math.asin(x0 / l), v / (l * math.cos(math.asin(x0 / l)))
    th_end = math.asin(x_end / l)
    k = G / l
    t = 0.0
    while t < t_max:
        k1t, k1w = w, k * math.sin(th)
        k2t, k2w = w + 0.5 * h * k1w, k * math.sin(th + 0.5 * h * k1t)
        k3t, k3w = w + 0.5 * h * k2w, k * math.sin(th + 0.5 * h * k2t)
        k4t, k4w = w + h * k3w, k * math.sin(th + h * k3t)
        th1 = th + h / 6 * (k1t + 2 * k2t + 2 * k3t + k4t)
        w1 = w + h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w)
        if th1 >= th_end:
            return t + h * (th_end - th) / (th1 - th)  # linear inside the last step
        if w1 <= 0.0:
            return None  # stopped before the end: falls back
        th, w, t = th1, w1, t + h
    return None


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("x0", type=float, nargs="+", help="CoM ahead of the stance ankle at toe-off (m)")
    ap.add_argument("--v", type=float, default=1.24, help="CoM horizontal speed at toe-off (m/s)")
    ap.add_argument("--l", type=float, default=1.029, help="ankle-CoM distance (m)")
    ap.add_argument("--end", type=float, default=0.323, help="CoM ahead of the ankle at the swing's end (m)")
    a = ap.parse_args(argv)
    if not (a.l > 0 and a.v > 0 and abs(a.end) < a.l and all(abs(x) < a.l and x < a.end for x in a.x0)):
        ap.error("expected l > 0, v > 0 and |x0| < l, |end| < l, x0 < end")
    rc = 0
    for x0 in a.x0:
        t = swing_time(x0, a.v, a.l, a.end)
        if t is None:
            print(f"x0 {x0:+.3f} m: does not reach {a.end:+.3f} m (falls back)")
            rc = 2
        else:
            print(f"x0 {x0:+.3f} m: T {t:.3f} s (v {a.v} m/s, l {a.l} m, end {a.end:+.3f} m)")
    return rc


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
